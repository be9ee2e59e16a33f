#pragma once
/// @file NurbsSurfaceOps.h
/// @brief Knot and degree operations on tensor-product NURBS surfaces (course notes 6.2): each is
/// the curve operation of NurbsCurveOps.h applied to every row (u direction: the curves of
/// control points (0..countU−1, j)) or column (v direction) of the homogeneous control net, which
/// share one knot vector, so the results share one too. The shape is unchanged.
///
/// Every function checks its surface (checkNurbsSurface) and arguments and returns a failed Result.

#include <vector>

#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

/// The two parameter directions of a surface.
enum class SurfaceDirection { U, V };

/// @p t inserted @p times times in direction @p direction (strictly inside the domain, the
/// multiplicity at most the degree).
Result<NurbsSurface> insertSurfaceKnot(const NurbsSurface& surface, SurfaceDirection direction, double t, int times = 1);
/// Every value of @p knots (non-decreasing, inside the domain) inserted in @p direction.
Result<NurbsSurface> refineSurfaceKnots(const NurbsSurface& surface, SurfaceDirection direction, const std::vector<double>& knots);
/// The degree in @p direction raised by @p times (the result is clamped in that direction).
Result<NurbsSurface> elevateSurfaceDegree(const NurbsSurface& surface, SurfaceDirection direction, int times = 1);
/// The same surface with p + 1 equal knots at each end in both directions.
Result<NurbsSurface> clampSurface(const NurbsSurface& surface);

/// The Bezier patches of a surface: patch (a, b) covers the a-th non-empty u span and the b-th
/// non-empty v span, with degreeU + 1 by degreeV + 1 control points and clamped knots over them.
struct BezierPatches {
    int spansU = 0, spansV = 0;
    std::vector<NurbsSurface> patches;  ///< spansU x spansV, patch (a, b) at a * spansV + b
    std::vector<double> breaksU, breaksV;  ///< spansU + 1 and spansV + 1 distinct knot values
    const NurbsSurface& patch(int a, int b) const { return patches[static_cast<std::size_t>(a * spansV + b)]; }
};
/// The Bezier decomposition (The NURBS Book A5.7, via refinement to full multiplicity).
Result<BezierPatches> decomposeBezierPatches(const NurbsSurface& surface);

}  // namespace isolab::geom
