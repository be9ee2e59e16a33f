#pragma once
/// @file SubdivisionAlgorithms.h
/// @brief The subdivision plugin's algorithms (course notes 7):
///   subdivision.surface (verb subdivide): a mesh file or mesh node refined by Catmull-Clark,
///     Loop, Doo-Sabin, butterfly or sqrt(3), with creases, corners, boundary rule and limit
///     positions; written with its faces as they are (-o) and/or added as a mesh node;
///   subdivision.curve (verb subdivide-curve): a polyline (points or a curve node's control
///     points) refined by Chaikin, the cubic B-spline rule, the four-point scheme or any mask of
///     equation (115); reported and/or added as a polyline curve node.
/// Qt-free.

#include <memory>

#include "isolab/plugin/Algorithm.h"

namespace isolab::subdivision {

std::unique_ptr<plugin::Algorithm> makeSurfaceAlgorithm();
std::unique_ptr<plugin::Algorithm> makeCurveAlgorithm();

}  // namespace isolab::subdivision
