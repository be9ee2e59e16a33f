// Ray/polygon (course notes 3.3.6): intersect the plane, then the odd/even crossing-number test in
// the projection that drops the coordinate of the normal's largest component (the least distorting).
#include <cmath>

#include "Primitives.h"

namespace isolab::raytracer {

Polygon::Polygon(std::vector<Point3> vertices) : m_vertices(std::move(vertices)) {
    ISOLAB_CHECK(m_vertices.size() >= 3);
    // Newell's normal: robust for non-convex and nearly collinear vertex runs.
    Vector3 n;
    for (std::size_t i = 0; i < m_vertices.size(); ++i) {
        const Point3& a = m_vertices[i];
        const Point3& b = m_vertices[(i + 1) % m_vertices.size()];
        n += Vector3{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
    }
    ISOLAB_CHECK(length(n) > 0);
    n = normalized(n);
    m_normal = Normal3(n);
    m_distance = dot(n, m_vertices[0].fromOrigin());
    int drop = 0;
    if (std::abs(n.y) > std::abs(n[drop])) drop = 1;
    if (std::abs(n.z) > std::abs(n[drop])) drop = 2;
    m_u = (drop + 1) % 3;
    m_v = (drop + 2) % 3;
    for (const auto& p : m_vertices) m_bounds.extend(p);
}

template <class Out>
void Polygon::crossings(const Ray& ray, double tMin, Out& out) const {
    const double nd = dot(m_normal, ray.direction);
    if (nd == 0) return;
    const double t = (m_distance - dot(m_normal, ray.origin.fromOrigin())) / nd;
    if (!(t > tMin && t < ray.tMax)) return;
    const Point3 p = ray.at(t);
    const double pu = p[m_u], pv = p[m_v];
    bool inside = false;
    for (std::size_t i = 0, j = m_vertices.size() - 1; i < m_vertices.size(); j = i++) {
        const double ui = m_vertices[i][m_u], vi = m_vertices[i][m_v];
        const double uj = m_vertices[j][m_u], vj = m_vertices[j][m_v];
        // Half-open rule on v so a vertex on the test ray is counted once.
        if ((vi > pv) != (vj > pv) && pu < ui + (pv - vi) * (uj - ui) / (vj - vi)) inside = !inside;
    }
    if (inside) out.push_back({t, m_normal, nd < 0, nullptr});
}

template void Polygon::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Polygon::crossings(const Ray&, double, FirstCrossing&) const;
template void Polygon::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
