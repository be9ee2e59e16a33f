// NURBS evaluation through homogeneous coordinates (course notes 6.5; The NURBS Book A3.2, A3.6,
// A4.2, A4.4).
#include "isolab/geom/NurbsEval.h"

#include <algorithm>
#include <cmath>

#include "isolab/geom/BSplineBasis.h"
#include "isolab/geom/Parallel.h"
#include "spline/SmallBuffer.h"

namespace isolab::geom {

using detail::kStackOrder;
using detail::SmallBuffer;

namespace {

std::vector<HomogeneousPoint> weighted(const std::vector<Point3>& points, const std::vector<double>& weights) {
    std::vector<HomogeneousPoint> out(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) out[i] = HomogeneousPoint::weighted(points[i], weights[i]);
    return out;
}

Vector3 spatialOf(const HomogeneousPoint& h) { return h.spatial(); }

/// The rational derivatives (A4.2) from the homogeneous ones: out[k] = C^(k), out[0] = C − O.
void rationalCurveDerivatives(const HomogeneousPoint* a, int order, std::span<Vector3> out) {
    for (int k = 0; k <= order; ++k) {
        Vector3 v = spatialOf(a[k]);
        for (int i = 1; i <= k; ++i) v -= out[static_cast<std::size_t>(k - i)] * (binomial(k, i) * a[i].w);
        out[static_cast<std::size_t>(k)] = v / a[0].w;
    }
}

}  // namespace

// ---------------------------------------------------------------------------------------- curves

Result<CurveEvaluator> CurveEvaluator::create(const NurbsCurve& curve, const std::string& location) {
    if (auto ok = checkNurbsCurve(curve, location); !ok) return Result<CurveEvaluator>::failureFrom(ok);
    CurveEvaluator e;
    e.m_degree = curve.degree;
    e.m_knots = curve.knots;
    e.m_points = weighted(curve.points, curve.weights);
    e.m_rational = curve.rational();
    return e;
}

HomogeneousPoint CurveEvaluator::homogeneousPoint(double u) const {
    u = std::clamp(u, uMin(), uMax());
    const int span = findSpan(m_knots, m_degree, u);
    SmallBuffer<double, kStackOrder> N(static_cast<std::size_t>(m_degree) + 1);
    basisFunctions(span, u, m_degree, m_knots, N.data());
    HomogeneousPoint c;
    for (int j = 0; j <= m_degree; ++j) c += m_points[static_cast<std::size_t>(span - m_degree + j)] * N[static_cast<std::size_t>(j)];
    return c;
}

Point3 CurveEvaluator::point(double u) const { return homogeneousPoint(u).projected(); }

void CurveEvaluator::derivatives(double u, int order, std::span<Vector3> out) const {
    ISOLAB_CHECK(order >= 0 && out.size() == static_cast<std::size_t>(order) + 1);
    u = std::clamp(u, uMin(), uMax());
    const auto P1 = static_cast<std::size_t>(m_degree) + 1;
    const int span = findSpan(m_knots, m_degree, u);
    const auto rows = static_cast<std::size_t>(order) + 1;
    SmallBuffer<double, 3 * kStackOrder> ders(rows * P1);
    basisFunctionDerivatives(span, u, m_degree, order, m_knots, ders.data());
    SmallBuffer<HomogeneousPoint, 3> a(rows);  // A^(k) (A3.2 on the weighted points)
    for (std::size_t k = 0; k < rows; ++k) {
        HomogeneousPoint s;
        for (std::size_t j = 0; j < P1; ++j) s += m_points[static_cast<std::size_t>(span - m_degree) + j] * ders[k * P1 + j];
        a[k] = s;
    }
    rationalCurveDerivatives(a.data(), order, out);
}

CurvePoint CurveEvaluator::derivatives(double u) const {
    std::array<Vector3, 3> d;
    derivatives(u, 2, d);
    return {Point3(d[0].vec()), d[1], d[2]};
}

// -------------------------------------------------------------------------------------- surfaces

Result<SurfaceEvaluator> SurfaceEvaluator::create(const NurbsSurface& surface, const std::string& location) {
    if (auto ok = checkNurbsSurface(surface, location); !ok) return Result<SurfaceEvaluator>::failureFrom(ok);
    SurfaceEvaluator e;
    e.m_degreeU = surface.degreeU;
    e.m_degreeV = surface.degreeV;
    e.m_countU = surface.countU;
    e.m_countV = surface.countV;
    e.m_knotsU = surface.knotsU;
    e.m_knotsV = surface.knotsV;
    e.m_points = weighted(surface.points, surface.weights);
    return e;
}

Point3 SurfaceEvaluator::point(double u, double v) const {
    u = std::clamp(u, uMin(), uMax());
    v = std::clamp(v, vMin(), vMax());
    const int p = m_degreeU, q = m_degreeV;
    const int su = findSpan(m_knotsU, p, u), sv = findSpan(m_knotsV, q, v);
    SmallBuffer<double, kStackOrder> Nu(static_cast<std::size_t>(p) + 1), Nv(static_cast<std::size_t>(q) + 1);
    basisFunctions(su, u, p, m_knotsU, Nu.data());
    basisFunctions(sv, v, q, m_knotsV, Nv.data());
    HomogeneousPoint s;
    for (int r = 0; r <= p; ++r) {
        const HomogeneousPoint* row = &m_points[static_cast<std::size_t>(su - p + r) * static_cast<std::size_t>(m_countV) +
                                                static_cast<std::size_t>(sv - q)];
        HomogeneousPoint t;
        for (int c = 0; c <= q; ++c) t += row[c] * Nv[static_cast<std::size_t>(c)];
        s += t * Nu[static_cast<std::size_t>(r)];
    }
    return s.projected();
}

namespace {

/// The P + 1 nonzero degree-P basis functions at u in span i and their first derivatives, for a
/// fixed degree (A2.2, then N'_{k,P} = P (N_{k,P-1} / (u_{k+P} - u_k) - N_{k+1,P-1} / (u_{k+P+1} -
/// u_{k+1})), The NURBS Book eq. 2.9), in registers: the evaluation hot path of degrees 1 to 3.
template <int P>
inline void basisAndDerivative(int span, double u, const double* U, double* N, double* dN) {
    double left[P + 1], right[P + 1], low[P + 1];
    N[0] = 1;
    for (int j = 1; j <= P; ++j) {
        left[j] = u - U[span + 1 - j];
        right[j] = U[span + j] - u;
        if (j == P)
            for (int r = 0; r < P; ++r) low[r] = N[r];
        double saved = 0;
        for (int r = 0; r < j; ++r) {
            const double temp = N[r] / (right[r + 1] + left[j - r]);
            N[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        N[j] = saved;
    }
    for (int r = 0; r <= P; ++r) {
        const int k = span - P + r;  // N_{k,P}
        double d = 0;
        if (r > 0) {
            const double den = U[k + P] - U[k];
            if (den != 0) d += low[r - 1] / den;
        }
        if (r < P) {
            const double den = U[k + P + 1] - U[k + 1];
            if (den != 0) d -= low[r] / den;
        }
        dN[r] = P * d;
    }
}

/// S, S_u, S_v of a rational surface of degrees (P, Q) at the spans (su, sv).
template <int P, int Q>
SurfacePoint fixedPointAndPartials(const HomogeneousPoint* points, int countV, const double* U, const double* V, int su, int sv,
                                   double u, double v) {
    double Nu[P + 1], dNu[P + 1], Nv[Q + 1], dNv[Q + 1];
    basisAndDerivative<P>(su, u, U, Nu, dNu);
    basisAndDerivative<Q>(sv, v, V, Nv, dNv);
    HomogeneousPoint a{}, au{}, av{};
    for (int r = 0; r <= P; ++r) {
        const HomogeneousPoint* row = points + static_cast<std::ptrdiff_t>(su - P + r) * countV + (sv - Q);
        HomogeneousPoint t{}, tv{};
        for (int c = 0; c <= Q; ++c) {
            t += row[c] * Nv[c];
            tv += row[c] * dNv[c];
        }
        a += t * Nu[r];
        au += t * dNu[r];
        av += tv * Nu[r];
    }
    const Point3 s = a.projected();
    const Vector3 so = s.fromOrigin();
    return {s, (au.spatial() - so * au.w) / a.w, (av.spatial() - so * av.w) / a.w};
}

}  // namespace

SurfacePoint SurfaceEvaluator::pointAndPartials(double u, double v) const {
    u = std::clamp(u, uMin(), uMax());
    v = std::clamp(v, vMin(), vMax());
    const int p = m_degreeU, q = m_degreeV;
    if (p == q && p <= 3) {  // the common bicubic, biquadratic and bilinear surfaces
        const int su = findSpan(m_knotsU, p, u), sv = findSpan(m_knotsV, q, v);
        const HomogeneousPoint* pts = m_points.data();
        const double *U = m_knotsU.data(), *V = m_knotsV.data();
        if (p == 3) return fixedPointAndPartials<3, 3>(pts, m_countV, U, V, su, sv, u, v);
        if (p == 2) return fixedPointAndPartials<2, 2>(pts, m_countV, U, V, su, sv, u, v);
        return fixedPointAndPartials<1, 1>(pts, m_countV, U, V, su, sv, u, v);
    }
    const auto P1 = static_cast<std::size_t>(p) + 1, Q1 = static_cast<std::size_t>(q) + 1;
    const int su = findSpan(m_knotsU, p, u), sv = findSpan(m_knotsV, q, v);
    SmallBuffer<double, 2 * kStackOrder> Nu(2 * P1), Nv(2 * Q1);  // values, then first derivatives
    basisFunctionDerivatives(su, u, p, 1, m_knotsU, Nu.data());
    basisFunctionDerivatives(sv, v, q, 1, m_knotsV, Nv.data());
    HomogeneousPoint a, au, av;
    for (std::size_t r = 0; r < P1; ++r) {
        const HomogeneousPoint* row = &m_points[(static_cast<std::size_t>(su - p) + r) * static_cast<std::size_t>(m_countV) +
                                                static_cast<std::size_t>(sv - q)];
        HomogeneousPoint t, tv;
        for (std::size_t c = 0; c < Q1; ++c) {
            t += row[c] * Nv[c];
            tv += row[c] * Nv[Q1 + c];
        }
        a += t * Nu[r];
        au += t * Nu[P1 + r];
        av += tv * Nu[r];
    }
    const Point3 s = a.projected();
    const Vector3 so = s.fromOrigin();
    return {s, (au.spatial() - so * au.w) / a.w, (av.spatial() - so * av.w) / a.w};
}

void SurfaceEvaluator::derivatives(double u, double v, int order, std::span<Vector3> out) const {
    const auto D = static_cast<std::size_t>(order) + 1;
    ISOLAB_CHECK(order >= 0 && out.size() == D * D);
    u = std::clamp(u, uMin(), uMax());
    v = std::clamp(v, vMin(), vMax());
    const int p = m_degreeU, q = m_degreeV;
    const auto P1 = static_cast<std::size_t>(p) + 1, Q1 = static_cast<std::size_t>(q) + 1;
    const int su = findSpan(m_knotsU, p, u), sv = findSpan(m_knotsV, q, v);
    SmallBuffer<double, 3 * kStackOrder> Nu(D * P1), Nv(D * Q1);
    basisFunctionDerivatives(su, u, p, order, m_knotsU, Nu.data());
    basisFunctionDerivatives(sv, v, q, order, m_knotsV, Nv.data());
    // A3.6 on the weighted points: A[k][l].
    SmallBuffer<HomogeneousPoint, 9> A(D * D);
    SmallBuffer<HomogeneousPoint, kStackOrder> temp(Q1);
    for (std::size_t k = 0; k < D; ++k) {
        for (std::size_t s = 0; s < Q1; ++s) {
            HomogeneousPoint t;
            for (std::size_t r = 0; r < P1; ++r)
                t += m_points[(static_cast<std::size_t>(su - p) + r) * static_cast<std::size_t>(m_countV) + static_cast<std::size_t>(sv - q) + s] *
                     Nu[k * P1 + r];
            temp[s] = t;
        }
        for (std::size_t l = 0; l + k < D; ++l) {
            HomogeneousPoint t;
            for (std::size_t s = 0; s < Q1; ++s) t += temp[s] * Nv[l * Q1 + s];
            A[k * D + l] = t;
        }
    }
    // A4.4: the quotient rule in two variables.
    for (std::size_t k = 0; k < D; ++k) {
        for (std::size_t l = 0; l < D; ++l) {
            if (k + l >= D) {
                out[k * D + l] = Vector3{};
                continue;
            }
            Vector3 val = A[k * D + l].spatial();
            for (std::size_t j = 1; j <= l; ++j)
                val -= out[k * D + l - j] * (binomial(int(l), int(j)) * A[j].w);
            for (std::size_t i = 1; i <= k; ++i) {
                val -= out[(k - i) * D + l] * (binomial(int(k), int(i)) * A[i * D].w);
                Vector3 v2;
                for (std::size_t j = 1; j <= l; ++j) v2 += out[(k - i) * D + l - j] * (binomial(int(l), int(j)) * A[i * D + j].w);
                val -= v2 * binomial(int(k), int(i));
            }
            out[k * D + l] = val / A[0].w;
        }
    }
}

Vector3 SurfaceEvaluator::normal(double u, double v) const {
    const SurfacePoint s = pointAndPartials(u, v);
    const Vector3 n = cross(s.du, s.dv);
    const double scale = length(s.du) * length(s.dv);
    if (length(n) > 1e-12 * scale && scale > 0) return normalized(n);
    // Singular point (a pole, or a collapsed edge): the normal just inside the domain.
    const double du = 1e-7 * (uMax() - uMin()), dv = 1e-7 * (vMax() - vMin());
    const double uu = u + (u - uMin() < uMax() - u ? du : -du);
    const double vv = v + (v - vMin() < vMax() - v ? dv : -dv);
    const SurfacePoint t = pointAndPartials(uu, vv);
    return normalized(cross(t.du, t.dv));
}

void SurfaceEvaluator::evaluate(std::span<const SurfaceParameter> uv, std::span<SurfacePoint> out, int threads) const {
    ISOLAB_CHECK(uv.size() == out.size());
    const auto body = [&](int64_t begin, int64_t end) {
        for (auto k = static_cast<std::size_t>(begin); k < static_cast<std::size_t>(end); ++k) out[k] = pointAndPartials(uv[k][0], uv[k][1]);
        return true;
    };
    if (threads == 1) {
        body(0, static_cast<int64_t>(uv.size()));
        return;
    }
    parallelFor(static_cast<int64_t>(uv.size()), body, {.threads = threads, .grain = 8192, .progress = {}});
}

// ---------------------------------------------------------------------------- checked one-offs

namespace {

Status checkFinite(double t, const char* name) {
    if (std::isfinite(t)) return Ok{};
    return Status::failure(std::string(name) + ": is not a finite number");
}

}  // namespace

Result<Point3> curvePoint(const NurbsCurve& curve, double u) {
    if (auto ok = checkFinite(u, "u"); !ok) return Result<Point3>::failureFrom(ok);
    auto e = CurveEvaluator::create(curve);
    if (!e) return Result<Point3>::failureFrom(e);
    return e->point(u);
}

Result<CurvePoint> curveDerivatives(const NurbsCurve& curve, double u) {
    if (auto ok = checkFinite(u, "u"); !ok) return Result<CurvePoint>::failureFrom(ok);
    auto e = CurveEvaluator::create(curve);
    if (!e) return Result<CurvePoint>::failureFrom(e);
    return e->derivatives(u);
}

namespace {
template <class T, class F>
Result<T> onSurface(const NurbsSurface& surface, double u, double v, F&& f) {
    if (auto ok = checkFinite(u, "u"); !ok) return Result<T>::failureFrom(ok);
    if (auto ok = checkFinite(v, "v"); !ok) return Result<T>::failureFrom(ok);
    auto e = SurfaceEvaluator::create(surface);
    if (!e) return Result<T>::failureFrom(e);
    return f(*e);
}
}  // namespace

Result<Point3> surfacePoint(const NurbsSurface& surface, double u, double v) {
    return onSurface<Point3>(surface, u, v, [&](const SurfaceEvaluator& e) { return e.point(u, v); });
}
Result<SurfacePoint> surfacePartials(const NurbsSurface& surface, double u, double v) {
    return onSurface<SurfacePoint>(surface, u, v, [&](const SurfaceEvaluator& e) { return e.pointAndPartials(u, v); });
}
Result<Vector3> surfaceNormal(const NurbsSurface& surface, double u, double v) {
    return onSurface<Vector3>(surface, u, v, [&](const SurfaceEvaluator& e) { return e.normal(u, v); });
}

}  // namespace isolab::geom
