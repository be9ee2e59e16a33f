// Ray/quadric (course notes 3.6): the general second-degree surface is a quadratic in t; the normal
// is its gradient. Crossings are entering where the gradient opposes the ray (the solid is Q <= 0).
#include "Primitives.h"

namespace isolab::raytracer {

Quadric::Quadric(const std::array<double, 10>& coefficients) : m_c(coefficients) {}

double Quadric::value(const Point3& p) const {
    const auto& c = m_c;
    return c[0] * p.x * p.x + c[1] * p.y * p.y + c[2] * p.z * p.z + c[3] * p.x * p.y + c[4] * p.x * p.z + c[5] * p.y * p.z +
           c[6] * p.x + c[7] * p.y + c[8] * p.z + c[9];
}

Normal3 Quadric::gradient(const Point3& p) const {
    const auto& c = m_c;
    return {2 * c[0] * p.x + c[3] * p.y + c[4] * p.z + c[6], 2 * c[1] * p.y + c[3] * p.x + c[5] * p.z + c[7],
            2 * c[2] * p.z + c[4] * p.x + c[5] * p.y + c[8]};
}

template <class Out>
void Quadric::crossings(const Ray& ray, double tMin, Out& out) const {
    const auto& c = m_c;
    const Point3& o = ray.origin;
    const Vector3& d = ray.direction;
    const double a = c[0] * d.x * d.x + c[1] * d.y * d.y + c[2] * d.z * d.z + c[3] * d.x * d.y + c[4] * d.x * d.z + c[5] * d.y * d.z;
    const double b = 2 * (c[0] * o.x * d.x + c[1] * o.y * d.y + c[2] * o.z * d.z) + c[3] * (o.x * d.y + o.y * d.x) +
                     c[4] * (o.x * d.z + o.z * d.x) + c[5] * (o.y * d.z + o.z * d.y) + c[6] * d.x + c[7] * d.y + c[8] * d.z;
    double t0 = 0, t1 = 0;
    const int n = solveQuadratic(a, b, value(o), t0, t1);
    for (int i = 0; i < n; ++i) {
        const double t = i == 0 ? t0 : t1;
        if (i == 1 && t1 == t0) break;
        const Normal3 nrm = geom::normalized(gradient(ray.at(t)));
        addCrossing(out, t, tMin, ray.tMax, nrm, dot(nrm, d) < 0);
    }
}

template void Quadric::crossings(const Ray&, double, std::vector<Crossing>&) const;
template void Quadric::crossings(const Ray&, double, FirstCrossing&) const;
template void Quadric::crossings(const Ray&, double, AnyCrossing&) const;

}  // namespace isolab::raytracer
