// Triangle meshes under a SAH BVH (see MeshShape.h).
#include "MeshShape.h"

#include <algorithm>
#include <cmath>

namespace isolab::raytracer {

MeshShape::MeshShape(const geom::TriangleMesh& mesh, int bvhWidth) : m_bvh(mesh, bvhWidth) {
    for (const auto& t : mesh.triangles)
        for (const std::uint32_t v : t) {
            const auto& p = mesh.positions[v];
            m_bounds.extend(Point3{p[0], p[1], p[2]});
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
}

Crossing MeshShape::makeCrossing(const MeshBvh::Hit& hit, const Ray& ray) const {
    const Point3 a = m_bvh.cornerAt(hit.slot, 0);
    const Normal3 geometric = geom::normalized(geom::normalFromCross(m_bvh.cornerAt(hit.slot, 1) - a, m_bvh.cornerAt(hit.slot, 2) - a));
    Normal3 n = geometric;
    if (!m_vertexNormals.empty()) {
        const auto& vn = m_vertexNormals[hit.triangle];
        const Normal3 smooth = geom::normalized(vn[0] * (1 - hit.u - hit.v) + vn[1] * hit.u + vn[2] * hit.v);
        if (dot(smooth, geometric) > 0) n = smooth;
    }
    return {hit.t, n, dot(geometric, ray.direction) < 0, nullptr};
}

void MeshShape::intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const {
    thread_local std::vector<MeshBvh::Hit> hits;
    hits.clear();
    m_bvh.all(ray, tMin, hits);
    std::sort(hits.begin(), hits.end(), [](const MeshBvh::Hit& a, const MeshBvh::Hit& b) { return a.t < b.t; });
    for (const MeshBvh::Hit& h : hits) out.push_back(makeCrossing(h, ray));
}

std::optional<Crossing> MeshShape::intersectFirst(const Ray& ray, double tMin) const {
    MeshBvh::Hit hit;
    if (!m_bvh.closest(ray, tMin, hit)) return std::nullopt;
    return makeCrossing(hit, ray);
}

bool MeshShape::occluded(const Ray& ray, double tMin) const { return m_bvh.any(ray, tMin); }

bool MeshShape::contains(const Point3& p) const {
    // An irrational-ish direction avoids edges and vertices of axis-aligned meshes.
    const Ray probe{p, geom::normalized(Vector3{1, 0.1234567, 0.0765432})};
    std::vector<Crossing> all;
    intersectAll(probe, 0, all);
    return all.size() % 2 == 1;
}

}  // namespace isolab::raytracer
