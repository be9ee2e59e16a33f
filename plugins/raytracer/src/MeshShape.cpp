// Triangle meshes under a SAH BVH (see MeshShape.h).
#include "MeshShape.h"

#include <algorithm>
#include <cmath>

namespace isolab::raytracer {

MeshShape::MeshShape(const geom::TriangleMesh& mesh) {
    auto point = [&](std::uint32_t i) {
        const auto& p = mesh.positions[i];
        return Point3{p[0], p[1], p[2]};
    };
    std::vector<Aabb> boxes;
    std::vector<Triangle> tris;
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
        const auto& t = mesh.triangles[f];
        const Point3 a = point(t[0]), b = point(t[1]), c = point(t[2]);
        const auto& pa = mesh.positions[t[0]];
        const auto& pb = mesh.positions[t[1]];
        const auto& pc = mesh.positions[t[2]];
        tris.push_back({{pa[0], pa[1], pa[2]}, {pb[0], pb[1], pb[2]}, {pc[0], pc[1], pc[2]}, f});
        Aabb box;
        box.extend(a);
        box.extend(b);
        box.extend(c);
        boxes.push_back(box);
        m_bounds.extend(box);
    }
    if (mesh.hasNormals()) {
        m_vertexNormals.reserve(mesh.triangles.size());
        // Corner normals where the mesh has them (creases: cap rims, box edges), else vertex normals.
        for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
            std::array<Normal3, 3> n;
            for (int k = 0; k < 3; ++k) {
                const auto& c = mesh.normalAt(f, k);
                n[static_cast<std::size_t>(k)] = Normal3{c[0], c[1], c[2]};
            }
            m_vertexNormals.push_back(n);
        }
    }
    m_bvh.build(boxes, 4);
    m_triangles.reserve(tris.size());
    for (std::uint32_t i : m_bvh.primitives()) m_triangles.push_back(tris[i]);
}

namespace {

Point3 vertexA(const float* a) { return {a[0], a[1], a[2]}; }
Vector3 edge(const float* from, const float* to) {
    return {static_cast<double>(to[0]) - from[0], static_cast<double>(to[1]) - from[1], static_cast<double>(to[2]) - from[2]};
}

}  // namespace

bool MeshShape::hitTriangle(const Triangle& tri, const Ray& ray, double tMin, double tMax, double& t, double& u, double& v) {
    const Vector3 e1 = edge(tri.a, tri.b), e2 = edge(tri.a, tri.c);
    const Vector3 p = cross(ray.direction, e2);
    const double det = dot(e1, p);
    if (det == 0) return false;
    const double invDet = 1 / det;
    const Vector3 s = ray.origin - vertexA(tri.a);
    u = dot(s, p) * invDet;
    if (u < 0 || u > 1) return false;
    const Vector3 q = cross(s, e1);
    v = dot(ray.direction, q) * invDet;
    if (v < 0 || u + v > 1) return false;
    t = dot(e2, q) * invDet;
    return t > tMin && t < tMax;
}

Crossing MeshShape::makeCrossing(const Triangle& tri, const Ray& ray, double t, double u, double v) const {
    const Normal3 geometric = geom::normalized(geom::normalFromCross(edge(tri.a, tri.b), edge(tri.a, tri.c)));
    Normal3 n = geometric;
    if (!m_vertexNormals.empty()) {
        const auto& vn = m_vertexNormals[tri.index];
        const Normal3 smooth = geom::normalized(vn[0] * (1 - u - v) + vn[1] * u + vn[2] * v);
        if (dot(smooth, geometric) > 0) n = smooth;
    }
    return {t, n, dot(geometric, ray.direction) < 0, nullptr};
}

void MeshShape::intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const {
    const std::size_t first = out.size();
    double tMax = ray.tMax;
    m_bvh.traverseLeafOrder(ray, tMin, tMax, [&](std::uint32_t i, double&) {
        double t = 0, u = 0, v = 0;
        if (hitTriangle(m_triangles[i], ray, tMin, ray.tMax, t, u, v)) out.push_back(makeCrossing(m_triangles[i], ray, t, u, v));
        return true;
    });
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(), [](const Crossing& a, const Crossing& b) { return a.t < b.t; });
}

std::optional<Crossing> MeshShape::intersectFirst(const Ray& ray, double tMin) const {
    double tMax = ray.tMax, bu = 0, bv = 0;
    std::int64_t best = -1;
    m_bvh.traverseLeafOrder(ray, tMin, tMax, [&](std::uint32_t i, double& tFar) {
        double t = 0, u = 0, v = 0;
        if (hitTriangle(m_triangles[i], ray, tMin, tFar, t, u, v)) {
            tFar = t;
            bu = u;
            bv = v;
            best = i;
        }
        return true;
    });
    if (best < 0) return std::nullopt;
    return makeCrossing(m_triangles[static_cast<std::size_t>(best)], ray, tMax, bu, bv);
}

bool MeshShape::occluded(const Ray& ray, double tMin) const {
    bool hit = false;
    double tMax = ray.tMax;
    m_bvh.traverseLeafOrder(ray, tMin, tMax, [&](std::uint32_t i, double&) {
        double t = 0, u = 0, v = 0;
        hit = hitTriangle(m_triangles[i], ray, tMin, ray.tMax, t, u, v);
        return !hit;
    });
    return hit;
}

bool MeshShape::contains(const Point3& p) const {
    // An irrational-ish direction avoids edges and vertices of axis-aligned meshes.
    const Ray probe{p, geom::normalized(Vector3{1, 0.1234567, 0.0765432})};
    std::vector<Crossing> all;
    intersectAll(probe, 0, all);
    return all.size() % 2 == 1;
}

}  // namespace isolab::raytracer
