#pragma once
// The homogeneous form of a NURBS curve (course notes 6.5: a B-spline in 4D) on which the knot
// algorithms of The NURBS Book (A5.1, A5.4, A5.6, A5.8, Bezier degree elevation) run unchanged for
// rational curves. Internal to libgeom/src/spline: callers have checked their input.
#include <utility>
#include <vector>

#include "isolab/geom/HomogeneousPoint.h"
#include "isolab/geom/Nurbs.h"

namespace isolab::geom::detail {

struct HCurve {
    int p = 0;
    std::vector<double> U;
    std::vector<HomogeneousPoint> Pw;
    double uMin() const { return U[static_cast<std::size_t>(p)]; }
    double uMax() const { return U[U.size() - static_cast<std::size_t>(p) - 1]; }
};

HCurve toHomogeneous(const NurbsCurve& curve);
NurbsCurve fromHomogeneous(const HCurve& h);

/// How many knots equal @p u.
int multiplicity(const std::vector<double>& U, double u);
/// A5.1: @p u inserted until its multiplicity is at least @p target (<= p + 1 at the ends, <= p inside).
HCurve insertToMultiplicity(const HCurve& h, double u, int target);
/// A5.4: every value of @p X (non-decreasing, inside the domain) inserted.
HCurve refine(const HCurve& h, const std::vector<double>& X);
/// The curve before / after a knot @p u of multiplicity >= p (clamped at u, C(u) shared).
HCurve leftOf(const HCurve& h, double u);
HCurve rightOf(const HCurve& h, double u);
/// The same curve over its domain with p + 1 knots at each end.
HCurve clamp(const HCurve& h);
bool clamped(const HCurve& h);
/// Whether an interior knot of @p U has multiplicity p + 1 (the curve may jump there).
bool discontinuous(const std::vector<double>& U, int p);
/// A5.6 on a clamped curve: the Bezier segments (p + 1 points each) and their knot intervals.
std::vector<std::vector<HomogeneousPoint>> decompose(const HCurve& h, std::vector<std::pair<double, double>>* intervals = nullptr);
/// A Bezier segment's degree raised by @p t.
std::vector<HomogeneousPoint> elevateBezier(const std::vector<HomogeneousPoint>& b, int t);
/// A5.8: removes @p u (present) up to @p num times while the homogeneous control points move by
/// at most @p tol; returns how many times it was removed.
int removeKnot(HCurve& h, double u, int num, double tol);
/// The 4D tolerance equivalent to the 3D distance @p d (The NURBS Book eq. 5.30).
double homogeneousTolerance(const HCurve& h, double d);
/// Degree raised by @p t via Bezier decomposition; interior knots then removed back down to
/// multiplicity (original + t) with a round-off tolerance. The result is clamped.
HCurve elevate(const HCurve& h, int t);

}  // namespace isolab::geom::detail
