#pragma once
/// @file MeshShape.h
/// @brief A triangle mesh as a ray-traced shape: Möller–Trumbore ray/triangle tests (1997) under a
/// binned SAH BVH. Closest-hit queries shrink the ray; all-hit queries (CSG) collect every triangle
/// crossing, entering where the geometric normal (counter-clockwise winding, outward) opposes the
/// ray. Shading uses the interpolated corner normals (TriangleMesh::cornerNormals, at creases) or
/// vertex normals when the mesh has them.

#include <array>

#include "Bvh.h"
#include "Shape.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::raytracer {

class MeshShape final : public Shape {
public:
    /// @p mesh should be closed and outward-oriented to be used as a CSG operand.
    explicit MeshShape(const geom::TriangleMesh& mesh);
    void intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const override;
    std::optional<Crossing> intersectFirst(const Ray& ray, double tMin) const override;
    /// Any hit (shadow rays): whether some triangle is crossed within (tMin, ray.tMax); stops at the
    /// first one found.
    bool occluded(const Ray& ray, double tMin) const override;
    Aabb bounds() const override { return m_bounds; }
    /// Parity of the crossings of a ray along +x (closed meshes).
    bool contains(const Point3& p) const override;
    std::size_t triangleCount() const { return m_triangles.size(); }

private:
    /// The vertices as the mesh stores them (float: 40 bytes a triangle); the tests subtract them in
    /// double, which is exact for floats, so the arithmetic is that of double vertices.
    struct Triangle {
        float a[3], b[3], c[3];
        std::uint32_t index;  ///< the mesh's triangle index
    };
    /// Möller–Trumbore: t, barycentric u, v when the ray crosses triangle @p tri within (tMin, tMax).
    static bool hitTriangle(const Triangle& tri, const Ray& ray, double tMin, double tMax, double& t, double& u, double& v);
    Crossing makeCrossing(const Triangle& tri, const Ray& ray, double t, double u, double v) const;

    std::vector<Triangle> m_triangles;  ///< in the BVH's leaf order (Bvh::traverseLeafOrder)
    std::vector<std::array<Normal3, 3>> m_vertexNormals;  ///< by original triangle index, or empty
    Bvh m_bvh;
    Aabb m_bounds;
};

}  // namespace isolab::raytracer
