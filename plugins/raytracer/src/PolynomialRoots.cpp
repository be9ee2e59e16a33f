// Root isolation by derivative recursion plus safeguarded Newton (see PolynomialRoots.h).
#include "PolynomialRoots.h"

#include <algorithm>
#include <cmath>

#include "isolab/geom/Result.h"

namespace isolab::raytracer {

double evaluatePolynomial(const std::vector<double>& c, double x) {
    double v = 0;
    for (std::size_t i = c.size(); i-- > 0;) v = v * x + c[i];
    return v;
}

namespace {

constexpr int kMaxCoefficients = 9;

double evaluate(const double* c, int n, double x) {
    double v = 0;
    for (int i = n; i-- > 0;) v = v * x + c[i];
    return v;
}

/// The root of p in [a, b] where p(a), p(b) have opposite signs: Newton steps kept inside the
/// shrinking bracket, bisection when a step leaves it.
double bracketedRoot(const double* p, int n, const double* dp, double a, double b, double fa) {
    double x = 0.5 * (a + b);
    for (int i = 0; i < 100; ++i) {
        const double fx = evaluate(p, n, x);
        if (fx == 0) return x;
        if ((fx < 0) == (fa < 0)) { a = x; fa = fx; } else b = x;
        const double dfx = evaluate(dp, n - 1, x);
        double next = dfx != 0 ? x - fx / dfx : 0.5 * (a + b);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (std::abs(next - x) <= 1e-15 * std::max(1.0, std::abs(x)) || b - a <= 1e-15 * std::max(1.0, std::abs(x))) return next;
        x = next;
    }
    return x;
}

}  // namespace

double evaluatePolynomial(const double* c, int count, double x) {
    double v = 0;
    for (int i = count; i-- > 0;) v = v * x + c[i];
    return v;
}

int polynomialRoots(const double* coefficients, int count, double lo, double hi, double* roots, int maxRoots) {
    ISOLAB_CHECK(count <= kMaxCoefficients);
    int n = count;
    while (n > 0 && coefficients[n - 1] == 0) --n;
    if (n < 2 || !(lo < hi)) return 0;
    const double* c = coefficients;
    int found = 0;
    if (n == 2) {
        const double x = -c[0] / c[1];
        if (x > lo && x < hi) roots[found++] = x;
        return found;
    }
    if (n == 3) {  // closed form: two simple roots (sign changes) when the discriminant is positive
        const double disc = c[1] * c[1] - 4 * c[2] * c[0];
        if (!(disc > 0)) return 0;
        const double q = -0.5 * (c[1] + std::copysign(std::sqrt(disc), c[1]));
        double x0 = q / c[2], x1 = q != 0 ? c[0] / q : x0;
        if (x0 > x1) std::swap(x0, x1);
        if (x0 > lo && x0 < hi && found < maxRoots) roots[found++] = x0;
        if (x1 > lo && x1 < hi && x1 > x0 && found < maxRoots) roots[found++] = x1;
        return found;
    }
    double dp[kMaxCoefficients];
    for (int i = 1; i < n; ++i) dp[i - 1] = c[i] * static_cast<double>(i);
    double knots[kMaxCoefficients + 1];
    knots[0] = lo;
    const int inner = polynomialRoots(dp, n - 1, lo, hi, knots + 1);
    knots[inner + 1] = hi;
    double fa = evaluate(c, n, lo);
    for (int i = 0; i <= inner && found < maxRoots; ++i) {
        const double a = knots[i], b = knots[i + 1];
        const double fb = evaluate(c, n, b);
        if ((fa < 0) != (fb < 0) && fb != 0) roots[found++] = bracketedRoot(c, n, dp, a, b, fa);
        fa = fb;
    }
    return found;
}

std::vector<double> polynomialRoots(const std::vector<double>& coefficients, double lo, double hi) {
    double roots[kMaxCoefficients];
    const int n = polynomialRoots(coefficients.data(), static_cast<int>(coefficients.size()), lo, hi, roots);
    return {roots, roots + n};
}

}  // namespace isolab::raytracer
