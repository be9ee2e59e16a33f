#include "MeshSet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshNormals.h"
#include "isolab/geom/VertexCache.h"

namespace isolab::view {

Result<NamedMesh> readNamedMesh(const std::filesystem::path& path) {
    auto mesh = geom::readMesh(path);
    if (!mesh) {
        std::string text = mesh.errorText();
        // The message must name the file even where the reader's does not.
        if (text.find(path.string()) == std::string::npos && text.find(path.filename().string()) == std::string::npos)
            text = path.string() + ": " + text;
        return Result<NamedMesh>::failure(text);
    }
    return NamedMesh{path.string(), std::move(*mesh), std::nullopt, true};
}

Result<MeshSet> loadMeshSet(const std::vector<std::filesystem::path>& paths, const LoadOptions& options) {
    MeshSet set;
    for (const auto& path : paths) {
        auto mesh = readNamedMesh(path);
        if (!mesh) return Result<MeshSet>::failureFrom(mesh);
        set.meshes.push_back(std::move(*mesh));
    }
    std::size_t triangles = 0;
    for (const auto& m : set.meshes) triangles += m.mesh.triangleCount();
    if (triangles == 0) {
        const std::string where = paths.size() == 1 ? paths.front().string() : std::string("the input meshes");
        return Result<MeshSet>::failure(where + ": no triangles to show");
    }
    finishMeshSet(set, options);
    return set;
}

namespace {

// Centre of the bounding box and the farthest vertex from it, over the meshes @p use accepts.
template <class Use>
std::pair<std::array<float, 3>, float> boundingSphere(const std::vector<NamedMesh>& meshes, Use use) {
    constexpr float inf = std::numeric_limits<float>::infinity();
    std::array<float, 3> lo{inf, inf, inf}, hi{-inf, -inf, -inf};
    for (const auto& m : meshes)
        if (use(m))
            for (const auto& p : m.mesh.positions)
                for (int i = 0; i < 3; ++i) {
                    lo[i] = std::min(lo[i], p[i]);
                    hi[i] = std::max(hi[i], p[i]);
                }
    if (lo[0] > hi[0]) lo = hi = {0, 0, 0};
    std::array<float, 3> centre{};
    for (int i = 0; i < 3; ++i) centre[i] = 0.5f * (lo[i] + hi[i]);
    float r2 = 0;
    for (const auto& m : meshes)
        if (use(m))
            for (const auto& p : m.mesh.positions) {
                const float dx = p[0] - centre[0], dy = p[1] - centre[1], dz = p[2] - centre[2];
                r2 = std::max(r2, dx * dx + dy * dy + dz * dz);
            }
    return {centre, r2 > 0 ? std::sqrt(r2) : 1.0f};
}

}  // namespace

/// The vertex buffers carry one normal per vertex: where a triangle's corner normal differs from its
/// vertex's (a crease), the corner gets a vertex of its own with that normal (and the vertex's
/// colour). The corner normals are then cleared (the triangle order is free to change).
void unweldCornerNormals(geom::TriangleMesh& mesh) {
    if (!mesh.hasCornerNormals()) {
        mesh.cornerNormals.clear();
        return;
    }
    const bool colours = mesh.hasColours();
    std::vector<bool> assigned(mesh.vertexCount(), mesh.hasNormals());
    if (!mesh.hasNormals()) mesh.normals.assign(mesh.vertexCount(), {0, 0, 0});
    std::map<std::pair<std::uint32_t, std::array<float, 3>>, std::uint32_t> copies;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        for (std::size_t c = 0; c < 3; ++c) {
            std::uint32_t& v = mesh.triangles[t][c];
            const auto& n = mesh.cornerNormals[t][c];
            if (!assigned[v]) {
                mesh.normals[v] = n;
                assigned[v] = true;
            }
            const auto& vn = mesh.normals[v];
            if (std::abs(vn[0] - n[0]) + std::abs(vn[1] - n[1]) + std::abs(vn[2] - n[2]) < 1e-6f) continue;
            auto [it, fresh] = copies.try_emplace({v, n}, static_cast<std::uint32_t>(mesh.positions.size()));
            if (fresh) {
                const auto p = mesh.positions[v];
                mesh.positions.push_back(p);
                mesh.normals.push_back(n);
                if (colours) {
                    const auto rgb = mesh.colours[v];
                    mesh.colours.push_back(rgb);
                }
            }
            v = it->second;
        }
    mesh.cornerNormals.clear();
}

void finishMeshSet(MeshSet& set, const LoadOptions& options) {
    set.stats = {};
    bool anyFramed = false;
    for (auto& m : set.meshes) {
        auto& mesh = m.mesh;
        unweldCornerNormals(mesh);
        anyFramed = anyFramed || (m.framed && !mesh.positions.empty());
        if (!mesh.hasNormals()) geom::computeVertexNormals(mesh);
        if (options.optimiseVertexCache && !mesh.triangles.empty())
            mesh.triangles = geom::optimiseVertexCache(mesh.triangles, mesh.vertexCount());
        set.stats.triangles += mesh.triangleCount();
        set.stats.indices += 3 * mesh.triangleCount();
        set.stats.vertices += mesh.vertexCount();
        if (!mesh.triangles.empty())
            set.stats.verticesSent += geom::verticesPerTriangle(mesh.triangles, mesh.vertexCount()) *
                                      static_cast<double>(mesh.triangleCount());
    }
    std::tie(set.centre, set.radius) =
        boundingSphere(set.meshes, [&](const NamedMesh& m) { return m.framed || !anyFramed; });
    std::tie(set.extentCentre, set.extentRadius) = boundingSphere(set.meshes, [](const NamedMesh&) { return true; });
}

}  // namespace isolab::view
