#pragma once
/// @file MeshTransform.h
/// @brief Applying a Transform to an indexed triangle mesh (course notes 3.4).

#include "isolab/geom/Transform.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

/// Maps positions as points and normals by the inverse transpose (renormalised, 3.4.2); when the
/// transform reverses handedness (a mirror) the triangle windings are reversed so they stay outward.
/// Vertex colours are properties of the surface, not of its placement: unchanged.
void transformMesh(TriangleMesh& mesh, const Transform& destinationFromSource);

}  // namespace isolab::geom
