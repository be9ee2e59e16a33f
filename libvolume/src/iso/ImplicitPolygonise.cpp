// Implicit fields to meshes: dense sampling + Marching Cubes 33 (extractIsosurface), or a sparse
// narrow band in an OpenVDB grid meshed by sparseIsosurface (the same MC33 cells);
// a volume's isosurface as a signed distance field (MC mesh -> OpenVDB level set).
#include "isolab/volume/ImplicitPolygonise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/Parallel.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/Sparse.h"
#include "sparse/SparseImpl.h"

namespace isolab::volume {
namespace {

using geom::Bounds;
using geom::ImplicitField;
using geom::TriangleMesh;

constexpr int kPadVoxels = 2;
constexpr int kBlock = 8;  // OpenVDB leaf size (FloatTree::LeafNodeType::DIM)
constexpr const char* kEmptyBand = "the field never reaches the level in the narrow band: the surface is empty";

void initialiseOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

/// Calls f(begin, end) on chunks of [0, n) (slices, blocks, vertices) from up to `threads` workers
/// (geom::parallelFor, oneTBB; 0: every core). Every index writes its own output.
template <class F>
void parallelRanges(int64_t n, int threads, F&& f) {
    geom::ParallelOptions parallel;
    parallel.threads = threads;
    // About eight chunks a worker: balanced, and few enough that a chunk is worth a task.
    parallel.grain = std::max<int64_t>(1, n / (8 * geom::workerCount(threads)));
    geom::parallelFor(n, [&](int64_t begin, int64_t end) {
        f(begin, end);
        return true;
    }, parallel);
}

/// Integer voxel index range [lo, hi] per axis of a grid with voxel centres at index * h.
struct IndexBox {
    std::array<int64_t, 3> lo{}, hi{};
    int64_t dim(int a) const { return hi[static_cast<std::size_t>(a)] - lo[static_cast<std::size_t>(a)] + 1; }
};

Result<IndexBox> indexBox(const Bounds& b, double h, int pad) {
    IndexBox box;
    for (int a = 0; a < 3; ++a) {
        const double lo = std::floor(b.min[a] / h) - pad, hi = std::ceil(b.max[a] / h) + pad;
        if (!std::isfinite(lo) || !std::isfinite(hi) || hi - lo > 1e7)
            return Result<IndexBox>::failure("the field's bounds are too large for the resolution");
        box.lo[static_cast<std::size_t>(a)] = static_cast<int64_t>(lo);
        box.hi[static_cast<std::size_t>(a)] = static_cast<int64_t>(hi);
    }
    return box;
}

/// A float strictly below the level (outside) or at or above it (inside), about max(1, |level|) away.
float besideLevel(double level, bool inside) {
    const double step = std::max(1.0, std::abs(level));
    const float toward = inside ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
    float v = static_cast<float>(inside ? level + step : level - step);
    while (inside ? double(v) < level : double(v) >= level) v = std::nextafter(v, toward);
    return v;
}

/// Outward unit normal from the field gradient (central differences, step h/2): the field
/// decreases outwards.
std::array<float, 3> fieldNormal(const ImplicitField& field, const geom::Vec3d& p, double h) {
    const double e = 0.5 * h;
    const geom::Vec3d g{field.value(p + geom::Vec3d{e, 0, 0}) - field.value(p - geom::Vec3d{e, 0, 0}),
                        field.value(p + geom::Vec3d{0, e, 0}) - field.value(p - geom::Vec3d{0, e, 0}),
                        field.value(p + geom::Vec3d{0, 0, e}) - field.value(p - geom::Vec3d{0, 0, e})};
    const geom::Vec3d n = geom::normalized(-g);
    return {float(n.x), float(n.y), float(n.z)};
}

Result<TriangleMesh> polygoniseDense(const ImplicitField& field, const Bounds& bounds, const PolygoniseOptions& options,
                                     PolygoniseStats* stats) {
    auto sampled = sampleImplicitField(field, bounds, options.resolutionMm, kPadVoxels, options.threads, options.budget);
    if (!sampled) return Result<TriangleMesh>::failureFrom(sampled);
    if (stats) {
        stats->gridDims = sampled->dims();
        stats->samples = sampled->voxelCount();
    }
    const auto range = sampled->range();
    if (!(range[1] >= field.level()))
        return Result<TriangleMesh>::failure("the field never reaches the level on the grid: the surface is empty (finer --resolution?)");
    IsoOptions iso;
    iso.level = field.level();
    iso.threads = options.threads;
    iso.normals = options.normals;
    iso.budget = options.budget;
    return extractIsosurface(*sampled, iso);  // Marching Cubes 33, as the narrow band
}

Result<TriangleMesh> polygoniseNarrowBand(const ImplicitField& field, const Bounds& bounds, const PolygoniseOptions& options,
                                          PolygoniseStats* stats) {
    using R = Result<TriangleMesh>;
    using openvdb::Coord;
    using openvdb::FloatGrid;
    using Leaf = FloatGrid::TreeType::LeafNodeType;
    static_assert(Leaf::DIM == kBlock);
    initialiseOpenVdb();

    const double h = options.resolutionMm;
    const double level = field.level();
    auto box = indexBox(bounds, h, kPadVoxels);
    if (!box) return R::failureFrom(box);
    // Blocks b cover voxels [8b, 8b + 8); coarse nodes sit at their corners, voxel index 8b.
    std::array<int64_t, 3> b0{}, nb{};
    for (std::size_t a = 0; a < 3; ++a) {
        b0[a] = static_cast<int64_t>(std::floor(double(box->lo[a]) / kBlock));
        nb[a] = static_cast<int64_t>(std::floor(double(box->hi[a]) / kBlock)) - b0[a] + 1;
    }
    const int64_t nodesX = nb[0] + 1, nodesY = nb[1] + 1, nodesZ = nb[2] + 1;
    const int64_t nodeCount = nodesX * nodesY * nodesZ, blockCount = nb[0] * nb[1] * nb[2];
    if (auto ok = options.budget.check(static_cast<uint64_t>(nodeCount), 8 + 1, "the narrow band's coarse grid"); !ok) return R::failureFrom(ok);

    std::vector<double> coarse(static_cast<std::size_t>(nodeCount));
    auto nodeIndex = [&](int64_t x, int64_t y, int64_t z) { return static_cast<std::size_t>(x + nodesX * (y + nodesY * z)); };
    parallelRanges(nodesZ, options.threads, [&](int64_t z0, int64_t z1) {
        for (int64_t z = z0; z < z1; ++z)
            for (int64_t y = 0; y < nodesY; ++y)
                for (int64_t x = 0; x < nodesX; ++x)
                    coarse[nodeIndex(x, y, z)] = field.value(geom::Vec3d{double((b0[0] + x) * kBlock), double((b0[1] + y) * kBlock),
                                                                         double((b0[2] + z) * kBlock)} * h);
    });

    // A block is near the surface when its corners bracket the level, or when the level is closer
    // to a corner than the field varies across the block (a local slope estimate); then the band is
    // dilated by one block so that the surface never reaches the band's edge.
    enum : char { Outside = 0, Inside = 1, Near = 2 };
    std::vector<char> state(static_cast<std::size_t>(blockCount), Outside);
    auto blockIndex = [&](int64_t x, int64_t y, int64_t z) { return static_cast<std::size_t>(x + nb[0] * (y + nb[1] * z)); };
    for (int64_t z = 0; z < nb[2]; ++z)
        for (int64_t y = 0; y < nb[1]; ++y)
            for (int64_t x = 0; x < nb[0]; ++x) {
                double lo = std::numeric_limits<double>::infinity(), hi = -lo, closest = lo;
                for (int c = 0; c < 8; ++c) {
                    const double v = coarse[nodeIndex(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1))];
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                    closest = std::min(closest, std::abs(v - level));
                }
                char s = lo >= level ? Inside : Outside;
                if ((lo < level && hi >= level) || closest <= 0.5 * (hi - lo)) s = Near;
                state[blockIndex(x, y, z)] = s;
            }
    std::vector<char> band(state.size(), 0);
    for (int64_t z = 0; z < nb[2]; ++z)
        for (int64_t y = 0; y < nb[1]; ++y)
            for (int64_t x = 0; x < nb[0]; ++x) {
                if (state[blockIndex(x, y, z)] != Near) continue;
                for (int64_t dz = -1; dz <= 1; ++dz)
                    for (int64_t dy = -1; dy <= 1; ++dy)
                        for (int64_t dx = -1; dx <= 1; ++dx) {
                            const int64_t X = x + dx, Y = y + dy, Z = z + dz;
                            if (X >= 0 && Y >= 0 && Z >= 0 && X < nb[0] && Y < nb[1] && Z < nb[2]) band[blockIndex(X, Y, Z)] = 1;
                        }
            }
    std::vector<std::array<int64_t, 3>> bandBlocks;
    for (int64_t z = 0; z < nb[2]; ++z)
        for (int64_t y = 0; y < nb[1]; ++y)
            for (int64_t x = 0; x < nb[0]; ++x)
                if (band[blockIndex(x, y, z)]) bandBlocks.push_back({x, y, z});
    if (bandBlocks.empty()) return R::failure("the field never reaches the level on the coarse grid: the surface is empty (finer --resolution?)");
    if (auto ok = options.budget.check(static_cast<uint64_t>(bandBlocks.size()), sizeof(Leaf), "the narrow band"); !ok) return R::failureFrom(ok);

    // Stored value: the field itself, in float as sampleImplicitField stores it, in an index space
    // that starts at the first block's corner (voxel 8·b0), so that sparseIsosurface (inside >= level,
    // points [0, dims)) meets the very samples the dense grid holds. Outside the band: the
    // background, below the level; blocks deep inside: inactive leaf-sized tiles above it. The
    // band's dilation keeps those tiles from touching the background, so every cut edge has an end
    // in a leaf, as sparseIsosurface's block selection needs.
    const float outsideValue = besideLevel(level, false), insideValue = besideLevel(level, true);
    FloatGrid::Ptr grid = FloatGrid::create(outsideValue);
    auto blockOrigin = [](const std::array<int64_t, 3>& blk) {
        return Coord(static_cast<int>(blk[0] * kBlock), static_cast<int>(blk[1] * kBlock), static_cast<int>(blk[2] * kBlock));
    };
    std::vector<Leaf*> leaves(bandBlocks.size(), nullptr);
    std::vector<char> reaches(bandBlocks.size(), 0);  // a sample of the block at or above the level
    parallelRanges(static_cast<int64_t>(bandBlocks.size()), options.threads, [&](int64_t begin, int64_t end) {
        for (int64_t n = begin; n < end; ++n) {
            const Coord origin = blockOrigin(bandBlocks[static_cast<std::size_t>(n)]);
            auto* leaf = new Leaf(origin, outsideValue, false);
            for (int k = 0; k < kBlock; ++k)
                for (int j = 0; j < kBlock; ++j)
                    for (int i = 0; i < kBlock; ++i) {
                        const Coord c = origin.offsetBy(i, j, k);
                        const geom::Vec3d p{double(b0[0] * kBlock + c.x()), double(b0[1] * kBlock + c.y()), double(b0[2] * kBlock + c.z())};
                        const float f = static_cast<float>(field.value(p * h));
                        leaf->setValueOn(c, f);
                        if (double(f) >= level) reaches[static_cast<std::size_t>(n)] = 1;
                    }
            leaves[static_cast<std::size_t>(n)] = leaf;
        }
    });
    auto& tree = grid->tree();
    for (Leaf* leaf : leaves) tree.addLeaf(leaf);  // the tree owns them now
    // Level 1: the tiles of the lowest internal nodes cover one 8³ block each.
    bool anyInside = std::any_of(reaches.begin(), reaches.end(), [](char r) { return r != 0; });
    for (int64_t z = 0; z < nb[2]; ++z)
        for (int64_t y = 0; y < nb[1]; ++y)
            for (int64_t x = 0; x < nb[0]; ++x)
                if (!band[blockIndex(x, y, z)] && state[blockIndex(x, y, z)] == Inside) {
                    tree.addTile(1, blockOrigin({x, y, z}), insideValue, false);
                    anyInside = true;
                }
    if (stats) {
        stats->gridDims = {box->dim(0), box->dim(1), box->dim(2)};
        stats->activeBlocks = static_cast<int64_t>(bandBlocks.size());
        stats->samples = nodeCount + static_cast<int64_t>(bandBlocks.size()) * kBlock * kBlock * kBlock;
    }

    if (!anyInside) return R::failure(kEmptyBand);

    VolumeGeometry geometry;
    geometry.spacingMm = {h, h, h};
    geometry.originMm = geom::Vec3d{double(b0[0] * kBlock), double(b0[1] * kBlock), double(b0[2] * kBlock)} * h;
    const SparseVolume sparse = sparseVolumeFromGrid(std::move(grid), {nb[0] * kBlock, nb[1] * kBlock, nb[2] * kBlock}, geometry);
    IsoOptions iso;
    iso.level = level;
    iso.threads = options.threads;
    iso.normals = false;  // the field's own gradient below
    iso.budget = options.budget;
    auto extracted = sparseIsosurface(sparse, iso);
    if (!extracted) return R::failureFrom(extracted);
    TriangleMesh mesh = std::move(*extracted);
    if (mesh.triangles.empty()) return R::failure(kEmptyBand);
    const geom::MeshTopology topology = geom::analyseTopology(mesh);
    if (!topology.watertight())
        return R::failure("the narrow-band mesh is not watertight (" + std::to_string(topology.boundaryEdges) + " boundary, " +
                          std::to_string(topology.nonManifoldEdges) + " non-manifold edges, " +
                          std::to_string(topology.degenerateTriangles) + " degenerate triangles); try the dense grid");
    if (options.normals) {
        mesh.normals.resize(mesh.positions.size());
        parallelRanges(static_cast<int64_t>(mesh.positions.size()), options.threads, [&](int64_t begin, int64_t end) {
            for (int64_t v = begin; v < end; ++v) {
                const auto& p = mesh.positions[static_cast<std::size_t>(v)];
                mesh.normals[static_cast<std::size_t>(v)] = fieldNormal(field, geom::Vec3d{p[0], p[1], p[2]}, h);
            }
        });
    }
    return mesh;
}

/// A float32 copy of the volume with one NaN voxel all around (NaN counts as outside in
/// extractIsosurface), so that its isosurface is closed where it reaches the volume's border.
Result<Volume> padWithNaN(const Volume& volume, const MemoryBudget& budget) {
    const Dims& d = volume.dims();
    auto padded = Volume::allocate({d[0] + 2, d[1] + 2, d[2] + 2}, ScalarType::Float32, budget);
    if (!padded) return padded;
    float* out = padded->dataAs<float>();
    std::fill(out, out + padded->voxelCount(), std::numeric_limits<float>::quiet_NaN());
    volume.visit([&](const auto* in) {
        for (int64_t k = 0; k < d[2]; ++k)
            for (int64_t j = 0; j < d[1]; ++j)
                for (int64_t i = 0; i < d[0]; ++i)
                    out[padded->index(i + 1, j + 1, k + 1)] = static_cast<float>(in[volume.index(i, j, k)]);
    });
    const VolumeGeometry& g = volume.geometry;
    VolumeGeometry& pg = padded->geometry;
    pg = g;
    if (g.isAffine()) {
        pg.originMm = g.patientFromVoxel(-1, -1, -1);
    } else {
        // Per-slice positions: shift each in-plane by one voxel, and extrapolate one slice each end.
        const geom::Vec3d inPlane = g.direction.column(0) * g.spacingMm[0] + g.direction.column(1) * g.spacingMm[1];
        const auto& s = g.slicePositionsMm;
        const std::size_t n = s.size();
        pg.slicePositionsMm.assign(n + 2, geom::Vec3d{});
        for (std::size_t k = 0; k < n; ++k) pg.slicePositionsMm[k + 1] = s[k] - inPlane;
        const geom::Vec3d firstStep = n >= 2 ? s[1] - s[0] : g.direction.column(2) * g.spacingMm[2];
        const geom::Vec3d lastStep = n >= 2 ? s[n - 1] - s[n - 2] : firstStep;
        pg.slicePositionsMm[0] = pg.slicePositionsMm[1] - firstStep;
        pg.slicePositionsMm[n + 1] = pg.slicePositionsMm[n] + lastStep;
        pg.originMm = pg.slicePositionsMm[0];
    }
    return padded;
}

/// A volume's isosurface as an OpenVDB narrow-band level set (negative inside).
class VdbDistanceField final : public geom::DistanceFunction {
public:
    VdbDistanceField(openvdb::FloatGrid::Ptr grid, const Bounds& surfaceBounds, double bandMm)
        : m_grid(std::move(grid)), m_bounds(surfaceBounds), m_bandMm(bandMm) {}

    double insideDistanceMm(const geom::Vec3d& p) const override {
        const openvdb::Vec3d index = m_grid->transform().worldToIndex(openvdb::Vec3d(p.x, p.y, p.z));
        const double d = -static_cast<double>(openvdb::tools::BoxSampler::sample(m_grid->tree(), index));
        return std::clamp(d, -m_bandMm, m_bandMm);
    }

    Bounds boundsWithin(double marginMm) const override {
        Bounds b = m_bounds;
        const double grow = std::clamp(marginMm, 0.0, m_bandMm) + m_grid->voxelSize()[0];
        b.min -= geom::Vec3d{grow, grow, grow};
        b.max += geom::Vec3d{grow, grow, grow};
        return b;
    }

private:
    openvdb::FloatGrid::Ptr m_grid;
    Bounds m_bounds;
    double m_bandMm;
};

}  // namespace

Result<Volume> sampleImplicitField(const ImplicitField& field, const Bounds& boundsMm, double resolutionMm, int padVoxels, int threads,
                                   const MemoryBudget& budget) {
    using R = Result<Volume>;
    if (!(resolutionMm > 0) || !std::isfinite(resolutionMm)) return R::failure("the resolution must be a positive number of mm");
    if (boundsMm.empty) return R::failure("no bounds to sample");
    auto box = indexBox(boundsMm, resolutionMm, std::max(padVoxels, 0));
    if (!box) return R::failureFrom(box);
    auto volume = Volume::allocate({box->dim(0), box->dim(1), box->dim(2)}, ScalarType::Float32, budget);
    if (!volume) return volume;
    volume->geometry.spacingMm = {resolutionMm, resolutionMm, resolutionMm};
    volume->geometry.originMm = geom::Vec3d{double(box->lo[0]), double(box->lo[1]), double(box->lo[2])} * resolutionMm;
    float* data = volume->dataAs<float>();
    const Dims dims = volume->dims();
    parallelRanges(dims[2], threads, [&](int64_t k0, int64_t k1) {
        for (int64_t k = k0; k < k1; ++k)
            for (int64_t j = 0; j < dims[1]; ++j)
                for (int64_t i = 0; i < dims[0]; ++i) {
                    const geom::Vec3d p = geom::Vec3d{double(box->lo[0] + i), double(box->lo[1] + j), double(box->lo[2] + k)} * resolutionMm;
                    data[volume->index(i, j, k)] = static_cast<float>(field.value(p));
                }
    });
    return volume;
}

Result<TriangleMesh> polygoniseImplicit(const ImplicitField& field, const PolygoniseOptions& options, PolygoniseStats* stats) {
    using R = Result<TriangleMesh>;
    if (!(options.resolutionMm > 0) || !std::isfinite(options.resolutionMm)) return R::failure("the resolution must be a positive number of mm");
    auto bounds = field.bounds();
    if (!bounds) return R::failureFrom(bounds);
    if (stats) stats->boundsMm = *bounds;
    return options.narrowBand ? polygoniseNarrowBand(field, *bounds, options, stats) : polygoniseDense(field, *bounds, options, stats);
}

Result<std::shared_ptr<const geom::DistanceFunction>> volumeDistanceField(const Volume& volume, const VolumeDistanceOptions& options) {
    using R = Result<std::shared_ptr<const geom::DistanceFunction>>;
    if (volume.empty()) return R::failure("no volume");
    double voxel = options.voxelSizeMm;
    if (voxel == 0) voxel = std::min({volume.geometry.spacingMm[0], volume.geometry.spacingMm[1], volume.geometry.spacingMm[2]});
    if (!(voxel > 0) || !std::isfinite(voxel)) return R::failure("the distance field's voxel size must be a positive number of mm");
    if (!(options.bandMm >= 0) || !std::isfinite(options.bandMm)) return R::failure("the distance band must be >= 0 mm");

    auto padded = padWithNaN(volume, options.budget);
    if (!padded) return R::failureFrom(padded);
    IsoOptions iso;
    iso.level = options.level;
    iso.threads = options.threads;
    iso.normals = false;
    iso.budget = options.budget;
    auto mesh = extractIsosurface(*padded, iso);
    if (!mesh) return R::failureFrom(mesh);
    if (mesh->triangles.empty()) return R::failure("the volume's isosurface is empty at this level");

    initialiseOpenVdb();
    const double halfWidthVoxels = std::max(3.0, std::ceil(options.bandMm / voxel) + 3.0);
    auto transform = openvdb::math::Transform::createLinearTransform(voxel);
    std::vector<openvdb::Vec3s> points;
    points.reserve(mesh->positions.size());
    for (const auto& p : mesh->positions) points.emplace_back(p[0], p[1], p[2]);
    std::vector<openvdb::Vec3I> triangles;
    triangles.reserve(mesh->triangles.size());
    for (const auto& t : mesh->triangles) triangles.emplace_back(t[0], t[1], t[2]);
    openvdb::FloatGrid::Ptr grid =
        openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*transform, points, triangles, static_cast<float>(halfWidthVoxels));
    const double bandMm = (halfWidthVoxels - 1.0) * voxel;  // exact (not clamped by OpenVDB) within this
    return std::shared_ptr<const geom::DistanceFunction>(std::make_shared<VdbDistanceField>(std::move(grid), geom::bounds(*mesh), bandMm));
}

Result<TriangleMesh> uniteWithVolumeSurface(const Volume& volume, double volumeLevel, const ImplicitField& field, double blendRadius,
                                            const PolygoniseOptions& options) {
    using R = Result<TriangleMesh>;
    if (!(blendRadius >= 0) || !std::isfinite(blendRadius)) return R::failure("the blend radius must be >= 0");
    VolumeDistanceOptions distanceOptions;
    distanceOptions.level = volumeLevel;
    distanceOptions.voxelSizeMm = options.resolutionMm;
    distanceOptions.bandMm = blendRadius;  // gain 1 per mm: the blend reaches this far into the volume's field
    distanceOptions.threads = options.threads;
    distanceOptions.budget = options.budget;
    auto distance = volumeDistanceField(volume, distanceOptions);
    if (!distance) return R::failureFrom(distance);
    std::vector<geom::ImplicitNode> operands{field.root(), geom::ImplicitNode::external(*distance, 1.0)};
    const geom::ImplicitNode root = blendRadius > 0 ? geom::ImplicitNode::combine(geom::ImplicitOp::SmoothUnion, std::move(operands), blendRadius)
                                                    : geom::ImplicitNode::combine(geom::ImplicitOp::Union, std::move(operands));
    return polygoniseImplicit(ImplicitField(root, field.level()), options);
}

}  // namespace isolab::volume
