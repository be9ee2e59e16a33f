// Exact conics and surfaces of revolution, ruled, extruded and swept surfaces (NurbsShapes.h).
#include "isolab/geom/NurbsShapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "isolab/geom/NurbsCurveOps.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/SplineFit.h"

namespace isolab::geom {

namespace {

std::size_t z(int i) { return static_cast<std::size_t>(i); }

bool finite(const Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const Point3& p) { return finite(p.fromOrigin()); }

/// A circle arc of the unit circle in a plane's (x, y) coordinates, with weights and knots.
struct UnitArc {
    std::vector<std::array<double, 2>> xy;
    std::vector<double> weights;
    std::vector<double> knots;
};

/// A7.1: one rational quadratic segment per 90° or less; the middle control point of each at
/// 1 / cos(half the segment's angle), its weight cos(half the angle).
UnitArc unitArc(double start, double sweep) {
    const int arcs = sweep <= kPi / 2 + 1e-12 ? 1 : sweep <= kPi + 1e-12 ? 2 : sweep <= 1.5 * kPi + 1e-12 ? 3 : 4;
    const double step = sweep / arcs, w1 = std::cos(step / 2);
    UnitArc a;
    a.xy.push_back({std::cos(start), std::sin(start)});
    a.weights.push_back(1);
    a.knots.assign(3, 0.0);
    for (int k = 1; k <= arcs; ++k) {
        const double mid = start + step * (k - 0.5), end = start + step * k;
        a.xy.push_back({std::cos(mid) / w1, std::sin(mid) / w1});
        a.weights.push_back(w1);
        a.xy.push_back({std::cos(end), std::sin(end)});
        a.weights.push_back(1);
        if (k < arcs) a.knots.insert(a.knots.end(), 2, double(k) / arcs);
    }
    if (std::abs(sweep - 2 * kPi) < 1e-12) a.xy.back() = a.xy.front();  // the full circle closes exactly
    a.knots.insert(a.knots.end(), 3, 1.0);
    return a;
}

/// Unit x and y axes of a plane from the caller's (y made perpendicular to x).
Result<std::pair<Vector3, Vector3>> planeAxes(const Vector3& xAxis, const Vector3& yAxis) {
    using R = Result<std::pair<Vector3, Vector3>>;
    if (!finite(xAxis) || length(xAxis) == 0) return R::failure("x_axis: must be a finite, non-zero vector");
    const Vector3 x = normalized(xAxis);
    if (!finite(yAxis)) return R::failure("y_axis: must be a finite vector");
    const Vector3 y = yAxis - x * dot(yAxis, x);
    if (!(length(y) > 1e-12 * length(yAxis))) return R::failure("y_axis: must not be parallel to the x axis");
    return std::pair{x, normalized(y)};
}

Result<Vector3> unitAxis(const Vector3& axis, const char* name) {
    if (!finite(axis) || length(axis) == 0) return Result<Vector3>::failure(std::string(name) + ": must be a finite, non-zero vector");
    return normalized(axis);
}

Status checkRadius(double r, const char* name) {
    if (std::isfinite(r) && r > 0) return Ok{};
    return Status::failure(std::string(name) + ": must be a finite number above 0 (it is " + std::to_string(r) + ")");
}

NurbsCurve placeArc(const UnitArc& a, const Point3& c, double r, const Vector3& x, const Vector3& y) {
    NurbsCurve curve;
    curve.degree = 2;
    curve.knots = a.knots;
    curve.weights = a.weights;
    for (const auto& q : a.xy) curve.points.push_back(c + x * (r * q[0]) + y * (r * q[1]));
    return curve;
}

Result<NurbsCurve> circleFrom(const UnitArc& a, const Point3& center, double radius, const Vector3& xAxis, const Vector3& yAxis) {
    if (!finite(center)) return Result<NurbsCurve>::failure("center: is not a finite point");
    if (auto ok = checkRadius(radius, "radius"); !ok) return Result<NurbsCurve>::failureFrom(ok);
    auto axes = planeAxes(xAxis, yAxis);
    if (!axes) return Result<NurbsCurve>::failureFrom(axes);
    return placeArc(a, center, radius, axes->first, axes->second);
}

/// The frame of a revolution: unit axis, and an x axis perpendicular to it.
struct AxisFrame {
    Vector3 x, y, axis;
};
AxisFrame frameAbout(const Vector3& axis) {
    const Vector3 x = anyPerpendicular(axis);
    return {x, cross(axis, x), axis};
}

Status checkCurve(const NurbsCurve& c, const char* name) {
    if (auto ok = checkNurbsCurve(c, name); !ok) return ok;
    return Ok{};
}

}  // namespace

Result<NurbsCurve> nurbsCircle(const Point3& center, double radius, const Vector3& xAxis, const Vector3& yAxis) {
    UnitArc a = unitArc(0, 2 * kPi);
    a.knots = {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4};  // course notes 6.6
    return circleFrom(a, center, radius, xAxis, yAxis);
}

Result<NurbsCurve> nurbsCircle7(const Point3& center, double radius, const Vector3& xAxis, const Vector3& yAxis) {
    UnitArc a;
    for (int k = 0; k <= 6; ++k) {
        const double angle = k * kPi / 3;
        const double d = k % 2 == 1 ? 2.0 : 1.0;  // corners of the triangle at r / cos 60°
        a.xy.push_back({d * std::cos(angle), d * std::sin(angle)});
        a.weights.push_back(k % 2 == 1 ? 0.5 : 1.0);
    }
    a.xy.back() = a.xy.front();
    a.knots = {0, 0, 0, 1, 1, 2, 2, 3, 3, 3};
    return circleFrom(a, center, radius, xAxis, yAxis);
}

Result<NurbsCurve> nurbsArc(const Point3& center, double radius, double startRadians, double endRadians, const Vector3& xAxis,
                            const Vector3& yAxis) {
    const double sweep = endRadians - startRadians;
    if (!std::isfinite(sweep) || !(sweep > 0) || sweep > 2 * kPi + 1e-12)
        return Result<NurbsCurve>::failure("angles: need 0 < end - start <= 2 pi (it is " + std::to_string(sweep) + ")");
    return circleFrom(unitArc(startRadians, std::min(sweep, 2 * kPi)), center, radius, xAxis, yAxis);
}

Result<NurbsCurve> conicArc(const Point3& p0, const Vector3& t0, const Point3& p2, const Vector3& t2, const Point3& onArc) {
    using R = Result<NurbsCurve>;
    if (!finite(p0) || !finite(p2) || !finite(onArc)) return R::failure("points: must be finite");
    if (!finite(t0) || !finite(t2) || length(t0) == 0 || length(t2) == 0) return R::failure("tangents: must be finite, non-zero vectors");
    // P1 = p0 + a t0 = p2 + b t2: the closest points of the two tangent lines.
    const Vector3 d = p2 - p0;
    const double A = dot(t0, t0), B = dot(t0, t2), C = dot(t2, t2), D = dot(t0, d), E = dot(t2, d);
    const double det = A * C - B * B;
    if (!(std::abs(det) > 1e-12 * A * C)) return R::failure("tangents: are parallel (split the conic, e.g. a half ellipse, in two)");
    const double a = (D * C - B * E) / det, b = (D * B - A * E) / det;
    const Point3 q0 = p0 + t0 * a, q2 = p2 + t2 * b;
    const double scale = std::max({distance(p0, p2), length(t0 * a), 1e-300});
    if (distance(q0, q2) > 1e-9 * scale) return R::failure("tangents: the tangent lines do not meet (not in one plane)");
    if (!(a > 0) || !(b < 0)) return R::failure("tangents: the tangent lines must meet ahead of p0 and behind p2");
    const Point3 p1 = lerp(q0, q2, 0.5);
    // Barycentric coordinates of onArc in (p0, p1, p2).
    const Vector3 e0 = p0 - p1, e2 = p2 - p1, r = onArc - p1;
    const double g00 = dot(e0, e0), g02 = dot(e0, e2), g22 = dot(e2, e2), gd = g00 * g22 - g02 * g02;
    const double b0 = (dot(r, e0) * g22 - dot(r, e2) * g02) / gd, b2 = (dot(r, e2) * g00 - dot(r, e0) * g02) / gd;
    const double b1 = 1 - b0 - b2;
    if (length(r - e0 * b0 - e2 * b2) > 1e-9 * scale) return R::failure("on_arc: is not in the plane of the end points and tangents");
    if (!(b0 > 0 && b1 > 0 && b2 > 0)) return R::failure("on_arc: must lie inside the triangle of the end points and the tangents' meeting point");
    NurbsCurve c = bsplineCurve(2, {p0, p1, p2}, {0, 0, 0, 1, 1, 1});
    c.weights[1] = b1 / (2 * std::sqrt(b0 * b2));
    return c;
}

Result<NurbsSurface> revolvedSurface(const NurbsCurve& profile, const Point3& axisPoint, const Vector3& axisDirection, double angleRadians) {
    using R = Result<NurbsSurface>;
    if (auto ok = checkCurve(profile, "profile"); !ok) return R::failureFrom(ok);
    if (!finite(axisPoint)) return R::failure("axis_point: is not a finite point");
    auto axis = unitAxis(axisDirection, "axis");
    if (!axis) return R::failureFrom(axis);
    if (!std::isfinite(angleRadians) || !(angleRadians > 0) || angleRadians > 2 * kPi + 1e-12)
        return R::failure("angle: must be in (0, 2 pi] (it is " + std::to_string(angleRadians) + ")");
    const UnitArc arc = unitArc(0, std::min(angleRadians, 2 * kPi));
    const AxisFrame fallback = frameAbout(*axis);
    NurbsSurface s;
    s.degreeU = 2;
    s.degreeV = profile.degree;
    s.knotsU = arc.knots;
    s.knotsV = profile.knots;
    s.countU = static_cast<int>(arc.xy.size());
    s.countV = static_cast<int>(profile.points.size());
    s.points.resize(z(s.countU) * z(s.countV));
    s.weights.resize(s.points.size());
    for (int j = 0; j < s.countV; ++j) {
        const Point3& P = profile.points[z(j)];
        const Point3 O = axisPoint + *axis * dot(P - axisPoint, *axis);  // (A8.1: project onto the axis)
        const Vector3 X0 = P - O;
        const double r = length(X0);
        const Vector3 X = r > 0 ? X0 / r : fallback.x, Y = cross(*axis, X);
        for (int i = 0; i < s.countU; ++i) {
            const auto idx = z(i) * z(s.countV) + z(j);
            const auto& q = arc.xy[z(i)];
            s.points[idx] = r > 0 ? O + X * (r * q[0]) + Y * (r * q[1]) : P;  // on the axis: the column collapses exactly
            s.weights[idx] = arc.weights[z(i)] * profile.weights[z(j)];
        }
    }
    return s;
}

Result<NurbsSurface> nurbsCylinder(const Point3& baseCenter, const Vector3& axis, double radius, double height) {
    if (auto ok = checkRadius(radius, "radius"); !ok) return Result<NurbsSurface>::failureFrom(ok);
    if (auto ok = checkRadius(height, "height"); !ok) return Result<NurbsSurface>::failureFrom(ok);
    auto t = unitAxis(axis, "axis");
    if (!t) return Result<NurbsSurface>::failureFrom(t);
    const AxisFrame f = frameAbout(*t);
    const Point3 rim = baseCenter + f.x * radius;
    return revolvedSurface(bsplineCurve(1, {rim, rim + *t * height}, {0, 0, 1, 1}), baseCenter, *t);
}

Result<NurbsSurface> nurbsCone(const Point3& baseCenter, const Vector3& axis, double radius, double height) {
    if (auto ok = checkRadius(radius, "radius"); !ok) return Result<NurbsSurface>::failureFrom(ok);
    if (auto ok = checkRadius(height, "height"); !ok) return Result<NurbsSurface>::failureFrom(ok);
    auto t = unitAxis(axis, "axis");
    if (!t) return Result<NurbsSurface>::failureFrom(t);
    const AxisFrame f = frameAbout(*t);
    return revolvedSurface(bsplineCurve(1, {baseCenter + f.x * radius, baseCenter + *t * height}, {0, 0, 1, 1}), baseCenter, *t);
}

Result<NurbsSurface> nurbsSphere(const Point3& center, double radius) {
    auto half = nurbsArc(center, radius, -kPi / 2, kPi / 2, {1, 0, 0}, {0, 0, 1});
    if (!half) return Result<NurbsSurface>::failureFrom(half);
    // The poles exactly on the axis, so that their columns collapse to one point.
    half->points.front() = center + Vector3{0, 0, -radius};
    half->points.back() = center + Vector3{0, 0, radius};
    return revolvedSurface(*half, center, {0, 0, 1});
}

Result<NurbsSurface> nurbsTorus(const Point3& center, const Vector3& axis, double majorRadius, double minorRadius) {
    if (auto ok = checkRadius(minorRadius, "minor_radius"); !ok) return Result<NurbsSurface>::failureFrom(ok);
    if (!std::isfinite(majorRadius) || !(majorRadius > minorRadius))
        return Result<NurbsSurface>::failure("major_radius: must exceed the minor radius (a ring torus)");
    auto t = unitAxis(axis, "axis");
    if (!t) return Result<NurbsSurface>::failureFrom(t);
    const AxisFrame f = frameAbout(*t);
    auto tube = nurbsCircle(center + f.x * majorRadius, minorRadius, f.x, *t);
    if (!tube) return Result<NurbsSurface>::failureFrom(tube);
    return revolvedSurface(*tube, center, *t);
}

Result<NurbsSurface> ruledSurface(const NurbsCurve& first, const NurbsCurve& second) {
    using R = Result<NurbsSurface>;
    if (auto ok = checkCurve(first, "first"); !ok) return R::failureFrom(ok);
    if (auto ok = checkCurve(second, "second"); !ok) return R::failureFrom(ok);
    const int p = std::max(first.degree, second.degree);
    std::array<NurbsCurve, 2> c{first, second};
    for (int k = 0; k < 2; ++k) {
        auto r = reparameterize(c[z(k)], 0, 1);
        if (!r) return R::failureFrom(r);
        auto e = elevateDegree(*r, p - r->degree);  // also clamps
        if (!e) return R::failureFrom(e);
        c[z(k)] = *e;
        c[z(k)].knots.front() = 0;
        c[z(k)].knots.back() = 1;
        for (int j = 0; j <= p; ++j) {
            c[z(k)].knots[z(j)] = 0;
            c[z(k)].knots[c[z(k)].knots.size() - 1 - z(j)] = 1;
        }
    }
    // Merge the knot vectors: each value with the larger of its two multiplicities.
    for (int k = 0; k < 2; ++k) {
        const auto& mine = c[z(k)].knots;
        const auto& other = c[z(1 - k)].knots;
        std::vector<double> missing;
        for (std::size_t i = z(p) + 1; i + z(p) + 1 < other.size(); ++i) {
            const double u = other[i];
            const auto want = std::count(other.begin(), other.end(), u), have = std::count(mine.begin(), mine.end(), u) +
                                                                                    std::count(missing.begin(), missing.end(), u);
            if (have < want) missing.push_back(u);
        }
        if (missing.empty()) continue;
        std::sort(missing.begin(), missing.end());
        auto refined = refineKnots(c[z(k)], missing);
        if (!refined) return R::failureFrom(refined);
        c[z(k)] = *refined;
    }
    NurbsSurface s;
    s.degreeU = p;
    s.degreeV = 1;
    s.knotsU = c[0].knots;
    s.knotsV = {0, 0, 1, 1};
    s.countU = static_cast<int>(c[0].points.size());
    s.countV = 2;
    for (int i = 0; i < s.countU; ++i)
        for (int k = 0; k < 2; ++k) {
            s.points.push_back(c[z(k)].points[z(i)]);
            s.weights.push_back(c[z(k)].weights[z(i)]);
        }
    return s;
}

Result<NurbsSurface> extrudedSurface(const NurbsCurve& curve, const Vector3& direction) {
    if (auto ok = checkCurve(curve, "curve"); !ok) return Result<NurbsSurface>::failureFrom(ok);
    if (!finite(direction) || length(direction) == 0) return Result<NurbsSurface>::failure("direction: must be a finite, non-zero vector");
    NurbsSurface s;
    s.degreeU = curve.degree;
    s.degreeV = 1;
    s.knotsU = curve.knots;
    s.knotsV = {0, 0, 1, 1};
    s.countU = static_cast<int>(curve.points.size());
    s.countV = 2;
    for (std::size_t i = 0; i < curve.points.size(); ++i) {
        s.points.push_back(curve.points[i]);
        s.points.push_back(curve.points[i] + direction);
        s.weights.insert(s.weights.end(), 2, curve.weights[i]);
    }
    return s;
}

Result<NurbsSurface> translationalSweep(const NurbsCurve& section, const NurbsCurve& path) {
    if (auto ok = checkCurve(section, "section"); !ok) return Result<NurbsSurface>::failureFrom(ok);
    auto start = curvePoint(path, path.knots.empty() ? 0.0 : path.uMin());
    if (!start) return Result<NurbsSurface>::failure("path: " + start.errorText());
    NurbsSurface s;
    s.degreeU = section.degree;
    s.degreeV = path.degree;
    s.knotsU = section.knots;
    s.knotsV = path.knots;
    s.countU = static_cast<int>(section.points.size());
    s.countV = static_cast<int>(path.points.size());
    for (std::size_t i = 0; i < section.points.size(); ++i)
        for (std::size_t j = 0; j < path.points.size(); ++j) {
            s.points.push_back(section.points[i] + (path.points[j] - *start));
            s.weights.push_back(section.weights[i] * path.weights[j]);
        }
    return s;
}

}  // namespace isolab::geom
