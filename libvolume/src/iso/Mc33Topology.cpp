// Marching Cubes 33 cell topology (Chernyaev 1995; Custodio et al. 2013; Lewiner et al. 2003),
// derived from the trilinear interpolant. See Mc33Topology.h for the approach.
#include "iso/Mc33Topology.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "isolab/geom/Math.h"
#include "isolab/geom/Result.h"

namespace isolab::volume::detail {
namespace {

using geom::Vec3d;

std::size_t u(int i) { return static_cast<std::size_t>(i); }

struct Face {
    std::array<int, 4> q{};  // corners in cyclic order
    Vec3d outwardNormal;
};

const std::array<Face, 6>& faces() {
    static const std::array<Face, 6> all = [] {
        std::array<Face, 6> f{};
        for (int axis = 0; axis < 3; ++axis) {
            const int b = (axis + 1) % 3, c = (axis + 2) % 3;
            for (int side = 0; side < 2; ++side) {
                auto corner = [&](int vb, int vc) { return (side << axis) | (vb << b) | (vc << c); };
                Face& face = f[u(2 * axis + side)];
                face.q = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
                face.outwardNormal[axis] = side == 0 ? -1.0 : 1.0;
            }
        }
        return f;
    }();
    return all;
}

bool isAmbiguous(int mask, const std::array<int, 4>& q) {
    auto in = [mask](int c) { return ((mask >> c) & 1) != 0; };
    return in(q[0]) == in(q[2]) && in(q[1]) == in(q[3]) && in(q[0]) != in(q[1]);
}

/// Small union-find over at most 64 elements.
struct UnionFind {
    std::array<int8_t, 64> parent{};
    explicit UnionFind(int n) { for (int i = 0; i < n; ++i) parent[u(i)] = static_cast<int8_t>(i); }
    int find(int x) {
        while (parent[u(x)] != x) x = parent[u(x)] = parent[u(parent[u(x)])];
        return x;
    }
    bool unite(int a, int b) {
        a = find(a), b = find(b);
        if (a == b) return false;
        parent[u(std::max(a, b))] = static_cast<int8_t>(std::min(a, b));
        return true;
    }
};

void addTriangle(Mc33Polygons& p, int a, int b, int c) {
    ISOLAB_CHECK(p.triangleCount < kMc33MaxTriangles);
    p.triangles[p.triangleCount++] = {static_cast<int8_t>(a), static_cast<int8_t>(b), static_cast<int8_t>(c)};
}

int addExtra(Mc33Polygons& p, uint16_t meanEdges, int anchor) {
    ISOLAB_CHECK(p.extraCount < kMc33MaxExtras);
    p.extras[p.extraCount] = {meanEdges, static_cast<int8_t>(anchor)};
    return kMc33ExtraBase + p.extraCount++;
}

uint16_t edgeMask(const int8_t* loop, int n) {
    uint16_t m = 0;
    for (int i = 0; i < n; ++i) m = static_cast<uint16_t>(m | (1u << loop[i]));
    return m;
}

/// Caps a loop with a fan from a vertex none of whose chords lies in a cube face, or, when there
/// is none, with a fan from an interior vertex at the loop's mean (as MC33 does for its
/// hexagons and larger polygons).
void appendDisc(const int8_t* loop, int n, Mc33Polygons& p) {
    for (int r = 0; r < n; ++r) {
        bool ok = true;
        for (int d = 2; d + 1 < n && ok; ++d) ok = !shareFace(loop[r], loop[(r + d) % n]);
        if (!ok) continue;
        for (int i = 1; i + 1 < n; ++i) addTriangle(p, loop[r], loop[(r + i) % n], loop[(r + i + 1) % n]);
        return;
    }
    const int centre = addExtra(p, edgeMask(loop, n), -1);
    for (int i = 0; i < n; ++i) addTriangle(p, centre, loop[i], loop[(i + 1) % n]);
}

/// Joins loops a and b by a tube. Both keep the orientation of their face segments, so the tube
/// winds like the discs it replaces. A ring of interior vertices (each halfway between a vertex of
/// a and the tube's centre) keeps every new edge off the cube's faces; the ring and b are zipped by
/// shortest diagonals in the unit cube.
void appendTube(const int8_t* a, int n, const int8_t* b, int m, Mc33Polygons& p) {
    const uint16_t both = static_cast<uint16_t>(edgeMask(a, n) | edgeMask(b, m));
    Vec3d centre;
    for (int i = 0; i < n; ++i) centre = centre + edgeMidpoint(a[i]);
    for (int j = 0; j < m; ++j) centre = centre + edgeMidpoint(b[j]);
    centre = centre / double(n + m);
    std::array<int, 12> ring{};
    std::array<Vec3d, 12> ringPos{};
    for (int i = 0; i < n; ++i) {
        ring[u(i)] = addExtra(p, both, a[i]);
        ringPos[u(i)] = (edgeMidpoint(a[i]) + centre) * 0.5;
    }
    for (int i = 0; i < n; ++i) {
        const int i1 = (i + 1) % n;
        addTriangle(p, a[i], a[i1], ring[u(i1)]);
        addTriangle(p, a[i], ring[u(i1)], ring[u(i)]);
    }
    // The strip leaves the ring traversed backwards; zip it forwards against b backwards.
    int start = 0;
    for (int j = 1; j < m; ++j)
        if (geom::norm(edgeMidpoint(b[j]) - ringPos[0]) < geom::norm(edgeMidpoint(b[start]) - ringPos[0])) start = j;
    int ringSteps = 0, bSteps = 0;
    while (ringSteps < n || bSteps < m) {
        const int r = ringSteps % n, r1 = (ringSteps + 1) % n;
        const int bj = ((start - bSteps) % m + m) % m, bPrev = (bj - 1 + m) % m;
        // A monotone path from (0, 0) to (n, m) over (ring steps, b steps); the bridge edge of state
        // (i, j) is ring[i mod n]–b[start − j mod m], so (n, 0) and (0, m) would reuse the first bridge:
        // start with a ring step, end with a b step, and never finish the ring before b has moved.
        const bool ringAllowed = ringSteps < n && !(ringSteps == n - 1 && bSteps == 0);
        const bool bAllowed = ringSteps > 0 && (bSteps < m - 1 || ringSteps == n);
        const bool advanceRing =
            !bAllowed || (ringAllowed && geom::norm(ringPos[u(r1)] - edgeMidpoint(b[bj])) <= geom::norm(ringPos[u(r)] - edgeMidpoint(b[bPrev])));
        if (advanceRing) {
            addTriangle(p, ring[u(r)], ring[u(r1)], b[bj]);
            ++ringSteps;
        } else {
            addTriangle(p, b[bPrev], b[bj], ring[u(r)]);
            ++bSteps;
        }
    }
}

/// Directs segment ea→eb on a face so the surface normal points away from the inside: with a
/// reference corner r of the face, N·((b−a) × (r − mid)) is negative for an inside r.
void orient(int& ea, int& eb, int referenceCorner, bool referenceInside, const Vec3d& faceNormal) {
    const Vec3d pa = edgeMidpoint(ea), pb = edgeMidpoint(eb);
    const double s = geom::dot(faceNormal, geom::cross(pb - pa, cornerPosition(referenceCorner) - (pa + pb) * 0.5));
    ISOLAB_CHECK(s != 0);
    if ((s < 0) != referenceInside) std::swap(ea, eb);
}

Mc33Config buildConfig(int mask, unsigned faceBits) {
    auto in = [mask](int c) { return ((mask >> c) & 1) != 0; };
    std::array<int, 12> next;
    next.fill(-1);
    UnionFind patches(8);
    for (int e = 0; e < 12; ++e) {
        const auto& ec = kEdgeCorners[u(e)];
        if (in(ec[0]) == in(ec[1])) patches.unite(ec[0], ec[1]);
    }
    int ambiguousIndex = 0;
    for (const Face& face : faces()) {
        const auto& q = face.q;
        std::array<int, 4> edges{};
        int cuts = 0;
        for (int s = 0; s < 4; ++s) {
            edges[u(s)] = edgeBetween(q[u(s)], q[u((s + 1) % 4)]);
            cuts += in(q[u(s)]) != in(q[u((s + 1) % 4)]) ? 1 : 0;
        }
        auto addSegment = [&](int ea, int eb, int referenceCorner) {
            orient(ea, eb, referenceCorner, in(referenceCorner), face.outwardNormal);
            ISOLAB_CHECK(next[u(ea)] == -1);
            next[u(ea)] = eb;
        };
        // The segment cutting off corner q[s] joins the edges before and after it.
        auto cutOff = [&](int s) { addSegment(edges[u((s + 3) % 4)], edges[u(s)], q[u(s)]); };
        if (cuts == 2) {
            // One segment, oriented by the corner after the first cut edge.
            int first = -1, second = -1;
            for (int s = 0; s < 4; ++s)
                if (in(q[u(s)]) != in(q[u((s + 1) % 4)])) (first < 0 ? first : second) = s;
            addSegment(edges[u(first)], edges[u(second)], q[u((first + 1) % 4)]);
        } else if (cuts == 4) {
            const bool joined = ((faceBits >> ambiguousIndex++) & 1u) != 0;
            // Joined inside corners: the outside corners are cut off, and the other way round.
            const bool cutInside = !joined;
            for (int s = 0; s < 4; ++s)
                if (in(q[u(s)]) == cutInside) cutOff(s);
            const int insideA = in(q[0]) ? q[0] : q[1], insideB = in(q[0]) ? q[2] : q[3];
            const int outsideA = in(q[0]) ? q[1] : q[0], outsideB = in(q[0]) ? q[3] : q[2];
            if (joined) patches.unite(insideA, insideB);
            else patches.unite(outsideA, outsideB);
        } else {
            ISOLAB_CHECK(cuts == 0);
        }
    }

    Mc33Config config;
    std::array<int, 8> patchId{};
    patchId.fill(-1);
    int patchCount = 0;
    for (int c = 0; c < 8; ++c) {
        const int root = patches.find(c);
        if (patchId[u(root)] < 0) patchId[u(root)] = patchCount++;
        config.cornerPatch[u(c)] = static_cast<uint8_t>(patchId[u(root)]);
    }
    std::array<bool, 12> visited{};
    int used = 0;
    for (int startEdge = 0; startEdge < 12; ++startEdge) {
        if (next[u(startEdge)] == -1 || visited[u(startEdge)]) continue;
        ISOLAB_CHECK(config.loopCount < kMc33MaxLoops);
        Mc33Loop& loop = config.loops[config.loopCount++];
        loop.start = static_cast<uint8_t>(used);
        for (int e = startEdge; !visited[u(e)]; e = next[u(e)]) {
            ISOLAB_CHECK(next[u(e)] != -1);
            visited[u(e)] = true;
            config.loopEdges[u(used++)] = static_cast<int8_t>(e);
        }
        loop.size = static_cast<uint8_t>(used - loop.start);
        ISOLAB_CHECK(loop.size >= 3);
        const auto& ec = kEdgeCorners[u(startEdge)];
        const int insideCorner = in(ec[0]) ? ec[0] : ec[1], outsideCorner = in(ec[0]) ? ec[1] : ec[0];
        loop.insidePatch = config.cornerPatch[u(insideCorner)];
        loop.outsidePatch = config.cornerPatch[u(outsideCorner)];
    }
    for (int a = 0; a < config.loopCount; ++a)
        for (int b = a + 1; b < config.loopCount; ++b) {
            const auto& la = config.loops[u(a)];
            const auto& lb = config.loops[u(b)];
            if ((la.outsidePatch == lb.outsidePatch) != (la.insidePatch == lb.insidePatch)) config.mayTube = true;
        }
    for (int l = 0; l < config.loopCount; ++l)
        appendDisc(&config.loopEdges[config.loops[u(l)].start], config.loops[u(l)].size, config.discs);
    return config;
}

}  // namespace

Mc33Table::Mc33Table() {
    for (int mask = 0; mask < 256; ++mask) {
        auto& ambiguous = m_ambiguous[u(mask)];
        for (const Face& face : faces()) {
            if (!isAmbiguous(mask, face.q)) continue;
            Mc33AmbiguousFace a;
            const int shift = ((mask >> face.q[0]) & 1) ? 0 : 1;  // rotate so that q[0], q[2] are inside
            for (int s = 0; s < 4; ++s) a.q[u(s)] = static_cast<uint8_t>(face.q[u((s + shift) % 4)]);
            ambiguous.push_back(a);
        }
        m_first[u(mask)] = m_configs.size();
        const unsigned combinations = 1u << ambiguous.size();
        for (unsigned bits = 0; bits < combinations; ++bits) m_configs.push_back(buildConfig(mask, bits));
        m_simple[u(mask)] = ambiguous.empty() && !m_configs.back().mayTube;
    }
}

const Mc33Table& mc33Table() {
    static const Mc33Table table;
    return table;
}

void mc33Relative(const std::array<double, 8>& values, double level, std::array<double, 8>& f) {
    for (std::size_t c = 0; c < 8; ++c) f[c] = mc33RelativeValue(values[c], level);
}

unsigned mc33FaceBits(int mask, const std::array<double, 8>& f) {
    unsigned bits = 0, b = 0;
    for (const auto& face : mc33Table().ambiguousFaces(mask)) {
        if (mc33FaceJoined(f[face.q[0]], f[face.q[2]], f[face.q[1]], f[face.q[3]])) bits |= 1u << b;
        ++b;
    }
    return bits;
}

namespace {

/// A slice z = t of the interior sweep, with u = 1 − t kept apart so that events within rounding of
/// either end stay distinct (values from 2^-100 to 2^100 put saddles there).
struct SweepEvent {
    double t = 0, u = 1;
    int source = -2;  ///< the square corner crossing zero there, kSweepBoundary (t = 0, 1) or kSweepSaddle
    /// The slice can join what neither neighbouring interval joins (several corners at zero, the
    /// saddle test zero at a corner's crossing, a double root): looked at on its own.
    bool special = false;
};
constexpr int kSweepBoundary = -2, kSweepSaddle = -1;

/// Roots in (0, 1) of the slice saddle test Q(t) = p0·p2 − p1·p3 = qa·t² + qb·t + qc, with
/// p_r = (1 − t)·lo_r + t·hi_r; q1 = Q(1). Near its vertex Q is evaluated in product form, whose
/// accuracy does not suffer from the cancellation in b² − 4ac: a saddle within 1e-6 of the level
/// makes two roots a few 1e-9 apart there. Roots close to 0 or 1 come from Vieta (products qc / qa
/// in t, q1 / qa in u = 1 − t), so a root at 2^-80 from a face keeps its distance.
int saddleRoots(double qa, double qb, double qc, double q1, const std::array<double, 4>& lo, const std::array<double, 4>& hi,
                std::array<SweepEvent, 2>& out) {
    std::array<double, 2> r{};
    int n = 0;
    if (qa == 0) {
        if (qb == 0) return 0;
        r[0] = -qc / qb;
        n = 1;
    } else {
        const double vertex = -qb / (2 * qa);
        if (vertex > -0.5 && vertex < 1.5) {
            std::array<double, 4> p{};
            for (int s = 0; s < 4; ++s) p[u(s)] = (1 - vertex) * lo[u(s)] + vertex * hi[u(s)];
            const double d = -(p[0] * p[2] - p[1] * p[3]) / qa;
            if (!(d >= 0)) return 0;
            const double h = std::sqrt(d);
            r = {vertex - h, vertex + h};
            n = h == 0 ? 1 : 2;
        } else {
            const double disc = qb * qb - 4 * qa * qc;
            if (!(disc >= 0)) return 0;
            const double w = -0.5 * (qb + (qb >= 0 ? std::sqrt(disc) : -std::sqrt(disc)));
            if (w == 0) return 0;
            r = {std::min(w / qa, qc / w), std::max(w / qa, qc / w)};
            n = 2;
        }
    }
    int kept = 0;
    for (int i = 0; i < n; ++i) {
        double t = r[u(i)], w = 1 - t;
        const double other = n == 2 ? r[u(1 - i)] : 0.0;
        if (n == 2 && std::abs(t) < 0.25 && std::abs(other) >= 0.25) t = qc / qa / other, w = 1 - t;
        if (n == 2 && std::abs(w) < 0.25 && std::abs(1 - other) >= 0.25) w = q1 / qa / (1 - other), t = 1 - w;
        if (n == 1 && qa == 0 && std::abs(w) < 0.25) w = q1 / qb, t = 1 - w;  // linear: Q = q1 − qb·u
        if (t > 0.0 && w > 0.0) out[u(kept++)] = {t, w, kSweepSaddle, n == 1 && qa != 0};
    }
    return kept;
}

}  // namespace

void mc33InteriorComponents(const std::array<double, 8>& f, std::array<int8_t, 8>& insideLabels, std::array<int8_t, 8>& outsideLabels) {
    // Slices z = t are squares with corners s = 0..3 at cube corners (0, 1, 3, 2) + 4t; each corner
    // value is linear in t and the slice's saddle test Q = p0·p2 − p1·p3 is quadratic in t. The
    // set's slice topology is constant between events (a corner value or Q crossing zero): the
    // sweep looks at every event slice and at one slice inside every interval, joining consecutive
    // slices through corners in both. Event slices matter for the closed set, which can join there
    // alone (a body saddle exactly at the level; two corners reaching it together). Their zeros stay
    // exact: corner values at a corner's own crossing come from a 2×2 determinant, and a root of Q
    // at a corner crossing where Q is exactly zero is that crossing (Vieta gives the other root).
    // Events do not depend on the side, so both sets are swept at once over the same slices.
    static constexpr std::array<int, 4> kSquare{0, 1, 3, 2};
    double largest = 0;
    for (double v : f) largest = std::max(largest, std::abs(v));
    // Products of up to four values must stay in range: past 2^±200 a power-of-two scale (exact) brings them back.
    const int scale = std::isfinite(largest) && largest > 0 && (largest > 0x1p200 || largest < 0x1p-200) ? -std::ilogb(largest) : 0;
    std::array<double, 4> lo{}, hi{};
    for (int s = 0; s < 4; ++s) {
        lo[u(s)] = f[u(kSquare[u(s)])];
        hi[u(s)] = f[u(kSquare[u(s)] + 4)];
        if (scale != 0) lo[u(s)] = std::ldexp(lo[u(s)], scale), hi[u(s)] = std::ldexp(hi[u(s)], scale);
    }
    auto saddleTest = [](const std::array<double, 4>& p) { return p[0] * p[2] - p[1] * p[3]; };

    std::array<SweepEvent, 10> events{};
    int eventCount = 0;
    events[u(eventCount++)] = {0.0, 1.0, kSweepBoundary};
    events[u(eventCount++)] = {1.0, 0.0, kSweepBoundary};
    for (int s = 0; s < 4; ++s)
        if ((lo[u(s)] < 0 && hi[u(s)] > 0) || (lo[u(s)] > 0 && hi[u(s)] < 0)) {
            const double t = lo[u(s)] / (lo[u(s)] - hi[u(s)]), w = hi[u(s)] / (hi[u(s)] - lo[u(s)]);
            if (t > 0.0 && w > 0.0) events[u(eventCount++)] = {t, w, s};
        }
    // Corner values on an event's slice, up to a positive factor.
    auto sliceValues = [&](const SweepEvent& e, std::array<double, 4>& p) {
        if (e.source >= 0) {
            // At t = lo_c / (lo_c − hi_c): p_r · (lo_c − hi_c) = lo_c·hi_r − lo_r·hi_c, zero for r = c.
            const int c = e.source;
            const double orientation = lo[u(c)] > hi[u(c)] ? 1.0 : -1.0;
            for (int r = 0; r < 4; ++r) p[u(r)] = orientation * (lo[u(c)] * hi[u(r)] - lo[u(r)] * hi[u(c)]);
        } else {
            for (int r = 0; r < 4; ++r) p[u(r)] = e.u * lo[u(r)] + e.t * hi[u(r)];
            if (e.source == kSweepBoundary) p = e.t == 0.0 ? lo : hi;
        }
    };

    // The saddle test's coefficients and its roots in (0, 1).
    std::array<double, 4> slope{};
    for (int s = 0; s < 4; ++s) slope[u(s)] = hi[u(s)] - lo[u(s)];
    const double qa = slope[0] * slope[2] - slope[1] * slope[3];
    const double qb = lo[0] * slope[2] + lo[2] * slope[0] - lo[1] * slope[3] - lo[3] * slope[1];
    const double qc = saddleTest(lo);
    const double q1 = saddleTest(hi);
    const bool saddleAlwaysZero = qa == 0 && qb == 0 && qc == 0 && q1 == 0;
    std::array<SweepEvent, 2> saddles{};
    const int rootCount = saddleRoots(qa, qb, qc, q1, lo, hi, saddles);
    std::array<bool, 2> keep{true, true};
    const int cornerEvents = eventCount;
    for (int n = 2; n < cornerEvents; ++n) {
        std::array<double, 4> p{};
        sliceValues(events[u(n)], p);
        bool seen = false;  // corners crossing together: one slice
        for (int m = 2; m < n; ++m)
            if (events[u(m)].t == events[u(n)].t && events[u(m)].u == events[u(n)].u) seen = events[u(m)].special = true;
        if (seen || saddleTest(p) != 0) continue;
        events[u(n)].special = true;
        if (rootCount == 0) continue;
        // Q vanishes exactly at this crossing: the nearer computed root is it.
        const double tc = events[u(n)].t;
        int nearest = -1;
        for (int r = 0; r < rootCount; ++r)
            if (keep[u(r)] && (nearest < 0 || std::abs(saddles[u(r)].t - tc) < std::abs(saddles[u(nearest)].t - tc))) nearest = r;
        if (nearest < 0) continue;
        keep[u(nearest)] = false;
        // A double root there when Q'(tc) = 2·qa·tc + qb is zero too (scaled by lo_c − hi_c, exact).
        const int c = events[u(n)].source;
        const bool doubleRoot = 2 * qa * lo[u(c)] + qb * (lo[u(c)] - hi[u(c)]) == 0;
        if (doubleRoot && rootCount == 2) keep[u(1 - nearest)] = false;
        if (rootCount == 2 && keep[u(1 - nearest)] && qa != 0) {
            const double other = qc / (qa * tc);  // Vieta: the product of the roots is qc / qa
            if (other > 0.0 && other < 1.0) saddles[u(1 - nearest)] = {other, 1 - other, kSweepSaddle};
            else keep[u(1 - nearest)] = false;
        }
    }
    for (int r = 0; r < rootCount; ++r)
        if (keep[u(r)]) events[u(eventCount++)] = saddles[u(r)];

    // Sort by t, then by u downwards (ties in t near 1); merge equal slices, keeping the exact kind.
    auto before = [](const SweepEvent& a, const SweepEvent& b) { return a.t < b.t || (a.t == b.t && a.u > b.u); };
    for (int n = 1; n < eventCount; ++n)
        for (int m = n; m > 0 && before(events[u(m)], events[u(m - 1)]); --m) std::swap(events[u(m)], events[u(m - 1)]);
    int unique = 0;
    for (int n = 0; n < eventCount; ++n) {
        SweepEvent& last = events[u(unique > 0 ? unique - 1 : 0)];
        if (unique > 0 && events[u(n)].t == last.t && events[u(n)].u == last.u) {
            const bool special = last.special || events[u(n)].special || last.source != events[u(n)].source;
            if (last.source == kSweepSaddle || events[u(n)].source == kSweepBoundary) last = events[u(n)];
            last.special = special;
            continue;
        }
        events[u(unique++)] = events[u(n)];
    }

    // One slice into one set's sweep: the closed inside {f >= 0} or the open outside {f < 0}. The
    // bilinear saddle value has the sign of Q = p0·p2 − p1·p3 for the diagonal (0, 2), of −Q for (1, 3).
    struct Sweep {
        bool closed;
        UnionFind uf;
        std::array<bool, 4> previous{};
        int slice = 0;
    };
    const int slices = 2 * unique - 1;
    std::array<Sweep, 2> sweeps{Sweep{true, UnionFind(4 * slices)}, Sweep{false, UnionFind(4 * slices)}};
    auto addSlice = [](Sweep& sweep, const std::array<double, 4>& p, double q) {
        const int base = 4 * sweep.slice;
        std::array<bool, 4> in{};
        for (int s = 0; s < 4; ++s) in[u(s)] = sweep.closed ? p[u(s)] >= 0 : p[u(s)] < 0;
        for (int s = 0; s < 4; ++s)
            if (in[u(s)] && in[u((s + 1) % 4)]) sweep.uf.unite(base + s, base + (s + 1) % 4);
        if (in[0] && in[2] && !in[1] && !in[3] && (sweep.closed ? q >= 0 : q > 0)) sweep.uf.unite(base, base + 2);
        if (in[1] && in[3] && !in[0] && !in[2] && (sweep.closed ? q <= 0 : q < 0)) sweep.uf.unite(base + 1, base + 3);
        if (sweep.slice > 0)
            for (int s = 0; s < 4; ++s)
                if (in[u(s)] && sweep.previous[u(s)]) sweep.uf.unite(base - 4 + s, base + s);
        sweep.previous = in;
        ++sweep.slice;
    };
    for (int n = 0; n < unique; ++n) {
        const SweepEvent& e = events[u(n)];
        std::array<double, 4> p{};
        // Other event slices join only what a neighbouring interval joins too (the open set never more).
        if (e.source == kSweepBoundary || e.special) {
            sliceValues(e, p);
            const double q = e.source == kSweepSaddle || saddleAlwaysZero ? 0.0 : saddleTest(p);
            addSlice(sweeps[0], p, q);
            if (e.source == kSweepBoundary) addSlice(sweeps[1], p, q);
        }
        if (n + 1 == unique) break;
        const double t = 0.5 * (e.t + events[u(n + 1)].t), w = 0.5 * (e.u + events[u(n + 1)].u);
        for (int r = 0; r < 4; ++r) p[u(r)] = w * lo[u(r)] + t * hi[u(r)];
        const double q = saddleAlwaysZero ? 0.0 : saddleTest(p);
        addSlice(sweeps[0], p, q);
        addSlice(sweeps[1], p, q);
    }
    for (int side = 0; side < 2; ++side) {
        Sweep& sweep = sweeps[u(side)];
        auto& label = side == 0 ? insideLabels : outsideLabels;
        auto in = [&sweep](double v) { return sweep.closed ? v >= 0 : v < 0; };
        label.fill(-1);
        const int top = 4 * (sweep.slice - 1);
        for (int s = 0; s < 4; ++s) {
            if (in(lo[u(s)])) label[u(kSquare[u(s)])] = static_cast<int8_t>(sweep.uf.find(s));
            if (in(hi[u(s)])) label[u(kSquare[u(s)] + 4)] = static_cast<int8_t>(sweep.uf.find(top + s));
        }
    }
}

const Mc33Polygons& mc33Polygonise(const Mc33Config& config, const std::array<double, 8>& f, Mc33Polygons& scratch,
                                   Mc33Counters& counters) {
    if (!config.mayTube) return config.discs;
    ++counters.interiorTests;
    // Boundary patches that the interpolant joins through the interior, inside and outside.
    UnionFind wanted(8);
    std::array<std::array<int8_t, 8>, 2> labels{};
    mc33InteriorComponents(f, labels[0], labels[1]);
    for (const auto& label : labels) {
        for (int c = 0; c < 8; ++c)
            for (int d = c + 1; d < 8; ++d)
                if (label[u(c)] >= 0 && label[u(c)] == label[u(d)]) wanted.unite(config.cornerPatch[u(c)], config.cornerPatch[u(d)]);
    }
    // Each tube joins two loops that bound a common patch, merging the patches on their far sides.
    UnionFind joined(8);
    std::array<int, kMc33MaxLoops> partner{};
    partner.fill(-1);
    int tubes = 0;
    for (int a = 0; a < config.loopCount; ++a)
        for (int b = a + 1; b < config.loopCount; ++b) {
            if (partner[u(a)] >= 0 || partner[u(b)] >= 0) continue;
            const auto& la = config.loops[u(a)];
            const auto& lb = config.loops[u(b)];
            int farA = -1, farB = -1;
            if (la.outsidePatch == lb.outsidePatch && la.insidePatch != lb.insidePatch) farA = la.insidePatch, farB = lb.insidePatch;
            else if (la.insidePatch == lb.insidePatch && la.outsidePatch != lb.outsidePatch) farA = la.outsidePatch, farB = lb.outsidePatch;
            else continue;
            if (wanted.find(farA) != wanted.find(farB) || joined.find(farA) == joined.find(farB)) continue;
            joined.unite(farA, farB);
            partner[u(a)] = b;
            partner[u(b)] = a;
            ++tubes;
        }
    if (tubes == 0) return config.discs;
    counters.tunnels += static_cast<uint64_t>(tubes);
    scratch.triangleCount = 0;
    scratch.extraCount = 0;
    for (int l = 0; l < config.loopCount; ++l) {
        const auto& loop = config.loops[u(l)];
        if (partner[u(l)] < 0) {
            appendDisc(&config.loopEdges[loop.start], loop.size, scratch);
        } else if (partner[u(l)] > l) {
            const auto& other = config.loops[u(partner[u(l)])];
            // The ring goes on the shorter loop: fewer interior vertices.
            if (loop.size <= other.size) appendTube(&config.loopEdges[loop.start], loop.size, &config.loopEdges[other.start], other.size, scratch);
            else appendTube(&config.loopEdges[other.start], other.size, &config.loopEdges[loop.start], loop.size, scratch);
        }
    }
    return scratch;
}

}  // namespace isolab::volume::detail
