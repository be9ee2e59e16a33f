#pragma once
/// @file SweepAlgorithms.h
/// @brief The sweeps plugin's algorithms (course notes 8.1):
///   sweeps.sweep   (verb sweep):   a sweep spec file (docs/sweep-spec.md) to a mesh;
///   sweeps.extrude (verb extrude): a section polygon extruded along +z with twist and end scale;
///   sweeps.revolve (verb revolve): an (r, z) profile revolved about +z;
///   sweeps.curves  (verb sweep-curves): a circle or a section curve node swept along a path curve
///                  node, as a mesh or (--exact) a NURBS surface node (CurveSweep.cpp).
/// Each writes the mesh (-o) and/or adds it to the document as a mesh node. Qt-free.

#include <memory>

#include "isolab/plugin/Algorithm.h"

namespace isolab::sweeps {

std::unique_ptr<plugin::Algorithm> makeSweepAlgorithm();
std::unique_ptr<plugin::Algorithm> makeExtrudeAlgorithm();
std::unique_ptr<plugin::Algorithm> makeRevolveAlgorithm();
std::unique_ptr<plugin::Algorithm> makeCurveSweepAlgorithm();

}  // namespace isolab::sweeps
