#pragma once
/// @file EdgeSplit.h
/// @brief Splitting an edge of the half-edge mesh at its midpoint (course notes exercise 2.3.3).

#include "isolab/geom/Mesh.h"

namespace isolab::geom {

/// Splits @p edge exactly in half: a new vertex at the midpoint, the (one or two) triangles beside
/// the edge each split in two through the opposite vertex, so the mesh stays a valid triangle mesh
/// (V + 1, E + 3, F + 2 for an interior edge; V + 1, E + 2, F + 1 on the boundary; the Euler
/// characteristic is unchanged). The new vertex interpolates normal (renormalised), colour and
/// texture coordinate; new faces copy the material of the face they were cut from; face normals
/// are updated. Returns the new vertex. The edge must be valid and not deleted (contract).
Mesh::VertexHandle splitEdge(Mesh& mesh, Mesh::EdgeHandle edge);

}  // namespace isolab::geom
