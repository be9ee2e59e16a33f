// Ray/sphere (course notes 3.3.1): |O + tD|² = r², a quadratic in t.
#include <type_traits>

#include "Primitives.h"

namespace isolab::raytracer {

Sphere::Sphere(double radius) : m_radius(radius) { ISOLAB_CHECK(radius > 0); }

Aabb Sphere::bounds() const { return {{-m_radius, -m_radius, -m_radius}, {m_radius, m_radius, m_radius}}; }

template <class Out>
void Sphere::crossings(const Ray& ray, double tMin, Out& out) const {
    const Vector3 o = ray.origin.fromOrigin();
    const Vector3& d = ray.direction;
    // Solve about the point of closest approach: the discriminant r² − |O⊥|² is then free of the
    // cancellation that b² − 4ac suffers for distant origins (Haines et al., Ray Tracing Gems ch. 7).
    const double a = dot(d, d);
    const double tc = -dot(o, d) / a;
    const Vector3 perp = o + d * tc;
    const double h2 = m_radius * m_radius - dot(perp, perp);
    if (h2 < 0) return;
    const double h = std::sqrt(h2 / a);
    const double t0 = tc - h, t1 = tc + h;
    if (t0 > tMin && t0 < ray.tMax) {
        out.push_back({t0, Normal3(ray.at(t0).fromOrigin() / m_radius), true, nullptr});
        if constexpr (kFirstOnly<Out>) return;  // the nearest: no second normal
    }
    if (h > 0) addCrossing(out, t1, tMin, ray.tMax, Normal3(ray.at(t1).fromOrigin() / m_radius), false);
}

template void Sphere::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Sphere::crossings(const Ray&, double, FirstCrossing&) const;
template void Sphere::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
