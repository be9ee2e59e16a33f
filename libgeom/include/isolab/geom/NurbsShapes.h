#pragma once
/// @file NurbsShapes.h
/// @brief Exact NURBS shapes (course notes 6.5-6.7): the circle of 6.6 (nine control points on a
/// square, weights 1 and 1/√2 = cos 45°), a seven-point circle (three 120° arcs on an equilateral
/// triangle, weights 1 and 1/2 = cos 60°), arcs of any angle (The NURBS Book A7.1), a conic arc
/// from two end points, their tangents and a point on it, surfaces of revolution (A8.1) with the
/// exact cylinder, cone, sphere and torus (6.7 exercise 7(d)), ruled and extruded surfaces, and
/// sweeps of a section curve along a path.
///
/// Conventions: angles in radians, lengths in mm; axes are normalised (a zero or non-finite axis
/// fails; a y axis not perpendicular to the x axis is made so by Gram-Schmidt). Surfaces of
/// revolution have u around the axis (counter-clockwise seen from the axis tip, u in [0, 1]) and v
/// along the profile, so that Su × Sv points away from the axis for a profile that climbs the axis
/// on the side of the x axis: the sphere, torus, cylinder and cone face outward. Their seam (u = 0
/// and 1) repeats the first column of control points exactly, and a profile point on the axis
/// collapses its whole column into one point (the poles of the sphere, the apex of the cone).

#include "isolab/geom/Math.h"
#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

/// The circle of course notes 6.6: 9 control points (midpoints and corners of the circumscribed
/// square, P_8 = P_0), degree 2, knots [0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4] (a quarter per unit),
/// weights 1 at the midpoints and 1/√2 at the corners; P_0 = center + radius · xAxis.
Result<NurbsCurve> nurbsCircle(const Point3& center, double radius, const Vector3& xAxis = {1, 0, 0}, const Vector3& yAxis = {0, 1, 0});
/// The seven-point circle: three 120° arcs whose middle control points are the corners of the
/// circumscribed equilateral triangle (at 2 · radius), weights 1 and 1/2, knots
/// [0, 0, 0, 1, 1, 2, 2, 3, 3, 3] (a third per unit).
Result<NurbsCurve> nurbsCircle7(const Point3& center, double radius, const Vector3& xAxis = {1, 0, 0}, const Vector3& yAxis = {0, 1, 0});
/// The arc from @p startRadians to @p endRadians (0 < end − start <= 2π) counter-clockwise about
/// xAxis × yAxis (A7.1): degree 2, one rational segment per 90° or less, knots on [0, 1].
Result<NurbsCurve> nurbsArc(const Point3& center, double radius, double startRadians, double endRadians, const Vector3& xAxis = {1, 0, 0},
                            const Vector3& yAxis = {0, 1, 0});
/// The conic arc (one rational quadratic segment, w0 = w2 = 1) from @p p0 with tangent direction
/// @p t0 to @p p2 with tangent direction @p t2, through @p onArc. The middle control point is the
/// intersection of the tangent lines; its weight w1 = b1 / (2 √(b0 b2)) from the barycentric
/// coordinates (b0, b1, b2) of onArc in the triangle (p0, p1, p2): w1 < 1 ellipse, = 1 parabola,
/// > 1 hyperbola. Fails for parallel or skew tangents, tangents that do not meet ahead of p0 and
/// behind p2, or a point off the plane or outside the triangle (split such a conic first).
Result<NurbsCurve> conicArc(const Point3& p0, const Vector3& t0, const Point3& p2, const Vector3& t2, const Point3& onArc);

/// The surface swept by @p profile turning about the axis through @p axisPoint along
/// @p axisDirection by @p angleRadians (0 < angle <= 2π): u around (the arc of nurbsArc), v the
/// profile's parameter. Exact for any NURBS profile (weights multiply).
Result<NurbsSurface> revolvedSurface(const NurbsCurve& profile, const Point3& axisPoint, const Vector3& axisDirection, double angleRadians = 2 * kPi);
/// The lateral surface of the cylinder x² + y² = r², 0 <= z <= height in the frame whose z axis is
/// @p axis at @p baseCenter (v = 0 at the base).
Result<NurbsSurface> nurbsCylinder(const Point3& baseCenter, const Vector3& axis, double radius, double height);
/// The lateral surface of the cone from the base circle of @p radius to the apex at @p height.
Result<NurbsSurface> nurbsCone(const Point3& baseCenter, const Vector3& axis, double radius, double height);
/// The sphere |P − center| = radius: a half circle from the south to the north pole (about z)
/// revolved; v = 0 the south pole.
Result<NurbsSurface> nurbsSphere(const Point3& center, double radius);
/// The torus (√(x² + y²) − R)² + z² = r² about @p axis (R > r > 0): the nine-point circle of
/// radius r at distance R revolved; closed in both directions.
Result<NurbsSurface> nurbsTorus(const Point3& center, const Vector3& axis, double majorRadius, double minorRadius);

/// The ruled surface S(u, v) between @p first (v = 0) and @p second (v = 1): both reparameterised to
/// [0, 1], raised to the same degree and refined to the same knots; degree 1 in v. Each v line is
/// the straight segment from first(u) to second(u) (rationally parameterised where the weights of
/// the two differ).
Result<NurbsSurface> ruledSurface(const NurbsCurve& first, const NurbsCurve& second);
/// S(u, v) = C(u) + v · @p direction, v in [0, 1] (exact).
Result<NurbsSurface> extrudedSurface(const NurbsCurve& curve, const Vector3& direction);
/// The translational sweep S(u, v) = section(u) + path(v) − path(vMin) (exact: control points
/// P_i + Q_j − path(vMin), weights w_i w_j; The NURBS Book 10.4). The section is in world mm.
Result<NurbsSurface> translationalSweep(const NurbsCurve& section, const NurbsCurve& path);

struct SweepSurfaceOptions {
    /// Copies of the section placed along the path (>= 2); 0: 4 per path span, at least 16.
    int sections = 0;
    /// The section's x axis at the start of the path (projected normal to the tangent); zero: one
    /// chosen from the tangent (anyPerpendicular).
    Vector3 initialX{0, 0, 0};
};
struct SweptSurface {
    NurbsSurface surface;
    /// The largest distance found between the surface and the exactly placed section halfway
    /// between two placed copies (16 points each): an estimate of the approximation error, mm.
    double estimatedErrorMm = 0;
};
/// The sweep of @p section (in its own frame: x, y across the path, z along the tangent) along
/// @p path with rotation-minimising frames (double reflection, Wang et al. 2008, on 16 steps per
/// copy). Approximated by skinning: the section's control points are placed rigidly at `sections`
/// parameters of the path, which is exact there, and each control point's track is interpolated by
/// a cubic through those places (SplineFit.h); between them the surface deviates from the true
/// sweep by O(h^4) in the spacing h, reported as estimatedErrorMm.
Result<SweptSurface> sweptSurface(const NurbsCurve& section, const NurbsCurve& path, const SweepSurfaceOptions& options = {});

}  // namespace isolab::geom
