// Root isolation by derivative recursion plus safeguarded Newton (see PolynomialRoots.h).
#include "PolynomialRoots.h"

#include <algorithm>
#include <cmath>

namespace isolab::raytracer {

double evaluatePolynomial(const std::vector<double>& c, double x) {
    double v = 0;
    for (std::size_t i = c.size(); i-- > 0;) v = v * x + c[i];
    return v;
}

namespace {

std::vector<double> derivative(const std::vector<double>& c) {
    std::vector<double> d;
    for (std::size_t i = 1; i < c.size(); ++i) d.push_back(c[i] * static_cast<double>(i));
    return d;
}

/// The root of p in [a, b] where p(a), p(b) have opposite signs: Newton steps kept inside the
/// shrinking bracket, bisection when a step leaves it.
double bracketedRoot(const std::vector<double>& p, const std::vector<double>& dp, double a, double b, double fa) {
    double x = 0.5 * (a + b);
    for (int i = 0; i < 100; ++i) {
        const double fx = evaluatePolynomial(p, x);
        if (fx == 0) return x;
        if ((fx < 0) == (fa < 0)) { a = x; fa = fx; } else b = x;
        const double dfx = evaluatePolynomial(dp, x);
        double next = dfx != 0 ? x - fx / dfx : 0.5 * (a + b);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (std::abs(next - x) <= 1e-15 * std::max(1.0, std::abs(x)) || b - a <= 1e-15 * std::max(1.0, std::abs(x))) return next;
        x = next;
    }
    return x;
}

}  // namespace

std::vector<double> polynomialRoots(const std::vector<double>& coefficients, double lo, double hi) {
    std::vector<double> c = coefficients;
    while (!c.empty() && c.back() == 0) c.pop_back();
    std::vector<double> roots;
    if (c.size() < 2 || !(lo < hi)) return roots;
    if (c.size() == 2) {
        const double x = -c[0] / c[1];
        if (x > lo && x < hi) roots.push_back(x);
        return roots;
    }
    const std::vector<double> dp = derivative(c);
    std::vector<double> knots{lo};
    for (double x : polynomialRoots(dp, lo, hi)) knots.push_back(x);
    knots.push_back(hi);
    for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
        const double a = knots[i], b = knots[i + 1];
        const double fa = evaluatePolynomial(c, a), fb = evaluatePolynomial(c, b);
        if ((fa < 0) != (fb < 0) && fb != 0) roots.push_back(bracketedRoot(c, dp, a, b, fa));
    }
    return roots;
}

}  // namespace isolab::raytracer
