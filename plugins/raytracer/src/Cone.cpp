// Ray/cone (course notes 3.3.3): the lateral surface x² + y² = (r0 + k z)², k = (r1 − r0)/h, is a
// quadratic in t; both nappes solve it, so hits outside 0 <= z <= h are dropped. A closed cone adds
// its two cap discs explicitly; the crossings are then sorted and alternate entering/leaving.
#include <algorithm>
#include <cmath>

#include "Primitives.h"

namespace isolab::raytracer {

Cone::Cone(double bottomRadius, double topRadius, double height, bool closed)
    : m_r0(bottomRadius), m_r1(topRadius), m_height(height), m_slope((topRadius - bottomRadius) / height), m_closed(closed) {
    ISOLAB_CHECK(height > 0 && bottomRadius >= 0 && topRadius >= 0 && bottomRadius + topRadius > 0);
}

Aabb Cone::bounds() const {
    const double r = std::max(m_r0, m_r1);
    return {{-r, -r, 0}, {r, r, m_height}};
}

bool Cone::contains(const Point3& p) const {
    if (!m_closed || p.z < 0 || p.z > m_height) return false;
    const double r = m_r0 + m_slope * p.z;
    return p.x * p.x + p.y * p.y <= r * r;
}

template <class Out>
void Cone::crossings(const Ray& ray, double tMin, Out& out) const {
    const Vector3 o = ray.origin.fromOrigin(), d = ray.direction;
    const double k = m_slope;
    const double ro = m_r0 + k * o.z;  // radius at the origin's height
    const double a = d.x * d.x + d.y * d.y - k * k * d.z * d.z;
    const double b = 2 * (o.x * d.x + o.y * d.y - k * ro * d.z);
    const double c = o.x * o.x + o.y * o.y - ro * ro;
    Crossing found[4];
    int count = 0;
    double t0 = 0, t1 = 0;
    const int roots = solveQuadratic(a, b, c, t0, t1);
    for (int i = 0; i < roots; ++i) {
        const double t = i == 0 ? t0 : t1;
        if (i == 1 && t1 == t0) break;
        const Point3 p = ray.at(t);
        if (p.z < 0 || p.z > m_height) continue;
        const double r = m_r0 + k * p.z;
        const Normal3 n = geom::normalized(Normal3{p.x, p.y, -k * r});  // gradient of x² + y² − (r0 + kz)²
        found[count++] = {t, n, dot(n, d) < 0, nullptr};
    }
    if (m_closed && d.z != 0) {
        for (int cap = 0; cap < 2; ++cap) {
            const double z = cap == 0 ? 0.0 : m_height, r = cap == 0 ? m_r0 : m_r1;
            if (r <= 0) continue;
            const double t = (z - o.z) / d.z;
            const Point3 p = ray.at(t);
            if (p.x * p.x + p.y * p.y > r * r) continue;
            const Normal3 n{0, 0, cap == 0 ? -1.0 : 1.0};
            found[count++] = {t, n, dot(n, d) < 0, nullptr};
        }
    }
    for (int i = 1; i < count; ++i)  // insertion sort of at most 4
        for (int j = i; j > 0 && found[j].t < found[j - 1].t; --j) std::swap(found[j], found[j - 1]);
    if (m_closed) {
        // A ray through the rim hits a cap and the side at the same t: keep the solid's alternation.
        int kept = 0;
        for (int i = 0; i < count; ++i)
            if (kept == 0 || found[i].entering != found[kept - 1].entering) found[kept++] = found[i];
        count = kept;
    }
    for (int i = 0; i < count; ++i) addCrossing(out, found[i].t, tMin, ray.tMax, found[i].normal, found[i].entering);
}

template void Cone::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Cone::crossings(const Ray&, double, FirstCrossing&) const;
template void Cone::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
