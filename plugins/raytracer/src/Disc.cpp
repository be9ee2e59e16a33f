// Ray/disc: the plane z = 0, then the radius test (the cap of 3.3.2 on its own).
#include "Primitives.h"

namespace isolab::raytracer {

Disc::Disc(double radius, double holeRadius) : m_radius(radius), m_holeRadius(holeRadius) {
    ISOLAB_CHECK(radius > 0 && holeRadius >= 0 && holeRadius < radius);
}

Aabb Disc::bounds() const { return {{-m_radius, -m_radius, 0}, {m_radius, m_radius, 0}}; }

template <class Out>
void Disc::crossings(const Ray& ray, double tMin, Out& out) const {
    if (ray.direction.z == 0) return;
    const double t = -ray.origin.z / ray.direction.z;
    if (!(t > tMin && t < ray.tMax)) return;
    const Point3 p = ray.at(t);
    const double r2 = p.x * p.x + p.y * p.y;
    if (r2 > m_radius * m_radius || r2 < m_holeRadius * m_holeRadius) return;
    out.push_back({t, Normal3{0, 0, 1}, ray.direction.z < 0, nullptr});
}

template void Disc::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Disc::crossings(const Ray&, double, FirstCrossing&) const;
template void Disc::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
