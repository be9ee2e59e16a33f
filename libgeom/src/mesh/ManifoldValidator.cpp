#include "isolab/geom/ManifoldValidator.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>

namespace isolab::geom {

namespace {

class Reporter {
public:
    explicit Reporter(ManifoldReport& r) : m_r(r) {}
    void add(ManifoldRule rule, std::uint32_t vertex, std::uint32_t face, std::string message) {
        ++m_r.issueCount;
        if (m_r.issues.size() < ManifoldReport::kMaxIssues) m_r.issues.push_back({rule, vertex, face, std::move(message)});
    }

private:
    ManifoldReport& m_r;
};

std::string faceName(std::size_t f) { return "face " + std::to_string(f); }
std::string vertexName(std::size_t v) { return "vertex " + std::to_string(v); }

}  // namespace

bool ManifoldReport::violates(ManifoldRule rule) const {
    return std::any_of(issues.begin(), issues.end(), [&](const ManifoldIssue& i) { return i.rule == rule; });
}

std::string ManifoldReport::summary(std::size_t maxLines) const {
    if (manifold()) return boundaryEdges ? "manifold with boundary" : "closed manifold";
    std::string s;
    for (std::size_t i = 0; i < issues.size() && i < maxLines; ++i) s += issues[i].message + "\n";
    if (issueCount > maxLines) s += "... and " + std::to_string(issueCount - maxLines) + " more\n";
    return s;
}

ManifoldReport validateManifold(std::size_t vertexCount, std::span<const std::vector<std::uint32_t>> polygons) {
    ManifoldReport report;
    Reporter add(report);
    struct Half {
        std::uint32_t lo, hi, face;
        bool forward;
    };
    std::vector<Half> halves;
    // Per vertex: the corners (prev, next) of its polygons, for the fan check.
    struct Corner {
        std::uint32_t vertex, prev, next, face;
    };
    std::vector<Corner> corners;
    std::vector<std::uint8_t> used(vertexCount, 0);
    for (std::size_t f = 0; f < polygons.size(); ++f) {
        const auto& p = polygons[f];
        const auto face = static_cast<std::uint32_t>(f);
        bool valid = true;
        for (const auto v : p)
            if (v >= vertexCount) {
                add.add(ManifoldRule::EdgeHasTwoEndPoints, v, face, faceName(f) + ": vertex index " + std::to_string(v) + " is out of range");
                valid = false;
            }
        if (!valid) continue;
        std::vector<std::uint32_t> distinct(p.begin(), p.end());
        std::sort(distinct.begin(), distinct.end());
        distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
        if (p.size() < 3 || distinct.size() < 3) {
            add.add(ManifoldRule::PolygonHasThreeVertices, ManifoldIssue::kNone, face,
                    faceName(f) + ": a polygon needs at least three distinct vertices and edges, it has " + std::to_string(distinct.size()));
            continue;
        }
        for (std::size_t k = 0; k < p.size(); ++k) {
            const std::uint32_t a = p[k], b = p[(k + 1) % p.size()];
            if (a == b) {
                add.add(ManifoldRule::EdgeHasTwoEndPoints, a, face, faceName(f) + ": an edge from " + vertexName(a) + " to itself");
                valid = false;
            }
        }
        if (distinct.size() != p.size()) {
            if (valid)
                add.add(ManifoldRule::EdgeHasTwoEndPoints, ManifoldIssue::kNone, face, faceName(f) + ": the polygon visits a vertex twice");
            continue;
        }
        for (std::size_t k = 0; k < p.size(); ++k) {
            const std::uint32_t a = p[k], b = p[(k + 1) % p.size()];
            halves.push_back({std::min(a, b), std::max(a, b), face, a < b});
            corners.push_back({p[k], p[(k + p.size() - 1) % p.size()], b, face});
            used[a] = 1;
        }
    }
    std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
        return x.lo < y.lo || (x.lo == y.lo && (x.hi < y.hi || (x.hi == y.hi && x.face < y.face)));
    });
    std::vector<std::uint32_t> edgeCount(vertexCount, 0);
    for (std::size_t g = 0; g < halves.size();) {
        std::size_t e = g;
        while (e < halves.size() && halves[e].lo == halves[g].lo && halves[e].hi == halves[g].hi) ++e;
        const Half& h = halves[g];
        ++edgeCount[h.lo];
        ++edgeCount[h.hi];
        const std::string edge = "edge (" + std::to_string(h.lo) + ", " + std::to_string(h.hi) + ")";
        if (e - g == 1) ++report.boundaryEdges;
        if (e - g > 2)
            add.add(ManifoldRule::EdgeInOneOrTwoPolygons, h.lo, halves[g + 2].face,
                    edge + " is an edge of " + std::to_string(e - g) + " polygons (faces " + std::to_string(halves[g].face) + ", " +
                        std::to_string(halves[g + 1].face) + ", " + std::to_string(halves[g + 2].face) + (e - g > 3 ? ", ..." : "") + ")");
        if (e - g == 2 && halves[g].forward == halves[g + 1].forward)
            add.add(ManifoldRule::ConsistentOrientation, h.lo, halves[g + 1].face,
                    edge + ": faces " + std::to_string(halves[g].face) + " and " + std::to_string(halves[g + 1].face) +
                        " traverse it in the same direction (inconsistent orientation)");
        g = e;
    }
    for (std::size_t v = 0; v < vertexCount; ++v) {
        const auto vi = static_cast<std::uint32_t>(v);
        if (!used[v]) add.add(ManifoldRule::VertexInPolygon, vi, ManifoldIssue::kNone, vertexName(v) + " is a vertex of no polygon");
        else if (edgeCount[v] < 2)
            add.add(ManifoldRule::VertexOnTwoEdges, vi, ManifoldIssue::kNone, vertexName(v) + " belongs to fewer than two edges");
    }
    // (g): the link of each vertex (the edges prev–next of its corners) must be connected.
    std::sort(corners.begin(), corners.end(), [](const Corner& x, const Corner& y) { return x.vertex < y.vertex; });
    std::unordered_map<std::uint32_t, std::uint32_t> parent;
    for (std::size_t g = 0; g < corners.size();) {
        std::size_t e = g;
        while (e < corners.size() && corners[e].vertex == corners[g].vertex) ++e;
        if (e - g > 1) {
            parent.clear();
            const auto find = [&](std::uint32_t x) {
                auto it = parent.try_emplace(x, x).first;
                while (it->second != x) {
                    x = it->second;
                    it = parent.find(x);
                }
                return x;
            };
            for (std::size_t k = g; k < e; ++k) {
                const auto a = find(corners[k].prev), b = find(corners[k].next);
                if (a != b) parent[a] = b;
            }
            std::size_t components = 0;
            for (const auto& [x, px] : parent) components += x == px ? 1 : 0;
            if (components > 1)
                add.add(ManifoldRule::VertexFanIsDisc, corners[g].vertex, corners[g].face,
                        vertexName(corners[g].vertex) + ": its polygons form " + std::to_string(components) +
                            " separate fans, not one disc (surfaces touch at the vertex)");
        }
        g = e;
    }
    return report;
}

ManifoldReport validateManifold(const TriangleMesh& mesh) {
    std::vector<std::vector<std::uint32_t>> polygons;
    polygons.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) polygons.push_back({t[0], t[1], t[2]});
    return validateManifold(mesh.positions.size(), polygons);
}

ManifoldReport validateManifold(const Mesh& mesh) {
    std::vector<std::vector<std::uint32_t>> polygons;
    polygons.reserve(mesh.n_faces());
    for (const auto f : mesh.faces()) {
        if (mesh.status(f).deleted()) continue;
        std::vector<std::uint32_t> p;
        for (const auto v : mesh.fv_range(f)) p.push_back(static_cast<std::uint32_t>(v.idx()));
        polygons.push_back(std::move(p));
    }
    ManifoldReport report = validateManifold(mesh.n_vertices(), polygons);
    // Deleted vertices are not isolated vertices of the surface.
    std::erase_if(report.issues, [&](const ManifoldIssue& i) {
        const bool gone = i.vertex != ManifoldIssue::kNone && i.rule == ManifoldRule::VertexInPolygon &&
                          mesh.status(Mesh::VertexHandle(static_cast<int>(i.vertex))).deleted();
        if (gone) --report.issueCount;
        return gone;
    });
    return report;
}

}  // namespace isolab::geom
