#pragma once
/// @file PrimitiveAlgorithm.h
/// @brief primitives.primitive (verb `primitive`): one of the course's primitives (3.5, 3.6.3)
/// tessellated by libgeom (Primitives.h) and written to a mesh file, added to the document as a
/// primitive node (with its tessellation as the preview mesh), or both. Qt-free.
///
///   isolab-cli primitive --kind torus --major 20 --minor 5 -o t.ply

#include <memory>

#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Algorithm.h"

namespace isolab::primitives {

/// The tessellation the parameters describe (validated values of the primitive table), placed at
/// "centre". The exact volume of the solid goes to @p exactVolumeMm3 (0 for the open disc and
/// open cylinders).
geom::TriangleMesh primitiveMesh(const plugin::ParameterValues& values, double* exactVolumeMm3 = nullptr);

std::unique_ptr<plugin::Algorithm> makePrimitiveAlgorithm();

}  // namespace isolab::primitives
