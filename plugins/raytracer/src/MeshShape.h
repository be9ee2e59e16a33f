#pragma once
/// @file MeshShape.h
/// @brief A triangle mesh as a ray-traced shape under its own 4-wide BVH (MeshBvh.h: watertight
/// float tests select the triangles, Möller–Trumbore in double gives t). Closest-hit queries shrink the ray; all-hit queries (CSG) collect every triangle
/// crossing, entering where the geometric normal (counter-clockwise winding, outward) opposes the
/// ray. Shading uses the interpolated corner normals (TriangleMesh::cornerNormals, at creases) or
/// vertex normals when the mesh has them.

#include <array>

#include "MeshBvh.h"
#include "Shape.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::raytracer {

class MeshShape final : public Shape {
public:
    /// @p mesh should be closed and outward-oriented to be used as a CSG operand.
    /// @p bvhWidth: children per BVH node, 4, 8 or 0 for the widest the CPU runs (MeshBvh).
    explicit MeshShape(const geom::TriangleMesh& mesh, int bvhWidth = 0);
    void intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const override;
    std::optional<Crossing> intersectFirst(const Ray& ray, double tMin) const override;
    /// Any hit (shadow rays): whether some triangle is crossed within (tMin, ray.tMax); stops at the
    /// first one found.
    bool occluded(const Ray& ray, double tMin) const override;
    Aabb bounds() const override { return m_bounds; }
    /// Parity of the crossings of a ray along +x (closed meshes).
    bool contains(const Point3& p) const override;
    std::size_t triangleCount() const { return m_bvh.triangleCount(); }
    const MeshBvh& bvh() const { return m_bvh; }

private:
    Crossing makeCrossing(const MeshBvh::Hit& hit, const Ray& ray) const;

    MeshBvh m_bvh;
    std::vector<std::array<Normal3, 3>> m_vertexNormals;  ///< by triangle index, or empty
    Aabb m_bounds;
};

}  // namespace isolab::raytracer
