// Binned SAH BVH construction (Wald, "On fast construction of SAH-based BVHs", 2007): 16 bins per
// axis over the centroid bounds, the split of least area-weighted cost, a leaf when none is cheaper.
#include "Bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isolab::raytracer {

namespace {

constexpr int kBins = 16;

struct Builder {
    const std::vector<Aabb>& boxes;
    std::vector<Point3> centres;
    std::vector<std::uint32_t>& prims;
    std::vector<BvhNode>& nodes;
    std::vector<std::uint8_t>& axes;
    std::uint32_t maxLeaf;
    bool sahLeaves = true;

    void build(std::uint32_t nodeIndex, std::uint32_t begin, std::uint32_t end, int level) {
        Aabb box, centroidBox;
        for (std::uint32_t i = begin; i < end; ++i) {
            box.extend(boxes[prims[i]]);
            centroidBox.extend(centres[prims[i]]);
        }
        nodes[nodeIndex].box = box;
        const std::uint32_t count = end - begin;
        auto makeLeaf = [&] {
            nodes[nodeIndex].offset = begin;
            nodes[nodeIndex].count = count;
        };
        if (count <= maxLeaf || level >= 60) return makeLeaf();
        double bestCost = kInfinity;
        int bestAxis = -1, bestSplit = 0;
        for (int axis = 0; axis < 3; ++axis) {
            const double lo = centroidBox.min[axis], extent = centroidBox.max[axis] - lo;
            if (!(extent > 0)) continue;
            Aabb binBox[kBins];
            std::uint32_t binCount[kBins] = {};
            for (std::uint32_t i = begin; i < end; ++i) {
                const int b = std::min(kBins - 1, static_cast<int>(kBins * (centres[prims[i]][axis] - lo) / extent));
                binBox[b].extend(boxes[prims[i]]);
                ++binCount[b];
            }
            double rightArea[kBins];
            std::uint32_t rightCount[kBins];
            Aabb acc;
            std::uint32_t n = 0;
            for (int b = kBins - 1; b > 0; --b) {
                acc.extend(binBox[b]);
                n += binCount[b];
                rightArea[b] = acc.surfaceArea();
                rightCount[b] = n;
            }
            acc = {};
            n = 0;
            for (int b = 0; b + 1 < kBins; ++b) {
                acc.extend(binBox[b]);
                n += binCount[b];
                if (n == 0 || rightCount[b + 1] == 0) continue;
                const double cost = acc.surfaceArea() * n + rightArea[b + 1] * rightCount[b + 1];
                if (cost < bestCost) {
                    bestCost = cost;
                    bestAxis = axis;
                    bestSplit = b;
                }
            }
        }
        // Leaf cost: one box test saved against intersecting every primitive.
        if (bestAxis < 0 || bestCost >= box.surfaceArea() * count) {
            if (bestAxis < 0 || (sahLeaves && count <= 4 * maxLeaf)) return makeLeaf();
        }
        const double lo = centroidBox.min[bestAxis], extent = centroidBox.max[bestAxis] - lo;
        auto* mid = std::partition(prims.data() + begin, prims.data() + end, [&](std::uint32_t p) {
            return std::min(kBins - 1, static_cast<int>(kBins * (centres[p][bestAxis] - lo) / extent)) <= bestSplit;
        });
        const auto split = static_cast<std::uint32_t>(mid - prims.data());
        if (split == begin || split == end) return makeLeaf();
        const auto left = static_cast<std::uint32_t>(nodes.size());
        nodes.emplace_back();
        axes.push_back(0);
        build(left, begin, split, level + 1);
        const auto right = static_cast<std::uint32_t>(nodes.size());
        nodes.emplace_back();
        axes.push_back(0);
        build(right, split, end, level + 1);
        nodes[nodeIndex].offset = right;
        nodes[nodeIndex].count = 0;
        axes[nodeIndex] = static_cast<std::uint8_t>(bestAxis);
    }
};

}  // namespace

void Bvh::build(const std::vector<Aabb>& boxes, std::uint32_t maxLeafSize, bool sahLeaves) {
    m_nodes.clear();
    m_axes.clear();
    m_flat.clear();
#if ISOLAB_RT_BVH_SSE2
    m_children.clear();
#endif
    m_primitives.resize(boxes.size());
    if (boxes.empty()) return;
    for (std::uint32_t i = 0; i < boxes.size(); ++i) m_primitives[i] = i;
    m_nodes.reserve(2 * boxes.size());
    m_nodes.emplace_back();
    m_axes.push_back(0);
    Builder builder{boxes, {}, m_primitives, m_nodes, m_axes, std::max<std::uint32_t>(1, maxLeafSize), sahLeaves};
    builder.centres.reserve(boxes.size());
    for (const auto& b : boxes) builder.centres.push_back(b.centre());
    builder.build(0, 0, static_cast<std::uint32_t>(boxes.size()), 0);
    m_flat.resize(m_nodes.size());
    for (std::size_t i = 0; i < m_nodes.size(); ++i) {
        const BvhNode& n = m_nodes[i];
        FlatNode& f = m_flat[i];
        for (int a = 0; a < 3; ++a) {
            f.bounds[0][a] = roundDown(n.box.min[a]);
            f.bounds[1][a] = roundUp(n.box.max[a]);
        }
        f.offset = n.offset;
        f.count = n.count;
        f.axis = m_axes[i];
    }
#if ISOLAB_RT_BVH_SSE2
    m_children.assign(m_nodes.size(), ChildBoxes{});
    for (std::size_t i = 0; i < m_nodes.size(); ++i) {
        if (m_flat[i].count > 0) continue;
        const std::size_t child[2] = {i + 1, m_flat[i].offset};
        for (int side = 0; side < 2; ++side)
            for (int a = 0; a < 3; ++a)
                for (int k = 0; k < 2; ++k) m_children[i].bounds[side][a][k] = m_flat[child[k]].bounds[side][a];
    }
#endif
}

}  // namespace isolab::raytracer
