#include "isolab/geom/MeshTransform.h"

#include <utility>

namespace isolab::geom {

void transformMesh(TriangleMesh& mesh, const Transform& destinationFromSource) {
    for (auto& p : mesh.positions) {
        const Point3 q = destinationFromSource(Point3{p[0], p[1], p[2]});
        p = {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z)};
    }
    for (auto& n : mesh.normals) {
        const Normal3 m = normalized(destinationFromSource(Normal3{n[0], n[1], n[2]}));
        n = {static_cast<float>(m.x), static_cast<float>(m.y), static_cast<float>(m.z)};
    }
    for (auto& corners : mesh.cornerNormals)
        for (auto& n : corners) {
            const Normal3 m = normalized(destinationFromSource(Normal3{n[0], n[1], n[2]}));
            n = {static_cast<float>(m.x), static_cast<float>(m.y), static_cast<float>(m.z)};
        }
    if (destinationFromSource.swapsHandedness()) {
        for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
        for (auto& corners : mesh.cornerNormals) std::swap(corners[1], corners[2]);
    }
}

}  // namespace isolab::geom
