// Ray casting against the model's elements through the ray tracer's BVH (Visibility.h).
#include "Visibility.h"

#include <algorithm>
#include <cmath>

namespace isolab::radiosity {

namespace {

std::vector<Triangle> elementTriangles(const Model& model) {
    std::vector<Triangle> out;
    out.reserve(model.size());
    for (std::size_t e = 0; e < model.size(); ++e) out.push_back(model.triangle(e));
    return out;
}

}  // namespace

Visibility::Visibility(const Model& model) { build(elementTriangles(model)); }
Visibility::Visibility(const std::vector<Triangle>& triangles) { build(triangles); }

void Visibility::build(const std::vector<Triangle>& triangles) {
    std::vector<raytracer::Aabb> boxes;
    boxes.reserve(triangles.size());
    raytracer::Aabb all;
    for (const Triangle& t : triangles) {
        raytracer::Aabb box;
        box.extend(t.a);
        box.extend(t.b);
        box.extend(t.c);
        all.extend(box);
        boxes.push_back(box);
    }
    m_sceneSize = all.empty() ? 0 : distance(all.min, all.max);
    if (triangles.empty()) return;
    m_bvh.build(boxes, 4);
    m_triangles.reserve(triangles.size());
    for (std::uint32_t i : m_bvh.primitives()) {
        const Triangle& t = triangles[i];
        m_triangles.push_back({t.a, t.b - t.a, t.c - t.a, i});
    }
}

template <bool kAnyHit>
bool Visibility::cast(const geom::Ray& ray, double tMin, double& tMax, Hit* hit) const {
    bool found = false;
    m_bvh.traverseLeafOrder(ray, tMin, tMax, [&](std::uint32_t i, double& tFar) {
        // Moller-Trumbore, both sides.
        const Tri& tri = m_triangles[i];
        const Vector3 p = cross(ray.direction, tri.e2);
        const double det = dot(tri.e1, p);
        if (det == 0) return true;
        const double invDet = 1 / det;
        const Vector3 s = ray.origin - tri.a;
        const double u = dot(s, p) * invDet;
        if (u < 0 || u > 1) return true;
        const Vector3 q = cross(s, tri.e1);
        const double v = dot(ray.direction, q) * invDet;
        if (v < 0 || u + v > 1) return true;
        const double t = dot(tri.e2, q) * invDet;
        if (!(t > tMin && t < tFar)) return true;
        found = true;
        if constexpr (kAnyHit) return false;
        tFar = t;
        *hit = {tri.index, t, u, v};
        return true;
    });
    return found;
}

std::optional<Visibility::Hit> Visibility::intersect(const geom::Ray& ray, double tMin) const {
    if (m_triangles.empty()) return std::nullopt;
    Hit hit;
    double tMax = ray.tMax;
    if (!cast<false>(ray, tMin, tMax, &hit)) return std::nullopt;
    return hit;
}

bool Visibility::visible(const Point3& from, const Point3& to) const {
    if (m_triangles.empty()) return true;
    const Vector3 d = to - from;
    const double len = length(d);
    if (!(len > 0)) return true;
    const double eps = 1e-6 + 1e-7 * m_sceneSize / len;
    if (eps >= 0.5) return true;
    geom::Ray ray{from, d, 1 - eps};
    double tMax = 1 - eps;
    return !cast<true>(ray, eps, tMax, nullptr);
}

}  // namespace isolab::radiosity
