#pragma once
/// @file BSplineBasis.h
/// @brief B-spline basis functions N_{i,p}(u) by the Cox-de Boor recurrence (course notes 6,
/// equation 90), in The NURBS Book's notation: degree p (the course's order k = p + 1), knots
/// U = {u_0, ..., u_m}, n + 1 = m - p basis functions (control points), domain [u_p, u_{n+1}].
/// Indices here start at 0 (the course's N_{i,k} is N_{i-1,k-1} here).
///
/// Conventions: spans are half-open [u_i, u_{i+1}) except the last non-empty span of the domain,
/// which includes u_{n+1}, so that a clamped curve reaches its last control point. Parameters
/// outside the domain are clamped to it by findSpan.
///
/// The low-level functions (findSpan, basisFunctions, basisFunctionDerivatives) assume a valid
/// knot vector (checkKnotVector of Nurbs.h passes; a contract, not checked on every call) and write into
/// caller buffers so that evaluation allocates nothing. evaluateBasis is the checked entry point
/// for user data.

#include <span>
#include <string>
#include <vector>

#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

/// The knot span index i with u_i <= u < u_{i+1}, p <= i <= n (binary search, The NURBS Book A2.1);
/// u at or beyond the domain end gives the last non-empty span, u before the start (or NaN) span p.
int findSpan(std::span<const double> knots, int degree, double u);

/// The p + 1 non-zero basis functions N_{span-p,p}(u) ... N_{span,p}(u) into @p out (A2.2).
void basisFunctions(int span, double u, int degree, std::span<const double> knots, double* out);

/// The non-zero basis functions and their derivatives up to @p order (A2.3): out[k * (p + 1) + j]
/// is the k-th derivative of N_{span-p+j,p} at u, 0 <= k <= order; derivatives above p are zero.
/// @p out holds (order + 1) * (p + 1) values.
void basisFunctionDerivatives(int span, double u, int degree, int order, std::span<const double> knots, double* out);

/// One basis function N_{i,p}(u) anywhere in [u_0, u_m] (A2.4), zero outside its support
/// [u_i, u_{i+p+1}); at the domain end u_{n+1} the last non-empty span is closed (as findSpan).
/// Contract: 0 <= i <= n.
double basisFunction(int i, int degree, std::span<const double> knots, double u);

/// The non-zero basis functions at one parameter and their derivatives (checked form).
struct BasisValues {
    int span = 0;                ///< N_{span-p..span,p} are the non-zero ones
    int degree = 0;
    int order = 0;               ///< highest derivative computed
    std::vector<double> values;  ///< (order + 1) x (degree + 1), row k = k-th derivatives
    double at(int derivative, int i) const { return values[static_cast<std::size_t>(derivative * (degree + 1) + i - (span - degree))]; }
};
/// findSpan and basisFunctionDerivatives after checking the knot vector, the parameter (finite)
/// and the order (0 <= order).
Result<BasisValues> evaluateBasis(const std::vector<double>& knots, int degree, double u, int order = 0);

/// Binomial coefficient C(n, k) as a double (0 outside 0 <= k <= n).
double binomial(int n, int k);

}  // namespace isolab::geom
