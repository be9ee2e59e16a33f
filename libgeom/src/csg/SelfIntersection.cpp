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

/// Möller–Trumbore: does the closed segment p0p1 meet triangle abc (boundary included)? Parallel
/// and coplanar segments are left to the coplanar test.
bool segmentHitsTriangle(const Vector3& p0, const Vector3& p1, const Vector3& a, const Vector3& b, const Vector3& c) {
    const Vector3 d = p1 - p0, e1 = b - a, e2 = c - a;
    const Vector3 h = cross(d, e2);
    const double det = dot(e1, h);
    const double scale = length(e1) * length(e2) * length(d);
    if (std::abs(det) <= 1e-12 * scale) return false;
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

/// Signed area of the projected triangle (u, v coordinates).
double orient2(const double* a, const double* b, const double* c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/// Whether two coplanar triangles overlap in an area (2-D, projected along the plane's dominant
/// axis): a proper edge crossing, or a vertex of one strictly inside the other. Touching along a
/// shared boundary is not an overlap.
bool coplanarOverlap(const Vector3 (&s)[3], const Vector3 (&t)[3], const Vector3& normal) {
    int drop = 0;
    const double n[3] = {std::abs(normal.x), std::abs(normal.y), std::abs(normal.z)};
    if (n[1] > n[drop]) drop = 1;
    if (n[2] > n[drop]) drop = 2;
    const int u = (drop + 1) % 3, w = (drop + 2) % 3;
    double sp[3][2], tp[3][2];
    for (int k = 0; k < 3; ++k) {
        sp[k][0] = s[k][u];
        sp[k][1] = s[k][w];
        tp[k][0] = t[k][u];
        tp[k][1] = t[k][w];
    }
    double extent = 0;
    for (int k = 0; k < 3; ++k)
        extent = std::max({extent, std::abs(sp[k][0] - sp[(k + 1) % 3][0]) + std::abs(sp[k][1] - sp[(k + 1) % 3][1]),
                           std::abs(tp[k][0] - tp[(k + 1) % 3][0]) + std::abs(tp[k][1] - tp[(k + 1) % 3][1])});
    const double eps = 1e-9 * extent * extent;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double* a = sp[i];
            const double* b = sp[(i + 1) % 3];
            const double* c = tp[j];
            const double* d = tp[(j + 1) % 3];
            const double d1 = orient2(a, b, c), d2 = orient2(a, b, d), d3 = orient2(c, d, a), d4 = orient2(c, d, b);
            if (((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps)))
                return true;
        }
    const auto inside = [eps](const double (&tri)[3][2], const double* p) {
        const double a = orient2(tri[0], tri[1], p), b = orient2(tri[1], tri[2], p), c = orient2(tri[2], tri[0], p);
        return (a > eps && b > eps && c > eps) || (a < -eps && b < -eps && c < -eps);
    };
    for (int k = 0; k < 3; ++k)
        if (inside(tp, sp[k]) || inside(sp, tp[k])) return true;
    // The same triangle twice (every vertex on the other's boundary): compare the centroids.
    const double cs[2] = {(sp[0][0] + sp[1][0] + sp[2][0]) / 3, (sp[0][1] + sp[1][1] + sp[2][1]) / 3};
    const double ct[2] = {(tp[0][0] + tp[1][0] + tp[2][0]) / 3, (tp[0][1] + tp[1][1] + tp[2][1]) / 3};
    return inside(tp, cs) || inside(sp, ct);
}

bool coplanar(const Vector3 (&s)[3], const Vector3 (&t)[3], Vector3& normal) {
    normal = cross(s[1] - s[0], s[2] - s[0]);
    const double len = length(normal);
    if (len == 0) return false;
    normal = normal / len;
    const double size = std::max({length(s[1] - s[0]), length(s[2] - s[0]), length(t[1] - t[0]), length(t[2] - t[0])});
    for (const auto& p : t)
        if (std::abs(dot(p - s[0], normal)) > 1e-7 * size) return false;
    return true;
}

/// Triangles @p s and @p t (indices into @p m) meet other than in the vertices they share: for no
/// shared vertex, any contact; for one, a crossing away from it; for a shared edge (neighbours),
/// a fold of one onto the other (coplanar, on the same side of the edge).
bool trianglesIntersect(const TriangleMesh& m, const std::array<std::uint32_t, 3>& si, const std::array<std::uint32_t, 3>& ti) {
    Vector3 s[3], t[3];
    for (int k = 0; k < 3; ++k) {
        s[k] = at(m, si[static_cast<std::size_t>(k)]);
        t[k] = at(m, ti[static_cast<std::size_t>(k)]);
    }
    int shared = 0;
    int sShared[3] = {-1, -1, -1};  // for each corner of s, the corner of t at the same vertex
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            if (si[static_cast<std::size_t>(a)] == ti[static_cast<std::size_t>(b)]) {
                sShared[a] = b;
                ++shared;
            }
    Vector3 normal;
    const bool flat = coplanar(s, t, normal);
    if (shared >= 2) {
        if (!flat) return false;
        // The corners not on the shared edge: on the same side of it means the faces overlap.
        int a = 0, b = 0;
        while (sShared[a] >= 0) ++a;
        bool onEdge[3] = {false, false, false};
        for (int k = 0; k < 3; ++k)
            if (sShared[k] >= 0) onEdge[sShared[k]] = true;
        while (onEdge[b]) ++b;
        int e0 = -1, e1 = -1;
        for (int k = 0; k < 3; ++k)
            if (sShared[k] >= 0) (e0 < 0 ? e0 : e1) = k;
        const Vector3 edge = s[e1] - s[e0];
        return dot(cross(edge, s[a] - s[e0]), cross(edge, t[b] - s[e0])) > 0;
    }
    if (flat) {
        if (shared == 0) return coplanarOverlap(s, t, normal);
        // One shared vertex in a plane: the wedges at it overlap, or an edge crosses.
        return coplanarOverlap(s, t, normal);
    }
    if (shared == 1) {
        // Non-coplanar triangles with one common vertex v meet only on the line L through v where
        // their planes cross; each covers a piece of L starting at v. They overlap beyond v when both
        // pieces leave v in the same direction: that direction lies strictly inside both wedges at v.
        int sv = 0;
        while (sShared[sv] < 0) ++sv;
        const int tv = sShared[sv];
        const Vector3 v = s[sv];
        const Vector3 s1 = normalized(s[(sv + 1) % 3] - v), s2 = normalized(s[(sv + 2) % 3] - v);
        const Vector3 t1 = normalized(t[(tv + 1) % 3] - v), t2 = normalized(t[(tv + 2) % 3] - v);
        const Vector3 ns = cross(s1, s2), nt = cross(t1, t2);
        Vector3 d = cross(ns, nt);
        const double len = length(d);
        if (len < 1e-12) return false;  // parallel planes through v: they meet only there
        d = d / len;
        const auto inWedge = [](const Vector3& e1, const Vector3& e2, const Vector3& n, const Vector3& dir) {
            const double den = dot(cross(e1, e2), n);
            if (den == 0) return false;
            const double a = dot(cross(dir, e2), n) / den, b = dot(cross(e1, dir), n) / den;
            return a > 1e-9 && b > 1e-9;
        };
        for (const double sign : {1.0, -1.0})
            if (inWedge(s1, s2, ns, d * sign) && inWedge(t1, t2, nt, d * sign)) return true;
        return false;
    }
    for (int k = 0; k < 3; ++k) {
        if (segmentHitsTriangle(s[k], s[(k + 1) % 3], t[0], t[1], t[2])) return true;
        if (segmentHitsTriangle(t[k], t[(k + 1) % 3], s[0], s[1], s[2])) return true;
    }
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
