#pragma once
/// @file CsgAlgorithm.h
/// @brief primitives.csg (verb `csg`): a CSG spec (docs/csg-spec.md) meshed through OpenVDB level
/// sets (geom::meshFromCsgTree) at a chosen voxel size, with the error bound reported. Qt-free.
///
///   isolab-cli csg SPEC.json -o OUT.ply [--voxel MM]

#include <memory>

#include "isolab/plugin/Algorithm.h"

namespace isolab::primitives {

std::unique_ptr<plugin::Algorithm> makeCsgAlgorithm();

}  // namespace isolab::primitives
