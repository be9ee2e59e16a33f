// Ray/torus (course notes 3.3.4): substituting P = O + sD into (x² + y² + z² + R² − r²)² = 4R²(x² + y²)
// gives a quartic in s. It is solved on the chord of the bounding sphere, measured from the point of
// closest approach to the centre with a unit direction, so the coefficients stay well scaled; the
// roots are isolated between those of the derivatives and polished (PolynomialRoots.h).
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "PolynomialRoots.h"
#include "Primitives.h"

namespace isolab::raytracer {

Torus::Torus(double majorRadius, double minorRadius) : m_major(majorRadius), m_minor(minorRadius) {
    ISOLAB_CHECK(majorRadius > 0 && minorRadius > 0);
}

Aabb Torus::bounds() const {
    const double e = m_major + m_minor;
    return {{-e, -e, -m_minor}, {e, e, m_minor}};
}

bool Torus::contains(const Point3& p) const {
    const double rho = std::hypot(p.x, p.y) - m_major;
    return rho * rho + p.z * p.z <= m_minor * m_minor;
}

Normal3 Torus::normalAt(const Point3& p) const {
    // The direction from the nearest point of the core circle (radius R in z = 0) to p.
    const double rho = std::hypot(p.x, p.y);
    const double sx = rho > 0 ? p.x / rho : 1, sy = rho > 0 ? p.y / rho : 0;
    return geom::normalized(Normal3{p.x - m_major * sx, p.y - m_major * sy, p.z});
}

template <class Out>
void Torus::crossings(const Ray& ray, double tMin, Out& out) const {
    const double len = length(ray.direction);
    if (len == 0) return;
    const Vector3 d = ray.direction / len;
    const double tc = -dot(ray.origin.fromOrigin(), d);  // in units of length
    const Vector3 o = ray.origin.fromOrigin() + d * tc;
    const double bound = m_major + m_minor;
    const double h2 = bound * bound - dot(o, o);
    if (h2 <= 0) return;
    const double h = std::sqrt(h2) * (1 + 1e-9) + 1e-12 * bound;
    // Cheap rejections before the quartic: the search interval [lo, hi] (s from the closest point)
    // is the bounding sphere's chord clipped to the slab |z| <= r and to (tMin, tMax).
    double lo = -h, hi = h;
    const double slab = m_minor * (1 + 1e-9) + 1e-12 * bound;
    if (d.z != 0) {
        double z0 = (-slab - o.z) / d.z, z1 = (slab - o.z) / d.z;
        if (z0 > z1) std::swap(z0, z1);
        lo = std::max(lo, z0);
        hi = std::min(hi, z1);
    } else if (std::abs(o.z) > slab) {
        return;
    }
    lo = std::max(lo, tMin * len - tc);
    if (ray.tMax < kInfinity) hi = std::min(hi, ray.tMax * len - tc);
    if (!(lo < hi)) return;
    // Within the slab the torus lies in the ring R − r <= ρ <= R + r about the axis; ρ² along the
    // chord is convex in s, so the chord misses the ring when both ends are inside the hole, or when
    // its point nearest the axis is outside the ring.
    auto rho2 = [&](double s) { return (o.x + s * d.x) * (o.x + s * d.x) + (o.y + s * d.y) * (o.y + s * d.y); };
    const double inner = std::max(0.0, m_major - slab), outer = m_major + slab;
    if (std::max(rho2(lo), rho2(hi)) < inner * inner) return;
    const double dxy = d.x * d.x + d.y * d.y;
    if (dxy > 0 && rho2(std::clamp(-(o.x * d.x + o.y * d.y) / dxy, lo, hi)) > outer * outer) return;
    const double R2 = m_major * m_major;
    const double k = dot(o, d);
    const double g = dot(o, o) + R2 - m_minor * m_minor;
    const double c[5]{g * g - 4 * R2 * (o.x * o.x + o.y * o.y),
                                4 * k * g - 8 * R2 * (o.x * d.x + o.y * d.y),
                                4 * k * k + 2 * g - 4 * R2 * dxy,
                                4 * k,
                                1};
    // The quartic is negative inside the solid: its sign at lo says whether the first root enters.
    const bool startsInside = evaluatePolynomial(c, 5, lo) < 0;
    double roots[4];
    const int count = polynomialRoots(c, 5, lo, hi, roots, kFirstOnly<Out> ? 1 : 4);
    for (int i = 0; i < count; ++i) {
        const double t = (tc + roots[i]) / len;
        if (!(t > tMin && t < ray.tMax)) continue;
        out.push_back({t, normalAt(ray.at(t)), (i % 2 == 0) != startsInside, nullptr});
    }
}

template void Torus::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Torus::crossings(const Ray&, double, FirstCrossing&) const;
template void Torus::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
