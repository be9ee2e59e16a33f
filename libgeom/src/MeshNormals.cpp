#include "isolab/geom/MeshNormals.h"

#include "isolab/geom/Vector3.h"

namespace isolab::geom {

void computeVertexNormals(TriangleMesh& mesh) {
    mesh.cornerNormals.clear();  // normals from the geometry alone: smooth everywhere
    std::vector<Vector3> sum(mesh.positions.size());
    const auto point = [&](std::uint32_t i) {
        const auto& p = mesh.positions[i];
        return Vector3{p[0], p[1], p[2]};
    };
    for (const auto& t : mesh.triangles) {
        if (t[0] >= sum.size() || t[1] >= sum.size() || t[2] >= sum.size()) continue;
        // |a × b| is twice the area: the cross product is the area weight itself.
        const Vector3 n = cross(point(t[1]) - point(t[0]), point(t[2]) - point(t[0]));
        for (const auto v : t) sum[v] += n;
    }
    mesh.normals.resize(mesh.positions.size());
    for (std::size_t i = 0; i < sum.size(); ++i) {
        const Vector3 u = normalized(sum[i]);
        mesh.normals[i] = {static_cast<float>(u.x), static_cast<float>(u.y), static_cast<float>(u.z)};
    }
}

}  // namespace isolab::geom
