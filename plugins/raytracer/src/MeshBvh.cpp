// The 4-wide triangle BVH's construction: the binary binned-SAH tree collapsed by opening, at each
// wide node, the child of largest surface area until four children remain (Wald, Benthin and
// Boulos, "Getting rid of packets", 2008; Embree's BVH4 does the same). Traversal: MeshBvhTraversal.cpp.
#include "MeshBvh.h"

#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace isolab::raytracer {

namespace {

/// The most triangles one leaf reference holds: 16 packets (4 count bits).
constexpr std::uint32_t kMaxLeafTriangles = 4 * 16;

template <int W>
void setChildBox(MeshBvh::Node<W>& node, int slot, const Aabb& box) {
    for (int a = 0; a < 3; ++a) {
        node.bounds[0][a][slot] = roundDown(box.min[a]);
        node.bounds[1][a][slot] = roundUp(box.max[a]);
    }
}

template <int W>
MeshBvh::Node<W> emptyNode() {
    MeshBvh::Node<W> n{};
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < W; ++k) {
            n.bounds[0][a][k] = std::numeric_limits<float>::infinity();
            n.bounds[1][a][k] = -std::numeric_limits<float>::infinity();
        }
    for (auto& c : n.child) c = MeshBvh::kEmpty;
    return n;
}

}  // namespace

/// The binary tree with each node's range of primitives (a subtree's primitives are contiguous).
/// A subtree of at most kMergeTriangles becomes one leaf of up to two packets: a wide node whose
/// children are all small leaves costs a cache line and a box test more than it saves.
struct MeshBvh::BinaryTree {
    static constexpr std::uint32_t kMergeTriangles = 8;
    const std::vector<BvhNode>& nodes;
    const std::vector<std::uint32_t>& order;
    std::vector<std::uint32_t> first, count;

    void measure() {
        first.assign(nodes.size(), 0);
        count.assign(nodes.size(), 0);
        // Children follow their parents in the array (left = parent + 1, right = offset > parent).
        for (std::size_t i = nodes.size(); i-- > 0;) {
            const BvhNode& n = nodes[i];
            if (n.count > 0) {
                first[i] = n.offset;
                count[i] = n.count;
            } else {
                first[i] = std::min(first[i + 1], first[n.offset]);
                count[i] = count[i + 1] + count[n.offset];
            }
        }
    }
    bool isLeaf(std::uint32_t node) const { return nodes[node].count > 0 || count[node] <= kMergeTriangles; }
};

MeshBvh::MeshBvh(const geom::TriangleMesh& mesh, int width) {
    const std::size_t n = mesh.triangles.size();
    // Packet indices have 27 bits; a mesh near that many packets would not fit in memory anyway.
    if (n >= (std::size_t{kOffsetMask} + 1) * 2)
        throw std::length_error("MeshBvh: " + std::to_string(n) + " triangles, over the limit of " +
                                std::to_string((std::size_t{kOffsetMask} + 1) * 2));
    if (n == 0) return;
    std::vector<Aabb> boxes(n);
    for (std::size_t f = 0; f < n; ++f)
        for (int k = 0; k < 3; ++k) {
            const auto& p = mesh.positions[mesh.triangles[f][static_cast<std::size_t>(k)]];
            boxes[f].extend(Point3{p[0], p[1], p[2]});
        }
    Bvh binary;
    binary.build(boxes, 4);
    m_slotOf.assign(n, kEmpty);
    m_packets.reserve(n / 3 + 1);
    m_width = width == 4 || !wide8Available() ? 4 : 8;
    BinaryTree tree{binary.nodes(), binary.primitives(), {}, {}};
    tree.measure();
    auto collapseAll = [&](auto& nodes) {
        using NodeW = typename std::remove_reference_t<decltype(nodes)>::value_type;
        constexpr int W = sizeof(NodeW::child) / sizeof(std::uint32_t);
        nodes.reserve(binary.nodes().size() / (W - 1) + 1);
        if (tree.isLeaf(0)) {  // one leaf: a root with one child
            nodes.push_back(emptyNode<W>());
            setChildBox(nodes[0], 0, binary.nodes()[0].box);
            const std::uint32_t ref = collapse(nodes, tree, 0, boxes, mesh);
            nodes[0].child[0] = ref;
        } else {
            collapse(nodes, tree, 0, boxes, mesh);
        }
    };
    if (m_width == 8) collapseAll(m_nodes8);
    else collapseAll(m_nodes4);
}

template <int W>
std::uint32_t MeshBvh::leafRange(std::vector<Node<W>>& nodes, const std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                                 const std::vector<Aabb>& boxes, const geom::TriangleMesh& mesh) {
    const std::uint32_t count = end - begin;
    if (count > kMaxLeafTriangles) {
        // A leaf the binary build could not split (many equal centroids): quarters under a node.
        const auto index = static_cast<std::uint32_t>(nodes.size());
        nodes.push_back(emptyNode<W>());
        for (std::uint32_t k = 0; k < 4; ++k) {
            const std::uint32_t b = begin + count * k / 4, e = begin + count * (k + 1) / 4;
            Aabb box;
            for (std::uint32_t i = b; i < e; ++i) box.extend(boxes[order[i]]);
            const std::uint32_t ref = leafRange(nodes, order, b, e, boxes, mesh);
            setChildBox(nodes[index], static_cast<int>(k), box);
            nodes[index].child[k] = ref;
        }
        return index;
    }
    const std::uint32_t packets = (count + 3) / 4;
    // Leaves of one triangle take a packet each: the packet offsets can outgrow their bits before
    // the triangle count does.
    if (m_packets.size() + packets - 1 > kOffsetMask)
        throw std::length_error("MeshBvh: more than " + std::to_string(std::size_t{kOffsetMask} + 1) + " triangle packets");
    const auto first = static_cast<std::uint32_t>(m_packets.size());
    for (std::uint32_t p = 0; p < packets; ++p) {
        Packet packet{};
        for (int lane = 0; lane < 4; ++lane) {
            const std::uint32_t i = begin + 4 * p + static_cast<std::uint32_t>(lane);
            packet.id[lane] = i < end ? order[i] : kEmpty;
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a)
                    packet.vertex[k][a][lane] =
                        i < end ? mesh.positions[mesh.triangles[order[i]][static_cast<std::size_t>(k)]][static_cast<std::size_t>(a)]
                                : std::numeric_limits<float>::quiet_NaN();
            if (i < end) m_slotOf[order[i]] = 4 * static_cast<std::uint32_t>(m_packets.size()) + static_cast<std::uint32_t>(lane);
        }
        m_packets.push_back(packet);
    }
    return kLeaf | ((packets - 1) << kCountShift) | first;
}

template <int W>
std::uint32_t MeshBvh::collapse(std::vector<Node<W>>& nodes, const BinaryTree& binary, std::uint32_t node, const std::vector<Aabb>& boxes,
                                const geom::TriangleMesh& mesh) {
    if (binary.isLeaf(node)) return leafRange(nodes, binary.order, binary.first[node], binary.first[node] + binary.count[node], boxes, mesh);
    // Open the inner child of largest area until there are W (or only leaves are left).
    std::uint32_t kids[W] = {node + 1, binary.nodes[node].offset};
    int count = 2;
    while (count < W) {
        int widest = -1;
        double area = -1;
        for (int k = 0; k < count; ++k) {
            if (binary.isLeaf(kids[k])) continue;
            const double a = binary.nodes[kids[k]].box.surfaceArea();
            if (a > area) {
                area = a;
                widest = k;
            }
        }
        if (widest < 0) break;
        const std::uint32_t opened = kids[widest];
        kids[widest] = opened + 1;
        kids[count++] = binary.nodes[opened].offset;
    }
    const auto index = static_cast<std::uint32_t>(nodes.size());
    nodes.push_back(emptyNode<W>());
    for (int k = 0; k < count; ++k) {
        const std::uint32_t ref = collapse(nodes, binary, kids[k], boxes, mesh);
        setChildBox(nodes[index], k, binary.nodes[kids[k]].box);  // nodes may have grown: index, not reference
        nodes[index].child[k] = ref;
    }
    return index;
}

}  // namespace isolab::raytracer
