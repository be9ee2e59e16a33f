// Closest points, arc length and curvature of NURBS (SplineQuery.h).
#include "isolab/geom/SplineQuery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "isolab/geom/NurbsEval.h"

namespace isolab::geom {

namespace {

Status checkFinitePoint(const Point3& p) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) return Ok{};
    return Status::failure("query: is not a finite point");
}

/// Parameters: 8 per non-empty span of @p knots over the domain, and the domain end.
std::vector<double> samples(const std::vector<double>& knots, int p, int perSpan) {
    std::vector<double> out;
    for (std::size_t k = static_cast<std::size_t>(p); k + static_cast<std::size_t>(p) + 1 < knots.size(); ++k)
        if (knots[k] < knots[k + 1])
            for (int s = 0; s < perSpan; ++s) out.push_back(knots[k] + (knots[k + 1] - knots[k]) * s / perSpan);
    out.push_back(knots[knots.size() - static_cast<std::size_t>(p) - 1]);
    return out;
}

/// Keeps @p u in [lo, hi]: wrapped when the direction is closed; otherwise a step past a bound
/// goes halfway to it (so that Newton does not stick on a boundary where it may be singular,
/// such as a pole), unless it starts there.
double keepInside(double u, double lo, double hi, bool closed, double from) {
    if (!closed) {
        if (u < lo) return from > lo ? 0.5 * (from + lo) : lo;
        if (u > hi) return from < hi ? 0.5 * (from + hi) : hi;
        return u;
    }
    const double span = hi - lo;
    u = std::fmod(u - lo, span);
    return lo + (u < 0 ? u + span : u);
}

}  // namespace

Result<CurveProjection> closestPointOnCurve(const NurbsCurve& curve, const Point3& query) {
    if (auto ok = checkFinitePoint(query); !ok) return Result<CurveProjection>::failureFrom(ok);
    auto e = CurveEvaluator::create(curve);
    if (!e) return Result<CurveProjection>::failureFrom(e);
    const double lo = e->uMin(), hi = e->uMax();
    const bool closed = distance(e->point(lo), e->point(hi)) <= 1e-12 * (1 + distance(e->point(lo), Point3{}));
    std::vector<std::pair<double, double>> start;  // (distance, u)
    for (double u : samples(curve.knots, curve.degree, 8)) start.push_back({distance(e->point(u), query), u});
    std::sort(start.begin(), start.end());
    CurveProjection best{start.front().second, e->point(start.front().second), start.front().first};
    for (std::size_t c = 0; c < std::min<std::size_t>(3, start.size()); ++c) {
        double u = start[c].second;
        for (int it = 0; it < 50; ++it) {
            const CurvePoint d = e->derivatives(u);
            const Vector3 r = d.point - query;
            const double f = dot(d.first, r), fp = dot(d.second, r) + dot(d.first, d.first);
            if (!(fp > 0)) break;  // not a minimum's neighbourhood: keep the sample
            const double next = keepInside(u - f / fp, lo, hi, closed, u);
            const double step = std::abs(next - u) * length(d.first);
            u = next;
            if (step < 1e-15 * (1 + length(r))) break;
        }
        const Point3 p = e->point(u);
        if (distance(p, query) < best.distanceMm) best = {u, p, distance(p, query)};
    }
    return best;
}

Result<SurfaceProjection> closestPointOnSurface(const NurbsSurface& surface, const Point3& query) {
    if (auto ok = checkFinitePoint(query); !ok) return Result<SurfaceProjection>::failureFrom(ok);
    auto e = SurfaceEvaluator::create(surface);
    if (!e) return Result<SurfaceProjection>::failureFrom(e);
    const double eps = 1e-12;
    const bool closedU = distance(e->point(e->uMin(), 0.5 * (e->vMin() + e->vMax())), e->point(e->uMax(), 0.5 * (e->vMin() + e->vMax()))) < eps &&
                         distance(e->point(e->uMin(), e->vMin()), e->point(e->uMax(), e->vMin())) < eps;
    const bool closedV = distance(e->point(0.5 * (e->uMin() + e->uMax()), e->vMin()), e->point(0.5 * (e->uMin() + e->uMax()), e->vMax())) < eps &&
                         distance(e->point(e->uMin(), e->vMin()), e->point(e->uMin(), e->vMax())) < eps;
    std::vector<std::array<double, 3>> start;
    const auto su = samples(surface.knotsU, surface.degreeU, 6), sv = samples(surface.knotsV, surface.degreeV, 6);
    for (double u : su)
        for (double v : sv) start.push_back({distance(e->point(u, v), query), u, v});
    std::sort(start.begin(), start.end());
    SurfaceProjection best{start[0][1], start[0][2], e->point(start[0][1], start[0][2]), start[0][0]};
    std::vector<Vector3> d(9);
    for (std::size_t c = 0; c < std::min<std::size_t>(4, start.size()); ++c) {
        double u = start[c][1], v = start[c][2];
        double current = distance(e->point(u, v), query), lambda = 0;
        for (int it = 0; it < 200; ++it) {
            e->derivatives(u, v, 2, d);
            {
            const Vector3 Su = d[3], Sv = d[1];
            // On a collapsed edge (a pole) one parameter is arbitrary: pick the one whose
            // neighbourhood just inside the domain comes nearest, then go on from there.
            for (int dir = 0; dir < 2; ++dir) {
                const Vector3& dead = dir == 0 ? Su : Sv;
                const Vector3& live = dir == 0 ? Sv : Su;
                if (!(length(dead) <= 1e-9 * length(live))) continue;
                const double lo = dir == 0 ? e->uMin() : e->vMin(), hi = dir == 0 ? e->uMax() : e->vMax();
                const double olo = dir == 0 ? e->vMin() : e->uMin(), ohi = dir == 0 ? e->vMax() : e->uMax();
                double& fixedPar = dir == 0 ? v : u;
                double& freePar = dir == 0 ? u : v;
                const double inside = fixedPar + (fixedPar - olo < ohi - fixedPar ? 1e-3 : -1e-3) * (ohi - olo);
                double bestD = 1e300, bestT = freePar;
                for (int k = 0; k <= 64; ++k) {
                    const double t = lo + (hi - lo) * k / 64;
                    const double dd = distance(dir == 0 ? e->point(t, inside) : e->point(inside, t), query);
                    if (dd < bestD) bestD = dd, bestT = t;
                }
                freePar = bestT;
                if (bestD < current) fixedPar = inside, current = bestD;
            }
            }
            e->derivatives(u, v, 2, d);
            const Vector3 r = d[0] - query.fromOrigin();
            const Vector3 Su = d[3], Sv = d[1], Suu = d[6], Suv = d[4], Svv = d[2];
            const double f = dot(r, Su), g = dot(r, Sv);
            // Newton on the gradient (lambda = 0), else Levenberg-Marquardt on |S - Q|: the
            // damped step always exists, also where Su or Sv vanishes (a pole), and is accepted
            // only when the distance decreases.
            bool moved = false;
            for (int attempt = 0; attempt < 12 && !moved; ++attempt) {
                double a, b, cc;
                if (lambda == 0) {
                    a = dot(Su, Su) + dot(r, Suu);
                    b = dot(Su, Sv) + dot(r, Suv);
                    cc = dot(Sv, Sv) + dot(r, Svv);
                } else {
                    a = dot(Su, Su) + lambda;
                    b = dot(Su, Sv);
                    cc = dot(Sv, Sv) + lambda;
                }
                const double det = a * cc - b * b;
                if (det > 1e-14 * (a * a + cc * cc) && a > 0 && cc > 0) {
                    const double du = (-f * cc + g * b) / det, dv = (-g * a + f * b) / det;
                    const double nu = keepInside(u + du, e->uMin(), e->uMax(), closedU, u);
                    const double nv = keepInside(v + dv, e->vMin(), e->vMax(), closedV, v);
                    const double next = distance(e->point(nu, nv), query);
                    if (next <= current) {
                        moved = next < current || (nu != u || nv != v);
                        const bool tiny = std::abs(nu - u) + std::abs(nv - v) < 1e-15;
                        u = nu;
                        v = nv;
                        current = next;
                        lambda = 0;
                        if (tiny) moved = false, attempt = 12;
                        continue;
                    }
                }
                lambda = lambda == 0 ? 1e-3 * (dot(Su, Su) + dot(Sv, Sv) + 1e-300) : lambda * 10;
            }
            if (!moved) break;
        }
        const Point3 p = e->point(u, v);
        if (distance(p, query) < best.distanceMm) best = {u, v, p, distance(p, query)};
    }
    return best;
}

namespace {

/// 7-point Gauss-Legendre on [a, b].
double gauss7(const std::function<double(double)>& f, double a, double b) {
    static constexpr std::array<double, 7> x{0.0, 0.4058451513773972, -0.4058451513773972, 0.7415311855993945, -0.7415311855993945,
                                             0.9491079123427585, -0.9491079123427585};
    static constexpr std::array<double, 7> w{0.4179591836734694, 0.3818300505051189, 0.3818300505051189, 0.2797053914892766,
                                             0.2797053914892766, 0.1294849661688697, 0.1294849661688697};
    const double h = 0.5 * (b - a), m = 0.5 * (a + b);
    double s = 0;
    for (std::size_t k = 0; k < 7; ++k) s += w[k] * f(m + h * x[k]);
    return s * h;
}

double adaptive(const std::function<double(double)>& f, double a, double b, double whole, double tol, int depth) {
    const double m = 0.5 * (a + b);
    const double left = gauss7(f, a, m), right = gauss7(f, m, b);
    if (std::abs(left + right - whole) <= tol || depth >= 30) return left + right;
    return adaptive(f, a, m, left, tol / 2, depth + 1) + adaptive(f, m, b, right, tol / 2, depth + 1);
}

}  // namespace

Result<double> arcLength(const NurbsCurve& curve, double u0, double u1, double relativeTolerance) {
    auto e = CurveEvaluator::create(curve);
    if (!e) return Result<double>::failureFrom(e);
    if (!std::isfinite(u0) || !std::isfinite(u1)) return Result<double>::failure("u: must be finite");
    if (!(relativeTolerance > 0)) return Result<double>::failure("relative_tolerance: must be above 0");
    const double sign = u1 < u0 ? -1 : 1;
    const double a = std::clamp(std::min(u0, u1), e->uMin(), e->uMax()), b = std::clamp(std::max(u0, u1), e->uMin(), e->uMax());
    const auto speed = [&](double u) { return length(e->derivatives(u).first); };
    // Per knot span (the integrand is smooth inside one).
    double total = 0;
    std::vector<double> cuts{a};
    for (double k : curve.knots)
        if (k > a && k < b && k != cuts.back()) cuts.push_back(k);
    cuts.push_back(b);
    double rough = 0;
    for (std::size_t s = 0; s + 1 < cuts.size(); ++s) rough += gauss7(speed, cuts[s], cuts[s + 1]);
    for (std::size_t s = 0; s + 1 < cuts.size(); ++s) {
        if (!(cuts[s + 1] > cuts[s])) continue;
        const double whole = gauss7(speed, cuts[s], cuts[s + 1]);
        total += adaptive(speed, cuts[s], cuts[s + 1], whole, relativeTolerance * rough / double(cuts.size()), 0);
    }
    return sign * total;
}

Result<double> arcLength(const NurbsCurve& curve, double relativeTolerance) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<double>::failureFrom(ok);
    return arcLength(curve, curve.uMin(), curve.uMax(), relativeTolerance);
}

Result<double> curveCurvature(const NurbsCurve& curve, double u) {
    if (!std::isfinite(u)) return Result<double>::failure("u: is not a finite number");
    auto e = CurveEvaluator::create(curve);
    if (!e) return Result<double>::failureFrom(e);
    const CurvePoint d = e->derivatives(u);
    const double speed = length(d.first);
    if (!(speed > 0)) return Result<double>::failure("u: the curve has no tangent at " + std::to_string(u));
    return length(cross(d.first, d.second)) / (speed * speed * speed);
}

Result<SurfaceCurvature> surfaceCurvature(const NurbsSurface& surface, double u, double v) {
    if (!std::isfinite(u) || !std::isfinite(v)) return Result<SurfaceCurvature>::failure("u, v: must be finite");
    auto e = SurfaceEvaluator::create(surface);
    if (!e) return Result<SurfaceCurvature>::failureFrom(e);
    std::vector<Vector3> d(9);
    e->derivatives(u, v, 2, d);
    const Vector3 Su = d[3], Sv = d[1];
    const Vector3 n0 = cross(Su, Sv);
    if (!(length(n0) > 1e-14 * length(Su) * length(Sv)) || length(n0) == 0)
        return Result<SurfaceCurvature>::failure("u, v: the surface is singular there (Su x Sv = 0)");
    const Vector3 n = normalized(n0);
    const double E = dot(Su, Su), F = dot(Su, Sv), G = dot(Sv, Sv);
    const double L = dot(d[6], n), M = dot(d[4], n), N = dot(d[2], n);
    const double den = E * G - F * F;
    SurfaceCurvature c;
    c.gaussian = (L * N - M * M) / den;
    c.mean = (E * N - 2 * F * M + G * L) / (2 * den);
    const double disc = std::sqrt(std::max(0.0, c.mean * c.mean - c.gaussian));
    c.k1 = c.mean + disc;
    c.k2 = c.mean - disc;
    return c;
}

}  // namespace isolab::geom
