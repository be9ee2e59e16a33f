#pragma once
/// @file PolygonMesh.h
/// @brief The flat polygon buffer that subdivision reads and writes (the control cage and each
/// refined level): shared vertices and faces of any size as index lists, counter-clockwise seen
/// from outside. It is to subdivision what TriangleMesh is to extraction; the OpenMesh half-edge
/// core (PolyMesh below, Mesh for triangles) is built from it where editing needs connectivity.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "isolab/geom/Mesh.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

struct PolygonMesh {
    std::vector<Point3> points;                ///< #V positions, mm
    std::vector<std::uint32_t> faceStarts{0};  ///< #F + 1 offsets into faceVertices; faceStarts[0] == 0
    std::vector<std::uint32_t> faceVertices;   ///< the faces' vertex indices, one face after another

    std::size_t vertexCount() const { return points.size(); }
    std::size_t faceCount() const { return faceStarts.empty() ? 0 : faceStarts.size() - 1; }
    std::size_t faceSize(std::size_t f) const { return faceStarts[f + 1] - faceStarts[f]; }
    std::span<const std::uint32_t> face(std::size_t f) const {
        return {faceVertices.data() + faceStarts[f], faceSize(f)};
    }
    /// Appends a face (no checks; checkPolygonMesh() says whether the result is valid).
    void addFace(std::span<const std::uint32_t> vertices) {
        faceVertices.insert(faceVertices.end(), vertices.begin(), vertices.end());
        faceStarts.push_back(static_cast<std::uint32_t>(faceVertices.size()));
    }
    void addFace(std::initializer_list<std::uint32_t> vertices) { addFace(std::span<const std::uint32_t>(vertices.begin(), vertices.size())); }
    bool allTriangles() const;
    bool allQuads() const;
};

/// What checkPolygonMesh() found out about a valid mesh.
struct PolygonMeshTopology {
    std::size_t edges = 0;
    std::size_t boundaryEdges = 0;
    std::size_t isolatedVertices = 0;  ///< vertices no face uses
    bool closed() const { return boundaryEdges == 0; }
};

/// Whether @p mesh is an oriented 2-manifold (with boundary) that subdivision can refine: finite
/// coordinates, faces of at least three distinct, in-range vertices, every edge used at most once
/// in each direction and by at most two faces (a direction used twice means two neighbours wound
/// the opposite way), and the faces around each vertex forming one fan. Fails with the first
/// problem, naming the face, edge or vertex ("face 12: vertex index 40 out of range (30 vertices)",
/// "edge 3-7: used by 3 faces (non-manifold)", "edge 3-7: faces 2 and 5 are oriented
/// inconsistently", "vertex 9: its faces form 2 separate fans (non-manifold vertex)").
Result<PolygonMeshTopology> checkPolygonMesh(const PolygonMesh& mesh);

/// The triangles of @p mesh as a polygon mesh (positions converted to double).
PolygonMesh polygonMeshFromTriangles(const TriangleMesh& mesh);
/// Triangulates each face of @p mesh as a fan from its first vertex (quads split along the 0-2
/// diagonal) into a TriangleMesh with area-weighted vertex normals; the subdivided surface for
/// the views, the ray tracer and the exporters.
TriangleMesh triangulatePolygonMesh(const PolygonMesh& mesh);

/// Joins pairs of triangles that share an edge, lie in one plane (unit normals within
/// @p angleTolerance radians) and together make a strictly convex quad: the quads a triangulated
/// quad mesh was made of (a box primitive's faces, a fan-triangulated OBJ), so that Catmull-Clark
/// and Doo-Sabin refine the cage the modeller meant. Longest shared edges go first (the
/// diagonals of rectangles); other faces stay as they are, and vertices are not touched.
PolygonMesh joinCoplanarTriangles(const PolygonMesh& mesh, double angleTolerance = 1e-6);

/// The OpenMesh polygon half-edge mesh with Isolab's traits (double positions), for schemes and
/// editing that walk connectivity.
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;

/// @p mesh as an OpenMesh polygon mesh; fails as checkPolygonMesh() does (OpenMesh would
/// otherwise drop faces it cannot add).
Result<PolyMesh> toPolyMesh(const PolygonMesh& mesh);
/// The vertices and faces of @p mesh (deleted elements skipped, indices compacted).
PolygonMesh fromPolyMesh(const PolyMesh& mesh);

}  // namespace isolab::geom
