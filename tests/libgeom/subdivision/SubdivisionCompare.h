#pragma once
// Comparing two refined meshes in the tests: vertex by vertex in the same order, or (for peers
// that number vertices their own way, such as Hbr) by a unique nearest match on a grid.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "isolab/geom/PolygonMesh.h"

namespace isolab::geom::test {

/// The largest coordinate distance between vertices of the same index (meshes of equal size).
inline double maxIndexedDistance(const PolygonMesh& a, const PolygonMesh& b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.points.size(); ++i) worst = std::max(worst, distance(a.points[i], b.points[i]));
    return worst;
}

/// How many faces of @p a are not a rotation of the face of @p b at the same index.
inline std::size_t facesNotMatching(const PolygonMesh& a, const PolygonMesh& b) {
    std::size_t bad = 0;
    for (std::size_t f = 0; f < a.faceCount(); ++f) {
        const auto fa = a.face(f), fb = b.face(f);
        bool same = false;
        if (fa.size() == fb.size())
            for (std::size_t r = 0; r < fa.size() && !same; ++r) {
                same = true;
                for (std::size_t i = 0; i < fa.size() && same; ++i) same = fa[i] == fb[(i + r) % fb.size()];
            }
        bad += !same;
    }
    return bad;
}

/// For each point of @p ours, the index of the one point of @p theirs within @p tolerance, or
/// nullopt when some point has none or several (a grid of cell 4 x tolerance).
inline std::optional<std::vector<std::uint32_t>> matchPoints(const std::vector<Point3>& ours, const std::vector<Point3>& theirs, double tolerance) {
    const double cell = 4 * tolerance;
    const auto key = [cell](long long i, long long j, long long k) { return (i * 73856093LL) ^ (j * 19349663LL) ^ (k * 83492791LL); };
    std::unordered_multimap<long long, std::uint32_t> grid;
    for (std::uint32_t i = 0; i < theirs.size(); ++i)
        grid.emplace(key(std::llround(theirs[i].x / cell), std::llround(theirs[i].y / cell), std::llround(theirs[i].z / cell)), i);
    std::vector<std::uint32_t> map(ours.size());
    for (std::size_t i = 0; i < ours.size(); ++i) {
        const long long ci = std::llround(ours[i].x / cell), cj = std::llround(ours[i].y / cell), ck = std::llround(ours[i].z / cell);
        int found = 0;
        for (long long di = -1; di <= 1; ++di)
            for (long long dj = -1; dj <= 1; ++dj)
                for (long long dk = -1; dk <= 1; ++dk) {
                    const auto range = grid.equal_range(key(ci + di, cj + dj, ck + dk));
                    for (auto it = range.first; it != range.second; ++it)
                        if (distance(ours[i], theirs[it->second]) <= tolerance) {
                            if (found && map[i] == it->second) continue;  // a hash collision of two cells
                            map[i] = it->second;
                            ++found;
                        }
                }
        if (found != 1) return std::nullopt;
    }
    return map;
}

}  // namespace isolab::geom::test
