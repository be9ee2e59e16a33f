#include "MeshSet.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshNormals.h"
#include "isolab/geom/VertexCache.h"

namespace isolab::view {

Result<MeshSet> loadMeshSet(const std::vector<std::filesystem::path>& paths, const LoadOptions& options) {
    MeshSet set;
    for (const auto& path : paths) {
        auto mesh = geom::readMesh(path);
        if (!mesh) {
            std::string text = mesh.errorText();
            // The message must name the file even where the reader's does not.
            if (text.find(path.string()) == std::string::npos && text.find(path.filename().string()) == std::string::npos)
                text = path.string() + ": " + text;
            return Result<MeshSet>::failure(text);
        }
        set.meshes.push_back({path.string(), std::move(*mesh)});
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

void finishMeshSet(MeshSet& set, const LoadOptions& options) {
    constexpr float inf = std::numeric_limits<float>::infinity();
    std::array<float, 3> lo{inf, inf, inf}, hi{-inf, -inf, -inf};
    set.stats = {};
    for (auto& [name, mesh] : set.meshes) {
        if (!mesh.hasNormals()) geom::computeVertexNormals(mesh);
        if (options.optimiseVertexCache && !mesh.triangles.empty())
            mesh.triangles = geom::optimiseVertexCache(mesh.triangles, mesh.vertexCount());
        for (const auto& p : mesh.positions)
            for (int i = 0; i < 3; ++i) {
                lo[i] = std::min(lo[i], p[i]);
                hi[i] = std::max(hi[i], p[i]);
            }
        set.stats.triangles += mesh.triangleCount();
        set.stats.indices += 3 * mesh.triangleCount();
        set.stats.vertices += mesh.vertexCount();
        if (!mesh.triangles.empty())
            set.stats.verticesSent += geom::verticesPerTriangle(mesh.triangles, mesh.vertexCount()) *
                                      static_cast<double>(mesh.triangleCount());
    }
    if (lo[0] > hi[0]) lo = hi = {0, 0, 0};
    for (int i = 0; i < 3; ++i) set.centre[i] = 0.5f * (lo[i] + hi[i]);
    float r2 = 0;
    for (const auto& [name, mesh] : set.meshes)
        for (const auto& p : mesh.positions) {
            const float dx = p[0] - set.centre[0], dy = p[1] - set.centre[1], dz = p[2] - set.centre[2];
            r2 = std::max(r2, dx * dx + dy * dy + dz * dz);
        }
    set.radius = r2 > 0 ? std::sqrt(r2) : 1.0f;
}

}  // namespace isolab::view
