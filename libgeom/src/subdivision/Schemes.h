#pragma once
// The schemes behind subdivide() (Subdivision.h), one file each in src/subdivision/.

#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::geom::detail {

Result<PolygonMesh> dooSabinRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
Result<PolygonMesh> butterflyRefine(const PolygonMesh& mesh, const SubdivisionOptions& options);
Result<PolygonMesh> sqrt3Refine(const PolygonMesh& mesh, const SubdivisionOptions& options);

}  // namespace isolab::geom::detail
