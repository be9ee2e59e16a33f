// Isosurfaces of sparse grids (Sparse.h): the cells of the dense engine (Marching Cubes 33,
// iso/Mc33Topology.h, or the reference table) run block by block over the grid's leaf nodes, with
// the dense engine's vertex and normal formulas (iso/GridVertex.h), so that with tolerance 0 the
// triangles are those of extractIsosurface on the dense volume.
//
// Blocks. A block is an 8³ brick of sample points [o, o + 8) aligned with OpenVDB's leaf nodes.
// It owns the grid edges that start at its points and the cells whose lower corner is one of them.
// Its cells read the points [o, o + 8], the gradients at those points the samples [o - 1, o + 9]:
// an 11³ cube gathered straight from the buffers of the 27 leaves around it (one probe each, no
// per-voxel accessor lookup), or from a tile's or the background's value where there is no leaf.
//
// Which blocks. A cut edge has an endpoint on the far side of the level from the background (the
// level is kept further than the tolerance from it, and inactive voxels of a dense-made grid are
// within the tolerance of the background; in a narrow-band level set the surface lies inside the
// band), that is a voxel of a leaf or of an active tile. The edge starts in that voxel's block or
// in one of its neighbours at -8 along the axes, so the blocks of the non-empty leaves and of the
// rims of active tiles, with those neighbours, hold every cut edge. A block whose points lie in
// tiles or the background on one side of the level is dropped before any sample is read.
//
// Welding. A block numbers its own vertices (edges it owns, then its cells' interior vertices) and
// lists the ones on its three lower faces by block-local edge code (sorted); an edge its cells use
// that starts in one of the seven blocks above it is a foreign reference, resolved after a prefix
// sum over the blocks by a binary search in that block's list. Both passes run over blocks with
// geom::parallelFor (oneTBB); ids are prefix sums in block order, so the mesh is the same for every
// thread count.
#include <openvdb/tools/Statistics.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>

#include "iso/CaseTable.h"
#include "iso/GridVertex.h"
#include "iso/Mc33Cell.h"
#include "iso/Mc33Topology.h"
#include "isolab/geom/Parallel.h"
#include "sparse/SparseImpl.h"

namespace isolab::volume {
namespace {

using geom::TriangleMesh;
using Accessor = openvdb::FloatGrid::ConstAccessor;

std::size_t u(int64_t i) { return static_cast<std::size_t>(i); }

constexpr int kCube = 11;                        // samples per axis gathered for a block: [o - 1, o + 9]
constexpr int kPoints = 9;                       // points per axis its cells and edges read: [o, o + 8]
constexpr uint32_t kForeign = 0x80000000u;      // a triangle corner that names a foreign reference

struct BlockKey {
    int32_t x = 0, y = 0, z = 0;  // block origin / 8
    auto operator<=>(const BlockKey& o) const {
        if (z != o.z) return z <=> o.z;
        if (y != o.y) return y <=> o.y;
        return x <=> o.x;
    }
    bool operator==(const BlockKey&) const = default;
};

struct BlockOutput {
    std::vector<std::array<float, 3>> positions, normals;
    std::vector<std::array<uint32_t, 3>> triangles;  ///< own ids, or kForeign | index in foreign
    std::vector<uint64_t> exports;                   ///< (edge code << 32) | own id, for edges on the lower faces, sorted
    std::vector<uint32_t> foreign;                   ///< (direction << 16) | edge code in that block
    std::size_t bytes() const {
        return positions.capacity() * 12 + normals.capacity() * 12 + triangles.capacity() * 12 + exports.capacity() * 8 + foreign.capacity() * 4;
    }
};

/// Per-task scratch: the gathered samples, inside flags and the edge → reference table of a block.
struct Scratch {
    std::array<float, kCube * kCube * kCube> samples{};
    std::array<uint16_t, kPoints * kPoints> rows{};  ///< inside flags, bit x of rows[y + 9z]
    std::array<uint32_t, kPoints * kPoints * kPoints * 3> edgeRef{};
    std::array<uint32_t, kPoints * kPoints * kPoints * 3> stamp{};
    std::array<Vec3d, kPoints * kPoints * kPoints> gradients{};
    std::array<uint32_t, kPoints * kPoints * kPoints> gradientStamp{};
    uint32_t generation = 0;
    std::array<int64_t, 3> o{};  ///< the block's first point
    detail::Mc33Polygons polygons;
};

struct Counters {
    uint64_t ambiguous = 0, tests = 0, tunnels = 0, interior = 0;
};

/// Block-local code of the edge from point p (each coordinate in [0, 8)) along axis.
uint32_t edgeCode(int x, int y, int z, int axis) { return uint32_t(((z * 8 + y) * 8 + x) * 3 + axis); }

class BlockExtractor {
public:
    BlockExtractor(const SparseVolume::Impl& impl, const IsoOptions& options, const std::vector<Mat3d>& jacobianInverseT)
        : m_level(options.level), m_normals(options.normals), m_mc33(options.method == IsoMethod::MC33), m_table(detail::mc33Table()),
          m_reference(detail::caseTable(detail::FaceRule::JoinInside)), m_jacobianInverseT(jacobianInverseT) {
        for (int a = 0; a < 3; ++a) m_n[a] = impl.dims[u(a)];
        const auto& g = impl.geometry;
        m_slicePositions.resize(u(m_n[2]));
        for (int64_t k = 0; k < m_n[2]; ++k) m_slicePositions[u(k)] = g.patientFromVoxel(0, 0, double(k));
        m_rowStep = g.direction.column(0) * g.spacingMm[0];
        m_columnStep = g.direction.column(1) * g.spacingMm[1];
        m_bounds = {{0, 0, 0}, {m_n[0] - 1, m_n[1] - 1, m_n[2] - 1}};
    }

    void run(const BlockKey& key, Accessor& accessor, Scratch& s, BlockOutput& out, Counters& counters) const {
        s.o = {int64_t(key.x) * 8, int64_t(key.y) * 8, int64_t(key.z) * 8};
        gather(accessor, s);
        // Points of the block's cells and edges that lie in the grid: [0, extent) per axis.
        int extent[3];
        for (int a = 0; a < 3; ++a) extent[a] = static_cast<int>(std::min<int64_t>(kPoints, m_n[a] - s.o[u(a)]));
        // Inside flags as rows of bits along x (bit x of rows[y + 9z]), 0 outside the grid.
        uint16_t any = 0, all = 0x1ff;
        for (int z = 0; z < kPoints; ++z)
            for (int y = 0; y < kPoints; ++y) {
                uint16_t row = 0;
                if (z < extent[2] && y < extent[1]) {
                    const float* values = &s.samples[u(1 + kCube * ((y + 1) + kCube * (z + 1)))];
                    for (int x = 0; x < extent[0]; ++x) row = static_cast<uint16_t>(row | uint16_t(static_cast<double>(values[x]) >= m_level) << x);  // NaN is outside
                    any |= row;
                    all &= row | static_cast<uint16_t>(~((1u << extent[0]) - 1));
                }
                s.rows[u(y + kPoints * z)] = row;
            }
        if (any == 0 || all == 0x1ff) return;
        if (++s.generation == 0) {
            s.stamp.fill(0);
            s.gradientStamp.fill(0);
            s.generation = 1;
        }
        emitOwnedVertices(s, out, extent);
        emitCells(s, out, extent, counters);
    }

private:
    static int point(int x, int y, int z) { return x + kPoints * (y + kPoints * z); }
    static int slot(int x, int y, int z, int axis) { return point(x, y, z) * 3 + axis; }
    /// The gathered sample at block point (x, y, z), each in [-1, 9].
    static float sample(const Scratch& s, int x, int y, int z) { return s.samples[u((x + 1) + kCube * ((y + 1) + kCube * (z + 1)))]; }

    void gather(Accessor& accessor, Scratch& s) const {
        // Without normals no gradient reads the samples at o - 1 and o + 9: the 8 leaves at o + 8·{0, 1}³.
        const int from = m_normals ? -1 : 0;
        for (int dz = from; dz <= 1; ++dz)
            for (int dy = from; dy <= 1; ++dy)
                for (int dx = from; dx <= 1; ++dx) {
                    // Leaf-local range [lo, hi) per axis and the cube index of leaf-local 0.
                    const int d[3] = {dx, dy, dz};
                    int lo[3], hi[3], base[3];
                    for (int a = 0; a < 3; ++a) {
                        lo[a] = d[a] < 0 ? 7 : 0;
                        hi[a] = d[a] > 0 ? (m_normals ? 2 : 1) : 8;
                        base[a] = d[a] < 0 ? -7 : d[a] == 0 ? 1 : 9;
                    }
                    const openvdb::Coord origin(int(s.o[0] + 8 * dx), int(s.o[1] + 8 * dy), int(s.o[2] + 8 * dz));
                    if (const auto* leaf = accessor.probeConstLeaf(origin)) {
                        const float* data = leaf->buffer().data();
                        for (int z = lo[2]; z < hi[2]; ++z)
                            for (int y = lo[1]; y < hi[1]; ++y) {
                                float* row = &s.samples[u(base[0] + kCube * ((y + base[1]) + kCube * (z + base[2])))];
                                for (int x = lo[0]; x < hi[0]; ++x) row[x] = data[(x << 6) | (y << 3) | z];  // OpenVDB: z fastest
                            }
                    } else {
                        const float value = accessor.getValue(origin);  // a tile's or the background
                        for (int z = lo[2]; z < hi[2]; ++z)
                            for (int y = lo[1]; y < hi[1]; ++y) {
                                float* row = &s.samples[u(base[0] + kCube * ((y + base[1]) + kCube * (z + base[2])))];
                                for (int x = lo[0]; x < hi[0]; ++x) row[x] = value;
                            }
                    }
                }
    }

    /// The dense engine's vertex on the edge from block point p along axis (FlyingEdges33.cpp's
    /// edgeVertex: positions from the slice origins and the row and column steps).
    void edgeVertex(Scratch& s, int x, int y, int z, int axis, Vec3d& position, Vec3d& normal) const {
        const int x2 = x + (axis == 0), y2 = y + (axis == 1), z2 = z + (axis == 2);
        const double va = static_cast<double>(sample(s, x, y, z)), vb = static_cast<double>(sample(s, x2, y2, z2));
        const double t = detail::edgeParameter(m_level, va, vb);
        const int64_t i = s.o[0] + x, j = s.o[1] + y, k = s.o[2] + z;
        const Vec3d pa = gridPoint(i, j, k), pb = gridPoint(i + (axis == 0), j + (axis == 1), k + (axis == 2));
        position = pa + (pb - pa) * t;
        if (m_normals) normal = detail::edgeNormal(gradient(s, x, y, z), gradient(s, x2, y2, z2), t);
    }

    Vec3d gridPoint(int64_t i, int64_t j, int64_t k) const { return m_slicePositions[u(k)] + m_rowStep * double(i) + m_columnStep * double(j); }

    /// The gradient at block point (x, y, z) in [0, 8]³, computed once per block (up to six edges share it).
    const Vec3d& gradient(Scratch& s, int x, int y, int z) const {
        const auto at = u(point(x, y, z));
        if (s.gradientStamp[at] == s.generation) return s.gradients[at];
        const int64_t ox = s.o[0], oy = s.o[1], oz = s.o[2];
        auto value = [&](int64_t a, int64_t b, int64_t c) { return static_cast<double>(sample(s, int(a - ox), int(b - oy), int(c - oz))); };
        s.gradients[at] = detail::gridGradient(value, m_bounds, m_jacobianInverseT[u(oz + z)], ox + x, oy + y, oz + z);
        s.gradientStamp[at] = s.generation;
        return s.gradients[at];
    }

    uint32_t store(BlockOutput& out, const Vec3d& p, const Vec3d& n) const {
        out.positions.push_back({float(p.x), float(p.y), float(p.z)});
        if (m_normals) out.normals.push_back({float(n.x), float(n.y), float(n.z)});
        return static_cast<uint32_t>(out.positions.size() - 1);
    }

    void emitOwnedVertices(Scratch& s, BlockOutput& out, const int extent[3]) const {
        Vec3d p, n;
        auto emit = [&](int x, int y, int z, int axis) {
            edgeVertex(s, x, y, z, axis, p, n);
            const uint32_t id = store(out, p, n);
            const auto at = u(slot(x, y, z, axis));
            s.edgeRef[at] = id;
            s.stamp[at] = s.generation;
            if (x == 0 || y == 0 || z == 0) out.exports.push_back((uint64_t(edgeCode(x, y, z, axis)) << 32) | id);
        };
        auto forBits = [](unsigned bits, auto&& f) {
            while (bits) {
                f(std::countr_zero(bits));
                bits &= bits - 1;
            }
        };
        const int ez = std::min(8, extent[2]), ey = std::min(8, extent[1]);
        const unsigned points = (1u << std::min(8, extent[0])) - 1, xEdges = (1u << std::min(8, extent[0] - 1)) - 1;
        for (int z = 0; z < ez; ++z)
            for (int y = 0; y < ey; ++y) {
                const unsigned row = s.rows[u(y + kPoints * z)];
                forBits((row ^ (row >> 1)) & xEdges, [&](int x) { emit(x, y, z, 0); });
                if (y + 1 < extent[1]) forBits((row ^ s.rows[u(y + 1 + kPoints * z)]) & points, [&](int x) { emit(x, y, z, 1); });
                if (z + 1 < extent[2]) forBits((row ^ s.rows[u(y + kPoints * (z + 1))]) & points, [&](int x) { emit(x, y, z, 2); });
            }
        std::sort(out.exports.begin(), out.exports.end());
    }

    /// The reference of the vertex on cell edge e of the cell at block point (x, y, z).
    uint32_t edgeReference(Scratch& s, BlockOutput& out, int x, int y, int z, int e) const {
        const int corner = detail::kEdgeCorners[u(e)][0], axis = e / 4;
        const int qx = x + (corner & 1), qy = y + ((corner >> 1) & 1), qz = z + ((corner >> 2) & 1);
        const auto at = u(slot(qx, qy, qz, axis));
        if (s.stamp[at] == s.generation) return s.edgeRef[at];
        // Not emitted here: the edge starts on an upper face, in the block above along those axes.
        const uint32_t direction = uint32_t(qx == 8) | uint32_t(qy == 8) << 1 | uint32_t(qz == 8) << 2;
        ISOLAB_CHECK(direction != 0);
        out.foreign.push_back(direction << 16 | edgeCode(qx & 7, qy & 7, qz & 7, axis));
        s.edgeRef[at] = kForeign | static_cast<uint32_t>(out.foreign.size() - 1);
        s.stamp[at] = s.generation;
        return s.edgeRef[at];
    }

    void emitCells(Scratch& s, BlockOutput& out, const int extent[3], Counters& counters) const {
        const int ez = std::min(8, extent[2] - 1), ey = std::min(8, extent[1] - 1);
        const unsigned cells = (1u << std::min(8, extent[0] - 1)) - 1;
        detail::Mc33Counters mc33;
        for (int z = 0; z < ez; ++z)
            for (int y = 0; y < ey; ++y) {
                const unsigned r0 = s.rows[u(y + kPoints * z)], r1 = s.rows[u(y + 1 + kPoints * z)];
                const unsigned r2 = s.rows[u(y + kPoints * (z + 1))], r3 = s.rows[u(y + 1 + kPoints * (z + 1))];
                const unsigned anyIn = r0 | r1 | r2 | r3, allIn = r0 & r1 & r2 & r3;
                unsigned active = (anyIn | (anyIn >> 1)) & ~(allIn & (allIn >> 1)) & cells;
                while (active) {
                    const int x = std::countr_zero(active);
                    active &= active - 1;
                    const int mask = int((r0 >> x) & 3u) | int((r1 >> x) & 3u) << 2 | int((r2 >> x) & 3u) << 4 | int((r3 >> x) & 3u) << 6;
                    if (!m_mc33) {
                        const auto& entry = m_reference[u(mask)];
                        for (int t = 0; t < entry.triangleCount; ++t) {
                            const auto& tri = entry.triangles[u(t)];
                            out.triangles.push_back({edgeReference(s, out, x, y, z, tri[0]), edgeReference(s, out, x, y, z, tri[1]),
                                                     edgeReference(s, out, x, y, z, tri[2])});
                        }
                        continue;
                    }
                    // MC33, as FlyingEdges33.cpp's cellRow decides it.
                    bool ambiguous = false;
                    const detail::Mc33Polygons* polygons = &detail::mc33CellPolygons(m_table, mask, m_level, [&](int c) {
                        return static_cast<double>(sample(s, x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1)));
                    }, s.polygons, mc33, ambiguous);
                    counters.ambiguous += ambiguous ? 1 : 0;
                    std::array<uint32_t, 12 + detail::kMc33MaxExtras> ids{};
                    std::array<bool, 12> known{};
                    for (int v = 0; v < polygons->extraCount; ++v) ids[u(12 + v)] = emitExtraVertex(s, out, x, y, z, polygons->extras[u(v)]);
                    counters.interior += polygons->extraCount;
                    auto id = [&](int r) {
                        if (r >= 12) return ids[u(r)];
                        if (!known[u(r)]) {
                            ids[u(r)] = edgeReference(s, out, x, y, z, r);
                            known[u(r)] = true;
                        }
                        return ids[u(r)];
                    };
                    for (int t = 0; t < polygons->triangleCount; ++t) {
                        const auto& tri = polygons->triangles[u(t)];
                        out.triangles.push_back({id(tri[0]), id(tri[1]), id(tri[2])});
                    }
                }
            }
        counters.tests += mc33.interiorTests;
        counters.tunnels += mc33.tunnels;
    }

    uint32_t emitExtraVertex(Scratch& s, BlockOutput& out, int x, int y, int z, const detail::Mc33Extra& extra) const {
        Vec3d p, n;
        detail::mc33ExtraVertex(extra, [&](int e, Vec3d& ep, Vec3d& en) {
            const int corner = detail::kEdgeCorners[u(e)][0];
            edgeVertex(s, x + (corner & 1), y + ((corner >> 1) & 1), z + ((corner >> 2) & 1), e / 4, ep, en);
        }, p, n);
        return store(out, p, n);
    }

    double m_level;
    bool m_normals, m_mc33;
    const detail::Mc33Table& m_table;
    const std::array<detail::CaseEntry, 256>& m_reference;
    const std::vector<Mat3d>& m_jacobianInverseT;
    int64_t m_n[3]{};
    std::vector<Vec3d> m_slicePositions;
    Vec3d m_rowStep, m_columnStep;
    detail::SampleBounds m_bounds;
};

/// The blocks that can hold a cut edge (see the top of the file), sorted, without those whose
/// points all lie on one side of the level. A block reads the points [o, o + 8], which lie in the
/// leaves (or tiles, or background) at o + 8·{0, 1}³: each leaf tells the eight blocks below it
/// which sides of the level the values they read from it take (one pass over its buffer), the
/// others are read as one value each.
std::vector<BlockKey> candidateBlocks(const SparseVolume::Impl& impl, double level, const int64_t n[3], int threads) {
    constexpr uint8_t kBelow = 1, kAbove = 2;
    struct Push {
        BlockKey key;
        uint8_t sides = 0;      // kBelow | kAbove of the values seen
        uint8_t neighbours = 0; // bit c: the leaf at o + 8·c told its sides
    };
    const auto& tree = impl.grid->tree();
    std::vector<const openvdb::FloatTree::LeafNodeType*> leaves;
    leaves.reserve(tree.leafCount());
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) leaves.push_back(leaf.getLeaf());
    std::vector<Push> pushes(leaves.size() * 8);
    geom::ParallelOptions parallel;
    parallel.threads = threads;
    parallel.grain = 256;
    const float levelF = static_cast<float>(level);
    const bool exactInFloat = double(levelF) == level;
    geom::parallelFor(static_cast<int64_t>(leaves.size()), [&](int64_t begin, int64_t end) {
        for (int64_t l = begin; l < end; ++l) {
            const float* data = leaves[u(l)]->buffer().data();
            auto inside = [&](float v) { return exactInFloat ? v >= levelF : static_cast<double>(v) >= level; };  // NaN is outside
            auto sidesOf = [](int above, int count) { return uint8_t((above > 0 ? kAbove : 0) | (above < count ? kBelow : 0)); };
            // Region c: the leaf's voxels with coordinate 0 along the axes of c's bits, the part
            // the block at -8 along those axes reads (OpenVDB's leaf offset: x << 6 | y << 3 | z).
            std::array<uint8_t, 8> sides{};
            int above = 0;
            for (int v = 0; v < 512; ++v) above += inside(data[v]);
            sides[0] = sidesOf(above, 512);
            int x0 = 0, y0 = 0, z0 = 0, xy = 0, xz = 0, yz = 0;
            for (int a = 0; a < 8; ++a) {
                for (int b = 0; b < 8; ++b) {
                    x0 += inside(data[(a << 3) | b]);
                    y0 += inside(data[(a << 6) | b]);
                    z0 += inside(data[(a << 6) | (b << 3)]);
                }
                xy += inside(data[a]);
                xz += inside(data[a << 3]);
                yz += inside(data[a << 6]);
            }
            sides[1] = sidesOf(x0, 64), sides[2] = sidesOf(y0, 64), sides[4] = sidesOf(z0, 64);
            sides[3] = sidesOf(xy, 8), sides[5] = sidesOf(xz, 8), sides[6] = sidesOf(yz, 8), sides[7] = sidesOf(inside(data[0]), 1);
            const auto o = leaves[u(l)]->origin();
            for (int c = 0; c < 8; ++c) {
                Push& p = pushes[u(l * 8 + c)];
                p.key = {(o.x() >> 3) - (c & 1), (o.y() >> 3) - ((c >> 1) & 1), (o.z() >> 3) - ((c >> 2) & 1)};
                p.sides = sides[u(c)];
                p.neighbours = uint8_t(1u << c);
            }
        }
        return true;
    }, parallel);
    // Rims of active tiles (their interiors are constant): candidates, their values read below.
    auto it = tree.cbeginValueOn();
    it.setMaxDepth(it.getLeafDepth() - 1);  // tiles only, not every active voxel of the leaves
    for (; it; ++it) {
        if (!it.isTileValue()) continue;
        openvdb::CoordBBox box;
        it.getBoundingBox(box);
        const openvdb::Coord a = box.min() >> 3, b = box.max() >> 3;
        for (int32_t z = a.z(); z <= b.z(); ++z)
            for (int32_t y = a.y(); y <= b.y(); ++y)
                for (int32_t x = a.x(); x <= b.x(); ++x)
                    if (x == a.x() || x == b.x() || y == a.y() || y == b.y() || z == a.z() || z == b.z())
                        for (int c = 0; c < 8; ++c) pushes.push_back({{x - (c & 1), y - ((c >> 1) & 1), z - ((c >> 2) & 1)}, 0, 0});
    }
    auto outside = [&](const BlockKey& k) {
        return k.x < 0 || k.y < 0 || k.z < 0 || int64_t(k.x) * 8 >= n[0] || int64_t(k.y) * 8 >= n[1] || int64_t(k.z) * 8 >= n[2];
    };
    pushes.erase(std::remove_if(pushes.begin(), pushes.end(), [&](const Push& p) { return outside(p.key); }), pushes.end());
    // Sorted by (z, y, x), through one 64-bit key where the block coordinates fit 21 bits each.
    auto packed = [](const BlockKey& k) { return uint64_t(uint32_t(k.z)) << 42 | uint64_t(uint32_t(k.y)) << 21 | uint64_t(uint32_t(k.x)); };
    const bool packable = n[0] < (int64_t(8) << 21) && n[1] < (int64_t(8) << 21) && n[2] < (int64_t(8) << 21);
    if (packable) std::sort(pushes.begin(), pushes.end(), [&](const Push& a, const Push& b) { return packed(a.key) < packed(b.key); });
    else std::sort(pushes.begin(), pushes.end(), [](const Push& a, const Push& b) { return a.key < b.key; });
    std::vector<Push> merged;
    merged.reserve(pushes.size() / 4);
    for (const Push& p : pushes) {
        if (!merged.empty() && merged.back().key == p.key) {
            merged.back().sides |= p.sides;
            merged.back().neighbours |= p.neighbours;
        } else {
            merged.push_back(p);
        }
    }
    pushes = {};
    // The neighbours no leaf stands for: a tile's value or the background.
    parallel.grain = 4096;
    geom::parallelFor(static_cast<int64_t>(merged.size()), [&](int64_t begin, int64_t end) {
        Accessor accessor = impl.grid->getConstAccessor();
        for (int64_t b = begin; b < end; ++b) {
            Push& p = merged[u(b)];
            for (int c = 0; c < 8 && p.sides != (kBelow | kAbove); ++c) {
                if ((p.neighbours >> c) & 1u) continue;
                const int64_t x = (int64_t(p.key.x) + (c & 1)) * 8, y = (int64_t(p.key.y) + ((c >> 1) & 1)) * 8, z = (int64_t(p.key.z) + ((c >> 2) & 1)) * 8;
                if (x >= n[0] || y >= n[1] || z >= n[2]) continue;
                p.sides |= double(accessor.getValue(openvdb::Coord{int(x), int(y), int(z)})) >= level ? kAbove : kBelow;
            }
        }
        return true;
    }, parallel);
    std::vector<BlockKey> blocks;
    blocks.reserve(merged.size());
    for (const Push& p : merged)
        if (p.sides == (kBelow | kAbove)) blocks.push_back(p.key);
    return blocks;
}

}  // namespace

Result<TriangleMesh> sparseIsosurface(const SparseVolume& sparse, const IsoOptions& options) { return sparseIsosurface(sparse, options, nullptr); }

Result<TriangleMesh> sparseIsosurface(const SparseVolume& sparse, const IsoOptions& options, SparseIsoStatistics* statistics) {
    using R = Result<TriangleMesh>;
    const auto& impl = sparse.impl();
    if (!impl.grid) return R::failure("no sparse grid to extract from");
    if (!std::isfinite(options.level)) return R::failure("level is not a finite number");
    const int64_t n[3] = {impl.dims[0], impl.dims[1], impl.dims[2]};
    if (n[0] < 2 || n[1] < 2 || n[2] < 2) return R::failure("the volume needs at least 2 samples along each axis for an isosurface");
    if (std::abs(options.level - impl.background) <= impl.tolerance) {
        char buffer[200];
        std::snprintf(buffer, sizeof buffer, "level %g is within the tolerance %g of the background %g: the surface would run through dropped voxels",
                      options.level, impl.tolerance, impl.background);
        return R::failure(buffer);
    }
    std::vector<Mat3d> jacobianInverseT(u(n[2]));
    for (int64_t k = 0; k < n[2]; ++k) {
        const Mat3d jacobian = impl.geometry.jacobian(k, n[2]);
        if (std::abs(jacobian.determinant()) < 1e-12) return R::failure("the voxel geometry is degenerate at slice " + std::to_string(k));
        jacobianInverseT[u(k)] = jacobian.inverse().transposed();
    }

    const std::vector<BlockKey> blocks = candidateBlocks(impl, options.level, n, options.threads);
    std::vector<BlockOutput> outputs(blocks.size());
    const BlockExtractor extractor(impl, options, jacobianInverseT);
    std::atomic<uint64_t> ambiguous{0}, tests{0}, tunnels{0}, interior{0};
    geom::ParallelOptions parallel;
    parallel.threads = options.threads;
    // About eight chunks a worker: balanced, and an accessor's cache shared by neighbouring blocks.
    parallel.grain = std::max<int64_t>(1, static_cast<int64_t>(blocks.size()) / (8 * geom::workerCount(options.threads)));
    if (options.progress) parallel.progress = [&](double f) { return options.progress(0.9 * f); };
    const bool done = geom::parallelFor(static_cast<int64_t>(blocks.size()), [&](int64_t begin, int64_t end) {
        Accessor accessor = impl.grid->getConstAccessor();
        auto scratch = std::make_unique<Scratch>();
        Counters counters;
        for (int64_t b = begin; b < end; ++b) extractor.run(blocks[u(b)], accessor, *scratch, outputs[u(b)], counters);
        ambiguous += counters.ambiguous, tests += counters.tests, tunnels += counters.tunnels, interior += counters.interior;
        return true;
    }, parallel);
    if (!done) return R::failure("cancelled");

    // Prefix sums in block order, then every block writes its vertices and resolved triangles.
    std::vector<uint64_t> vertexBase(blocks.size() + 1, 0), triangleBase(blocks.size() + 1, 0);
    std::size_t workingBytes = blocks.capacity() * sizeof(BlockKey) + outputs.capacity() * sizeof(BlockOutput);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        vertexBase[b + 1] = vertexBase[b] + outputs[b].positions.size();
        triangleBase[b + 1] = triangleBase[b] + outputs[b].triangles.size();
        workingBytes += outputs[b].bytes();
    }
    const uint64_t vertices = vertexBase.back(), triangles = triangleBase.back();
    if (vertices >= std::numeric_limits<uint32_t>::max()) return R::failure("the isosurface has more than 4 billion vertices");
    if (auto ok = options.budget.check(vertices * (options.normals ? 24u : 12u) + triangles * 12u, 1, "the isosurface mesh"); !ok)
        return R::failureFrom(ok);
    TriangleMesh mesh;
    if (triangles == 0) {
        // No cut edge: say why when the level misses the data (active values and the background).
        float lo = float(impl.background), hi = lo;
        if (impl.grid->activeVoxelCount() > 0) {
            const auto extrema = openvdb::tools::minMax(impl.grid->tree());
            lo = std::min(lo, extrema.min());
            hi = std::max(hi, extrema.max());
        }
        if (options.level < lo || options.level > hi) {
            char buffer[160];
            std::snprintf(buffer, sizeof buffer, "level %g is outside the data range [%g, %g]: the surface would be empty", options.level, double(lo), double(hi));
            return R::failure(buffer);
        }
    }
    mesh.positions.resize(vertices);
    if (options.normals) mesh.normals.resize(vertices);
    mesh.triangles.resize(triangles);
    std::atomic<bool> broken{false};
    geom::ParallelOptions second = parallel;
    second.progress = nullptr;
    geom::parallelFor(static_cast<int64_t>(blocks.size()), [&](int64_t begin, int64_t end) {
        for (int64_t b = begin; b < end; ++b) {
            BlockOutput& out = outputs[u(b)];
            const uint64_t base = vertexBase[u(b)];
            std::copy(out.positions.begin(), out.positions.end(), mesh.positions.begin() + static_cast<std::ptrdiff_t>(base));
            if (options.normals) std::copy(out.normals.begin(), out.normals.end(), mesh.normals.begin() + static_cast<std::ptrdiff_t>(base));
            // Foreign references: the block above along the direction's axes, by its sorted list.
            std::array<int64_t, 8> neighbour;
            neighbour.fill(-1);
            std::vector<uint32_t> resolved(out.foreign.size());
            for (std::size_t f = 0; f < out.foreign.size(); ++f) {
                const uint32_t direction = out.foreign[f] >> 16, code = out.foreign[f] & 0xffffu;
                if (neighbour[direction] < 0) {
                    const BlockKey& k = blocks[u(b)];
                    const BlockKey want{k.x + int32_t(direction & 1), k.y + int32_t((direction >> 1) & 1), k.z + int32_t((direction >> 2) & 1)};
                    const auto it = std::lower_bound(blocks.begin(), blocks.end(), want);
                    neighbour[direction] = (it != blocks.end() && *it == want) ? it - blocks.begin() : int64_t(blocks.size());
                }
                const auto nb = u(neighbour[direction]);
                bool found = false;
                if (nb < blocks.size()) {
                    const auto& list = outputs[nb].exports;
                    const auto it = std::lower_bound(list.begin(), list.end(), uint64_t(code) << 32);
                    if (it != list.end() && (*it >> 32) == code) {
                        resolved[f] = static_cast<uint32_t>(vertexBase[nb] + (*it & 0xffffffffu));
                        found = true;
                    }
                }
                if (!found) broken = true;
            }
            auto global = [&](uint32_t r) { return (r & kForeign) ? resolved[r & ~kForeign] : static_cast<uint32_t>(base + r); };
            uint64_t t = triangleBase[u(b)];
            for (const auto& tri : out.triangles) mesh.triangles[u(int64_t(t++))] = {global(tri[0]), global(tri[1]), global(tri[2])};
        }
        return true;
    }, second);
    // A foreign edge with no owner would be a bug in the block selection above.
    ISOLAB_CHECK(!broken.load());
    if (options.statistics) *options.statistics = {ambiguous.load(), tests.load(), tunnels.load(), interior.load()};
    if (statistics) {
        statistics->blocks = blocks.size();
        uint64_t active = 0;
        for (const auto& o : outputs) active += o.positions.empty() ? 0 : 1;
        statistics->activeBlocks = active;
        statistics->workingBytes = workingBytes + vertexBase.capacity() * 16;
    }
    if (options.progress && !options.progress(1.0)) return R::failure("cancelled");
    return mesh;
}

}  // namespace isolab::volume
