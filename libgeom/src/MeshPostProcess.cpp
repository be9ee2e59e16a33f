// Mesh post-processing: Taubin smoothing, quadric decimation, largest component.
#include "isolab/geom/MeshPostProcess.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include "isolab/geom/Mesh.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/MeshNormals.h"

namespace isolab::geom {
namespace {

Vec3d toVec(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }

/// One-ring neighbours (compressed rows) and whether each vertex lies on a boundary edge.
struct Adjacency {
    std::vector<uint32_t> offsets, neighbours;
    std::vector<char> boundary;
};

Adjacency buildAdjacency(const TriangleMesh& mesh) {
    const std::size_t n = mesh.positions.size();
    // Directed edges; an undirected edge used once is a boundary edge.
    std::vector<std::pair<uint32_t, uint32_t>> edges;
    edges.reserve(mesh.triangles.size() * 3);
    for (const auto& t : mesh.triangles)
        for (int e = 0; e < 3; ++e) {
            const uint32_t a = t[static_cast<std::size_t>(e)], b = t[static_cast<std::size_t>((e + 1) % 3)];
            if (a == b || a >= n || b >= n) continue;
            edges.emplace_back(std::min(a, b), std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    Adjacency adj;
    adj.boundary.assign(n, 0);
    std::vector<std::pair<uint32_t, uint32_t>> unique;
    unique.reserve(edges.size() / 2 + 1);
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if (j - i == 1) adj.boundary[edges[i].first] = adj.boundary[edges[i].second] = 1;
        unique.push_back(edges[i]);
        i = j;
    }
    std::vector<uint32_t> degree(n + 1, 0);
    for (const auto& [a, b] : unique) {
        ++degree[a];
        ++degree[b];
    }
    adj.offsets.assign(n + 1, 0);
    for (std::size_t v = 0; v < n; ++v) adj.offsets[v + 1] = adj.offsets[v] + degree[v];
    adj.neighbours.resize(adj.offsets[n]);
    std::vector<uint32_t> fill(adj.offsets.begin(), adj.offsets.end() - 1);
    for (const auto& [a, b] : unique) {
        adj.neighbours[fill[a]++] = b;
        adj.neighbours[fill[b]++] = a;
    }
    return adj;
}

void laplacianStep(std::vector<Vec3d>& x, std::vector<Vec3d>& scratch, const Adjacency& adj, double factor) {
    const std::size_t n = x.size();
    for (std::size_t v = 0; v < n; ++v) {
        const uint32_t begin = adj.offsets[v], end = adj.offsets[v + 1];
        if (adj.boundary[v] || begin == end) {
            scratch[v] = x[v];
            continue;
        }
        Vec3d mean;
        for (uint32_t i = begin; i < end; ++i) mean += x[adj.neighbours[i]];
        mean = mean / static_cast<double>(end - begin);
        scratch[v] = x[v] + (mean - x[v]) * factor;
    }
    x.swap(scratch);
}

}  // namespace

Result<TriangleMesh> smoothTaubin(const TriangleMesh& mesh, const TaubinOptions& options) {
    using R = Result<TriangleMesh>;
    if (options.iterations < 0) return R::failure("smoothing iterations must be >= 0");
    if (!(options.lambda > 0 && options.lambda < 1)) return R::failure("Taubin lambda must lie in (0, 1)");
    if (!(options.passBand > 0 && options.passBand < 1 / options.lambda)) return R::failure("Taubin pass band must lie in (0, 1/lambda)");
    const double mu = 1.0 / (options.passBand - 1.0 / options.lambda);

    const Adjacency adj = buildAdjacency(mesh);
    std::vector<Vec3d> x(mesh.positions.size()), scratch(mesh.positions.size());
    for (std::size_t v = 0; v < x.size(); ++v) x[v] = toVec(mesh.positions[v]);
    for (int it = 0; it < options.iterations; ++it) {
        laplacianStep(x, scratch, adj, options.lambda);
        laplacianStep(x, scratch, adj, mu);
    }
    TriangleMesh out = mesh;
    out.cornerNormals.clear();  // the surface moved: the vertex normals are recomputed below
    for (std::size_t v = 0; v < x.size(); ++v) out.positions[v] = {float(x[v].x), float(x[v].y), float(x[v].z)};
    if (mesh.hasNormals()) computeVertexNormals(out);
    return out;
}

Result<TriangleMesh> decimateQuadric(const TriangleMesh& input, const DecimateOptions& options) {
    using R = Result<TriangleMesh>;
    if (!(options.targetFraction > 0 && options.targetFraction <= 1)) return R::failure("the decimation target fraction must lie in (0, 1]");
    if (!(options.maxNormalFlipDegrees > 0 && options.maxNormalFlipDegrees <= 180))
        return R::failure("the largest normal change must lie in (0, 180] degrees");
    const MeshTopology before = analyseTopology(input);
    if (!before.manifold()) return R::failure("the mesh is not manifold: " + std::to_string(before.nonManifoldEdges) +
                                              " non-manifold edges, " + std::to_string(before.nonManifoldVertices) + " non-manifold vertices");
    MeshConversionReport report;
    Mesh mesh = toOpenMesh(input, &report);
    if (report.droppedTriangles() > 0)
        return R::failure(std::to_string(report.droppedTriangles()) + " triangles cannot be held by the half-edge mesh (inconsistent winding or invalid indices)");
    mesh.request_vertex_status();
    mesh.request_edge_status();
    mesh.request_halfedge_status();
    mesh.request_face_status();
    mesh.request_face_normals();
    mesh.update_face_normals();

    using Decimater = OpenMesh::Decimater::DecimaterT<Mesh>;
    Decimater decimater(mesh);
    OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle flipping;
    decimater.add(quadric);
    decimater.add(flipping);
    decimater.module(quadric).unset_max_err();
    decimater.module(flipping).set_max_normal_deviation(options.maxNormalFlipDegrees);
    if (!decimater.initialize()) return R::failure("the decimater could not be initialised");
    const auto target = static_cast<std::size_t>(std::llround(options.targetFraction * static_cast<double>(mesh.n_faces())));
    decimater.decimate_to_faces(0, std::max<std::size_t>(target, 4));
    mesh.garbage_collection();

    TriangleMesh out = fromOpenMesh(mesh, false);
    if (input.hasNormals()) computeVertexNormals(out);
    if (before.watertight()) {
        const MeshTopology after = analyseTopology(out);
        if (!after.watertight() || !after.manifold())
            return R::failure("decimation would break the mesh's watertightness (" + std::to_string(after.boundaryEdges) + " boundary, " +
                              std::to_string(after.nonManifoldEdges) + " non-manifold edges, " +
                              std::to_string(after.degenerateTriangles) + " degenerate triangles)");
    }
    return out;
}

TriangleMesh largestComponent(const TriangleMesh& mesh) {
    const std::size_t n = mesh.positions.size();
    std::vector<uint32_t> parent(n);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](uint32_t v) {
        while (parent[v] != v) {
            parent[v] = parent[parent[v]];
            v = parent[v];
        }
        return v;
    };
    auto valid = [&](const std::array<uint32_t, 3>& t) { return t[0] < n && t[1] < n && t[2] < n; };
    for (const auto& t : mesh.triangles) {
        if (!valid(t)) continue;
        const uint32_t a = find(t[0]);
        parent[find(t[1])] = a;
        parent[find(t[2])] = a;
    }
    std::vector<double> area(n, 0.0);
    for (const auto& t : mesh.triangles) {
        if (!valid(t)) continue;
        const Vec3d a = toVec(mesh.positions[t[0]]), b = toVec(mesh.positions[t[1]]), c = toVec(mesh.positions[t[2]]);
        // A tiny bias by count keeps zero-area components (all degenerate) selectable.
        area[find(t[0])] += 0.5 * norm(cross(b - a, c - a)) + 1e-30;
    }
    if (mesh.triangles.empty()) return {};
    const auto best = static_cast<uint32_t>(std::max_element(area.begin(), area.end()) - area.begin());
    if (area[best] == 0.0) return {};

    TriangleMesh out;
    std::vector<uint32_t> remap(n, UINT32_MAX);
    std::vector<char> used(n, 0);
    for (const auto& t : mesh.triangles)
        if (valid(t) && find(t[0]) == best) used[t[0]] = used[t[1]] = used[t[2]] = 1;
    for (std::size_t v = 0; v < n; ++v) {
        if (!used[v]) continue;
        remap[v] = static_cast<uint32_t>(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
        if (mesh.hasNormals()) out.normals.push_back(mesh.normals[v]);
        if (mesh.hasColours()) out.colours.push_back(mesh.colours[v]);
    }
    const bool corners = mesh.hasCornerNormals();
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        if (!valid(t) || find(t[0]) != best) continue;
        out.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
        if (corners) out.cornerNormals.push_back(mesh.cornerNormals[i]);
    }
    return out;
}

}  // namespace isolab::geom
