// Ray/sphere (course notes 3.3.1): |O + tD|² = r², a quadratic in t.
#include "Primitives.h"

namespace isolab::raytracer {

Sphere::Sphere(double radius) : m_radius(radius) { ISOLAB_CHECK(radius > 0); }

Aabb Sphere::bounds() const { return {{-m_radius, -m_radius, -m_radius}, {m_radius, m_radius, m_radius}}; }

void Sphere::intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const {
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
    addCrossing(out, t0, tMin, ray.tMax, Normal3(ray.at(t0).fromOrigin() / m_radius), true);
    if (h > 0) addCrossing(out, t1, tMin, ray.tMax, Normal3(ray.at(t1).fromOrigin() / m_radius), false);
}

}  // namespace isolab::raytracer
