#pragma once
/// @file SplineQuery.h
/// @brief Measurements on NURBS curves and surfaces: the closest point (Newton's method on
/// C'·(C − P) = 0, resp. the 2 x 2 system of The NURBS Book 6.1, started from the best of a coarse
/// sampling, 8 samples per knot span, and kept in the domain: clamped, or wrapped where the curve
/// or surface is closed), arc length by adaptive Gauss-Legendre quadrature per knot span,
/// curvature |C' × C''| / |C'|³, and the Gaussian and mean curvature of a surface from its first
/// and second fundamental forms.
///
/// All take user data and check it first (a failed Result, never a crash).

#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

struct CurveProjection {
    double u = 0;
    Point3 point;
    double distanceMm = 0;
};
/// The point of @p curve closest to @p query.
Result<CurveProjection> closestPointOnCurve(const NurbsCurve& curve, const Point3& query);

struct SurfaceProjection {
    double u = 0, v = 0;
    Point3 point;
    double distanceMm = 0;
};
/// The point of @p surface closest to @p query.
Result<SurfaceProjection> closestPointOnSurface(const NurbsSurface& surface, const Point3& query);

/// The length of @p curve between @p u0 and @p u1 (clamped to the domain), mm, to a relative
/// accuracy of about @p relativeTolerance (> 0).
Result<double> arcLength(const NurbsCurve& curve, double u0, double u1, double relativeTolerance = 1e-13);
/// The length of the whole curve.
Result<double> arcLength(const NurbsCurve& curve, double relativeTolerance = 1e-13);

/// |C' × C''| / |C'|³ at @p u, 1/mm; fails where C' = 0 (no tangent).
Result<double> curveCurvature(const NurbsCurve& curve, double u);

struct SurfaceCurvature {
    double gaussian = 0;  ///< K = (LN − M²) / (EG − F²), 1/mm²
    double mean = 0;      ///< H = (EN − 2FM + GL) / (2 (EG − F²)), 1/mm, signed w.r.t. Su × Sv (−1/r on an outward sphere)
    double k1 = 0, k2 = 0;  ///< principal curvatures H ± √(H² − K), k1 >= k2
};
/// The curvatures at (u, v); fails where Su × Sv = 0.
Result<SurfaceCurvature> surfaceCurvature(const NurbsSurface& surface, double u, double v);

}  // namespace isolab::geom
