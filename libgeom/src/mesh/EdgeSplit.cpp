#include "isolab/geom/EdgeSplit.h"

#include "isolab/geom/Result.h"

namespace isolab::geom {

Mesh::VertexHandle splitEdge(Mesh& mesh, Mesh::EdgeHandle edge) {
    ISOLAB_CHECK(edge.is_valid() && edge.idx() < static_cast<int>(mesh.n_edges()) && !mesh.status(edge).deleted());
    const auto h = mesh.halfedge_handle(edge, 0);
    const auto a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
    const auto v = mesh.add_vertex((mesh.point(a) + mesh.point(b)) * 0.5);
    mesh.set_normal(v, (mesh.normal(a) + mesh.normal(b)).normalize_cond());
    mesh.set_color(v, (mesh.color(a) + mesh.color(b)) * 0.5f);
    mesh.set_texcoord2D(v, (mesh.texcoord2D(a) + mesh.texcoord2D(b)) * 0.5f);
    // OpenMesh's TriConnectivity::split_copy rewires the half-edges (each adjacent triangle
    // (a, b, c) becomes (a, v, c) and (v, b, c)) and copies face properties to the new faces.
    mesh.split_copy(edge, v);
    for (const auto f : mesh.vf_range(v)) mesh.update_normal(f);
    return v;
}

}  // namespace isolab::geom
