#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/Result.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace isolab::geom {

namespace {

Vec3d toVec(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }

bool inRange(const std::array<uint32_t, 3>& t, std::size_t vertexCount) {
    return t[0] < vertexCount && t[1] < vertexCount && t[2] < vertexCount;
}

/// Union-find with path halving and union by index (enough here: the trees stay shallow).
class DisjointSets {
public:
    explicit DisjointSets(std::size_t n) : m_parent(n) { std::iota(m_parent.begin(), m_parent.end(), 0u); }
    uint32_t find(uint32_t x) {
        while (m_parent[x] != x) {
            m_parent[x] = m_parent[m_parent[x]];
            x = m_parent[x];
        }
        return x;
    }
    void unite(uint32_t a, uint32_t b) {
        a = find(a);
        b = find(b);
        if (a == b) return;
        if (a < b) std::swap(a, b);
        m_parent[a] = b;
    }

private:
    std::vector<uint32_t> m_parent;
};

/// One use of an undirected edge (a, b), a < b, by a triangle: b and the triangle's corners
/// (3 * triangle + k) at a and at b.
struct EdgeUse {
    uint32_t other;
    uint32_t cornerA;
    uint32_t cornerB;

    /// Whether the triangle runs along the edge from a to b (corner b follows corner a).
    bool forward() const { return cornerB - cornerB % 3 + (cornerA % 3 + 1) % 3 == cornerB; }
};

/// Mean of the vertices: a reference point inside (or near) the solid, so the signed tetrahedra
/// stay small and their sum does not cancel badly far from the origin (patient coordinates are
/// often hundreds of mm off). For a closed mesh the result does not depend on it.
Vec3d referencePoint(const TriangleMesh& mesh) {
    Vec3d sum;
    for (const auto& p : mesh.positions) sum += toVec(p);
    return mesh.positions.empty() ? sum : sum / static_cast<double>(mesh.positions.size());
}

}  // namespace

MeshTopology analyseTopology(const TriangleMesh& mesh) {
    MeshTopology topo;
    const std::size_t vertexCount = mesh.positions.size();
    const std::size_t triangleCount = mesh.triangles.size();
    ISOLAB_CHECK(triangleCount < (std::size_t{1} << 32) / 3 && vertexCount < (std::size_t{1} << 32));

    // Triangles that take part in the edge topology: in range, three distinct indices. Zero-area
    // triangles with distinct indices are degenerate but still connect their edges.
    std::vector<uint8_t> valid(triangleCount, 0);
    std::vector<uint8_t> used(vertexCount, 0);
    std::size_t faceCount = 0;
    for (std::size_t i = 0; i < triangleCount; ++i) {
        const auto& t = mesh.triangles[i];
        if (!inRange(t, vertexCount)) {
            ++topo.degenerateTriangles;
            continue;
        }
        used[t[0]] = used[t[1]] = used[t[2]] = 1;
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
            ++topo.degenerateTriangles;
            continue;
        }
        const Vec3d p0 = toVec(mesh.positions[t[0]]);
        const Vec3d n = cross(toVec(mesh.positions[t[1]]) - p0, toVec(mesh.positions[t[2]]) - p0);
        if (n.x == 0 && n.y == 0 && n.z == 0) ++topo.degenerateTriangles;
        valid[i] = 1;
        ++faceCount;
    }

    // Edge uses bucketed by their smaller vertex (counting sort, O(F)); each bucket is short for
    // real meshes (about six), so sorting it by the other vertex is cheap.
    std::vector<uint32_t> bucketStart(vertexCount + 1, 0);
    for (std::size_t i = 0; i < triangleCount; ++i) {
        if (!valid[i]) continue;
        const auto& t = mesh.triangles[i];
        for (int k = 0; k < 3; ++k) ++bucketStart[std::min(t[k], t[(k + 1) % 3]) + 1];
    }
    std::partial_sum(bucketStart.begin(), bucketStart.end(), bucketStart.begin());
    std::vector<EdgeUse> uses(bucketStart[vertexCount]);
    {
        std::vector<uint32_t> fill(bucketStart.begin(), bucketStart.end() - 1);
        for (std::size_t i = 0; i < triangleCount; ++i) {
            if (!valid[i]) continue;
            const auto& t = mesh.triangles[i];
            for (uint32_t k = 0; k < 3; ++k) {
                const uint32_t a = t[k], b = t[(k + 1) % 3];
                const uint32_t cornerA = static_cast<uint32_t>(3 * i) + k;
                const uint32_t cornerB = static_cast<uint32_t>(3 * i) + (k + 1) % 3;
                if (a < b) uses[fill[a]++] = {b, cornerA, cornerB};
                else uses[fill[b]++] = {a, cornerB, cornerA};
            }
        }
    }

    // Corners (triangle, vertex) joined across every shared edge: a vertex whose corners fall into
    // more than one set has incident triangles that do not form one connected fan.
    DisjointSets cornerSets(3 * triangleCount);
    for (uint32_t a = 0; a < vertexCount; ++a) {
        const auto first = uses.begin() + bucketStart[a], last = uses.begin() + bucketStart[a + 1];
        std::sort(first, last, [](const EdgeUse& x, const EdgeUse& y) { return x.other < y.other; });
        for (auto group = first; group != last;) {
            auto end = group;
            while (end != last && end->other == group->other) ++end;
            const auto count = static_cast<std::size_t>(end - group);
            ++topo.edges;
            if (count == 1) {
                ++topo.boundaryEdges;
            } else if (count >= 3) {
                ++topo.nonManifoldEdges;
            } else {
                // Consistent winding: the two triangles traverse the edge in opposite directions.
                if (group[0].forward() == group[1].forward()) ++topo.misorientedEdges;
            }
            for (auto u = group + 1; u != end; ++u) {
                cornerSets.unite(group->cornerA, u->cornerA);
                cornerSets.unite(group->cornerB, u->cornerB);
            }
            group = end;
        }
    }

    std::vector<uint32_t> fanRoot(vertexCount, UINT32_MAX);
    std::vector<uint8_t> nonManifold(vertexCount, 0);
    DisjointSets vertexSets(vertexCount);
    for (std::size_t i = 0; i < triangleCount; ++i) {
        const auto& t = mesh.triangles[i];
        if (!inRange(t, vertexCount)) continue;
        vertexSets.unite(t[0], t[1]);
        vertexSets.unite(t[1], t[2]);
        if (!valid[i]) continue;
        for (uint32_t k = 0; k < 3; ++k) {
            const uint32_t root = cornerSets.find(static_cast<uint32_t>(3 * i) + k);
            uint32_t& seen = fanRoot[t[k]];
            if (seen == UINT32_MAX) seen = root;
            else if (seen != root) nonManifold[t[k]] = 1;
        }
    }

    std::size_t usedCount = 0;
    for (uint32_t v = 0; v < vertexCount; ++v) {
        if (!used[v]) {
            ++topo.isolatedVertices;
            continue;
        }
        ++usedCount;
        topo.nonManifoldVertices += nonManifold[v];
        if (vertexSets.find(v) == v) ++topo.components;
    }
    topo.eulerCharacteristic = static_cast<long long>(usedCount) - static_cast<long long>(topo.edges) +
                               static_cast<long long>(faceCount);
    return topo;
}

double surfaceAreaMm2(const TriangleMesh& mesh) {
    double area = 0;
    for (const auto& t : mesh.triangles) {
        if (!inRange(t, mesh.positions.size())) continue;
        const Vec3d p0 = toVec(mesh.positions[t[0]]);
        area += norm(cross(toVec(mesh.positions[t[1]]) - p0, toVec(mesh.positions[t[2]]) - p0));
    }
    return 0.5 * area;
}

double enclosedVolumeMm3(const TriangleMesh& mesh) {
    const Vec3d c = referencePoint(mesh);
    double sixVolume = 0;
    for (const auto& t : mesh.triangles) {
        if (!inRange(t, mesh.positions.size())) continue;
        const Vec3d a = toVec(mesh.positions[t[0]]) - c;
        const Vec3d b = toVec(mesh.positions[t[1]]) - c;
        const Vec3d d = toVec(mesh.positions[t[2]]) - c;
        sixVolume += dot(a, cross(b, d));
    }
    return sixVolume / 6.0;
}

Vec3d enclosedCentroidMm(const TriangleMesh& mesh) {
    // Each signed tetrahedron (c, p0, p1, p2) has its centroid at c + (a + b + d) / 4 relative to c.
    const Vec3d c = referencePoint(mesh);
    double sixVolume = 0;
    Vec3d moment;
    for (const auto& t : mesh.triangles) {
        if (!inRange(t, mesh.positions.size())) continue;
        const Vec3d a = toVec(mesh.positions[t[0]]) - c;
        const Vec3d b = toVec(mesh.positions[t[1]]) - c;
        const Vec3d d = toVec(mesh.positions[t[2]]) - c;
        const double v = dot(a, cross(b, d));
        sixVolume += v;
        moment += (a + b + d) * v;
    }
    if (sixVolume == 0) return c;
    return c + moment / (4.0 * sixVolume);
}

Bounds bounds(const TriangleMesh& mesh) {
    Bounds b;
    if (mesh.positions.empty()) return b;
    b.empty = false;
    b.min = b.max = toVec(mesh.positions.front());
    for (const auto& p : mesh.positions) {
        for (int k = 0; k < 3; ++k) {
            b.min[k] = std::min(b.min[k], static_cast<double>(p[static_cast<std::size_t>(k)]));
            b.max[k] = std::max(b.max[k], static_cast<double>(p[static_cast<std::size_t>(k)]));
        }
    }
    return b;
}

}  // namespace isolab::geom
