#pragma once
/// @file Mesh.h
/// @brief The half-edge mesh shared by every plugin and view (OpenMesh TriMesh, double precision,
/// LPS mm), and conversion to and from the flat TriangleMesh buffer that extraction produces.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

/// Traits of the Isolab mesh: double positions and normals (mm), float RGB colours in [0, 1],
/// float 2D texture coordinates, face normals, half-edge normals (the normal at the vertex a
/// half-edge points to, in the half-edge's face: TriangleMesh::cornerNormals at creases; zero where
/// the vertex normal holds), and status bits so editing operations can delete elements and collect
/// garbage. The per-face material is a named property (materialProperty()).
struct MeshTraits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
    using Color = OpenMesh::Vec3f;
    using TexCoord2D = OpenMesh::Vec2f;

    VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Color |
                     OpenMesh::Attributes::TexCoord2D | OpenMesh::Attributes::Status);
    HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge | OpenMesh::Attributes::Normal);
    EdgeAttributes(OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Status);
};

using Mesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

/// Name of the per-face int material property (0 = default material).
inline constexpr const char* kMaterialPropertyName = "isolab:material";

/// The per-face material property, added (all faces 0) when the mesh does not have it yet.
OpenMesh::FPropHandleT<int> ensureMaterialProperty(Mesh& mesh);
/// The per-face material property, or nullopt when the mesh has none.
std::optional<OpenMesh::FPropHandleT<int>> materialProperty(const Mesh& mesh);

/// Name of the mesh property (bool) that says the vertex colour attribute holds colours. Every Mesh
/// has the attribute (MeshTraits), so it alone cannot tell a coloured mesh from one whose colours
/// were never set: toOpenMesh sets this for a TriangleMesh with colours, fromOpenMesh writes
/// TriangleMesh::colours only when it is set. Code that colours a mesh's vertices itself calls
/// setHasVertexColours(mesh, true).
inline constexpr const char* kVertexColoursPropertyName = "isolab:vertex_colours";
bool hasVertexColours(const Mesh& mesh);
void setHasVertexColours(Mesh& mesh, bool coloured);

/// What toOpenMesh could not convert.
struct MeshConversionReport {
    /// Triangles with an out-of-range or repeated vertex index (never passed to OpenMesh).
    std::size_t invalidTriangles = 0;
    /// Triangles OpenMesh's add_face refused: they would make a non-manifold edge or vertex, or
    /// join two patches with opposite winding ("complex edge/vertex").
    std::size_t rejectedTriangles = 0;
    /// Indices (into TriangleMesh::triangles) of the first invalid or rejected triangles, up to
    /// kMaxListed, in input order.
    std::vector<std::uint32_t> droppedTriangleIndices;
    static constexpr std::size_t kMaxListed = 100;

    std::size_t droppedTriangles() const { return invalidTriangles + rejectedTriangles; }
};

/// Builds the half-edge mesh: one vertex per TriangleMesh vertex (same order and index, isolated
/// vertices included), faces in input order. Vertex normals are copied when the input has them and
/// computed (area-weighted face normals) otherwise; face normals are computed.
///
/// Vertex colours, when the input has them, go to the colour attribute (linear RGB, as they are)
/// and the mesh is marked as coloured (hasVertexColours).
///
/// OpenMesh's half-edge structure cannot hold non-manifold configurations: add_face fails for a
/// triangle that would be a third face on an edge, or make a vertex's fan non-manifold, or use an
/// edge in the same direction as an existing face. Such triangles, and triangles with invalid
/// indices, are dropped, counted in @p report (when given), and otherwise ignored; the face handles
/// of the result are then no longer equal to the triangle indices. OpenMesh itself prints a line on
/// its error stream (omerr) for every face it refuses. Use convertToOpenMesh for a warning.
Mesh toOpenMesh(const TriangleMesh& mesh, MeshConversionReport* report = nullptr);

/// toOpenMesh, with a warning diagnostic (count and first indices) when triangles were dropped.
Result<Mesh> convertToOpenMesh(const TriangleMesh& mesh);

/// Flattens the half-edge mesh into an indexed triangle buffer (positions rounded to float).
/// Deleted vertices and faces are skipped and the remaining vertices renumbered in order; non-
/// triangular faces (if any were added through the PolyMesh API) are fan-triangulated. Vertex
/// normals are written when @p withNormals (OpenMesh's stored vertex normals, as they are); vertex
/// colours when the mesh is marked as coloured (hasVertexColours), those of the surviving vertices.
TriangleMesh fromOpenMesh(const Mesh& mesh, bool withNormals = true);

}  // namespace isolab::geom
