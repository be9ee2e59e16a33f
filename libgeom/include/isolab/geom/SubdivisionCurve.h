#pragma once
/// @file SubdivisionCurve.h
/// @brief Subdivision of polylines (course notes 7.1): each step maps the control points P^i to
/// P^{i+1} with about twice as many by the general rule of equation (115),
///     p_j^{i+1} = sum_k alpha_{2k-j} p_k^i,
/// the even-indexed alpha making the even new points and the odd-indexed ones the odd points.
/// Named schemes: Chaikin's corner cutting (equations 111/112, mask 1/4 (1, 3, 3, 1), limit the
/// uniform quadratic B-spline), the uniform cubic B-spline rule (113/114, mask 1/8 (1, 4, 6, 4, 1)),
/// the interpolating four-point scheme (Dyn, Levin and Gregory 1987) and any row of Pascal's
/// triangle (degree d: binomial(d + 1, i) / 2^d, limit the uniform B-spline of degree d; the
/// exercises' (1, 2, 1) / 2 is d = 1, (1, 5, 10, 10, 5, 1) / 16 is d = 4). Qt-free, double precision.
///
/// Closed polylines are periodic (p_{k+n} = p_k) and double exactly: n points become 2n.
/// Open polylines (footnote 46: the count does not quite double) take these end rules:
/// - Chaikin: both endpoints are kept and every edge is cut; this is Chaikin on the polygon with
///   each endpoint doubled, so the limit is the uniform quadratic B-spline of (P0, P0, P1, ...,
///   P_{n-1}, P_{n-1}): a straight piece from P0 to (P0 + P1) / 2, then the B-spline of the polygon.
///   n points become 2n.
/// - Cubic B-spline: OpenSubdiv's boundary crease rule for curves: the endpoints stay, the edge
///   points are midpoints, interior vertices take (1, 6, 1) / 8. This equals the uniform rule on the
///   polygon extended by the phantom points 2 P0 - P1 and 2 P_{n-1} - P_{n-2}, so the limit is the
///   uniform cubic B-spline of that extended polygon, which interpolates both endpoints.
///   n points become 2n - 1.
/// - Four-point: the old points stay; the first and last edge use the phantom points 2 P0 - P1 and
///   2 P_{n-1} - P_{n-2} (linear extrapolation, so straight lines stay straight). 2n - 1 points.
/// - A user mask (and the Pascal rows): no end rule is invented; only the new points whose whole
///   mask window lies on the polyline are made (j from -1 - first to 2n - 1 - last), so a mask of
///   length L gives 2n + 2 - L points and the curve shrinks at its ends.

#include <cstddef>
#include <vector>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Vector3.h"

namespace isolab::geom {

/// The coefficients alpha of equation (115): alpha[i] is alpha_{first + i}, zero outside.
struct CurveSubdivisionMask {
    std::vector<double> alpha;
    int first = 0;
    int last() const { return first + static_cast<int>(alpha.size()) - 1; }
};

/// Row d + 1 of Pascal's triangle over 2^d, centred (first = -floor((d + 1) / 2)): the mask whose
/// limit is the uniform B-spline of degree @p degree (1 to 16; a contract). Degree 2 is Chaikin's
/// mask (116), degree 3 the cubic rule's (117).
CurveSubdivisionMask pascalMask(int degree);
/// The four-point scheme's mask: p_{2j} = p_j, p_{2j+1} = (1/2 + w)(p_j + p_{j+1}) - w (p_{j-1} + p_{j+2}).
CurveSubdivisionMask fourPointMask(double tension);

/// Whether @p mask makes an affine (origin-independent) rule: non-empty, finite, and its even and
/// its odd sub-masks each summing to one (within 1e-9). The failure says which sub-mask sums to what.
Status checkCurveMask(const CurveSubdivisionMask& mask);

enum class CurveScheme { Chaikin, CubicBSpline, FourPoint, Mask };

/// Largest four-point tension for which the scheme is C1 (Dyn, Levin, Gregory): (sqrt(5) - 1) / 8.
inline constexpr double kFourPointMaxTension = 0.15450849718747373;

struct CurveSubdivisionOptions {
    CurveScheme scheme = CurveScheme::CubicBSpline;
    bool closed = false;
    int levels = 1;                 ///< refinement steps, 0 (the polyline itself) or more
    double tension = 1.0 / 16;      ///< four-point w, in [0, kFourPointMaxTension)
    CurveSubdivisionMask mask;      ///< CurveScheme::Mask only
    std::size_t maxPoints = 0;      ///< refuse when the result would have more points; 0: no limit
    std::size_t memoryBudgetBytes = 0;  ///< refuse when the peak (two levels of points) exceeds it; 0: no limit
};

/// How many points subdivideCurve() of @p pointCount points makes with @p options, after the same
/// checks (but no size limit). Fails for too few points (closed: 3, open: 2; a user mask on an
/// open polyline: enough for two new points) or bad options.
Result<std::size_t> curveSubdivisionPointCount(std::size_t pointCount, const CurveSubdivisionOptions& options);

/// @p points (mm) refined by @p options.levels steps. Fails with a message for a bad mask (not
/// affine), a tension outside the C1 range, too few points, non-finite coordinates, or a result
/// over options.maxPoints / options.memoryBudgetBytes (refused before allocating; the message
/// gives the count and MiB).
Result<std::vector<Point3>> subdivideCurve(const std::vector<Point3>& points, const CurveSubdivisionOptions& options);

/// Limit positions and unit tangents (zero where the polygon is degenerate).
struct CurveLimit {
    std::vector<Point3> positions;
    std::vector<Vector3> tangents;
};
/// Where the refined polylines converge, in closed form.
/// - CubicBSpline: one limit point per control point, (P_{i-1} + 4 P_i + P_{i+1}) / 6, tangent
///   along P_{i+1} - P_{i-1}; open ends (phantom points): P0 with tangent P1 - P0.
/// - Chaikin: the limit curve (a quadratic B-spline) passes through each edge midpoint
///   (P_i + P_{i+1}) / 2 with tangent along P_{i+1} - P_i: one limit point per edge (closed: n;
///   open: P0, the n - 1 midpoints, P_{n-1}).
/// Other schemes fail (their limit has no such closed form here).
Result<CurveLimit> curveLimit(const std::vector<Point3>& points, const CurveSubdivisionOptions& options);

}  // namespace isolab::geom
