// Ray/cylinder (course notes 3.3.2). The tube x² + y² = r² is a quadratic in t whose leading
// coefficient Dx² + Dy² vanishes for rays parallel to the axis; the closed cylinder is the tube's
// t-interval intersected with the slab 0 <= z <= h (the cap trick), so caps need no disc tests.
#include <algorithm>
#include <cmath>

#include "Primitives.h"

namespace isolab::raytracer {

namespace {

/// The t-interval inside the infinite tube; false when the ray misses it.
bool tubeInterval(const Ray& ray, double radius, double& t0, double& t1) {
    const double ox = ray.origin.x, oy = ray.origin.y, dx = ray.direction.x, dy = ray.direction.y;
    const double a = dx * dx + dy * dy;
    const double c = ox * ox + oy * oy - radius * radius;
    if (a == 0) {  // parallel to the axis: inside for every t, or never
        if (c > 0) return false;
        t0 = -kInfinity;
        t1 = kInfinity;
        return true;
    }
    return solveQuadratic(a, 2 * (ox * dx + oy * dy), c, t0, t1) == 2;
}

Normal3 tubeNormal(const Point3& p, double radius) { return Normal3{p.x / radius, p.y / radius, 0}; }

}  // namespace

Cylinder::Cylinder(double radius, double height, Kind kind) : m_radius(radius), m_height(height), m_kind(kind) {
    ISOLAB_CHECK(radius > 0 && (kind == Kind::Infinite || height > 0));
}

Aabb Cylinder::bounds() const {
    if (m_kind == Kind::Infinite) return Aabb::infinite();
    return {{-m_radius, -m_radius, 0}, {m_radius, m_radius, m_height}};
}

bool Cylinder::contains(const Point3& p) const {
    if (m_kind == Kind::Open) return false;
    const bool inTube = p.x * p.x + p.y * p.y <= m_radius * m_radius;
    return m_kind == Kind::Infinite ? inTube : inTube && p.z >= 0 && p.z <= m_height;
}

template <class Out>
void Cylinder::crossings(const Ray& ray, double tMin, Out& out) const {
    double t0 = 0, t1 = 0;
    if (!tubeInterval(ray, m_radius, t0, t1)) return;
    if (m_kind == Kind::Infinite) {
        if (std::isfinite(t0)) {
            addCrossing(out, t0, tMin, ray.tMax, tubeNormal(ray.at(t0), m_radius), true);
            if (t1 > t0) addCrossing(out, t1, tMin, ray.tMax, tubeNormal(ray.at(t1), m_radius), false);
        }
        return;
    }
    if (m_kind == Kind::Open) {
        if (!std::isfinite(t0)) return;  // along the axis inside the tube: never meets the wall
        for (double t : {t0, t1}) {
            if (t == t1 && t1 == t0) break;
            const Point3 p = ray.at(t);
            if (p.z < 0 || p.z > m_height) continue;
            const Normal3 n = tubeNormal(p, m_radius);
            addCrossing(out, t, tMin, ray.tMax, n, dot(n, ray.direction) < 0);
        }
        return;
    }
    // Closed: intersect with the slab interval.
    double s0 = -kInfinity, s1 = kInfinity;
    Normal3 n0 = tubeNormal(ray.at(t0), m_radius), n1 = tubeNormal(ray.at(t1), m_radius);
    if (ray.direction.z == 0) {
        if (ray.origin.z < 0 || ray.origin.z > m_height) return;
    } else {
        s0 = -ray.origin.z / ray.direction.z;
        s1 = (m_height - ray.origin.z) / ray.direction.z;
        Normal3 c0{0, 0, -1}, c1{0, 0, 1};
        if (s0 > s1) {
            std::swap(s0, s1);
            std::swap(c0, c1);
        }
        if (s0 > t0) { t0 = s0; n0 = c0; }
        if (s1 < t1) { t1 = s1; n1 = c1; }
    }
    if (t0 > t1) return;
    addCrossing(out, t0, tMin, ray.tMax, n0, true);
    if (t1 > t0) addCrossing(out, t1, tMin, ray.tMax, n1, false);
}

template void Cylinder::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Cylinder::crossings(const Ray&, double, FirstCrossing&) const;
template void Cylinder::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
