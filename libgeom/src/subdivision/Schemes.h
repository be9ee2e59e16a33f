#pragma once
// Private to libgeom/src/subdivision: the refinement entry points subdivide() dispatches to.
// Catmull-Clark and Loop live in CatmullClark.cpp and Loop.cpp on the shared refinement topology
// (RefinementTopology.h); Doo-Sabin, butterfly and sqrt(3) in their own files.

#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::geom::detail {

/// Each takes a mesh already checked with checkPolygonMesh() and options already validated
/// (levels in 1..12, budget checked); they report progress and honour cancellation.
Result<PolygonMesh> catmullClarkRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
Result<PolygonMesh> loopRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
/// Defined by DooSabin.cpp, Butterfly.cpp and Sqrt3.cpp. Declared weak until those files are in
/// the tree, so that libgeom links without them: subdivide() tests the address and fails with
/// "not built" instead of calling through a null pointer. Drop the attribute when they land.
[[gnu::weak]] Result<PolygonMesh> dooSabinRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
[[gnu::weak]] Result<PolygonMesh> butterflyRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
[[gnu::weak]] Result<PolygonMesh> sqrt3Refine(const PolygonMesh& mesh, const SubdivisionOptions& options);

}  // namespace isolab::geom::detail
