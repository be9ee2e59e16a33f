#pragma once
/// @file MeshBvh.h
/// @brief A triangle mesh's own wide BVH: the binary binned-SAH tree of Bvh.h collapsed to nodes of
/// W children (4, or 8 where the CPU has AVX2: checked at run time) whose float boxes sit side by
/// side (SoA) and are slab-tested at once, and leaves of packets of four triangles (SoA float
/// vertices) tested at once with the watertight ray/triangle test of Woop, Benthin and Wald
/// ("Watertight ray/triangle intersection", JCGT 2013). Children are visited nearest entry first;
/// deferred subtrees entered beyond a closer hit are dropped. Float boxes are rounded outwards and
/// the slab test's exit grows by 1 + 2γ₃ (Ize, "Robust BVH ray traversal", JCGT 2013; pbrt-v3
/// 3.9.2), so no box the ray meets is missed.
///
/// The float tests only select candidates: a candidate's t, u, v come from Möller–Trumbore (1997) in
/// double on the same float vertices, and the double t decides against (tMin, tMax), so hits lie
/// where the double-precision tracer put them while shared edges and vertices never let a ray through.

#include <cstdint>
#include <vector>

#include "Bvh.h"
#include "Shape.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::raytracer {

class MeshBvh {
public:
    /// One triangle's hit: the mesh's triangle index, t (units of |D|) and the barycentric weights u
    /// (of corner 1) and v (of corner 2).
    struct Hit {
        std::uint32_t triangle = 0;
        std::uint32_t slot = 0;  ///< where the leaves hold it: packet × 4 + lane
        double t = 0, u = 0, v = 0;
    };

    /// Builds over every triangle of @p mesh (the positions are copied into the leaves) with nodes
    /// of @p width children: 4, 8 (used only where the CPU runs AVX2, else 4), or 0 for the widest
    /// the CPU runs. @throw std::length_error over 2^28 triangles or 2^27 triangle packets.
    explicit MeshBvh(const geom::TriangleMesh& mesh, int width = 0);
    /// The children per node in use: 4 or 8.
    int width() const { return m_width; }
    /// Whether this build and CPU run the 8-wide (AVX2) traversal.
    static bool wide8Available();

    /// The nearest hit with tMin < t < ray.tMax.
    bool closest(const Ray& ray, double tMin, Hit& hit) const;
    /// Whether some triangle is crossed with tMin < t < ray.tMax (stops at the first found).
    bool any(const Ray& ray, double tMin) const;
    /// Appends every hit with tMin < t < ray.tMax, in no particular order.
    void all(const Ray& ray, double tMin, std::vector<Hit>& out) const;

    /// Corner @p k (0..2) of the mesh's triangle @p triangle as the leaves store it.
    Point3 corner(std::uint32_t triangle, int k) const { return cornerAt(m_slotOf[triangle], k); }
    /// The same by the hit's slot (no look-up).
    Point3 cornerAt(std::uint32_t slot, int k) const {
        const Packet& p = m_packets[slot / 4];
        return {p.vertex[k][0][slot % 4], p.vertex[k][1][slot % 4], p.vertex[k][2][slot % 4]};
    }
    std::size_t triangleCount() const { return m_slotOf.size(); }
    std::size_t nodeCount() const { return m_width == 8 ? m_nodes8.size() : m_nodes4.size(); }
    std::size_t packetCount() const { return m_packets.size(); }

    /// Child references: a leaf sets kLeaf, holds its first packet in the low 27 bits and its packet
    /// count − 1 in bits 27..30; kEmpty marks an unused child slot (its box is empty).
    static constexpr std::uint32_t kLeaf = 0x80000000u, kEmpty = 0xFFFFFFFFu;
    static constexpr int kCountShift = 27;
    static constexpr std::uint32_t kOffsetMask = (1u << kCountShift) - 1;

    /// W children's boxes, bounds[min/max][axis][child], and their references.
    template <int W>
    struct alignas(64) Node {
        float bounds[2][3][W];
        std::uint32_t child[W];
    };
    /// Four triangles, vertex[corner][axis][lane]; a lane without a triangle holds NaN (never hit)
    /// and id kEmpty.
    struct alignas(16) Packet {
        float vertex[3][3][4];
        std::uint32_t id[4];
    };

private:
    struct BinaryTree;
    template <int W>
    std::uint32_t collapse(std::vector<Node<W>>& nodes, const BinaryTree& binary, std::uint32_t node, const std::vector<Aabb>& boxes,
                           const geom::TriangleMesh& mesh);
    template <int W>
    std::uint32_t leafRange(std::vector<Node<W>>& nodes, const std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                            const std::vector<Aabb>& boxes, const geom::TriangleMesh& mesh);

    int m_width = 4;
    std::vector<Node<4>> m_nodes4;  ///< width 4: [0] is the root
    std::vector<Node<8>> m_nodes8;  ///< width 8: [0] is the root
    std::vector<Packet> m_packets;
    std::vector<std::uint32_t> m_slotOf;  ///< per mesh triangle: packet × 4 + lane
};

}  // namespace isolab::raytracer
