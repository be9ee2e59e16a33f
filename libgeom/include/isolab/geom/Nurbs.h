#pragma once
/// @file Nurbs.h
/// @brief The one description of a spline curve or surface: degree, knot vector, control points
/// and weights (course notes 5 and 6; The NURBS Book's notation: n + 1 control points P_0..P_n,
/// degree p, m + 1 = n + p + 2 knots). Bezier curves and patches, uniform, open uniform and
/// non-uniform B-splines and NURBS are all this one form; polylines too (degree 1). The check
/// decides once what a malformed one is, naming the field, so the scene, the splines plugin, the
/// exchange code and the renderers all refuse it the same way. Evaluation is in Spline*.h.

#include <string>
#include <vector>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

/// A NURBS curve C(u) = sum N_{i,p}(u) w_i P_i / sum N_{i,p}(u) w_i on [knots[p], knots[n+1]].
/// Non-rational when every weight is 1.
struct NurbsCurve {
    int degree = 3;
    std::vector<double> knots;   ///< non-decreasing, points.size() + degree + 1 of them
    std::vector<Point3> points;  ///< control points (mm)
    std::vector<double> weights; ///< one per point, each finite and > 0

    double uMin() const { return knots[degree]; }
    double uMax() const { return knots[knots.size() - degree - 1]; }
    bool rational() const;
};

/// A tensor-product NURBS surface S(u, v); control point (i, j) is points[i * countV + j], i along
/// u (0 <= i < countU), j along v.
struct NurbsSurface {
    int degreeU = 3, degreeV = 3;
    int countU = 0, countV = 0;
    std::vector<double> knotsU, knotsV;  ///< countU + degreeU + 1 and countV + degreeV + 1 knots
    std::vector<Point3> points;          ///< countU * countV control points (mm)
    std::vector<double> weights;         ///< one per point, each finite and > 0

    const Point3& point(int i, int j) const { return points[static_cast<std::size_t>(i) * countV + j]; }
    double weight(int i, int j) const { return weights[static_cast<std::size_t>(i) * countV + j]; }
    bool rational() const;
};

/// Why @p curve is not a valid NURBS curve, as a failure naming the field ("degree", "points",
/// "points[3]", "weights[2]", "knots", "knots[5]"): degree >= 1; at least degree + 1 points, all
/// finite; as many weights, each finite and > 0; points + degree + 1 finite knots, non-decreasing,
/// no knot more than degree + 1 times, and a non-empty domain knots[p] < knots[n + 1]. @p location
/// prefixes the failure's location ("curve 'Path' (node 4)").
Status checkNurbsCurve(const NurbsCurve& curve, const std::string& location = {});
/// The same rules in each direction ("degree_u", "knots_v[3]", ...), and countU * countV points.
Status checkNurbsSurface(const NurbsSurface& surface, const std::string& location = {});

/// Why @p knots is not a valid knot vector of degree @p degree on its own (the rules of
/// checkNurbsCurve for the degree and the knots, with knots.size() - degree - 1 basis functions).
Status checkKnotVector(const std::vector<double>& knots, int degree, const std::string& location = {});

/// Knots of the open uniform (clamped) B-spline with @p count control points of degree @p degree
/// on [0, 1]: degree + 1 zeros, count - degree - 1 equally spaced interior knots, degree + 1 ones
/// (section 6.1.4). Requires count > degree >= 1.
std::vector<double> clampedUniformKnots(int count, int degree);
/// Knots of a uniform (unclamped, periodic) B-spline: 0, 1, ..., count + degree (section 6.1.3).
std::vector<double> uniformKnots(int count, int degree);
/// Knots of @p segments Bezier segments of degree @p degree joined end to end (piecewise Bezier,
/// segments * degree + 1 points): 0 (degree + 1 times), 1, 2, ... (degree times each), segments
/// (degree + 1 times).
std::vector<double> piecewiseBezierKnots(int segments, int degree);

/// The curve with every weight 1 (a B-spline) through @p points with @p knots.
NurbsCurve bsplineCurve(int degree, std::vector<Point3> points, std::vector<double> knots);

}  // namespace isolab::geom
