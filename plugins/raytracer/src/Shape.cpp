// Shape, Aabb and Transformed: the placement of a primitive by transforming the ray (course notes 3.4).
#include "Shape.h"

#include <algorithm>
#include <cmath>

namespace isolab::raytracer {

bool Aabb::finite() const {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(min[i]) || !std::isfinite(max[i])) return false;
    return true;
}

void Aabb::extend(const Point3& p) {
    for (int i = 0; i < 3; ++i) {
        min[i] = std::min(min[i], p[i]);
        max[i] = std::max(max[i], p[i]);
    }
}

void Aabb::extend(const Aabb& b) {
    if (b.empty()) return;
    extend(b.min);
    extend(b.max);
}

double Aabb::surfaceArea() const {
    if (empty()) return 0;
    const Vector3 d = max - min;
    return 2 * (d.x * d.y + d.y * d.z + d.z * d.x);
}

Aabb Aabb::transformed(const Transform& t) const {
    if (empty()) return {};
    if (!finite()) return infinite();
    Aabb out;
    for (int i = 0; i < 8; ++i) out.extend(t(Point3{(i & 1) ? max.x : min.x, (i & 2) ? max.y : min.y, (i & 4) ? max.z : min.z}));
    return out;
}

bool Aabb::clip(const Point3& origin, const Vector3& inv, double tMin, double tMax, double& t0, double& t1) const {
    t0 = tMin;
    t1 = tMax;
    for (int i = 0; i < 3; ++i) {
        double a = (min[i] - origin[i]) * inv[i];
        double b = (max[i] - origin[i]) * inv[i];
        if (std::isnan(a) || std::isnan(b)) {  // 0 * inf: the ray lies in a slab plane
            if (origin[i] < min[i] || origin[i] > max[i]) return false;
            continue;
        }
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1) return false;
    }
    return true;
}

namespace {

struct ScratchPool {
    std::vector<std::unique_ptr<std::vector<Crossing>>> lists;
    std::size_t used = 0;
};

thread_local ScratchPool t_scratch;

}  // namespace

ScratchCrossings::ScratchCrossings() {
    ScratchPool& pool = t_scratch;
    if (pool.used == pool.lists.size()) pool.lists.push_back(std::make_unique<std::vector<Crossing>>());
    m_list = pool.lists[pool.used++].get();
    m_list->clear();
}

ScratchCrossings::~ScratchCrossings() { --t_scratch.used; }

std::optional<Crossing> Shape::intersectFirst(const Ray& ray, double tMin) const {
    ScratchCrossings scratch;
    std::vector<Crossing>& all = *scratch;
    intersectAll(ray, tMin, all);
    if (all.empty()) return std::nullopt;
    return all.front();
}

Transformed::Transformed(ShapePtr shape, const Transform& parentFromObject, const Material* material)
    : m_shape(std::move(shape)), m_parentFromObject(parentFromObject), m_objectFromParent(parentFromObject.inverse()),
      m_material(material), m_bounds(m_shape->bounds().transformed(parentFromObject)) {
    const geom::Matrix4& m = m_objectFromParent.matrix();
    m_affine = m_objectFromParent.isAffine();
    m_translation = m_affine;
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col)
            if (m(r, col) != (r == col ? 1.0 : 0.0)) m_translation = false;
    m_offset = {m(0, 3), m(1, 3), m(2, 3)};
}

Ray Transformed::toObject(const Ray& ray) const {
    // The same arithmetic as Transform's operators, less the terms that are exactly 0 or 1.
    if (m_translation) return {ray.origin + m_offset, ray.direction, ray.tMax};
    if (!m_affine) return m_objectFromParent(ray);
    const geom::Matrix4& m = m_objectFromParent.matrix();
    const Point3& p = ray.origin;
    const Vector3& v = ray.direction;
    return {Point3{m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2) * p.z + m(0, 3), m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2) * p.z + m(1, 3),
                   m(2, 0) * p.x + m(2, 1) * p.y + m(2, 2) * p.z + m(2, 3)},
            Vector3{m(0, 0) * v.x + m(0, 1) * v.y + m(0, 2) * v.z, m(1, 0) * v.x + m(1, 1) * v.y + m(1, 2) * v.z,
                    m(2, 0) * v.x + m(2, 1) * v.y + m(2, 2) * v.z},
            ray.tMax};
}

Crossing Transformed::toParent(Crossing c) const {
    // A translation keeps the shape's unit normal as it is.
    c.normal = m_translation ? c.normal : geom::normalized(m_parentFromObject(c.normal));
    if (!c.material) c.material = m_material;
    return c;
}

void Transformed::intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const {
    const std::size_t first = out.size();
    m_shape->intersectAll(toObject(ray), tMin, out);
    for (std::size_t i = first; i < out.size(); ++i) out[i] = toParent(out[i]);
}

std::optional<Crossing> Transformed::intersectFirst(const Ray& ray, double tMin) const {
    auto c = m_shape->intersectFirst(toObject(ray), tMin);
    if (!c) return std::nullopt;
    return toParent(*c);
}

void Transformed::collectMaterials(std::vector<const Material*>& out) const {
    if (m_material) out.push_back(m_material);
    m_shape->collectMaterials(out);
}

int solveQuadratic(double a, double b, double c, double& t0, double& t1) {
    if (a == 0) {
        if (b == 0) return 0;
        t0 = t1 = -c / b;
        return 1;
    }
    const double disc = b * b - 4 * a * c;
    if (disc < 0) return 0;
    // q = -(b + sign(b) sqrt(disc)) / 2 avoids cancellation (Numerical Recipes 5.6).
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    t0 = q / a;
    t1 = q != 0 ? c / q : t0;
    if (t0 > t1) std::swap(t0, t1);
    return 2;
}

}  // namespace isolab::raytracer
