#pragma once
/// @file SplineFit.h
/// @brief B-spline curves through or near data points (The NURBS Book 9.2.1, A9.1, and 9.4.1,
/// A9.7 style): parameters by uniform, chord-length or centripetal spacing, knots by averaging
/// (interpolation, eq. 9.8) or by the spacing of eq. 9.69 (approximation); the interpolation
/// system is solved by LU with partial pivoting, the least-squares one by Householder QR (not the
/// normal equations, which square the condition number). Dense: O(n^3) in the control points,
/// meant for up to a few thousand.
///
/// Results are non-rational, clamped, on [0, 1]. Bad input (too few points, non-finite ones,
/// repeated consecutive points that make the parameters collapse, impossible counts) is a failed
/// Result naming the index.

#include <vector>

#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

enum class Parameterisation {
    Uniform,      ///< equally spaced
    ChordLength,  ///< proportional to |Q_k − Q_{k−1}| (eq. 9.5)
    Centripetal,  ///< proportional to sqrt|Q_k − Q_{k−1}| (eq. 9.6), better at sharp turns
};

/// The parameters u_0 = 0 < ... < u_m = 1 of @p points.
Result<std::vector<double>> fitParameters(const std::vector<Point3>& points, Parameterisation parameterisation);

/// The degree-@p degree curve through every point, C(u_k) = Q_k (global interpolation, A9.1).
Result<NurbsCurve> interpolateCurve(const std::vector<Point3>& points, int degree,
                                    Parameterisation parameterisation = Parameterisation::ChordLength);
/// The same with given parameters (strictly increasing, as many as points) and knots by averaging.
Result<NurbsCurve> interpolateCurve(const std::vector<Point3>& points, int degree, const std::vector<double>& parameters);

/// The least-squares curve of @p controlPoints control points (degree < controlPoints <= points)
/// that passes through the first and last point (A9.7 style).
Result<NurbsCurve> approximateCurve(const std::vector<Point3>& points, int degree, int controlPoints,
                                    Parameterisation parameterisation = Parameterisation::ChordLength);

}  // namespace isolab::geom
