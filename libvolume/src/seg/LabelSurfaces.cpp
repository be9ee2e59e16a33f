// Multi-label surface nets (LabelSurfaces.h).
#include "isolab/volume/LabelSurfaces.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "isolab/geom/MeshNormals.h"

namespace isolab::volume {

namespace {

/// One boundary face between the voxel below (low) and above (high) it along an axis (its corners,
/// counter-clockwise seen from +axis in index space, are kept apart as slots).
struct Face {
    int64_t lowVoxel, highVoxel;     ///< linear voxel indices, -1 outside the volume
    Label low, high;
};

struct Grid {
    Dims d;
    int64_t cx, cy;  ///< corner grid strides: corners are (d0 + 1) x (d1 + 1) x (d2 + 1)
    int64_t corner(int64_t i, int64_t j, int64_t k) const { return i + cx * (j + cy * k); }
    std::array<int64_t, 3> cornerIndex(int64_t id) const { return {id % cx, (id / cx) % cy, id / (cx * cy)}; }
};

/// The patient position of continuous voxel coordinates, extrapolated linearly beyond the first
/// and last slice (patientFromVoxel clamps k when the slices are uneven).
Vec3d positionOf(const VolumeGeometry& g, int64_t slices, double i, double j, double k) {
    if (g.isAffine() || (k >= 0 && k <= static_cast<double>(slices - 1))) return g.patientFromVoxel(i, j, k);
    const double edge = k < 0 ? 0.0 : static_cast<double>(slices - 1);
    const Mat3d jac = g.jacobian(k < 0 ? 0 : slices - 1, slices);
    return g.patientFromVoxel(i, j, edge) + jac.column(2) * (k - edge);
}

/// The face-connected component (its smallest member's bit) of the voxel at bit @p start among
/// the set bits of @p mask (the 2x2x2 voxels around a corner; bit = dx + 2 dy + 4 dz).
int componentOf(unsigned mask, int start) {
    unsigned seen = 1u << start, frontier = seen;
    while (frontier) {
        unsigned next = 0;
        for (int b = 0; b < 8; ++b) {
            if (!(frontier & (1u << b))) continue;
            for (int axis : {1, 2, 4}) {
                const unsigned n = 1u << (b ^ axis);
                if ((mask & n) && !(seen & n)) next |= n;
            }
        }
        seen |= next;
        frontier = next;
    }
    return __builtin_ctz(seen);
}

}  // namespace

Result<std::vector<LabelSurface>> labelSurfaces(const Volume& labels, const LabelSurfaceOptions& options, const MemoryBudget& budget) {
    using Out = Result<std::vector<LabelSurface>>;
    if (labels.scalarType() != ScalarType::UInt16) return Out::failure("a label map holds uint16 labels");
    const Dims d = labels.dims();
    const Grid grid{d, d[0] + 1, d[1] + 1};
    const Label* v = labels.dataAs<Label>();
    std::vector<char> wanted(65536, 0);
    if (options.labels.empty()) {
        for (Label l : labelsPresent(labels)) wanted[l] = 1;
    } else {
        for (Label l : options.labels)
            if (l != 0) wanted[l] = 1;
    }
    auto labelAt = [&](int64_t i, int64_t j, int64_t k) -> Label {
        if (i < 0 || j < 0 || k < 0 || i >= d[0] || j >= d[1] || k >= d[2]) return 0;
        return v[labels.index(i, j, k)];
    };
    auto voxelAt = [&](int64_t i, int64_t j, int64_t k) -> int64_t {
        if (i < 0 || j < 0 || k < 0 || i >= d[0] || j >= d[1] || k >= d[2]) return -1;
        return labels.index(i, j, k);
    };

    // 1. The faces between different labels (at least one side wanted), voxel layer by layer. The
    // faces of voxel layer k touch corner layers k and k + 1 only: each corner gets its slot (its
    // index in cornerIds) from a dense map of those two layers, in the order corners first appear.
    std::vector<Face> faces;
    std::vector<std::array<uint32_t, 4>> faceSlots;
    std::vector<int64_t> cornerIds;
    constexpr uint32_t kUnset = 0xffffffffu;
    const int64_t layerCorners = grid.cx * grid.cy;
    if (auto ok = budget.check(static_cast<uint64_t>(2 * layerCorners), sizeof(uint32_t), "the segment surfaces"); !ok) return Out::failureFrom(ok);
    std::array<std::vector<uint32_t>, 2> layerSlots{std::vector<uint32_t>(static_cast<std::size_t>(layerCorners), kUnset),
                                                    std::vector<uint32_t>(static_cast<std::size_t>(layerCorners), kUnset)};
    auto slotOf = [&](int64_t ci, int64_t cj, int64_t ck) {
        uint32_t& slot = layerSlots[static_cast<std::size_t>(ck & 1)][static_cast<std::size_t>(ci + grid.cx * cj)];
        if (slot == kUnset) {
            slot = static_cast<uint32_t>(cornerIds.size());
            cornerIds.push_back(grid.corner(ci, cj, ck));
        }
        return slot;
    };
    for (int64_t k = -1; k < d[2]; ++k) {
        if (options.progress && !options.progress(0.4 * static_cast<double>(k + 1) / static_cast<double>(d[2] + 1)))
            return Out::failure("cancelled");
        // Corner layer k + 1 is new: its map is the one layer k - 1 used.
        std::fill(layerSlots[static_cast<std::size_t>((k + 1) & 1)].begin(), layerSlots[static_cast<std::size_t>((k + 1) & 1)].end(), kUnset);
        for (int64_t j = -1; j < d[1]; ++j) {
            const bool interiorRow = k >= 0 && j >= 0 && k + 1 < d[2] && j + 1 < d[1];
            const Label* row = interiorRow ? v + labels.index(0, j, k) : nullptr;
            const int64_t dy = d[0], dz = d[0] * d[1];
            for (int64_t i = -1; i < d[0]; ++i) {
                // The common case first: a voxel with its three forward neighbours inside and equal.
                if (interiorRow && i >= 0 && i + 1 < d[0]) {
                    const Label x = row[i];
                    if (row[i + 1] == x && row[i + dy] == x && row[i + dz] == x) continue;
                }
                const Label here = labelAt(i, j, k);
                for (int axis = 0; axis < 3; ++axis) {
                    std::array<int64_t, 3> p{i, j, k}, q = p;
                    q[axis] += 1;
                    // Only pairs with at least one voxel inside along the other axes.
                    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
                    if (p[b] < 0 || p[c] < 0) continue;
                    const Label there = labelAt(q[0], q[1], q[2]);
                    if (here == there || (!wanted[here] && !wanted[there])) continue;
                    Face f;
                    f.low = here;
                    f.high = there;
                    f.lowVoxel = voxelAt(p[0], p[1], p[2]);
                    f.highVoxel = voxelAt(q[0], q[1], q[2]);
                    // Corners: along axis at q[axis]; (0,0), (1,0), (1,1), (0,1) in (b, c).
                    static constexpr int kOffsets[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
                    std::array<uint32_t, 4> slots{};
                    for (int n = 0; n < 4; ++n) {
                        std::array<int64_t, 3> cc{};
                        cc[axis] = q[axis];
                        cc[b] = p[b] + kOffsets[n][0];
                        cc[c] = p[c] + kOffsets[n][1];
                        slots[static_cast<std::size_t>(n)] = slotOf(cc[0], cc[1], cc[2]);
                    }
                    faces.push_back(f);
                    faceSlots.push_back(slots);
                }
            }
        }
    }
    if (auto ok = budget.check(faces.size() * 3, sizeof(Face), "the segment surfaces"); !ok) return Out::failureFrom(ok);
    layerSlots = {};

    // 2. One position per corner, shared by all segments.
    std::vector<Vec3d> index(cornerIds.size()), home(cornerIds.size());  // continuous voxel coordinates
    for (std::size_t s = 0; s < cornerIds.size(); ++s) {
        const auto c = grid.cornerIndex(cornerIds[s]);
        home[s] = index[s] = Vec3d{static_cast<double>(c[0]) - 0.5, static_cast<double>(c[1]) - 0.5, static_cast<double>(c[2]) - 0.5};
    }

    // 3. Constrained smoothing along the boundaries' edges (all segments' alike).
    if (options.smoothingIterations > 0 && !faces.empty()) {
        std::vector<std::pair<uint32_t, uint32_t>> edges;
        edges.reserve(faces.size() * 4);
        for (const auto& s : faceSlots)
            for (int e = 0; e < 4; ++e) {
                uint32_t a = s[static_cast<std::size_t>(e)], b = s[static_cast<std::size_t>((e + 1) % 4)];
                edges.emplace_back(std::min(a, b), std::max(a, b));
            }
        std::sort(edges.begin(), edges.end());
        edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
        std::vector<uint32_t> start(cornerIds.size() + 1, 0), neighbours(edges.size() * 2);
        for (const auto& [a, b] : edges) ++start[a + 1], ++start[b + 1];
        for (std::size_t s = 0; s < cornerIds.size(); ++s) start[s + 1] += start[s];
        std::vector<uint32_t> fill(start.begin(), start.end() - 1);
        for (const auto& [a, b] : edges) neighbours[fill[a]++] = b, neighbours[fill[b]++] = a;
        std::vector<Vec3d> next(index.size());
        // Taubin's lambda|mu smoothing (a shrinking step, then an inflating one; pass band 0.1), so
        // convex segments keep their volume.
        const double lambda = options.relaxation, mu = 1.0 / (0.1 - 1.0 / lambda);
        for (int it = 0; it < 2 * options.smoothingIterations; ++it) {
            if (options.progress && !options.progress(0.4 + 0.2 * it / options.smoothingIterations)) return Out::failure("cancelled");
            const double step = it % 2 == 0 ? lambda : mu;
            for (std::size_t s = 0; s < index.size(); ++s) {
                Vec3d mean;
                for (uint32_t n = start[s]; n < start[s + 1]; ++n) mean += index[neighbours[n]];
                mean = mean / static_cast<double>(start[s + 1] - start[s]);
                Vec3d p = index[s] + (mean - index[s]) * step;
                p.x = std::clamp(p.x, home[s].x - 0.5, home[s].x + 0.5);
                p.y = std::clamp(p.y, home[s].y - 0.5, home[s].y + 0.5);
                p.z = std::clamp(p.z, home[s].z - 0.5, home[s].z + 0.5);
                next[s] = p;
            }
            index.swap(next);
        }
    }
    std::vector<std::array<float, 3>> patient(index.size());
    for (std::size_t s = 0; s < index.size(); ++s) {
        const Vec3d p = positionOf(labels.geometry, d[2], index[s].x, index[s].y, index[s].z);
        patient[s] = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
    }
    // Index space is mapped with its handedness: flip the winding when it mirrors.
    const bool mirrored = labels.geometry.jacobian(0, d[2]).determinant() < 0;

    // 4. Each segment's mesh: a vertex per (corner, face-connected part of the segment there).
    std::vector<int> meshOf(65536, -1);
    std::vector<LabelSurface> out;
    auto meshFor = [&](Label l) -> std::size_t {
        if (meshOf[l] < 0) {
            meshOf[l] = static_cast<int>(out.size());
            out.push_back({l, {}});
        }
        return static_cast<std::size_t>(meshOf[l]);
    };
    // The vertices made at each corner: a short list per corner slot (label, component, mesh vertex).
    struct CornerVertex {
        Label label;
        uint8_t component;
        uint32_t vertex;
        uint32_t next;
    };
    constexpr uint32_t kNone = 0xffffffffu;
    std::vector<uint32_t> firstAt(cornerIds.size(), kNone);
    std::vector<CornerVertex> cornerVertices;
    cornerVertices.reserve(cornerIds.size() * 2);
    auto vertex = [&](std::size_t m, uint32_t s, Label l, int64_t voxel) -> uint32_t {
        // The 2x2x2 voxels around the corner and which of them carry l.
        const auto c = grid.cornerIndex(cornerIds[s]);
        unsigned mask = 0;
        int self = 0;
        const bool inside = c[0] >= 1 && c[1] >= 1 && c[2] >= 1 && c[0] < d[0] && c[1] < d[1] && c[2] < d[2];
        const int64_t base = inside ? labels.index(c[0] - 1, c[1] - 1, c[2] - 1) : -1;
        for (int b = 0; b < 8; ++b) {
            const int64_t i = c[0] - 1 + (b & 1), j = c[1] - 1 + ((b >> 1) & 1), k = c[2] - 1 + ((b >> 2) & 1);
            const int64_t n = inside ? base + (b & 1) + ((b >> 1) & 1) * d[0] + ((b >> 2) & 1) * d[0] * d[1] : voxelAt(i, j, k);
            if (n >= 0 && v[n] == l) mask |= 1u << b;
            if (n == voxel && voxel >= 0) self = b;
        }
        const auto component = static_cast<uint8_t>(componentOf(mask, self));
        for (uint32_t e = firstAt[s]; e != kNone; e = cornerVertices[e].next)
            if (cornerVertices[e].label == l && cornerVertices[e].component == component) return cornerVertices[e].vertex;
        const auto made = static_cast<uint32_t>(out[m].mesh.positions.size());
        out[m].mesh.positions.push_back(patient[s]);
        cornerVertices.push_back({l, component, made, firstAt[s]});
        firstAt[s] = static_cast<uint32_t>(cornerVertices.size() - 1);
        return made;
    };
    for (std::size_t n = 0; n < faces.size(); ++n) {
        if (options.progress && n % 65536 == 0 && !options.progress(0.8 + 0.2 * static_cast<double>(n) / static_cast<double>(faces.size())))
            return Out::failure("cancelled");
        const Face& f = faces[n];
        const auto& s = faceSlots[n];
        // The same diagonal for both sides: the shorter one (ties: through corner 0).
        auto length2 = [&](uint32_t a, uint32_t b) {
            double sum = 0;
            for (int x = 0; x < 3; ++x) sum += double(patient[a][x] - patient[b][x]) * double(patient[a][x] - patient[b][x]);
            return sum;
        };
        const bool diagonal02 = length2(s[0], s[2]) <= length2(s[1], s[3]);
        for (int side = 0; side < 2; ++side) {
            const Label l = side == 0 ? f.low : f.high;
            if (l == 0 || !wanted[l]) continue;
            const int64_t voxel = side == 0 ? f.lowVoxel : f.highVoxel;
            const std::size_t m = meshFor(l);
            std::array<uint32_t, 4> q;
            for (int c = 0; c < 4; ++c) q[static_cast<std::size_t>(c)] = vertex(m, s[static_cast<std::size_t>(c)], l, voxel);
            // Counter-clockwise order faces +axis: outward for the low side; reversed for the high side.
            const bool reverse = (side == 1) != mirrored;
            auto& tris = out[m].mesh.triangles;
            if (diagonal02) {
                tris.push_back({q[0], q[1], q[2]});
                tris.push_back({q[0], q[2], q[3]});
            } else {
                tris.push_back({q[0], q[1], q[3]});
                tris.push_back({q[1], q[2], q[3]});
            }
            if (reverse) {
                std::swap(tris[tris.size() - 1][1], tris[tris.size() - 1][2]);
                std::swap(tris[tris.size() - 2][1], tris[tris.size() - 2][2]);
            }
        }
    }
    std::sort(out.begin(), out.end(), [](const LabelSurface& a, const LabelSurface& b) { return a.label < b.label; });
    if (options.normals)
        for (auto& s : out) geom::computeVertexNormals(s.mesh);
    return out;
}

}  // namespace isolab::volume
