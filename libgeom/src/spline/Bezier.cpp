// Bezier curves and patches (course notes 5).
#include "isolab/geom/Bezier.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "isolab/geom/BSplineBasis.h"

namespace isolab::geom {

namespace {

Vector3 lerpOf(const Vector3& a, const Vector3& b, double t) { return a * (1 - t) + b * t; }
Point3 lerpOf(const Point3& a, const Point3& b, double t) { return lerp(a, b, t); }

/// de Casteljau down to the last two points (b0, b1) of the triangle: P(t) = lerp(b0, b1, t)
/// and P'(t) = n (b1 − b0). A single point gives (P0, P0).
template <class T>
std::pair<T, T> deCasteljauPair(std::vector<T> b, double t) {
    if (b.size() == 1) return {b[0], b[0]};
    for (std::size_t level = b.size() - 1; level > 1; --level)
        for (std::size_t i = 0; i < level; ++i) b[i] = lerpOf(b[i], b[i + 1], t);
    return {b[0], b[1]};
}

Status checkT(double t) {
    if (std::isfinite(t) && t >= 0 && t <= 1) return Ok{};
    return Status::failure("t: must be in [0, 1] (it is " + std::to_string(t) + ")");
}

Status checkCurveAndT(std::span<const Point3> points, double t) {
    if (auto ok = checkBezierPoints(points); !ok) return ok;
    return checkT(t);
}

/// P_{n-k} ... in reverse order access: p[n - k].
const Point3& fromEnd(std::span<const Point3> p, std::size_t k) { return p[p.size() - 1 - k]; }

Status checkJoin(std::span<const Point3> p, std::span<const Point3> q, std::size_t minDegree) {
    if (auto ok = checkBezierPoints(p); !ok) return Status::failure("first curve: " + ok.errorText());
    if (auto ok = checkBezierPoints(q); !ok) return Status::failure("second curve: " + ok.errorText());
    if (p.size() < minDegree + 1 || q.size() < minDegree + 1)
        return Status::failure("this join needs both curves of degree " + std::to_string(minDegree) + " or more");
    return Ok{};
}

}  // namespace

double bernstein(int i, int n, double t) {
    if (i < 0 || i > n) return 0;
    return binomial(n, i) * std::pow(1 - t, n - i) * std::pow(t, i);
}

Status checkBezierPoints(std::span<const Point3> points) {
    if (points.empty()) return Status::failure("points: a Bezier curve needs at least one control point");
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z))
            return Status::failure("points[" + std::to_string(i) + "]: is not a finite point");
    return Ok{};
}

Result<Point3> bezierPointBernstein(std::span<const Point3> points, double t) {
    if (auto ok = checkCurveAndT(points, t); !ok) return Result<Point3>::failureFrom(ok);
    const int n = static_cast<int>(points.size()) - 1;
    Vector3 offset;
    for (int i = 1; i <= n; ++i) offset += (points[static_cast<std::size_t>(i)] - points[0]) * bernstein(i, n, t);
    return points[0] + offset;  // the weights sum to one (equation 91): an affine combination
}

Result<Point3> bezierPoint(std::span<const Point3> points, double t) {
    if (auto ok = checkCurveAndT(points, t); !ok) return Result<Point3>::failureFrom(ok);
    const auto [b0, b1] = deCasteljauPair(std::vector<Point3>(points.begin(), points.end()), t);
    return lerp(b0, b1, t);
}

Result<std::pair<std::vector<Point3>, std::vector<Point3>>> subdivideBezier(std::span<const Point3> points, double t) {
    using R = Result<std::pair<std::vector<Point3>, std::vector<Point3>>>;
    if (auto ok = checkCurveAndT(points, t); !ok) return R::failureFrom(ok);
    std::vector<Point3> b(points.begin(), points.end());
    const std::size_t n = b.size() - 1;
    std::vector<Point3> left(n + 1), right(n + 1);
    left[0] = b[0];
    right[n] = b[n];
    for (std::size_t level = 1; level <= n; ++level) {
        for (std::size_t i = 0; i + level <= n; ++i) b[i] = lerp(b[i], b[i + 1], t);
        left[level] = b[0];
        right[n - level] = b[n - level];
    }
    return std::pair{std::move(left), std::move(right)};
}

Result<std::vector<Point3>> elevateBezierDegree(std::span<const Point3> points, int times) {
    if (auto ok = checkBezierPoints(points); !ok) return Result<std::vector<Point3>>::failureFrom(ok);
    if (times < 0) return Result<std::vector<Point3>>::failure("times: must be at least 0");
    std::vector<Point3> p(points.begin(), points.end());
    for (int k = 0; k < times; ++k) {
        const std::size_t n = p.size() - 1;
        std::vector<Point3> q(n + 2);
        q[0] = p[0];
        q[n + 1] = p[n];
        for (std::size_t i = 1; i <= n; ++i) q[i] = lerp(p[i], p[i - 1], double(i) / double(n + 1));
        p = std::move(q);
    }
    return p;
}

Result<std::vector<Vector3>> bezierHodograph(std::span<const Point3> points) {
    if (auto ok = checkBezierPoints(points); !ok) return Result<std::vector<Vector3>>::failureFrom(ok);
    const double n = double(points.size() - 1);
    std::vector<Vector3> d;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) d.push_back((points[i + 1] - points[i]) * n);
    return d;
}

Result<Vector3> bezierDerivative(std::span<const Point3> points, double t, int order) {
    if (auto ok = checkCurveAndT(points, t); !ok) return Result<Vector3>::failureFrom(ok);
    if (order < 1) return Result<Vector3>::failure("order: must be at least 1");
    auto h = *bezierHodograph(points);
    for (int k = 1; k < order && !h.empty(); ++k) {
        const double m = double(h.size() - 1);
        for (std::size_t i = 0; i + 1 < h.size(); ++i) h[i] = (h[i + 1] - h[i]) * m;
        h.pop_back();
    }
    if (h.empty()) return Vector3{};
    const auto [b0, b1] = deCasteljauPair(std::move(h), t);
    return lerpOf(b0, b1, t);
}

Result<Continuity> bezierJoinContinuity(std::span<const Point3> p, std::span<const Point3> q, double tolerance) {
    if (auto ok = checkJoin(p, q, 0); !ok) return Result<Continuity>::failureFrom(ok);
    if (!(tolerance >= 0)) return Result<Continuity>::failure("tolerance: must be at least 0");
    if (distance(p.back(), q.front()) > tolerance) return Continuity::None;
    if (p.size() < 2 || q.size() < 2) return Continuity::C0;
    const Vector3 dp = *bezierDerivative(p, 1), dq = *bezierDerivative(q, 0);
    const double scale = std::max({length(dp), length(dq), 1e-300});
    if (length(dp - dq) > tolerance * scale) {
        const Vector3 a = normalized(dp), b = normalized(dq);
        if (length(dp) > 0 && length(dq) > 0 && length(a - b) <= tolerance) return Continuity::G1;
        return Continuity::C0;
    }
    const Vector3 ddp = *bezierDerivative(p, 1, 2), ddq = *bezierDerivative(q, 0, 2);
    const double scale2 = std::max({length(ddp), length(ddq), scale});
    return length(ddp - ddq) <= tolerance * scale2 ? Continuity::C2 : Continuity::C1;
}

Result<std::vector<Point3>> joinC0(std::span<const Point3> p, std::span<const Point3> q) {
    if (auto ok = checkJoin(p, q, 0); !ok) return Result<std::vector<Point3>>::failureFrom(ok);
    std::vector<Point3> out(q.begin(), q.end());
    out[0] = p.back();  // (80)
    return out;
}

Result<std::vector<Point3>> joinC1(std::span<const Point3> p, std::span<const Point3> q) {
    if (auto ok = checkJoin(p, q, 1); !ok) return Result<std::vector<Point3>>::failureFrom(ok);
    const double n = double(p.size() - 1), m = double(q.size() - 1);
    std::vector<Point3> out(q.begin(), q.end());
    out[0] = p.back();
    out[1] = p.back() + (p.back() - fromEnd(p, 1)) * (n / m);  // (82) when n == m
    return out;
}

Result<std::vector<Point3>> joinG1(std::span<const Point3> p, std::span<const Point3> q) {
    if (auto ok = checkJoin(p, q, 1); !ok) return Result<std::vector<Point3>>::failureFrom(ok);
    const Vector3 d = p.back() - fromEnd(p, 1);
    if (length(d) == 0) return Result<std::vector<Point3>>::failure("first curve: P_n = P_(n-1), the end tangent has no direction");
    std::vector<Point3> out(q.begin(), q.end());
    double reach = distance(q[1], q[0]);
    if (reach == 0) reach = length(d);
    out[0] = p.back();
    out[1] = p.back() + normalized(d) * reach;
    return out;
}

Result<std::vector<Point3>> joinC2(std::span<const Point3> p, std::span<const Point3> q) {
    if (auto ok = checkJoin(p, q, 2); !ok) return Result<std::vector<Point3>>::failureFrom(ok);
    auto out = *joinC1(p, q);
    const double n = double(p.size() - 1), m = double(q.size() - 1);
    // m (m − 1)(Q2 − 2 Q1 + Q0) = n (n − 1)(Pn − 2 Pn−1 + Pn−2); (86) when n == m.
    const Vector3 second = (fromEnd(p, 0) - fromEnd(p, 1)) - (fromEnd(p, 1) - fromEnd(p, 2));
    out[2] = out[1] + (out[1] - out[0]) + second * (n * (n - 1) / (m * (m - 1)));
    return out;
}

Status checkBezierPatch(const BezierPatch& patch) {
    if (patch.degreeU < 0 || patch.degreeV < 0) return Status::failure("degree: must be at least 0");
    const auto count = static_cast<std::size_t>(patch.degreeU + 1) * static_cast<std::size_t>(patch.degreeV + 1);
    if (patch.points.size() != count)
        return Status::failure("points: needs (degree_u + 1) x (degree_v + 1) = " + std::to_string(count) + " control points, not " +
                               std::to_string(patch.points.size()));
    return checkBezierPoints(patch.points);
}

Result<PatchPoint> bezierPatchPoint(const BezierPatch& patch, double u, double v) {
    if (auto ok = checkBezierPatch(patch); !ok) return Result<PatchPoint>::failureFrom(ok);
    if (auto ok = checkT(u); !ok) return Result<PatchPoint>::failure("u: must be in [0, 1]");
    if (auto ok = checkT(v); !ok) return Result<PatchPoint>::failure("v: must be in [0, 1]");
    const int n = patch.degreeU, m = patch.degreeV;
    std::vector<Point3> rows(static_cast<std::size_t>(n + 1));
    std::vector<Vector3> rowsDv(static_cast<std::size_t>(n + 1));
    for (int i = 0; i <= n; ++i) {
        std::vector<Point3> row(patch.points.begin() + i * (m + 1), patch.points.begin() + (i + 1) * (m + 1));
        const auto [b0, b1] = deCasteljauPair(std::move(row), v);
        rows[static_cast<std::size_t>(i)] = lerp(b0, b1, v);
        rowsDv[static_cast<std::size_t>(i)] = (b1 - b0) * double(m);
    }
    const auto [c0, c1] = deCasteljauPair(rows, u);
    const auto [d0, d1] = deCasteljauPair(rowsDv, u);
    PatchPoint out{lerp(c0, c1, u), (c1 - c0) * double(n), lerpOf(d0, d1, u), {}};
    out.normal = normalized(cross(out.du, out.dv));
    return out;
}

}  // namespace isolab::geom
