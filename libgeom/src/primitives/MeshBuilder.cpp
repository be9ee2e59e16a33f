#include "primitives/MeshBuilder.h"

namespace isolab::geom::detail {

void appendPolygonTriangles(std::span<const std::uint32_t> loop, PolygonSplit split, std::uint32_t centre,
                            std::vector<std::array<std::uint32_t, 3>>& out) {
    const std::size_t n = loop.size();
    if (n < 3) return;
    switch (split) {
        case PolygonSplit::CentreVertex:
            for (std::size_t i = 0; i < n; ++i) out.push_back({centre, loop[i], loop[(i + 1) % n]});
            break;
        case PolygonSplit::Fan:
            for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({loop[0], loop[i], loop[i + 1]});
            break;
        case PolygonSplit::Strip: {
            // Zig-zag from edge (0, 1) to the opposite side: 0, 1, n−1, 2, n−2, ... Every other
            // triangle of a strip is wound backwards, so swap its first two vertices.
            std::uint32_t order[3] = {loop[0], loop[1], 0};
            std::size_t lo = 2, hi = n - 1, k = 0;
            bool fromHigh = true;
            while (lo <= hi) {
                order[2] = fromHigh ? loop[hi--] : loop[lo++];
                fromHigh = !fromHigh;
                if (k % 2 == 0) out.push_back({order[0], order[1], order[2]});
                else out.push_back({order[1], order[0], order[2]});
                order[0] = order[1];
                order[1] = order[2];
                ++k;
            }
            break;
        }
    }
}

void MeshBuilder::polygon(const std::vector<std::uint32_t>& loop, PolygonSplit split, std::uint32_t centre) {
    std::vector<std::array<std::uint32_t, 3>> triangles;
    appendPolygonTriangles(loop, split, centre, triangles);
    for (const auto& t : triangles) triangle(t[0], t[1], t[2]);
}

void stitchRows(MeshBuilder& b, const std::vector<Row>& rows, int segments, bool periodic) {
    const auto s = static_cast<std::uint32_t>(segments);
    for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
        const Row& lo = rows[k];
        const Row& hi = rows[k + 1];
        for (std::uint32_t j = 0; j < s; ++j) {
            const std::uint32_t j1 = periodic ? (j + 1) % s : j + 1;
            if (lo.pole && hi.pole) continue;
            if (lo.pole) {
                b.triangle(lo.first, hi.first + j1, hi.first + j);
            } else if (hi.pole) {
                b.triangle(lo.first + j, lo.first + j1, hi.first);
            } else {
                b.triangle(lo.first + j, lo.first + j1, hi.first + j1);
                b.triangle(lo.first + j, hi.first + j1, hi.first + j);
            }
        }
    }
}

}  // namespace isolab::geom::detail
