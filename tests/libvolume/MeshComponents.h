#pragma once
// Per-component topology of a triangle mesh, for the isosurface suites (Mc33Test, Mc33TiesTest).
#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <vector>

#include "isolab/geom/TriangleMesh.h"

namespace isolab::test {

/// Euler characteristic V − E + F of every connected component (by shared vertices), sorted.
inline std::vector<long long> componentEulerCharacteristics(const geom::TriangleMesh& mesh) {
    std::vector<uint32_t> parent(mesh.positions.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (const auto& t : mesh.triangles) {
        parent[find(t[1])] = find(t[0]);
        parent[find(t[2])] = find(t[0]);
    }
    std::map<uint32_t, long long> chi;
    std::set<uint32_t> used;
    for (const auto& t : mesh.triangles)
        for (uint32_t v : t) used.insert(v);
    for (uint32_t v : used) chi[find(v)] += 1;
    std::set<std::pair<uint32_t, uint32_t>> edges;
    for (const auto& t : mesh.triangles) {
        chi[find(t[0])] += 1;
        for (int e = 0; e < 3; ++e) {
            const uint32_t a = t[static_cast<std::size_t>(e)], b = t[static_cast<std::size_t>((e + 1) % 3)];
            edges.insert({std::min(a, b), std::max(a, b)});
        }
    }
    for (const auto& [a, b] : edges) chi[find(a)] -= 1;
    std::vector<long long> out;
    for (const auto& [root, value] : chi) out.push_back(value);
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace isolab::test
