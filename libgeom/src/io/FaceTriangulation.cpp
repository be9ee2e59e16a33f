// Splitting the polygonal faces of OBJ, PLY and OFF files into triangles: fan for convex faces
// (Figure 16 (b) of the course notes), ear clipping for the rest (Meisters 1975, "Polygons have
// ears"), in the plane of the face's Newell normal.
#include <cmath>

#include "io/MeshIOCommon.h"

namespace isolab::geom::detail {

namespace {

/// Twice the signed area of the 2D triangle (a, b, c): > 0 when counter-clockwise.
double area2(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/// Above this many corners a non-convex face is fanned: ear clipping costs O(n^2) or more.
constexpr std::size_t kEarClipLimit = 512;

thread_local PolygonCapture* activeCapture = nullptr;

}  // namespace

PolygonCapture::PolygonCapture() : m_previous(activeCapture) { activeCapture = this; }
PolygonCapture::~PolygonCapture() { activeCapture = m_previous; }
PolygonCapture* PolygonCapture::active() { return activeCapture; }

const std::vector<std::array<std::uint32_t, 3>>& FaceTriangulator::split(const std::vector<std::uint32_t>& ids,
                                                                       const std::vector<std::array<float, 3>>& positions,
                                                                       FaceTally& tally) {
    const auto& triangles = splitFace(ids, positions, tally);
    if (PolygonCapture* capture = activeCapture; capture && !triangles.empty()) {
        const bool plain = ids.size() == 3 && triangles.size() == 1 && triangles[0] == std::array<std::uint32_t, 3>{0, 1, 2};
        if (plain) capture->vertices.insert(capture->vertices.end(), ids.begin(), ids.end());
        else
            for (std::uint32_t slot : m_slots) capture->vertices.push_back(ids[slot]);
        capture->starts.push_back(static_cast<std::uint32_t>(capture->vertices.size()));
    }
    return triangles;
}

const std::vector<std::array<std::uint32_t, 3>>& FaceTriangulator::splitFace(const std::vector<std::uint32_t>& ids,
                                                                           const std::vector<std::array<float, 3>>& positions,
                                                                           FaceTally& tally) {
    m_triangles.clear();
    const std::size_t n = ids.size();
    if (n == 3 && ids[0] != ids[1] && ids[1] != ids[2] && ids[2] != ids[0]) {
        m_triangles.push_back({0, 1, 2});
        return m_triangles;
    }
    // Merge consecutive repeats (zero-length edges), also across the closing edge.
    m_slots.clear();
    for (std::uint32_t i = 0; i < n; ++i)
        if (m_slots.empty() || ids[m_slots.back()] != ids[i]) m_slots.push_back(i);
    while (m_slots.size() > 1 && ids[m_slots.back()] == ids[m_slots.front()]) m_slots.pop_back();
    bool repeated = m_slots.size() != n;
    // A vertex visited twice may be the bridge of a keyhole face (a face with a hole); more often
    // than that is no polygon at all: keep the distinct corners in first-seen order.
    bool keyhole = false;
    if (m_slots.size() > 3) {
        std::vector<std::uint32_t> sorted;
        sorted.reserve(m_slots.size());
        for (std::uint32_t s : m_slots) sorted.push_back(ids[s]);
        std::sort(sorted.begin(), sorted.end());
        std::size_t most = 1;
        for (std::size_t i = 1, run = 1; i < sorted.size(); ++i) {
            run = sorted[i] == sorted[i - 1] ? run + 1 : 1;
            most = std::max(most, run);
        }
        keyhole = most == 2;
        if (most > 2) {
            std::vector<std::uint32_t> distinct;
            for (std::uint32_t s : m_slots) {
                bool seen = false;
                for (std::uint32_t d : distinct) seen = seen || ids[d] == ids[s];
                if (!seen) distinct.push_back(s);
            }
            m_slots = std::move(distinct);
            repeated = true;
        }
    }
    const std::size_t k = m_slots.size();
    if (k < 3) {
        ++tally.tooSmall;
        return m_triangles;
    }
    if (repeated) ++tally.repeats;
    const auto fan = [this, k] {
        m_triangles.clear();
        for (std::size_t j = 1; j + 1 < k; ++j) m_triangles.push_back({m_slots[0], m_slots[j], m_slots[j + 1]});
    };
    if (k == 3) {
        fan();
        return m_triangles;
    }
    ++tally.polygons;
    tally.fromPolygons += k - 2;

    // Newell's normal; the face is projected on the plane of the two other axes, counter-clockwise.
    double normal[3] = {0, 0, 0};
    for (std::size_t i = 0; i < k; ++i) {
        const auto& a = positions[ids[m_slots[i]]];
        const auto& b = positions[ids[m_slots[(i + 1) % k]]];
        for (int c = 0; c < 3; ++c) {
            const int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
            normal[c] += (static_cast<double>(a[c1]) - b[c1]) * (static_cast<double>(a[c2]) + b[c2]);
        }
    }
    int axis = 0;
    for (int c = 1; c < 3; ++c)
        if (std::abs(normal[c]) > std::abs(normal[axis])) axis = c;
    if (!(std::abs(normal[axis]) > 0)) {  // zero area or NaN: nothing to clip
        ++tally.notSimple;
        fan();
        return m_triangles;
    }
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const double flip = normal[axis] > 0 ? 1.0 : -1.0;
    m_points.resize(k);
    for (std::size_t i = 0; i < k; ++i) {
        const auto& p = positions[ids[m_slots[i]]];
        m_points[i] = {flip * p[static_cast<std::size_t>(u)], static_cast<double>(p[static_cast<std::size_t>(v)])};
    }
    bool convex = !keyhole;
    for (std::size_t i = 0; i < k && convex; ++i) convex = area2(m_points[(i + k - 1) % k], m_points[i], m_points[(i + 1) % k]) >= 0;
    if (convex) {
        fan();
        return m_triangles;
    }
    if (k > kEarClipLimit || !earClip(tally)) {
        ++tally.notSimple;
        fan();
    }
    return m_triangles;
}

bool FaceTriangulator::earClip(FaceTally& tally) {
    const std::size_t k = m_slots.size();
    m_prev.resize(k);
    m_next.resize(k);
    for (std::uint32_t i = 0; i < k; ++i) {
        m_prev[i] = static_cast<std::uint32_t>((i + k - 1) % k);
        m_next[i] = static_cast<std::uint32_t>((i + 1) % k);
    }
    const auto same = [this](std::uint32_t a, std::uint32_t b) { return m_points[a] == m_points[b]; };
    // An ear: a convex corner whose triangle holds no other corner (corners at the same place as
    // the triangle's own, as on a keyhole's bridge, do not count). Collinear corners are clipped
    // only when nothing else can be (@p flat).
    const auto isEar = [&](std::uint32_t i, bool flat) {
        const std::uint32_t a = m_prev[i], c = m_next[i];
        const double area = area2(m_points[a], m_points[i], m_points[c]);
        if (flat ? area < 0 : area <= 0) return false;
        for (std::uint32_t j = m_next[c]; j != a; j = m_next[j]) {
            if (same(j, a) || same(j, i) || same(j, c)) continue;
            const auto& q = m_points[j];
            if (area2(m_points[a], m_points[i], q) >= 0 && area2(m_points[i], m_points[c], q) >= 0 &&
                area2(m_points[c], m_points[a], q) >= 0)
                return false;
        }
        return true;
    };
    m_triangles.clear();
    std::size_t remaining = k;
    std::uint32_t i = 0;
    std::size_t stall = 0;
    bool flat = false;
    while (remaining > 3) {
        if (isEar(i, flat)) {
            m_triangles.push_back({m_slots[m_prev[i]], m_slots[i], m_slots[m_next[i]]});
            m_next[m_prev[i]] = m_next[i];
            m_prev[m_next[i]] = m_prev[i];
            i = m_prev[i];
            --remaining;
            stall = 0;
            flat = false;
            continue;
        }
        i = m_next[i];
        if (++stall > remaining) {
            if (flat) return false;  // no ear at all: the face crosses itself
            flat = true;
            stall = 0;
        }
    }
    m_triangles.push_back({m_slots[m_prev[i]], m_slots[i], m_slots[m_next[i]]});
    ++tally.earClipped;
    return true;
}

}  // namespace isolab::geom::detail
