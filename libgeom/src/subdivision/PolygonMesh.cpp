#include "isolab/geom/PolygonMesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace isolab::geom {

bool PolygonMesh::allTriangles() const {
    for (std::size_t f = 0; f < faceCount(); ++f)
        if (faceSize(f) != 3) return false;
    return true;
}

bool PolygonMesh::allQuads() const {
    for (std::size_t f = 0; f < faceCount(); ++f)
        if (faceSize(f) != 4) return false;
    return true;
}

namespace {

std::string edgeName(std::uint32_t a, std::uint32_t b) { return "edge " + std::to_string(a) + "-" + std::to_string(b); }

/// One directed edge of one face: from -> to, in face `face` at corner `corner` (the index of
/// `from` in faceVertices).
struct DirectedEdge {
    std::uint32_t from, to, face, corner;
};

}  // namespace

Result<PolygonMeshTopology> checkPolygonMesh(const PolygonMesh& mesh) {
    using R = Result<PolygonMeshTopology>;
    const std::size_t nv = mesh.vertexCount();
    if (mesh.faceStarts.empty() || mesh.faceStarts.front() != 0)
        return R::failure("faceStarts must begin with 0");
    if (mesh.faceStarts.back() != mesh.faceVertices.size())
        return R::failure("faceStarts must end at the number of face vertices (" + std::to_string(mesh.faceVertices.size()) + ")");
    if (nv > UINT32_MAX) return R::failure("too many vertices for 32-bit indices");
    for (std::size_t v = 0; v < nv; ++v) {
        const Point3& p = mesh.points[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return R::failure("coordinates are not finite", "vertex " + std::to_string(v));
    }
    std::vector<DirectedEdge> edges;
    edges.reserve(mesh.faceVertices.size());
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
        const std::string where = "face " + std::to_string(f);
        if (mesh.faceStarts[f + 1] < mesh.faceStarts[f]) return R::failure("faceStarts decrease", where);
        const auto face = mesh.face(f);
        if (face.size() < 3) return R::failure("has " + std::to_string(face.size()) + " vertices (at least 3 needed)", where);
        for (std::size_t i = 0; i < face.size(); ++i) {
            if (face[i] >= nv)
                return R::failure("vertex index " + std::to_string(face[i]) + " out of range (" + std::to_string(nv) + " vertices)", where);
            for (std::size_t j = 0; j < i; ++j)
                if (face[j] == face[i]) return R::failure("uses vertex " + std::to_string(face[i]) + " twice", where);
        }
        for (std::size_t i = 0; i < face.size(); ++i)
            edges.push_back({face[i], face[(i + 1) % face.size()], static_cast<std::uint32_t>(f),
                             mesh.faceStarts[f] + static_cast<std::uint32_t>(i)});
    }
    // Directed edges sorted by (from, to): a repeat is two faces using the edge the same way.
    std::vector<std::uint32_t> order(edges.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
    const auto key = [&](std::uint32_t i) { return std::pair(edges[i].from, edges[i].to); };
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
    const auto findEdge = [&](std::uint32_t from, std::uint32_t to) -> std::int64_t {
        auto it = std::lower_bound(order.begin(), order.end(), std::pair(from, to),
                                   [&](std::uint32_t i, const std::pair<std::uint32_t, std::uint32_t>& k) { return key(i) < k; });
        if (it == order.end() || key(*it) != std::pair(from, to)) return -1;
        return *it;
    };
    for (std::size_t k = 1; k < order.size(); ++k) {
        const DirectedEdge& a = edges[order[k - 1]];
        const DirectedEdge& b = edges[order[k]];
        if (a.from != b.from || a.to != b.to) continue;
        // Three or more faces on one undirected edge always repeat a direction; tell them apart.
        const bool reverse = findEdge(a.to, a.from) >= 0;
        if (reverse)
            return R::failure("used by 3 or more faces (non-manifold)", edgeName(std::min(a.from, a.to), std::max(a.from, a.to)));
        return R::failure("faces " + std::to_string(a.face) + " and " + std::to_string(b.face) + " are oriented inconsistently",
                          edgeName(a.from, a.to));
    }
    PolygonMeshTopology topology;
    for (const auto& e : edges) {
        const bool twin = findEdge(e.to, e.from) >= 0;
        if (!twin) ++topology.boundaryEdges;
        else if (e.from < e.to) ++topology.edges;
    }
    topology.edges += topology.boundaryEdges;

    // Vertex fans: rotate around each vertex from corner to corner through twin edges. The corner
    // of face f at v has the outgoing edge v -> next; the twin next -> v belongs to the face whose
    // outgoing edge at v comes next around v (clockwise).
    std::vector<std::uint32_t> cornersOf(nv + 1, 0);
    for (const auto& e : edges) ++cornersOf[e.from + 1];
    for (std::size_t v = 0; v < nv; ++v) cornersOf[v + 1] += cornersOf[v];
    // Outgoing edges are sorted by from, so order[cornersOf[v] .. cornersOf[v+1]) are v's corners.
    std::vector<char> visited(edges.size(), 0);
    const auto previousCorner = [&](const DirectedEdge& e) {
        // The edge entering e.from in e's face: prev -> e.from.
        const std::uint32_t f = e.face;
        const std::uint32_t begin = mesh.faceStarts[f];
        const std::uint32_t size = mesh.faceStarts[f + 1] - begin;
        const std::uint32_t local = e.corner - begin;
        return mesh.faceVertices[begin + (local + size - 1) % size];
    };
    for (std::size_t v = 0; v < nv; ++v) {
        const std::uint32_t count = cornersOf[v + 1] - cornersOf[v];
        if (count == 0) {
            ++topology.isolatedVertices;
            continue;
        }
        // Start from a corner whose incoming edge (prev -> v) has no twin (v -> prev), if any:
        // that is one end of a boundary fan.
        std::uint32_t start = order[cornersOf[v]];
        for (std::uint32_t k = cornersOf[v]; k < cornersOf[v + 1]; ++k) {
            const DirectedEdge& e = edges[order[k]];
            if (findEdge(static_cast<std::uint32_t>(v), previousCorner(e)) < 0) {
                start = order[k];
                break;
            }
        }
        std::uint32_t walked = 0;
        std::int64_t current = start;
        while (current >= 0 && !visited[static_cast<std::size_t>(current)]) {
            visited[static_cast<std::size_t>(current)] = 1;
            ++walked;
            const DirectedEdge& e = edges[static_cast<std::size_t>(current)];
            // The twin of the outgoing edge v -> to is to -> v, in the neighbouring face; that
            // face's outgoing edge at v is the next corner.
            const std::int64_t twin = findEdge(e.to, e.from);
            if (twin < 0) break;
            const DirectedEdge& t = edges[static_cast<std::size_t>(twin)];
            const std::uint32_t f = t.face;
            const std::uint32_t begin = mesh.faceStarts[f];
            const std::uint32_t size = mesh.faceStarts[f + 1] - begin;
            const std::uint32_t local = (t.corner - begin + 1) % size;  // the corner at v
            const std::uint32_t next = mesh.faceVertices[begin + (local + 1) % size];
            current = findEdge(static_cast<std::uint32_t>(v), next);
        }
        if (walked != count) {
            std::size_t fans = 1;
            // Count the remaining fans for the message.
            for (std::uint32_t k = cornersOf[v]; k < cornersOf[v + 1]; ++k) {
                if (visited[order[k]]) continue;
                ++fans;
                std::int64_t c = order[k];
                while (c >= 0 && !visited[static_cast<std::size_t>(c)]) {
                    visited[static_cast<std::size_t>(c)] = 1;
                    const DirectedEdge& e = edges[static_cast<std::size_t>(c)];
                    const std::int64_t twin = findEdge(e.to, e.from);
                    if (twin < 0) break;
                    const DirectedEdge& t = edges[static_cast<std::size_t>(twin)];
                    const std::uint32_t begin = mesh.faceStarts[t.face];
                    const std::uint32_t size = mesh.faceStarts[t.face + 1] - begin;
                    const std::uint32_t local = (t.corner - begin + 1) % size;
                    c = findEdge(static_cast<std::uint32_t>(v), mesh.faceVertices[begin + (local + 1) % size]);
                }
            }
            return R::failure("its faces form " + std::to_string(fans) + " separate fans (non-manifold vertex)", "vertex " + std::to_string(v));
        }
    }
    return topology;
}

PolygonMesh joinCoplanarTriangles(const PolygonMesh& mesh, double angleTolerance) {
    const std::size_t nf = mesh.faceCount();
    // Directed edges of the triangles, sorted, to find each interior edge's two triangles.
    struct Edge {
        std::uint32_t from, to, face;
    };
    std::vector<Edge> edges;
    for (std::size_t f = 0; f < nf; ++f) {
        if (mesh.faceSize(f) != 3) continue;
        const auto t = mesh.face(f);
        for (int i = 0; i < 3; ++i) edges.push_back({t[i], t[(i + 1) % 3], static_cast<std::uint32_t>(f)});
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return std::pair(a.from, a.to) < std::pair(b.from, b.to); });
    const auto find = [&](std::uint32_t from, std::uint32_t to) -> const Edge* {
        auto it = std::lower_bound(edges.begin(), edges.end(), std::pair(from, to),
                                   [](const Edge& e, const std::pair<std::uint32_t, std::uint32_t>& k) { return std::pair(e.from, e.to) < k; });
        if (it == edges.end() || it->from != from || it->to != to) return nullptr;
        if (it + 1 != edges.end() && (it + 1)->from == from && (it + 1)->to == to) return nullptr;  // not manifold here
        return &*it;
    };
    const auto third = [&](std::uint32_t f, std::uint32_t a, std::uint32_t b) {
        for (std::uint32_t v : mesh.face(f))
            if (v != a && v != b) return v;
        return a;
    };
    const auto normal = [&](std::uint32_t f) {
        const auto t = mesh.face(f);
        const Vector3 n = cross(mesh.points[t[1]] - mesh.points[t[0]], mesh.points[t[2]] - mesh.points[t[0]]);
        const double len = length(n);
        return len > 0 ? n / len : Vector3{0, 0, 0};
    };
    struct Candidate {
        double length;
        std::uint32_t first, second;
        std::array<std::uint32_t, 4> quad;
    };
    std::vector<Candidate> candidates;
    const double cosTolerance = std::cos(angleTolerance);
    for (const Edge& e : edges) {
        if (e.from > e.to) continue;  // each undirected edge once
        const Edge* twin = find(e.to, e.from);
        if (!twin || !find(e.from, e.to)) continue;
        const Vector3 n1 = normal(e.face), n2 = normal(twin->face);
        if (!(dot(n1, n2) >= cosTolerance)) continue;
        // Triangle (a, b, c) with a -> b, its neighbour (b, a, d): the quad (a, d, b, c).
        const std::uint32_t a = e.from, b = e.to, c = third(e.face, a, b), d = third(twin->face, a, b);
        const std::array<std::uint32_t, 4> quad{a, d, b, c};
        bool convex = true;
        for (int i = 0; i < 4 && convex; ++i) {
            const Point3& p = mesh.points[quad[i]];
            const Point3& q = mesh.points[quad[(i + 1) % 4]];
            const Point3& r = mesh.points[quad[(i + 2) % 4]];
            convex = dot(cross(q - p, r - q), n1) > 0;
        }
        if (convex) candidates.push_back({length(mesh.points[b] - mesh.points[a]), e.face, twin->face, quad});
    }
    std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) { return x.length > y.length; });
    std::vector<char> used(nf, 0);
    std::vector<std::array<std::uint32_t, 4>> quadOf(nf);
    std::vector<char> quadStart(nf, 0);
    for (const Candidate& c : candidates) {
        if (used[c.first] || used[c.second]) continue;
        used[c.first] = used[c.second] = 1;
        const std::uint32_t at = std::min(c.first, c.second);  // the quad takes the earlier face's place
        quadStart[at] = 1;
        quadOf[at] = c.quad;
    }
    PolygonMesh out;
    out.points = mesh.points;
    out.faceVertices.reserve(mesh.faceVertices.size());
    for (std::size_t f = 0; f < nf; ++f) {
        if (quadStart[f]) out.addFace({quadOf[f][0], quadOf[f][1], quadOf[f][2], quadOf[f][3]});
        else if (!used[f]) out.addFace(mesh.face(f));
    }
    return out;
}

PolygonMesh polygonMeshFromTriangles(const TriangleMesh& mesh) {
    PolygonMesh out;
    out.points.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions) out.points.emplace_back(p[0], p[1], p[2]);
    out.faceStarts.reserve(mesh.triangles.size() + 1);
    out.faceVertices.reserve(mesh.triangles.size() * 3);
    for (const auto& t : mesh.triangles) out.addFace({t[0], t[1], t[2]});
    return out;
}

TriangleMesh triangulatePolygonMesh(const PolygonMesh& mesh) {
    TriangleMesh out;
    out.positions.reserve(mesh.points.size());
    for (const auto& p : mesh.points)
        out.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
    std::vector<Vector3> normals(mesh.points.size(), Vector3{0, 0, 0});
    out.triangles.reserve(mesh.faceVertices.size());
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
        const auto face = mesh.face(f);
        for (std::size_t i = 1; i + 1 < face.size(); ++i) {
            const std::uint32_t a = face[0], b = face[i], c = face[i + 1];
            out.triangles.push_back({a, b, c});
            const Vector3 n = cross(mesh.points[b] - mesh.points[a], mesh.points[c] - mesh.points[a]);
            normals[a] += n;
            normals[b] += n;
            normals[c] += n;
        }
    }
    out.normals.reserve(normals.size());
    for (const auto& n : normals) {
        const double len = length(n);
        const Vector3 u = len > 0 ? n / len : Vector3{0, 0, 1};
        out.normals.push_back({static_cast<float>(u.x), static_cast<float>(u.y), static_cast<float>(u.z)});
    }
    return out;
}

Result<PolyMesh> toPolyMesh(const PolygonMesh& mesh) {
    auto check = checkPolygonMesh(mesh);
    if (!check) return Result<PolyMesh>::failure(check.diagnostics());
    PolyMesh out;
    std::vector<PolyMesh::VertexHandle> handles;
    handles.reserve(mesh.points.size());
    for (const auto& p : mesh.points) handles.push_back(out.add_vertex(PolyMesh::Point(p.x, p.y, p.z)));
    std::vector<PolyMesh::VertexHandle> face;
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
        face.clear();
        for (std::uint32_t v : mesh.face(f)) face.push_back(handles[v]);
        if (!out.add_face(face).is_valid())
            return Result<PolyMesh>::failure("OpenMesh could not add the face", "face " + std::to_string(f));
    }
    return out;
}

PolygonMesh fromPolyMesh(const PolyMesh& mesh) {
    PolygonMesh out;
    std::vector<std::uint32_t> index(mesh.n_vertices(), UINT32_MAX);
    for (const auto v : mesh.vertices()) {
        if (mesh.status(v).deleted()) continue;
        index[static_cast<std::size_t>(v.idx())] = static_cast<std::uint32_t>(out.points.size());
        const auto& p = mesh.point(v);
        out.points.emplace_back(p[0], p[1], p[2]);
    }
    std::vector<std::uint32_t> face;
    for (const auto f : mesh.faces()) {
        if (mesh.status(f).deleted()) continue;
        face.clear();
        for (const auto v : mesh.fv_range(f)) face.push_back(index[static_cast<std::size_t>(v.idx())]);
        out.addFace(face);
    }
    return out;
}

}  // namespace isolab::geom
