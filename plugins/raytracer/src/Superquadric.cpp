// Ray/superquadric (course notes 3.6, Barr 1981). No closed form: the ray is clipped to the bounding
// box and the degree-1 inside-outside function g(t) = radial(O + tD) is searched for g = 1. For
// exponents <= 2, radial() is a norm, hence convex along any line: golden-section search finds its
// minimum, and one bisection on each monotone side gives the entry and exit exactly, with no missed
// thin slivers near silhouettes. Pinched shapes (exponents > 2) are sampled and bisected.
#include <algorithm>
#include <cmath>

#include "Primitives.h"

namespace isolab::raytracer {

Superquadric::Superquadric(const Vector3& radii, double northSouthExponent, double eastWestExponent)
    : m_radii(radii), m_n(northSouthExponent), m_e(eastWestExponent) {
    ISOLAB_CHECK(radii.x > 0 && radii.y > 0 && radii.z > 0 && m_n > 0 && m_e > 0);
}

Aabb Superquadric::bounds() const { return {Point3{} - m_radii, Point3{} + m_radii}; }

double Superquadric::radial(const Point3& p) const {
    const double u = std::pow(std::abs(p.x / m_radii.x), 2 / m_e) + std::pow(std::abs(p.y / m_radii.y), 2 / m_e);
    return std::pow(std::pow(u, m_e / m_n) + std::pow(std::abs(p.z / m_radii.z), 2 / m_n), m_n / 2);
}

Normal3 Superquadric::normalAt(const Point3& p) const {
    const double ax = std::abs(p.x / m_radii.x), ay = std::abs(p.y / m_radii.y), az = std::abs(p.z / m_radii.z);
    const double u = std::pow(ax, 2 / m_e) + std::pow(ay, 2 / m_e);
    const double w = u > 0 ? std::pow(u, m_e / m_n - 1) : 0;
    auto term = [](double a, double exponent) { return a > 0 ? std::pow(a, exponent) : 0.0; };
    Normal3 n{std::copysign(w * term(ax, 2 / m_e - 1) / m_radii.x, p.x), std::copysign(w * term(ay, 2 / m_e - 1) / m_radii.y, p.y),
              std::copysign(term(az, 2 / m_n - 1) / m_radii.z, p.z)};
    if (std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && length(n) > 0) return geom::normalized(n);
    // Singular exponent at an axis: central differences of the radial function.
    const double h = 1e-7 * (m_radii.x + m_radii.y + m_radii.z);
    Normal3 fd{radial(p + Vector3{h, 0, 0}) - radial(p - Vector3{h, 0, 0}), radial(p + Vector3{0, h, 0}) - radial(p - Vector3{0, h, 0}),
               radial(p + Vector3{0, 0, h}) - radial(p - Vector3{0, 0, h})};
    return geom::normalized(fd);
}

template <class Out>
void Superquadric::crossings(const Ray& ray, double tMin, Out& out) const {
    const Vector3 inv{1 / ray.direction.x, 1 / ray.direction.y, 1 / ray.direction.z};
    double ta = 0, tb = 0;
    Aabb box = bounds();
    box.min -= m_radii * 1e-9;
    box.max += m_radii * 1e-9;
    if (!box.clip(ray.origin, inv, -kInfinity, kInfinity, ta, tb)) return;
    auto g = [&](double t) { return radial(ray.at(t)) - 1; };
    auto bisect = [&](double lo, double hi) {  // g(lo) and g(hi) of opposite sign
        const bool loInside = g(lo) < 0;
        for (int i = 0; i < 100 && hi - lo > 1e-14 * std::max(1.0, std::abs(lo)); ++i) {
            const double mid = 0.5 * (lo + hi);
            if ((g(mid) < 0) == loInside) lo = mid; else hi = mid;
        }
        return 0.5 * (lo + hi);
    };
    std::vector<double> roots;
    if (m_n <= 2 && m_e <= 2) {
        constexpr double kGolden = 0.6180339887498949;
        double a = ta, b = tb;
        double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a);
        double f1 = g(x1), f2 = g(x2);
        for (int i = 0; i < 200 && b - a > 1e-13 * (tb - ta); ++i) {
            if (f1 < 0 || f2 < 0) break;  // a point inside is enough to split the line
            if (f1 < f2) { b = x2; x2 = x1; f2 = f1; x1 = b - kGolden * (b - a); f1 = g(x1); }
            else { a = x1; x1 = x2; f1 = f2; x2 = a + kGolden * (b - a); f2 = g(x2); }
        }
        const double tm = f1 < f2 ? x1 : x2;
        if (g(tm) >= 0) return;
        if (g(ta) > 0) roots.push_back(bisect(ta, tm));
        if (g(tb) > 0) roots.push_back(bisect(tm, tb));
    } else {
        constexpr int kSamples = 512;
        double prevT = ta, prevG = g(ta);
        for (int i = 1; i <= kSamples; ++i) {
            const double t = ta + (tb - ta) * i / kSamples;
            const double gt = g(t);
            if ((gt < 0) != (prevG < 0)) roots.push_back(bisect(prevT, t));
            prevT = t;
            prevG = gt;
        }
    }
    for (std::size_t i = 0; i < roots.size(); ++i) {
        const double t = roots[i];
        addCrossing(out, t, tMin, ray.tMax, normalAt(ray.at(t)), i % 2 == 0);
    }
}

template void Superquadric::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Superquadric::crossings(const Ray&, double, FirstCrossing&) const;
template void Superquadric::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
