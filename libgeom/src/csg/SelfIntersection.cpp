#include "isolab/geom/SelfIntersection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "isolab/geom/Vector3.h"

namespace isolab::geom {

namespace {

Vector3 at(const TriangleMesh& m, std::uint32_t i) {
    const auto& p = m.positions[i];
    return {p[0], p[1], p[2]};
}

/// Möller–Trumbore: does the closed segment p0p1 meet triangle abc (boundary included)?
bool segmentHitsTriangle(const Vector3& p0, const Vector3& p1, const Vector3& a, const Vector3& b, const Vector3& c) {
    const Vector3 d = p1 - p0, e1 = b - a, e2 = c - a;
    const Vector3 h = cross(d, e2);
    const double det = dot(e1, h);
    const double scale = length(e1) * length(e2) * length(d);
    if (std::abs(det) <= 1e-12 * scale) return false;  // parallel or coplanar: not reported
    const double f = 1 / det;
    const Vector3 s = p0 - a;
    const double u = f * dot(s, h);
    if (u < 0 || u > 1) return false;
    const Vector3 q = cross(s, e1);
    const double v = f * dot(d, q);
    if (v < 0 || u + v > 1) return false;
    const double t = f * dot(e2, q);
    return t >= 0 && t <= 1;
}

bool trianglesIntersect(const TriangleMesh& m, const std::array<std::uint32_t, 3>& s, const std::array<std::uint32_t, 3>& t) {
    const Vector3 sa = at(m, s[0]), sb = at(m, s[1]), sc = at(m, s[2]);
    const Vector3 ta = at(m, t[0]), tb = at(m, t[1]), tc = at(m, t[2]);
    const Vector3 sv[3] = {sa, sb, sc}, tv[3] = {ta, tb, tc};
    for (int k = 0; k < 3; ++k) {
        if (segmentHitsTriangle(sv[k], sv[(k + 1) % 3], ta, tb, tc)) return true;
        if (segmentHitsTriangle(tv[k], tv[(k + 1) % 3], sa, sb, sc)) return true;
    }
    return false;
}

bool shareVertex(const std::array<std::uint32_t, 3>& s, const std::array<std::uint32_t, 3>& t) {
    for (auto a : s)
        for (auto b : t)
            if (a == b) return true;
    return false;
}

}  // namespace

std::optional<std::pair<std::uint32_t, std::uint32_t>> findSelfIntersection(const TriangleMesh& mesh) {
    const std::size_t f = mesh.triangles.size();
    if (f < 2) return std::nullopt;
    // Triangle bounding boxes and the mean extent, which sets the grid cell.
    std::vector<std::array<double, 6>> boxes(f);
    double lo[3] = {1e300, 1e300, 1e300}, mean = 0;
    for (std::size_t i = 0; i < f; ++i) {
        auto& bx = boxes[i];
        bx = {1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
        for (const auto v : mesh.triangles[i])
            for (int a = 0; a < 3; ++a) {
                bx[a] = std::min<double>(bx[a], mesh.positions[v][a]);
                bx[3 + a] = std::max<double>(bx[3 + a], mesh.positions[v][a]);
            }
        for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], bx[a]);
        mean += std::max({bx[3] - bx[0], bx[4] - bx[1], bx[5] - bx[2]});
    }
    mean /= static_cast<double>(f);
    double cell = mean > 0 ? 2 * mean : 1.0;
    struct Entry {
        std::uint64_t key;
        std::uint32_t triangle;
        bool operator<(const Entry& o) const { return key < o.key || (key == o.key && triangle < o.triangle); }
    };
    std::vector<Entry> entries;
    const auto cellOf = [&](double x, int a) { return static_cast<std::int64_t>(std::floor((x - lo[a]) / cell)); };
    for (;;) {
        entries.clear();
        bool tooMany = false;
        for (std::size_t i = 0; i < f && !tooMany; ++i) {
            const auto& bx = boxes[i];
            for (auto z = cellOf(bx[2], 2); z <= cellOf(bx[5], 2); ++z)
                for (auto y = cellOf(bx[1], 1); y <= cellOf(bx[4], 1); ++y)
                    for (auto x = cellOf(bx[0], 0); x <= cellOf(bx[3], 0); ++x)
                        entries.push_back({(static_cast<std::uint64_t>(z) << 42) | (static_cast<std::uint64_t>(y) << 21) |
                                               static_cast<std::uint64_t>(x),
                                           static_cast<std::uint32_t>(i)});
            tooMany = entries.size() > 16 * f + 1024;
        }
        if (!tooMany) break;
        cell *= 2;  // a few huge triangles: coarser cells
    }
    std::sort(entries.begin(), entries.end());
    std::optional<std::pair<std::uint32_t, std::uint32_t>> best;
    for (std::size_t g = 0; g < entries.size();) {
        std::size_t e = g;
        while (e < entries.size() && entries[e].key == entries[g].key) ++e;
        const std::uint64_t key = entries[g].key;
        for (std::size_t p = g; p < e; ++p)
            for (std::size_t q = p + 1; q < e; ++q) {
                const std::uint32_t i = entries[p].triangle, j = entries[q].triangle;
                if (best && i >= best->first) continue;
                const auto& bi = boxes[i];
                const auto& bj = boxes[j];
                bool overlap = true;
                std::uint64_t firstKey = 0;
                for (int a = 0; a < 3 && overlap; ++a) {
                    overlap = bi[a] <= bj[3 + a] && bj[a] <= bi[3 + a];
                    // Test each pair once: in the lowest cell their boxes share.
                    firstKey |= static_cast<std::uint64_t>(cellOf(std::max(bi[a], bj[a]), a)) << (21 * a);
                }
                if (!overlap || firstKey != key) continue;
                if (shareVertex(mesh.triangles[i], mesh.triangles[j])) continue;
                if (trianglesIntersect(mesh, mesh.triangles[i], mesh.triangles[j]))
                    if (!best || std::pair{i, j} < *best) best = std::pair{i, j};
            }
        g = e;
    }
    return best;
}

Status checkSolid(const TriangleMesh& mesh, const std::string& name, bool checkIntersections) {
    const auto vertexCount = mesh.positions.size();
    const auto fail = [&](std::size_t face, const std::string& message) {
        return Status::failure(message, name + " face " + std::to_string(face));
    };
    if (mesh.triangles.empty()) return Status::failure("the mesh has no triangles", name);
    struct DirectedEdge {
        std::uint32_t lo, hi, face;
        bool forward;
        bool operator<(const DirectedEdge& o) const { return lo < o.lo || (lo == o.lo && (hi < o.hi || (hi == o.hi && face < o.face))); }
    };
    std::vector<DirectedEdge> edges;
    edges.reserve(mesh.triangles.size() * 3);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        for (const auto v : t)
            if (v >= vertexCount) return fail(i, "vertex index " + std::to_string(v) + " is out of range");
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return fail(i, "the triangle repeats a vertex");
        if (lengthSquared(cross(at(mesh, t[1]) - at(mesh, t[0]), at(mesh, t[2]) - at(mesh, t[0]))) == 0)
            return fail(i, "the triangle has zero area");
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[k], b = t[(k + 1) % 3];
            edges.push_back({std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(i), a < b});
        }
    }
    std::sort(edges.begin(), edges.end());
    for (std::size_t g = 0; g < edges.size();) {
        std::size_t e = g;
        while (e < edges.size() && edges[e].lo == edges[g].lo && edges[e].hi == edges[g].hi) ++e;
        const std::string edge = "edge (" + std::to_string(edges[g].lo) + ", " + std::to_string(edges[g].hi) + ")";
        if (e - g == 1) return fail(edges[g].face, edge + " is in only one triangle: the mesh is open");
        if (e - g > 2)
            return fail(edges[g + 2].face, edge + " is in " + std::to_string(e - g) + " triangles: the mesh is not manifold");
        if (edges[g].forward == edges[g + 1].forward)
            return fail(edges[g + 1].face, edge + " is used twice in the same direction: inconsistent orientation");
        g = e;
    }
    // Vertex fans: with every edge in two triangles each vertex's link is a union of cycles; it must
    // be one cycle (a single disc), or two solids touch at the vertex.
    struct Corner {
        std::uint32_t vertex, next, prev, face;
        bool operator<(const Corner& o) const { return vertex < o.vertex || (vertex == o.vertex && next < o.next); }
    };
    std::vector<Corner> corners;
    corners.reserve(mesh.triangles.size() * 3);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        for (int k = 0; k < 3; ++k) corners.push_back({t[k], t[(k + 1) % 3], t[(k + 2) % 3], static_cast<std::uint32_t>(i)});
    }
    std::sort(corners.begin(), corners.end());
    for (std::size_t g = 0; g < corners.size();) {
        std::size_t e = g;
        while (e < corners.size() && corners[e].vertex == corners[g].vertex) ++e;
        // Walk the fan: from a corner (v, n, p), the next corner round v is the one whose 'next' is p.
        std::size_t visited = 1;
        std::uint32_t at0 = corners[g].next, cur = corners[g].prev;
        while (cur != at0 && visited <= e - g) {
            const auto it = std::lower_bound(corners.begin() + static_cast<std::ptrdiff_t>(g),
                                             corners.begin() + static_cast<std::ptrdiff_t>(e),
                                             Corner{corners[g].vertex, cur, 0, 0});
            if (it == corners.begin() + static_cast<std::ptrdiff_t>(e) || it->next != cur) break;
            cur = it->prev;
            ++visited;
        }
        if (visited != e - g)
            return fail(corners[g].face, "vertex " + std::to_string(corners[g].vertex) +
                                             ": its triangles form more than one fan (the surface touches itself there)");
        g = e;
    }
    if (checkIntersections)
        if (const auto hit = findSelfIntersection(mesh))
            return fail(hit->first, "the mesh intersects itself: triangles " + std::to_string(hit->first) + " and " +
                                        std::to_string(hit->second) + " cross");
    return Ok{};
}

}  // namespace isolab::geom
