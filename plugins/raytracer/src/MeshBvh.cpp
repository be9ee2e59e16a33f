// The 4-wide triangle BVH's construction: the binary binned-SAH tree collapsed by opening, at each
// wide node, the child of largest surface area until four children remain (Wald, Benthin and
// Boulos, "Getting rid of packets", 2008; Embree's BVH4 does the same). Traversal: MeshBvhTraversal.cpp.
#include "MeshBvh.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace isolab::raytracer {

namespace {

/// The most triangles one leaf reference holds: 16 packets (4 count bits).
constexpr std::uint32_t kMaxLeafTriangles = 4 * 16;

void setChildBox(MeshBvh::Node& node, int slot, const Aabb& box) {
    for (int a = 0; a < 3; ++a) {
        node.bounds[0][a][slot] = roundDown(box.min[a]);
        node.bounds[1][a][slot] = roundUp(box.max[a]);
    }
}

MeshBvh::Node emptyNode() {
    MeshBvh::Node n{};
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 4; ++k) {
            n.bounds[0][a][k] = std::numeric_limits<float>::infinity();
            n.bounds[1][a][k] = -std::numeric_limits<float>::infinity();
        }
    for (auto& c : n.child) c = MeshBvh::kEmpty;
    return n;
}

}  // namespace

MeshBvh::MeshBvh(const geom::TriangleMesh& mesh) {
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
    m_nodes.reserve(binary.nodes().size() / 3 + 1);
    m_packets.reserve(n / 3 + 1);
    if (binary.nodes()[0].count > 0) {  // one leaf: a root with one child
        m_nodes.push_back(emptyNode());
        setChildBox(m_nodes[0], 0, binary.nodes()[0].box);
        m_nodes[0].child[0] = collapse(binary.nodes(), binary.primitives(), 0, boxes, mesh);
    } else {
        collapse(binary.nodes(), binary.primitives(), 0, boxes, mesh);
    }
}

std::uint32_t MeshBvh::leafRange(const std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                                 const std::vector<Aabb>& boxes, const geom::TriangleMesh& mesh) {
    const std::uint32_t count = end - begin;
    if (count > kMaxLeafTriangles) {
        // A leaf the binary build could not split (many equal centroids): quarters under a node.
        const auto index = static_cast<std::uint32_t>(m_nodes.size());
        m_nodes.push_back(emptyNode());
        for (std::uint32_t k = 0; k < 4; ++k) {
            const std::uint32_t b = begin + count * k / 4, e = begin + count * (k + 1) / 4;
            Aabb box;
            for (std::uint32_t i = b; i < e; ++i) box.extend(boxes[order[i]]);
            const std::uint32_t ref = leafRange(order, b, e, boxes, mesh);
            setChildBox(m_nodes[index], static_cast<int>(k), box);
            m_nodes[index].child[k] = ref;
        }
        return index;
    }
    const auto first = static_cast<std::uint32_t>(m_packets.size());
    const std::uint32_t packets = (count + 3) / 4;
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

std::uint32_t MeshBvh::collapse(const std::vector<BvhNode>& binary, const std::vector<std::uint32_t>& order, std::uint32_t node,
                                const std::vector<Aabb>& boxes, const geom::TriangleMesh& mesh) {
    const BvhNode& b = binary[node];
    if (b.count > 0) return leafRange(order, b.offset, b.offset + b.count, boxes, mesh);
    // Open the inner child of largest area until there are four (or only leaves are left).
    std::uint32_t kids[4] = {node + 1, b.offset, 0, 0};
    int count = 2;
    while (count < 4) {
        int widest = -1;
        double area = -1;
        for (int k = 0; k < count; ++k) {
            const BvhNode& c = binary[kids[k]];
            if (c.count == 0 && c.box.surfaceArea() > area) {
                area = c.box.surfaceArea();
                widest = k;
            }
        }
        if (widest < 0) break;
        const std::uint32_t opened = kids[widest];
        kids[widest] = opened + 1;
        kids[count++] = binary[opened].offset;
    }
    const auto index = static_cast<std::uint32_t>(m_nodes.size());
    m_nodes.push_back(emptyNode());
    for (int k = 0; k < count; ++k) {
        const std::uint32_t ref = collapse(binary, order, kids[k], boxes, mesh);
        setChildBox(m_nodes[index], k, binary[kids[k]].box);  // m_nodes may have grown: index, not reference
        m_nodes[index].child[k] = ref;
    }
    return index;
}

Point3 MeshBvh::corner(std::uint32_t triangle, int k) const {
    const std::uint32_t slot = m_slotOf[triangle];
    const Packet& p = m_packets[slot / 4];
    const std::uint32_t lane = slot % 4;
    return {p.vertex[k][0][lane], p.vertex[k][1][lane], p.vertex[k][2][lane]};
}

}  // namespace isolab::raytracer
