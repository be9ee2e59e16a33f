#pragma once
/// @file Bezier.h
/// @brief Bezier curves and tensor-product patches of any degree (course notes 5): the Bernstein
/// form (equation 75), de Casteljau evaluation (5.1, "linear interpolation"), subdivision,
/// degree elevation, the hodograph, and the joins of 5.2 (equations 80-86).
///
/// A degree-n curve is its n + 1 control points P_0..P_n (mm), t in [0, 1]. Every function that
/// takes control points from the caller refuses empty or non-finite ones (and t outside [0, 1]
/// where it must be inside) with a failed Result. Rational Bezier curves are NURBS: see Nurbs.h.

#include <span>
#include <utility>
#include <vector>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Vector3.h"

namespace isolab::geom {

/// The Bernstein polynomial B_{i,n}(t) = C(n, i) (1 − t)^{n−i} t^i (0 outside 0 <= i <= n).
double bernstein(int i, int n, double t);

/// Why @p points are not the control points of a Bezier curve (none, or one not finite).
Status checkBezierPoints(std::span<const Point3> points);

/// P(t) by equation 75 (the Bernstein form, as an affine combination about P_0).
Result<Point3> bezierPointBernstein(std::span<const Point3> points, double t);
/// P(t) by de Casteljau's repeated linear interpolation (numerically the better of the two).
Result<Point3> bezierPoint(std::span<const Point3> points, double t);
/// The two halves of the curve split at @p t in (0, 1), each of the same degree, with
/// left.back() == right.front() == P(t) (de Casteljau's triangle).
Result<std::pair<std::vector<Point3>, std::vector<Point3>>> subdivideBezier(std::span<const Point3> points, double t);
/// The same curve with degree n + @p times: Q_i = (i / (n + 1)) P_{i−1} + (1 − i / (n + 1)) P_i,
/// applied @p times (>= 0).
Result<std::vector<Point3>> elevateBezierDegree(std::span<const Point3> points, int times = 1);
/// The hodograph: the control vectors n (P_{i+1} − P_i) of the derivative, a degree n − 1 Bezier
/// curve of vectors (empty for a single point).
Result<std::vector<Vector3>> bezierHodograph(std::span<const Point3> points);
/// The derivative of order @p order (>= 1) at @p t (zero above the degree).
Result<Vector3> bezierDerivative(std::span<const Point3> points, double t, int order = 1);

/// The continuity of a join (course notes 4, 5.2), from the weakest.
enum class Continuity { None, C0, G1, C1, C2 };

/// How the curve P joins the curve Q at P(1) = Q(0): C2 when positions and first and second
/// derivatives agree, C1 when positions and first derivatives agree, G1 when the first
/// derivatives are parallel and point the same way, C0 when only the positions agree; within
/// @p tolerance (mm for positions, relative for derivatives).
Result<Continuity> bezierJoinContinuity(std::span<const Point3> p, std::span<const Point3> q, double tolerance = 1e-9);

/// Q with Q_0 = P_n (equation 80).
Result<std::vector<Point3>> joinC0(std::span<const Point3> p, std::span<const Point3> q);
/// Q with Q_0 = P_n and Q_1 placed so that P'(1) = Q'(0): for equal degrees Q_1 = 2 P_n − P_{n−1}
/// (equation 82); for degrees n and m, Q_1 = P_n + (n / m)(P_n − P_{n−1}). Needs degrees >= 1.
Result<std::vector<Point3>> joinC1(std::span<const Point3> p, std::span<const Point3> q);
/// Q with Q_0 = P_n and Q_1 moved onto the ray from P_n along P_n − P_{n−1}, keeping its
/// distance |Q_1 − Q_0| (the tangent direction matches, the speed is Q's own). A zero distance
/// takes |P_n − P_{n−1}|. Fails when P_n = P_{n−1} (no tangent direction).
Result<std::vector<Point3>> joinG1(std::span<const Point3> p, std::span<const Point3> q);
/// Q with C1 and Q_2 placed so that P''(1) = Q''(0): for equal degrees
/// Q_2 = P_{n−2} + 4 (P_n − P_{n−1}) (equation 86). Needs degrees >= 2.
Result<std::vector<Point3>> joinC2(std::span<const Point3> p, std::span<const Point3> q);

/// A tensor-product Bezier patch (equation 87, any degrees): control point (i, j) is
/// points[i * (degreeV + 1) + j], i along u (0..degreeU), j along v (0..degreeV).
struct BezierPatch {
    int degreeU = 3, degreeV = 3;
    std::vector<Point3> points;  ///< (degreeU + 1) x (degreeV + 1), mm
    const Point3& point(int i, int j) const { return points[static_cast<std::size_t>(i * (degreeV + 1) + j)]; }
};

/// A patch point with its partial derivatives and unit normal Su × Sv / |Su × Sv| (zero where
/// the patch is singular).
struct PatchPoint {
    Point3 point;
    Vector3 du, dv, normal;
};

/// Why @p patch is malformed (degrees >= 0, the point count, finite points).
Status checkBezierPatch(const BezierPatch& patch);
/// S(u, v), its partials and normal, (u, v) in [0, 1]^2 (de Casteljau along v, then along u).
Result<PatchPoint> bezierPatchPoint(const BezierPatch& patch, double u, double v);

}  // namespace isolab::geom
