#pragma once
/// @file MeshMetrics.h
/// @brief Measurements and topology checks of an indexed triangle mesh.

#include <cstddef>
#include <cstdint>

#include "isolab/geom/Math.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

/// Edge-based topology of a triangle mesh.
struct MeshTopology {
    std::size_t edges = 0;             ///< undirected edges
    std::size_t boundaryEdges = 0;     ///< edges in exactly one triangle
    std::size_t nonManifoldEdges = 0;  ///< edges in three or more triangles
    std::size_t misorientedEdges = 0;  ///< edges used twice in the same direction (inconsistent winding)
    std::size_t degenerateTriangles = 0;  ///< repeated index or zero area
    std::size_t nonManifoldVertices = 0;  ///< vertices whose triangle fan is not a single disc/half-disc
    std::size_t components = 0;        ///< connected components (by shared vertices)
    std::size_t isolatedVertices = 0;  ///< vertices used by no triangle
    long long eulerCharacteristic = 0; ///< V - E + F over the used vertices

    /// Every edge in exactly two consistently oriented triangles, no degenerate triangles.
    bool watertight() const { return boundaryEdges == 0 && nonManifoldEdges == 0 && misorientedEdges == 0 && degenerateTriangles == 0; }
    /// Edge- and vertex-manifold (boundaries allowed).
    bool manifold() const { return nonManifoldEdges == 0 && nonManifoldVertices == 0; }
};

/// Edge and vertex topology in O(F) time and memory (edges bucketed by their smaller vertex).
/// Triangles with a repeated or out-of-range index count as degenerate and take no part in edges,
/// fans or F (vertices of repeated-index ones still count as used); zero-area triangles with three distinct indices count as
/// degenerate and still connect their edges. Components are counted over the triangles (isolated
/// vertices are reported apart, not as components).
MeshTopology analyseTopology(const TriangleMesh& mesh);

/// Total surface area, mm².
double surfaceAreaMm2(const TriangleMesh& mesh);

/// Signed enclosed volume by the divergence theorem, mm³ (positive for outward winding): the sum of
/// signed tetrahedra from the vertex mean, in double. Independent of that point for closed meshes.
double enclosedVolumeMm3(const TriangleMesh& mesh);

/// Centroid of the enclosed solid, LPS mm (volume-weighted tetrahedron centroids; meaningful for
/// closed meshes). The vertex mean when the volume is zero.
Vec3d enclosedCentroidMm(const TriangleMesh& mesh);

/// Axis-aligned bounds of all vertices (isolated ones included); empty for no vertices.
struct Bounds {
    Vec3d min, max;
    bool empty = true;
};
Bounds bounds(const TriangleMesh& mesh);

}  // namespace isolab::geom
