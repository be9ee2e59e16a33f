#pragma once
/// @file SelfIntersection.h
/// @brief Input checks for mesh CSG and sweeps: closed 2-manifold, and no two triangles crossing.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

/// The first pair (by the smaller face index) of triangles that meet other than in the vertices
/// they share, found through a uniform grid over the triangles' bounding boxes (expected O(F) for
/// meshes with even triangle sizes). Triangles sharing no vertex: any contact (edge against
/// triangle both ways, Möller–Trumbore; coplanar ones by a 2-D overlap test). Sharing one vertex:
/// they cross beyond it (the line where their planes meet leaves the vertex inside both; coplanar:
/// their wedges overlap). Sharing an edge: folded onto each other (coplanar, on the same side).
std::optional<std::pair<std::uint32_t, std::uint32_t>> findSelfIntersection(const TriangleMesh& mesh);

/// What a solid operand must be: every triangle index valid and distinct, no zero-area triangle,
/// every edge in exactly two triangles with opposite directions (closed, consistently oriented),
/// vertex fans single discs, and no self-intersection. The failure names @p name and a face index
/// ("mesh A face 17: edge (3, 9) is in only one triangle: the mesh is open").
Status checkSolid(const TriangleMesh& mesh, const std::string& name, bool checkIntersections = true);

}  // namespace isolab::geom
