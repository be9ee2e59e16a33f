#pragma once
/// @file Bvh.h
/// @brief A bounding volume hierarchy built with the binned surface area heuristic (Wald 2007;
/// MacDonald and Booth 1990), over any primitives given by their boxes: the scene's objects and a
/// mesh's triangles. Traversal is front-to-back with a stack, so closest-hit queries shrink tMax.

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "Shape.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define ISOLAB_RT_BVH_SSE2 1
#else
#define ISOLAB_RT_BVH_SSE2 0
#endif

namespace isolab::raytracer {

/// The nearest float <= / >= @p v (boxes rounded outwards; NaN stays NaN).
inline float roundDown(double v) {
    float f = static_cast<float>(v);
    if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
}
inline float roundUp(double v) {
    float f = static_cast<float>(v);
    if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
}

struct BvhNode {
    Aabb box;
    std::uint32_t offset = 0;  ///< leaf: first index into primitives(); inner: the right child
    std::uint32_t count = 0;   ///< primitives in a leaf; 0 for an inner node (left child = this + 1)
};

class Bvh {
public:
    /// Builds over @p boxes (finite, non-empty); leaves hold at most @p maxLeafSize primitives, or up
    /// to 4× that where the SAH finds no cheaper split (@p sahLeaves). Without @p sahLeaves every
    /// node above maxLeafSize is split (for primitives that cost far more than a box test: the scene's
    /// objects, each then tested only when the ray meets its own box).
    void build(const std::vector<Aabb>& boxes, std::uint32_t maxLeafSize = 4, bool sahLeaves = true);
    const std::vector<BvhNode>& nodes() const { return m_nodes; }
    const std::vector<std::uint32_t>& primitives() const { return m_primitives; }
    bool empty() const { return m_nodes.empty(); }

    /// Calls visit(primitiveIndex, tMax) for every primitive whose leaf box the ray meets within
    /// (tMin, tMax); visit may lower tMax (closest hit) and returns false to stop (any hit).
    template <class Visit>
    void traverse(const Ray& ray, double tMin, double& tMax, Visit&& visit) const {
        walk<false>(ray, tMin, tMax, visit);
    }
    /// The same, but visit gets the position in primitives() (leaf order), so a caller that keeps
    /// its primitives in that order reads them sequentially.
    template <class Visit>
    void traverseLeafOrder(const Ray& ray, double tMin, double& tMax, Visit&& visit) const {
        walk<true>(ray, tMin, tMax, visit);
    }

private:
    template <bool kLeafOrder, class Visit>
    void walk(const Ray& ray, double tMin, double& tMax, Visit& visit) const {
        if (m_flat.empty()) return;
        const double ox = ray.origin.x, oy = ray.origin.y, oz = ray.origin.z;
        const double ix = 1 / ray.direction.x, iy = 1 / ray.direction.y, iz = 1 / ray.direction.z;
        // The near plane of each slab by the direction's sign, so no swaps; a NaN (0 × ∞: the origin
        // on a slab plane of an axis-parallel ray) fails both comparisons and leaves the interval.
        const int nx = ix < 0, ny = iy < 0, nz = iz < 0;
        auto enter = [&](const FlatNode& n, double& tEntry) {
            double t0 = tMin, t1 = tMax;
            const double ax = (static_cast<double>(n.bounds[nx][0]) - ox) * ix, bx = (static_cast<double>(n.bounds[1 - nx][0]) - ox) * ix;
            const double ay = (static_cast<double>(n.bounds[ny][1]) - oy) * iy, by = (static_cast<double>(n.bounds[1 - ny][1]) - oy) * iy;
            const double az = (static_cast<double>(n.bounds[nz][2]) - oz) * iz, bz = (static_cast<double>(n.bounds[1 - nz][2]) - oz) * iz;
            t0 = ax > t0 ? ax : t0;
            t1 = bx < t1 ? bx : t1;
            t0 = ay > t0 ? ay : t0;
            t1 = by < t1 ? by : t1;
            t0 = az > t0 ? az : t0;
            t1 = bz < t1 ? bz : t1;
            tEntry = t0;
            return t0 <= t1;
        };
        const int negative[3] = {nx, ny, nz};
#if ISOLAB_RT_BVH_SSE2
        const __m128d origin[3] = {_mm_set1_pd(ox), _mm_set1_pd(oy), _mm_set1_pd(oz)};
        const __m128d inverse[3] = {_mm_set1_pd(ix), _mm_set1_pd(iy), _mm_set1_pd(iz)};
#endif
        // Deferred far children with their entry distances: one whose entry lies beyond a tMax that a
        // closer hit has since lowered is dropped without testing its children.
        std::uint32_t stack[64];
        double stackEntry[64];
        int top = 0;
        std::uint32_t node = 0;
        double entry = 0;
        if (!enter(m_flat[0], entry)) return;
        for (;;) {
            const FlatNode& n = m_flat[node];
            if (n.count > 0) {
                for (std::uint32_t i = 0; i < n.count; ++i)
                    if (!visit(kLeafOrder ? n.offset + i : m_primitives[n.offset + i], tMax)) return;
            } else {
                // Visit the child on the ray's near side of the split axis first.
                std::uint32_t nearChild = node + 1, farChild = n.offset;
                double a0 = 0, b0 = 0;
#if ISOLAB_RT_BVH_SSE2
                // Both children's slabs at once, two double lanes (left, right): the same arithmetic
                // as enter(), and max/min_pd return their second operand on a NaN, as enter() does.
                const ChildBoxes& cb = m_children[node];
                __m128d t0 = _mm_set1_pd(tMin), t1 = _mm_set1_pd(tMax);
                for (int a = 0; a < 3; ++a) {
                    const __m128d nearPlane = loadPair(cb.bounds[negative[a]][a]);
                    const __m128d farPlane = loadPair(cb.bounds[1 - negative[a]][a]);
                    t0 = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(nearPlane, origin[a]), inverse[a]), t0);
                    t1 = _mm_min_pd(_mm_mul_pd(_mm_sub_pd(farPlane, origin[a]), inverse[a]), t1);
                }
                const int hits = _mm_movemask_pd(_mm_cmple_pd(t0, t1));
                double entries[2];
                _mm_storeu_pd(entries, t0);
                const int first = negative[n.axis];  // lane of the child on the near side of the split
                a0 = entries[first];
                b0 = entries[1 - first];
                if (first) std::swap(nearChild, farChild);
                const bool hitNear = (hits >> first) & 1;
                const bool hitFar = (hits >> (1 - first)) & 1;
#else
                if (negative[n.axis]) std::swap(nearChild, farChild);
                const bool hitNear = enter(m_flat[nearChild], a0);
                const bool hitFar = enter(m_flat[farChild], b0);
#endif
                if (hitNear && hitFar) {
                    if (b0 < a0) {
                        std::swap(nearChild, farChild);
                        std::swap(a0, b0);
                    }
                    stackEntry[top] = b0;
                    stack[top++] = farChild;
                    node = nearChild;
                    continue;
                }
                if (hitNear) { node = nearChild; continue; }
                if (hitFar) { node = farChild; continue; }
            }
            do {
                if (top == 0) return;
                --top;
            } while (stackEntry[top] > tMax);
            node = stack[top];
        }
    }

    std::vector<BvhNode> m_nodes;
    std::vector<std::uint8_t> m_axes;
    std::vector<std::uint32_t> m_primitives;
    /// The traversal copy: 32-byte nodes with float boxes rounded outwards (never tighter than the
    /// double boxes, so no hit is lost), bounds[0] = min, bounds[1] = max.
    struct FlatNode {
        float bounds[2][3];
        std::uint32_t offset;
        std::uint32_t count : 30;
        std::uint32_t axis : 2;
    };
    std::vector<FlatNode> m_flat;
#if ISOLAB_RT_BVH_SSE2
    /// Per inner node, its two children's boxes side by side: bounds[min/max][axis][left/right].
    struct ChildBoxes {
        float bounds[2][3][2];
    };
    std::vector<ChildBoxes> m_children;  ///< by node index (leaves' entries unused)
    static __m128d loadPair(const float* p) {
        return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
    }
#endif
};

}  // namespace isolab::raytracer
