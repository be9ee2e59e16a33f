#pragma once
// Comparing two triangle meshes as sets: vertices matched by position (within a tolerance, mm),
// then triangles compared as oriented index triples. Used by the streamed and sparse suites and the
// golden files (tests/golden).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "isolab/geom/TriangleMesh.h"

namespace isolab::test {

struct MeshDifference {
    bool sameCounts = false;
    std::size_t unmatchedVertices = 0;    ///< vertices of b with no vertex of a within the tolerance
    std::size_t differentTriangles = 0;   ///< triangles of b (mapped) not in a, plus the reverse
    double maxNormalDifference = 0;       ///< over matched vertices (when both have normals)
    bool identical() const { return sameCounts && unmatchedVertices == 0 && differentTriangles == 0; }
    std::string text() const {
        return "counts " + std::string(sameCounts ? "equal" : "differ") + ", unmatched vertices " + std::to_string(unmatchedVertices) +
               ", different triangles " + std::to_string(differentTriangles) + ", max normal difference " + std::to_string(maxNormalDifference);
    }
};

inline MeshDifference compareMeshes(const geom::TriangleMesh& a, const geom::TriangleMesh& b, double toleranceMm = 5e-5) {
    MeshDifference d;
    d.sameCounts = a.positions.size() == b.positions.size() && a.triangles.size() == b.triangles.size();
    const double cell = 2 * toleranceMm;
    auto key = [&](int64_t x, int64_t y, int64_t z) { return (uint64_t(x) * 73856093u) ^ (uint64_t(y) * 19349663u) ^ (uint64_t(z) * 83492791u); };
    std::unordered_multimap<uint64_t, uint32_t> grid;
    grid.reserve(a.positions.size());
    auto cellOf = [&](const std::array<float, 3>& p, int axis) { return static_cast<int64_t>(std::floor(double(p[std::size_t(axis)]) / cell)); };
    for (uint32_t v = 0; v < a.positions.size(); ++v) grid.emplace(key(cellOf(a.positions[v], 0), cellOf(a.positions[v], 1), cellOf(a.positions[v], 2)), v);
    std::vector<uint32_t> map(b.positions.size(), UINT32_MAX);
    for (uint32_t v = 0; v < b.positions.size(); ++v) {
        const auto& p = b.positions[v];
        double best = toleranceMm;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto range = grid.equal_range(key(cellOf(p, 0) + dx, cellOf(p, 1) + dy, cellOf(p, 2) + dz));
                    for (auto it = range.first; it != range.second; ++it) {
                        const auto& q = a.positions[it->second];
                        const double dist = std::max({std::abs(double(p[0]) - q[0]), std::abs(double(p[1]) - q[1]), std::abs(double(p[2]) - q[2])});
                        if (dist <= best) {
                            best = dist;
                            map[v] = it->second;
                        }
                    }
                }
        if (map[v] == UINT32_MAX) {
            ++d.unmatchedVertices;
            continue;
        }
        if (a.hasNormals() && b.hasNormals())
            for (int c = 0; c < 3; ++c)
                d.maxNormalDifference = std::max(d.maxNormalDifference, std::abs(double(a.normals[map[v]][std::size_t(c)]) - b.normals[v][std::size_t(c)]));
    }
    // Oriented triples, rotated so the smallest index comes first.
    auto canonical = [](std::array<uint32_t, 3> t) {
        while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
        return t;
    };
    std::vector<std::array<uint32_t, 3>> ta, tb;
    ta.reserve(a.triangles.size());
    tb.reserve(b.triangles.size());
    for (const auto& t : a.triangles) ta.push_back(canonical(t));
    for (const auto& t : b.triangles) {
        if (map[t[0]] == UINT32_MAX || map[t[1]] == UINT32_MAX || map[t[2]] == UINT32_MAX) {
            ++d.differentTriangles;
            continue;
        }
        tb.push_back(canonical({map[t[0]], map[t[1]], map[t[2]]}));
    }
    std::sort(ta.begin(), ta.end());
    std::sort(tb.begin(), tb.end());
    std::vector<std::array<uint32_t, 3>> onlyOne;
    std::set_symmetric_difference(ta.begin(), ta.end(), tb.begin(), tb.end(), std::back_inserter(onlyOne));
    d.differentTriangles += onlyOne.size();
    return d;
}

}  // namespace isolab::test
