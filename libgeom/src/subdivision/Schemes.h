#pragma once
// Private to libgeom/src/subdivision: the refinement entry points subdivide() dispatches to.
// Catmull-Clark and Loop live in CatmullClark.cpp and Loop.cpp on the shared refinement topology
// (RefinementTopology.h); Doo-Sabin, butterfly and sqrt(3) in their own files on SchemeSupport.h.

#include <cstddef>

#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::geom::detail {

/// Catmull-Clark and Loop take a mesh already checked with checkPolygonMesh() and options already
/// validated (levels in 1..12, budget checked); they report progress and honour cancellation.
Result<PolygonMesh> catmullClarkRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
Result<PolygonMesh> loopRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
/// Feature-adaptive Catmull-Clark (AdaptiveCatmullClark.cpp) on a checked mesh with validated
/// options and 0 <= @p regularLevels < options.levels; @p budgetBytes (0: none) is checked before
/// each adaptive level, the uniform part having been checked by the caller.
Result<PolygonMesh> catmullClarkAdaptiveRefine(const PolygonMesh& mesh, const SubdivisionOptions& options, int regularLevels,
                                               std::size_t budgetBytes);
/// Doo-Sabin, butterfly and sqrt(3) check their input and budget themselves (SchemeSupport.h).
Result<PolygonMesh> dooSabinRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
Result<PolygonMesh> butterflyRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
Result<PolygonMesh> sqrt3Refine(const PolygonMesh& mesh, const SubdivisionOptions& options);

}  // namespace isolab::geom::detail
