#pragma once
/// @file NurbsCurveOps.h
/// @brief Knot and degree operations on NURBS curves (course notes 6.1.5, 6.1.7: "use multiple knot
/// values", "change the order"), all on the homogeneous form (6.5) so that they hold for rational
/// curves exactly: knot insertion (Boehm, The NURBS Book A5.1), refinement (A5.4), removal within a
/// tolerance (A5.8), degree elevation (Bezier decomposition A5.6, elevation of each segment, then
/// removal of the knots the original continuity allows), splitting and Bezier decomposition.
///
/// Every function checks its curve (checkNurbsCurve) and its other arguments and returns a failed
/// Result naming the problem; none changes the shape of the curve (except removeKnot, within its
/// tolerance). Parameters keep their meaning: the result's C(u) is the input's C(u).

#include <utility>
#include <vector>

#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

/// @p u inserted @p times (>= 1) times. Fails unless uMin < u < uMax and the multiplicity of u
/// stays at most the degree.
Result<NurbsCurve> insertKnot(const NurbsCurve& curve, double u, int times = 1);
/// Every knot of @p knots inserted (non-decreasing, each strictly inside the domain, resulting
/// multiplicities at most the degree).
Result<NurbsCurve> refineKnots(const NurbsCurve& curve, const std::vector<double>& knots);

struct KnotRemoval {
    NurbsCurve curve;
    int removed = 0;  ///< how many of the requested removals were possible within the tolerance
};
/// Removes the interior knot @p u up to @p times times while the curve moves by at most about
/// @p toleranceMm (A5.8's control point test, with the homogeneous tolerance of eq. 5.30 for
/// rational curves). Fails if u is not an interior knot.
Result<KnotRemoval> removeKnot(const NurbsCurve& curve, double u, int times, double toleranceMm);

/// The same curve of degree + @p times (>= 0). The result is clamped; interior knots keep their
/// continuity (multiplicity + times).
Result<NurbsCurve> elevateDegree(const NurbsCurve& curve, int times = 1);

/// The curve restricted to [uMin, u] and [u, uMax] (both clamped at u), for uMin < u < uMax.
Result<std::pair<NurbsCurve, NurbsCurve>> splitCurve(const NurbsCurve& curve, double u);

/// The Bezier segments of the curve in order (each a clamped NURBS of p + 1 points over its own
/// knot interval [u_a, u_b], one per non-empty span).
Result<std::vector<NurbsCurve>> decomposeBezier(const NurbsCurve& curve);

/// The same curve with p + 1 equal knots at each end (an unclamped, e.g. uniform, curve cut to its
/// domain [u_p, u_{n+1}]).
Result<NurbsCurve> clampCurve(const NurbsCurve& curve);

/// The curve traversed backwards: C_r(u) = C(uMin + uMax − u).
Result<NurbsCurve> reverseCurve(const NurbsCurve& curve);

/// The same curve with its knots mapped affinely so that the domain is [@p a, @p b] (a < b).
Result<NurbsCurve> reparameterize(const NurbsCurve& curve, double a, double b);

}  // namespace isolab::geom
