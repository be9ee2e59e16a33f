// Ray/box (course notes 3.3.8): the slab method (Kay and Kajiya), remembering which slab gave the
// entry and exit so the normal is that face's.
#include <cmath>

#include "Primitives.h"

namespace isolab::raytracer {

Box::Box(const Point3& min, const Point3& max) : m_min(min), m_max(max) {
    ISOLAB_CHECK(min.x < max.x && min.y < max.y && min.z < max.z);
}

bool Box::contains(const Point3& p) const {
    return p.x >= m_min.x && p.x <= m_max.x && p.y >= m_min.y && p.y <= m_max.y && p.z >= m_min.z && p.z <= m_max.z;
}

template <class Out>
void Box::crossings(const Ray& ray, double tMin, Out& out) const {
    double t0 = -kInfinity, t1 = kInfinity;
    int axis0 = -1, axis1 = -1;
    for (int i = 0; i < 3; ++i) {
        const double d = ray.direction[i], o = ray.origin[i];
        if (d == 0) {  // parallel to this slab: inside it or never
            if (o < m_min[i] || o > m_max[i]) return;
            continue;
        }
        double a = (m_min[i] - o) / d, b = (m_max[i] - o) / d;
        if (a > b) std::swap(a, b);
        if (a > t0) { t0 = a; axis0 = i; }
        if (b < t1) { t1 = b; axis1 = i; }
        if (t0 > t1) return;
    }
    auto faceNormal = [&](int axis, double t) {
        Normal3 n;
        const double p = ray.at(t)[axis];
        const double s = std::abs(p - m_max[axis]) < std::abs(p - m_min[axis]) ? 1.0 : -1.0;
        if (axis == 0) n.x = s; else if (axis == 1) n.y = s; else n.z = s;
        return n;
    };
    if (axis0 >= 0) addCrossing(out, t0, tMin, ray.tMax, faceNormal(axis0, t0), true);
    if (axis1 >= 0 && t1 > t0) addCrossing(out, t1, tMin, ray.tMax, faceNormal(axis1, t1), false);
}

template void Box::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Box::crossings(const Ray&, double, FirstCrossing&) const;
template void Box::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
