#include "isolab/geom/PolygonTriangulation.h"

#include <vector>

#include "primitives/MeshBuilder.h"

namespace isolab::geom {

Mesh triangulate(const PolyMesh& poly, PolygonSplit method) {
    Mesh mesh;
    mesh.reserve(poly.n_vertices() + (method == PolygonSplit::CentreVertex ? poly.n_faces() : 0), 3 * poly.n_faces(),
                 3 * poly.n_faces());
    for (const auto v : poly.vertices()) {
        const auto w = mesh.add_vertex(poly.point(v));
        mesh.set_normal(w, poly.normal(v));
        mesh.set_color(w, poly.color(v));
        mesh.set_texcoord2D(w, poly.texcoord2D(v));
    }
    OpenMesh::FPropHandleT<int> polyMaterial;
    const bool hasMaterial = poly.get_property_handle(polyMaterial, kMaterialPropertyName);
    OpenMesh::FPropHandleT<int> material;  // invalid unless the polygon mesh has materials
    if (hasMaterial) material = ensureMaterialProperty(mesh);
    std::vector<std::uint32_t> loop;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (const auto f : poly.faces()) {
        loop.clear();
        for (const auto v : poly.fv_range(f)) loop.push_back(static_cast<std::uint32_t>(v.idx()));
        std::uint32_t centre = 0;
        const auto split = loop.size() == 3 ? PolygonSplit::Fan : method;
        if (split == PolygonSplit::CentreVertex) {
            // Figure 16(a): the vertex mean as the central vertex.
            Mesh::Point p(0, 0, 0), n(0, 0, 0);
            OpenMesh::Vec3f c(0, 0, 0);
            OpenMesh::Vec2f t(0, 0);
            for (const auto i : loop) {
                const Mesh::VertexHandle h(static_cast<int>(i));
                p += mesh.point(h);
                n += mesh.normal(h);
                c += mesh.color(h);
                t += mesh.texcoord2D(h);
            }
            const double k = static_cast<double>(loop.size());
            const auto w = mesh.add_vertex(p / k);
            mesh.set_normal(w, n.normalize_cond());
            mesh.set_color(w, c / static_cast<float>(k));
            mesh.set_texcoord2D(w, t / static_cast<float>(k));
            centre = static_cast<std::uint32_t>(w.idx());
        }
        triangles.clear();
        detail::appendPolygonTriangles(loop, split, centre, triangles);
        for (const auto& tri : triangles) {
            const auto g = mesh.add_face(Mesh::VertexHandle(static_cast<int>(tri[0])), Mesh::VertexHandle(static_cast<int>(tri[1])),
                                         Mesh::VertexHandle(static_cast<int>(tri[2])));
            if (g.is_valid() && hasMaterial) mesh.property(material, g) = poly.property(polyMaterial, f);
        }
    }
    mesh.update_face_normals();
    return mesh;
}

}  // namespace isolab::geom
