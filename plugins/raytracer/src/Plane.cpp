// Ray/plane (course notes 3.3.5): t = (d − N·O) / (N·D); the half-space N·P <= d is the solid.
#include "Primitives.h"

namespace isolab::raytracer {

Plane::Plane(const Vector3& normal, double distance) {
    const double len = length(normal);
    ISOLAB_CHECK(len > 0);
    m_normal = Normal3(normal / len);
    m_distance = distance / len;
}

template <class Out>
void Plane::crossings(const Ray& ray, double tMin, Out& out) const {
    const double nd = dot(m_normal, ray.direction);
    if (nd == 0) return;  // parallel: inside or outside for the whole ray (contains())
    const double t = (m_distance - dot(m_normal, ray.origin.fromOrigin())) / nd;
    addCrossing(out, t, tMin, ray.tMax, m_normal, nd < 0);
}

template void Plane::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Plane::crossings(const Ray&, double, FirstCrossing&) const;
template void Plane::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
