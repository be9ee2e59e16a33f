#pragma once
/// @file Bvh.h
/// @brief A bounding volume hierarchy built with the binned surface area heuristic (Wald 2007;
/// MacDonald and Booth 1990), over any primitives given by their boxes: the scene's objects and a
/// mesh's triangles. Traversal is front-to-back with a stack, so closest-hit queries shrink tMax.

#include <cstdint>
#include <vector>

#include "Shape.h"

namespace isolab::raytracer {

struct BvhNode {
    Aabb box;
    std::uint32_t offset = 0;  ///< leaf: first index into primitives(); inner: the right child
    std::uint32_t count = 0;   ///< primitives in a leaf; 0 for an inner node (left child = this + 1)
};

class Bvh {
public:
    /// Builds over @p boxes (finite, non-empty); leaves hold at most @p maxLeafSize primitives.
    void build(const std::vector<Aabb>& boxes, std::uint32_t maxLeafSize = 4);
    const std::vector<BvhNode>& nodes() const { return m_nodes; }
    const std::vector<std::uint32_t>& primitives() const { return m_primitives; }
    bool empty() const { return m_nodes.empty(); }

    /// Calls visit(primitiveIndex, tMax) for every primitive whose leaf box the ray meets within
    /// (tMin, tMax); visit may lower tMax (closest hit) and returns false to stop (any hit).
    template <class Visit>
    void traverse(const Ray& ray, double tMin, double& tMax, Visit&& visit) const {
        if (m_nodes.empty()) return;
        const Vector3 inv{1 / ray.direction.x, 1 / ray.direction.y, 1 / ray.direction.z};
        const bool negative[3] = {inv.x < 0, inv.y < 0, inv.z < 0};
        std::uint32_t stack[64];
        int top = 0;
        std::uint32_t node = 0;
        double t0 = 0, t1 = 0;
        if (!m_nodes[0].box.clip(ray.origin, inv, tMin, tMax, t0, t1)) return;
        for (;;) {
            const BvhNode& n = m_nodes[node];
            if (n.count > 0) {
                for (std::uint32_t i = 0; i < n.count; ++i)
                    if (!visit(m_primitives[n.offset + i], tMax)) return;
            } else {
                // Visit the child on the ray's near side of the split axis first.
                std::uint32_t nearChild = node + 1, farChild = n.offset;
                const int axis = m_axes[node];
                if (negative[axis]) std::swap(nearChild, farChild);
                double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
                const bool hitNear = m_nodes[nearChild].box.clip(ray.origin, inv, tMin, tMax, a0, a1);
                const bool hitFar = m_nodes[farChild].box.clip(ray.origin, inv, tMin, tMax, b0, b1);
                if (hitNear && hitFar) {
                    if (b0 < a0) std::swap(nearChild, farChild);
                    stack[top++] = farChild;
                    node = nearChild;
                    continue;
                }
                if (hitNear) { node = nearChild; continue; }
                if (hitFar) { node = farChild; continue; }
            }
            if (top == 0) return;
            node = stack[--top];
        }
    }

private:
    std::vector<BvhNode> m_nodes;
    std::vector<std::uint8_t> m_axes;
    std::vector<std::uint32_t> m_primitives;
};

}  // namespace isolab::raytracer
