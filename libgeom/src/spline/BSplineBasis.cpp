// B-spline basis functions by Cox-de Boor (course notes 6, equation 90; The NURBS Book A2.1-A2.4).
#include "isolab/geom/BSplineBasis.h"

#include <algorithm>
#include <cmath>

#include "spline/SmallBuffer.h"

namespace isolab::geom {

using detail::SmallBuffer;
using detail::kStackOrder;

double binomial(int n, int k) {
    if (k < 0 || k > n) return 0;
    double c = 1;
    for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
    return std::round(c);
}

int findSpan(std::span<const double> knots, int degree, double u) {
    const int n = static_cast<int>(knots.size()) - degree - 2;  // index of the last control point
    if (!(u > knots[static_cast<std::size_t>(degree)])) {
        // The first non-empty span at or after u_p.
        int k = degree;
        while (k < n && knots[static_cast<std::size_t>(k)] == knots[static_cast<std::size_t>(k) + 1]) ++k;
        return k;
    }
    if (u >= knots[static_cast<std::size_t>(n) + 1]) {
        // The last non-empty span: the domain end belongs to it (A2.1's special case, generalised to
        // knot vectors whose last span is empty).
        int k = n;
        while (k > degree && knots[static_cast<std::size_t>(k)] == knots[static_cast<std::size_t>(k) + 1]) --k;
        return k;
    }
    int low = degree, high = n + 1;
    int mid = (low + high) / 2;
    while (u < knots[static_cast<std::size_t>(mid)] || u >= knots[static_cast<std::size_t>(mid) + 1]) {
        if (u < knots[static_cast<std::size_t>(mid)]) high = mid;
        else low = mid;
        mid = (low + high) / 2;
    }
    return mid;
}

void basisFunctions(int span, double u, int degree, std::span<const double> knots, double* out) {
    const auto p = static_cast<std::size_t>(degree);
    SmallBuffer<double, kStackOrder> left(p + 1), right(p + 1);
    const auto i = static_cast<std::size_t>(span);
    out[0] = 1;
    for (std::size_t j = 1; j <= p; ++j) {
        left[j] = u - knots[i + 1 - j];
        right[j] = knots[i + j] - u;
        double saved = 0;
        for (std::size_t r = 0; r < j; ++r) {
            const double temp = out[r] / (right[r + 1] + left[j - r]);
            out[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        out[j] = saved;
    }
}

void basisFunctionDerivatives(int span, double u, int degree, int order, std::span<const double> knots, double* out) {
    const int p = degree;
    const auto P1 = static_cast<std::size_t>(p + 1);
    const auto i = static_cast<std::size_t>(span);
    // ndu[j][r] (row-major, (p+1)^2): basis functions (upper triangle) and knot differences (lower).
    SmallBuffer<double, kStackOrder * kStackOrder> ndu(P1 * P1);
    SmallBuffer<double, kStackOrder> left(P1), right(P1);
    SmallBuffer<double, 2 * kStackOrder> a(2 * P1);
    const auto at = [&](int row, int col) -> double& { return ndu[static_cast<std::size_t>(row) * P1 + static_cast<std::size_t>(col)]; };
    const auto A = [&](int row, int col) -> double& { return a[static_cast<std::size_t>(row) * P1 + static_cast<std::size_t>(col)]; };
    at(0, 0) = 1;
    for (int j = 1; j <= p; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        left[ju] = u - knots[i + 1 - ju];
        right[ju] = knots[i + ju] - u;
        double saved = 0;
        for (int r = 0; r < j; ++r) {
            at(j, r) = right[static_cast<std::size_t>(r) + 1] + left[ju - static_cast<std::size_t>(r)];
            const double temp = at(r, j - 1) / at(j, r);
            at(r, j) = saved + right[static_cast<std::size_t>(r) + 1] * temp;
            saved = left[ju - static_cast<std::size_t>(r)] * temp;
        }
        at(j, j) = saved;
    }
    const auto ders = [&](int k, int j) -> double& { return out[static_cast<std::size_t>(k) * P1 + static_cast<std::size_t>(j)]; };
    for (int j = 0; j <= p; ++j) ders(0, j) = at(j, p);
    const int top = std::min(order, p);
    for (int r = 0; r <= p; ++r) {
        int s1 = 0, s2 = 1;
        A(0, 0) = 1;
        for (int k = 1; k <= top; ++k) {
            double d = 0;
            const int rk = r - k, pk = p - k;
            if (r >= k) {
                A(s2, 0) = A(s1, 0) / at(pk + 1, rk);
                d = A(s2, 0) * at(rk, pk);
            }
            const int j1 = rk >= -1 ? 1 : -rk;
            const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
            for (int j = j1; j <= j2; ++j) {
                A(s2, j) = (A(s1, j) - A(s1, j - 1)) / at(pk + 1, rk + j);
                d += A(s2, j) * at(rk + j, pk);
            }
            if (r <= pk) {
                A(s2, k) = -A(s1, k - 1) / at(pk + 1, r);
                d += A(s2, k) * at(r, pk);
            }
            ders(k, r) = d;
            std::swap(s1, s2);
        }
    }
    double factor = p;
    for (int k = 1; k <= top; ++k) {
        for (int j = 0; j <= p; ++j) ders(k, j) *= factor;
        factor *= (p - k);
    }
    for (int k = top + 1; k <= order; ++k)
        for (int j = 0; j <= p; ++j) ders(k, j) = 0;
}

double basisFunction(int i, int degree, std::span<const double> knots, double u) {
    const int p = degree;
    const int n = static_cast<int>(knots.size()) - p - 2;
    ISOLAB_CHECK(i >= 0 && i <= n);
    const auto U = [&](int k) { return knots[static_cast<std::size_t>(k)]; };
    if (u < U(i) || u > U(i + p + 1)) return 0;
    // The zero-degree functions N_{i+j,0}; the domain end closes the last non-empty span.
    const int closedSpan = u == U(n + 1) ? findSpan(knots, p, u) : -1;
    SmallBuffer<double, kStackOrder> N(static_cast<std::size_t>(p + 1));
    for (int j = 0; j <= p; ++j) {
        const int k = i + j;
        const bool inSpan = closedSpan >= 0 ? k == closedSpan : (u >= U(k) && u < U(k + 1));
        N[static_cast<std::size_t>(j)] = inSpan ? 1.0 : 0.0;
    }
    for (int k = 1; k <= p; ++k) {
        double saved = N[0] == 0 ? 0 : ((u - U(i)) * N[0]) / (U(i + k) - U(i));
        for (int j = 0; j < p - k + 1; ++j) {
            const double uLeft = U(i + j + 1), uRight = U(i + j + k + 1);
            const auto ju = static_cast<std::size_t>(j);
            if (N[ju + 1] == 0) {
                N[ju] = saved;
                saved = 0;
            } else {
                const double temp = N[ju + 1] / (uRight - uLeft);
                N[ju] = saved + (uRight - u) * temp;
                saved = (u - uLeft) * temp;
            }
        }
    }
    return N[0];
}

Result<BasisValues> evaluateBasis(const std::vector<double>& knots, int degree, double u, int order) {
    if (auto ok = checkKnotVector(knots, degree); !ok) return Result<BasisValues>::failureFrom(ok);
    if (!std::isfinite(u)) return Result<BasisValues>::failure("u: is not a finite number");
    if (order < 0) return Result<BasisValues>::failure("order: must be at least 0 (it is " + std::to_string(order) + ")");
    const auto n = knots.size() - static_cast<std::size_t>(degree) - 2;
    u = std::clamp(u, knots[static_cast<std::size_t>(degree)], knots[n + 1]);
    BasisValues b;
    b.degree = degree;
    b.order = order;
    b.span = findSpan(knots, degree, u);
    b.values.resize(static_cast<std::size_t>((order + 1) * (degree + 1)));
    basisFunctionDerivatives(b.span, u, degree, order, knots, b.values.data());
    return b;
}

}  // namespace isolab::geom
