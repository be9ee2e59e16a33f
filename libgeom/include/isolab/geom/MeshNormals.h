#pragma once
/// @file MeshNormals.h
/// @brief Vertex normals of an indexed triangle mesh from its faces.

#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

/// Sets mesh.normals to the normalised area-weighted sum of the normals of each vertex's triangles
/// (outward for counter-clockwise winding); vertices in no triangle get (0, 0, 0).
void computeVertexNormals(TriangleMesh& mesh);

}  // namespace isolab::geom
