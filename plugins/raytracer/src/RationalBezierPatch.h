#pragma once
/// @file RationalBezierPatch.h
/// @brief Evaluation of one rational tensor-product Bezier patch of the ray tracer's NURBS shape
/// (NurbsShape.h): S(u, v) and its first partials on the local square [0, 1]², from the
/// homogeneous control net (x w, y w, z w, w), point (i, j) at i * (degreeV + 1) + j. The
/// Bernstein basis and its derivative are formed by de Casteljau's triangle (course notes 5,
/// equation 75), the 4-D sums row by row, then projected with the quotient rule (course notes 6.5:
/// S = A / w, S_u = (A_u − w_u S) / w). Fixed-size stack buffers: degrees 1 to 3 get an unrolled
/// instantiation each, higher degrees (up to kMaxPatchDegree) one generic loop; nothing allocates.
/// Outside [0, 1]² the polynomials extrapolate (Newton's iterates may step a little beyond a patch).

#include "Shape.h"
#include "isolab/geom/HomogeneousPoint.h"

namespace isolab::raytracer {

/// The largest degree a patch may have in either direction (the "surface" node allows 32).
inline constexpr int kMaxPatchDegree = 32;

/// A patch point with its first partial derivatives (mm, mm per unit local parameter); @c w is the
/// homogeneous weight there (> 0 inside the patch for positive weights).
struct PatchSample {
    Point3 point;
    Vector3 du, dv;
    double w = 1;
};

namespace detail {

/// B_{i,p}(t) and dB_{i,p}/dt for i = 0..p into b and db (p + 1 each; p >= 1).
template <int kMax>
inline void bernsteinAndDerivative(int p, double t, double* b, double* db) {
    const double s = 1 - t;
    double lower[kMax + 1];  // the degree p − 1 basis
    lower[0] = 1;
    for (int k = 1; k < p; ++k) {
        double carry = 0;
        for (int i = 0; i < k; ++i) {
            const double x = lower[i];
            lower[i] = carry + s * x;
            carry = t * x;
        }
        lower[k] = carry;
    }
    for (int i = 0; i <= p; ++i) {
        const double left = i > 0 ? lower[i - 1] : 0, right = i < p ? lower[i] : 0;
        b[i] = s * right + t * left;
        db[i] = p * (left - right);
    }
}

/// The patch at (u, v): degrees kP x kQ when both are > 0 (unrolled), else the runtime p x q.
template <int kP, int kQ>
inline PatchSample evaluatePatch(const geom::HomogeneousPoint* net, int p, int q, double u, double v) {
    constexpr int kMax = (kP > 0 && kQ > 0) ? (kP > kQ ? kP : kQ) : kMaxPatchDegree;
    if constexpr (kP > 0 && kQ > 0) {
        p = kP;
        q = kQ;
    }
    double bu[kMax + 1], dbu[kMax + 1], bv[kMax + 1], dbv[kMax + 1];
    bernsteinAndDerivative<kMax>(p, u, bu, dbu);
    bernsteinAndDerivative<kMax>(q, v, bv, dbv);
    double a[4] = {0, 0, 0, 0}, au[4] = {0, 0, 0, 0}, av[4] = {0, 0, 0, 0};
    for (int i = 0; i <= p; ++i) {
        double r[4] = {0, 0, 0, 0}, rv[4] = {0, 0, 0, 0};
        const geom::HomogeneousPoint* row = net + i * (q + 1);
        for (int j = 0; j <= q; ++j) {
            const double c[4] = {row[j].x, row[j].y, row[j].z, row[j].w};
            for (int k = 0; k < 4; ++k) {
                r[k] += bv[j] * c[k];
                rv[k] += dbv[j] * c[k];
            }
        }
        for (int k = 0; k < 4; ++k) {
            a[k] += bu[i] * r[k];
            au[k] += dbu[i] * r[k];
            av[k] += bu[i] * rv[k];
        }
    }
    PatchSample out;
    const double inv = 1 / a[3];
    out.point = {a[0] * inv, a[1] * inv, a[2] * inv};
    out.du = {(au[0] - au[3] * out.point.x) * inv, (au[1] - au[3] * out.point.y) * inv, (au[2] - au[3] * out.point.z) * inv};
    out.dv = {(av[0] - av[3] * out.point.x) * inv, (av[1] - av[3] * out.point.y) * inv, (av[2] - av[3] * out.point.z) * inv};
    out.w = a[3];
    return out;
}

}  // namespace detail

/// One patch evaluator: the unrolled instantiation for its degrees, or the generic one.
using PatchEvaluateFn = PatchSample (*)(const geom::HomogeneousPoint* net, int p, int q, double u, double v);

/// The evaluator for degrees @p p x @p q (1 <= p, q <= kMaxPatchDegree).
inline PatchEvaluateFn patchEvaluator(int p, int q) {
    using detail::evaluatePatch;
    static constexpr PatchEvaluateFn kFixed[3][3] = {
        {&evaluatePatch<1, 1>, &evaluatePatch<1, 2>, &evaluatePatch<1, 3>},
        {&evaluatePatch<2, 1>, &evaluatePatch<2, 2>, &evaluatePatch<2, 3>},
        {&evaluatePatch<3, 1>, &evaluatePatch<3, 2>, &evaluatePatch<3, 3>},
    };
    if (p >= 1 && p <= 3 && q >= 1 && q <= 3) return kFixed[p - 1][q - 1];
    return &evaluatePatch<0, 0>;
}

}  // namespace isolab::raytracer
