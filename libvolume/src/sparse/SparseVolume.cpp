// Sparse volumes through OpenVDB (Museth 2013, "VDB: High-resolution sparse volumes with dynamic
// topology"). Dense → grid with tools::copyFromDense (tolerance against the background); the
// isosurface is extracted by our marching cubes over the blocks of cubes that can hold surface,
// and welded by global edge id.
//
// Which cubes can hold surface: a cube is cut only when its corners straddle the level. Inactive
// voxels read as the background, which lies on one side of the level (the level is kept further
// than the tolerance from it), so a cut cube has an active corner: in an active leaf, or in an
// active tile, whose interior is constant so that only the 8³ blocks on its rim matter. A cube
// with lower corner c has corners in [c, c + 1], so the blocks of lower corners are the active
// blocks and their neighbours at -8 along each axis. Contiguous blocks along x form one run, one
// marchingCubes call on (8m + 1) × 9 × 9 samples (clipped to the grid). Normals: a run sees no
// neighbours beyond its box, so vertices whose gradient needs a sample outside it get the
// in-memory normal from the grid (central differences through J^-T, as MarchingCubes.cpp).
#include "isolab/volume/Sparse.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/Statistics.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>
#include <unordered_map>

#include "isolab/geom/Parallel.h"
#include "iso/PolygonSoup.h"

namespace isolab::volume {
using geom::TriangleMesh;

struct SparseVolume::Impl {
    openvdb::FloatGrid::Ptr grid;
    Dims dims{0, 0, 0};
    VolumeGeometry geometry;
    double background = 0, tolerance = 0;
};

SparseVolume::SparseVolume() : m_impl(std::make_shared<Impl>()) {}
SparseVolume::~SparseVolume() = default;
SparseVolume::SparseVolume(const SparseVolume&) = default;
SparseVolume& SparseVolume::operator=(const SparseVolume&) = default;
SparseVolume::SparseVolume(SparseVolume&&) noexcept = default;
SparseVolume& SparseVolume::operator=(SparseVolume&&) noexcept = default;
SparseVolume::SparseVolume(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}

const Dims& SparseVolume::dims() const { return m_impl->dims; }
const VolumeGeometry& SparseVolume::geometry() const { return m_impl->geometry; }
double SparseVolume::background() const { return m_impl->background; }
double SparseVolume::tolerance() const { return m_impl->tolerance; }
uint64_t SparseVolume::activeVoxelCount() const { return m_impl->grid ? m_impl->grid->activeVoxelCount() : 0; }
uint64_t SparseVolume::leafCount() const { return m_impl->grid ? m_impl->grid->tree().leafCount() : 0; }
uint64_t SparseVolume::memoryBytes() const { return m_impl->grid ? m_impl->grid->memUsage() : 0; }

double SparseVolume::sampleAtPatient(const Vec3d& patientMm) const {
    if (!m_impl->grid) return m_impl->background;
    openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(*m_impl->grid);
    return sampler.wsSample(openvdb::Vec3R(patientMm.x, patientMm.y, patientMm.z));
}

namespace detail {
namespace {

constexpr double kCornerGuard = 1e-3;  // MarchingCubes.cpp's guard of edge parameters

void initialiseOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

/// patientFromVoxel as a 4×4 matrix (OpenVDB's row-vector convention: translation in the last row).
openvdb::math::Transform::Ptr transformOf(const VolumeGeometry& g) {
    openvdb::Mat4d m = openvdb::Mat4d::identity();
    for (int c = 0; c < 3; ++c) {
        const Vec3d axis = g.direction.column(c) * g.spacingMm[static_cast<std::size_t>(c)];
        for (int r = 0; r < 3; ++r) m(c, r) = axis[r];
    }
    m(3, 0) = g.originMm.x;
    m(3, 1) = g.originMm.y;
    m(3, 2) = g.originMm.z;
    return openvdb::math::Transform::createLinearTransform(m);
}

struct BlockKey {
    int32_t x, y, z;  // block origin / 8
    bool operator<(const BlockKey& o) const { return std::tie(z, y, x) < std::tie(o.z, o.y, o.x); }
};

struct Run {
    int64_t i0, j0, k0;   // first sample
    int64_t sx, sy, sz;   // samples
};

struct RunOutput {
    std::vector<std::array<float, 3>> positions, normals;
    std::vector<uint64_t> edges;  // global edge id, or ~0 for vertices inside a cube
    std::vector<std::array<uint32_t, 3>> triangles;
    std::string error;
};

constexpr uint64_t kNoEdge = ~uint64_t(0);
constexpr double kOnGridTolerance = 1e-4;  // local coordinates are small: float error ≪ this

}  // namespace
}  // namespace detail

Result<SparseVolume> toSparse(const Volume& volume, const SparseOptions& options) {
    using R = Result<SparseVolume>;
    if (volume.empty()) return R::failure("no volume to make sparse");
    if (!volume.geometry.isAffine()) return R::failure("a volume with per-slice positions (uneven slices) cannot be held as a sparse grid; resample it first");
    if (!std::isfinite(options.tolerance) || options.tolerance < 0) return R::failure("the sparse tolerance must be a finite number ≥ 0");
    const auto range = volume.range();
    if (std::isnan(range[0])) return R::failure("every voxel is NaN: nothing to make sparse");
    const double background = options.background.value_or(range[0]);
    if (!std::isfinite(background)) return R::failure("the sparse background must be a finite number");
    for (auto d : volume.dims())
        if (d > (int64_t(1) << 30)) return R::failure("dims are too large for a sparse grid");
    detail::initialiseOpenVdb();
    auto impl = std::make_unique<SparseVolume::Impl>();
    impl->dims = volume.dims();
    impl->geometry = volume.geometry;
    impl->background = background;
    impl->tolerance = options.tolerance;
    impl->grid = openvdb::FloatGrid::create(static_cast<float>(background));
    impl->grid->setTransform(detail::transformOf(volume.geometry));
    impl->grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    const auto& d = volume.dims();
    const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0), openvdb::Coord(int(d[0] - 1), int(d[1] - 1), int(d[2] - 1)));
    try {
        volume.visit([&](const auto* data) {
            using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
            // Our layout is i fastest: OpenVDB's LayoutXYZ. The dense wrapper only reads.
            openvdb::tools::Dense<T, openvdb::tools::LayoutXYZ> dense(box, const_cast<T*>(data));
            openvdb::tools::copyFromDense(dense, *impl->grid, static_cast<float>(options.tolerance));
        });
    } catch (const std::exception& e) {
        return R::failure(std::string("OpenVDB could not build the grid: ") + e.what());
    }
    return SparseVolume(std::move(impl));
}

Result<TriangleMesh> sparseIsosurface(const SparseVolume& sparse, const IsoOptions& options) {
    using R = Result<TriangleMesh>;
    const auto& impl = sparse.impl();
    if (!impl.grid) return R::failure("no sparse grid to extract from");
    if (!std::isfinite(options.level)) return R::failure("level is not a finite number");
    const Dims dims = impl.dims;
    const int64_t nx = dims[0], ny = dims[1], nz = dims[2];
    if (nx < 2 || ny < 2 || nz < 2) return R::failure("the volume needs at least 2 samples along each axis for an isosurface");
    if (std::abs(options.level - impl.background) <= impl.tolerance) {
        char buffer[200];
        std::snprintf(buffer, sizeof buffer, "level %g is within the tolerance %g of the background %g: the surface would run through dropped voxels",
                      options.level, impl.tolerance, impl.background);
        return R::failure(buffer);
    }
    float lo = float(impl.background), hi = lo;
    {
        // Data range: active values and the background (inactive voxels read as it).
        if (impl.grid->activeVoxelCount() > 0) {
            const auto extrema = openvdb::tools::minMax(impl.grid->tree());
            lo = extrema.min();
            hi = extrema.max();
        }
        lo = std::min(lo, float(impl.background));
        hi = std::max(hi, float(impl.background));
        if (impl.grid->activeVoxelCount() == 0) lo = hi = float(impl.background);
    }
    if (options.level < lo || options.level > hi) {
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, "level %g is outside the data range [%g, %g]: the surface would be empty", options.level, double(lo), double(hi));
        return R::failure(buffer);
    }
    const VolumeGeometry& geometry = impl.geometry;
    const Mat3d jacobian = geometry.jacobian(0, nz);
    if (std::abs(jacobian.determinant()) < 1e-12) return R::failure("the voxel geometry is degenerate");
    const Mat3d jacobianInverseT = jacobian.inverse().transposed();

    // Blocks of cube lower corners.
    std::set<detail::BlockKey> blocks;
    auto addActive = [&](int32_t bx, int32_t by, int32_t bz) {
        for (int dz = 0; dz < 2; ++dz)
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    const detail::BlockKey key{bx - dx, by - dy, bz - dz};
                    if (key.x < 0 || key.y < 0 || key.z < 0) continue;
                    if (int64_t(key.x) * 8 > nx - 2 || int64_t(key.y) * 8 > ny - 2 || int64_t(key.z) * 8 > nz - 2) continue;
                    blocks.insert(key);
                }
    };
    const auto& tree = impl.grid->tree();
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) {
        if (leaf->isEmpty()) continue;
        const auto o = leaf->origin();
        addActive(o.x() >> 3, o.y() >> 3, o.z() >> 3);
    }
    for (auto it = tree.cbeginValueOn(); it; ++it) {
        if (!it.isTileValue()) continue;
        openvdb::CoordBBox box;
        it.getBoundingBox(box);
        const openvdb::Coord a = box.min() >> 3, b = box.max() >> 3;
        for (int32_t z = a.z(); z <= b.z(); ++z)
            for (int32_t y = a.y(); y <= b.y(); ++y)
                for (int32_t x = a.x(); x <= b.x(); ++x)
                    if (x == a.x() || x == b.x() || y == a.y() || y == b.y() || z == a.z() || z == b.z()) addActive(x, y, z);
    }
    // Blocks whose cubes' corners all lie in tiles (no leaf among the block and its +8 neighbours)
    // with values on one side of the level hold no surface: skip them without reading samples.
    {
        auto accessor = impl.grid->getConstAccessor();
        for (auto it = blocks.begin(); it != blocks.end();) {
            bool leaf = false, below = false, above = false;
            for (int c = 0; c < 8 && !leaf; ++c) {
                const openvdb::Coord o((it->x + (c & 1)) * 8, (it->y + ((c >> 1) & 1)) * 8, (it->z + ((c >> 2) & 1)) * 8);
                if (accessor.probeConstLeaf(o)) leaf = true;
                else (double(accessor.getValue(o)) >= options.level ? above : below) = true;
            }
            it = (!leaf && !(below && above)) ? blocks.erase(it) : std::next(it);
        }
    }
    // Runs of blocks along x.
    std::vector<detail::Run> runs;
    for (auto it = blocks.begin(); it != blocks.end();) {
        auto end = std::next(it);
        int32_t lastX = it->x;
        while (end != blocks.end() && end->z == it->z && end->y == it->y && end->x == lastX + 1) lastX = (end++)->x;
        detail::Run r;
        r.i0 = int64_t(it->x) * 8;
        r.j0 = int64_t(it->y) * 8;
        r.k0 = int64_t(it->z) * 8;
        r.sx = std::min<int64_t>(int64_t(lastX + 1) * 8 + 1, nx) - r.i0;
        r.sy = std::min<int64_t>(r.j0 + 9, ny) - r.j0;
        r.sz = std::min<int64_t>(r.k0 + 9, nz) - r.k0;
        runs.push_back(r);
        it = end;
    }

    // Extract runs in parallel (geom::parallelFor, oneTBB); each chunk of runs has its own accessor.
    VolumeGeometry runGeometry = geometry;
    runGeometry.originMm = Vec3d{0, 0, 0};
    const Mat3d voxelFromRun = Mat3d::fromColumns(geometry.direction.column(0) * geometry.spacingMm[0], geometry.direction.column(1) * geometry.spacingMm[1],
                                                  geometry.direction.column(2) * geometry.spacingMm[2])
                                   .inverse();
    std::vector<detail::RunOutput> outputs(runs.size());
    auto work = [&](int64_t begin, int64_t end) {
        auto accessor = impl.grid->getConstAccessor();
        auto value = [&](int64_t i, int64_t j, int64_t k) { return double(accessor.getValue(openvdb::Coord(int(i), int(j), int(k)))); };
        auto gradient = [&](int64_t a, int64_t b, int64_t c) {
            auto diff = [](int64_t l, int64_t h, double vl, double vh) { return h > l ? (vh - vl) / static_cast<double>(h - l) : 0.0; };
            const int64_t a0 = std::max<int64_t>(a - 1, 0), a1 = std::min(a + 1, nx - 1);
            const int64_t b0 = std::max<int64_t>(b - 1, 0), b1 = std::min(b + 1, ny - 1);
            const int64_t c0 = std::max<int64_t>(c - 1, 0), c1 = std::min(c + 1, nz - 1);
            return jacobianInverseT * Vec3d{diff(a0, a1, value(a0, b, c), value(a1, b, c)), diff(b0, b1, value(a, b0, c), value(a, b1, c)),
                                            diff(c0, c1, value(a, b, c0), value(a, b, c1))};
        };
        for (auto r = static_cast<std::size_t>(begin); r < static_cast<std::size_t>(end); ++r) {
            const detail::Run& run = runs[r];
            auto mini = Volume::allocate({run.sx, run.sy, run.sz}, ScalarType::Float32);
            if (!mini) {
                outputs[r].error = mini.errorText();
                return false;
            }
            float* samples = mini->dataAs<float>();
            float runLo = std::numeric_limits<float>::infinity(), runHi = -runLo;
            for (int64_t k = 0; k < run.sz; ++k)
                for (int64_t j = 0; j < run.sy; ++j)
                    for (int64_t i = 0; i < run.sx; ++i) {
                        const float v = accessor.getValue(openvdb::Coord(int(run.i0 + i), int(run.j0 + j), int(run.k0 + k)));
                        samples[mini->index(i, j, k)] = v;
                        runLo = std::min(runLo, v);
                        runHi = std::max(runHi, v);
                    }
            if (!(options.level >= double(runLo) && options.level <= double(runHi))) continue;
            mini->geometry = runGeometry;
            IsoOptions runOptions;
            runOptions.level = options.level;
            runOptions.threads = 1;
            runOptions.normals = options.normals;
            auto part = marchingCubes(*mini, runOptions);
            if (!part) {
                outputs[r].error = part.errorText();
                return false;
            }
            detail::RunOutput& out = outputs[r];
            const Vec3d origin = geometry.patientFromVoxel(double(run.i0), double(run.j0), double(run.k0));
            out.positions.reserve(part->positions.size());
            for (std::size_t v = 0; v < part->positions.size(); ++v) {
                const auto& p = part->positions[v];
                const Vec3d local{p[0], p[1], p[2]};
                const Vec3d q = voxelFromRun * local;
                std::array<double, 3> dist{};
                for (int a = 0; a < 3; ++a) dist[std::size_t(a)] = std::abs(q[a] - std::round(q[a]));
                const auto axis = static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
                bool onEdge = true;
                for (int a = 0; a < 3; ++a)
                    if (a != axis && dist[std::size_t(a)] > detail::kOnGridTolerance) onEdge = false;
                const Vec3d patient = origin + local;
                out.positions.push_back({float(patient.x), float(patient.y), float(patient.z)});
                if (!onEdge) {
                    out.edges.push_back(detail::kNoEdge);
                    if (options.normals) out.normals.push_back(part->normals[v]);
                    continue;
                }
                std::array<int64_t, 3> lower{};
                for (int a = 0; a < 3; ++a) lower[std::size_t(a)] = static_cast<int64_t>(a == axis ? std::floor(q[a]) : std::round(q[a]));
                const int64_t gi = run.i0 + lower[0], gj = run.j0 + lower[1], gk = run.k0 + lower[2];
                out.edges.push_back(static_cast<uint64_t>(gi + nx * (gj + ny * gk)) * 3u + static_cast<uint64_t>(axis));
                if (!options.normals) continue;
                // Does either end's gradient reach outside the run's box (and not past the grid's border)?
                auto reachesOut = [&](int64_t l, int64_t size, int64_t first, int64_t n) {
                    return (l == 0 && first > 0) || (l == size - 1 && first + size < n);
                };
                std::array<int64_t, 3> upper = lower;
                upper[std::size_t(axis)] += 1;
                bool fix = false;
                for (const auto& e : {lower, upper})
                    fix = fix || reachesOut(e[0], run.sx, run.i0, nx) || reachesOut(e[1], run.sy, run.j0, ny) || reachesOut(e[2], run.sz, run.k0, nz);
                if (!fix) {
                    out.normals.push_back(part->normals[v]);
                    continue;
                }
                int64_t i2 = gi, j2 = gj, k2 = gk;
                (axis == 0 ? i2 : axis == 1 ? j2 : k2) += 1;
                const double va = value(gi, gj, gk), vb = value(i2, j2, k2);
                double t = (options.level - va) / (vb - va);
                if (!std::isfinite(t)) t = 0.5;
                t = std::clamp(t, detail::kCornerGuard, 1.0 - detail::kCornerGuard);
                const Vec3d n = geom::normalized(-(gradient(gi, gj, gk) * (1.0 - t) + gradient(i2, j2, k2) * t));
                out.normals.push_back({float(n.x), float(n.y), float(n.z)});
            }
            out.triangles = std::move(part->triangles);
        }
        return true;
    };
    geom::ParallelOptions parallel;
    parallel.threads = options.threads;
    // About eight chunks a worker: balanced, and an accessor's cache shared by neighbouring runs.
    parallel.grain = std::max<int64_t>(1, static_cast<int64_t>(runs.size()) / (8 * geom::workerCount(options.threads)));
    geom::parallelFor(static_cast<int64_t>(runs.size()), work, parallel);
    for (const auto& o : outputs)
        if (!o.error.empty()) return R::failure(o.error);

    // Weld by global edge id.
    std::size_t vertexBound = 0, triangleTotal = 0;
    for (const auto& o : outputs) {
        vertexBound += o.positions.size();
        triangleTotal += o.triangles.size();
    }
    if (auto ok = options.budget.check(vertexBound * (options.normals ? 24u : 12u) + triangleTotal * 12u, 1, "the isosurface mesh"); !ok)
        return R::failureFrom(ok);
    TriangleMesh mesh;
    mesh.positions.reserve(vertexBound / 2);
    mesh.triangles.reserve(triangleTotal);
    std::unordered_map<uint64_t, uint32_t> byEdge;
    byEdge.reserve(vertexBound / 2);
    std::vector<uint32_t> remap;
    for (auto& o : outputs) {
        remap.resize(o.positions.size());
        for (std::size_t v = 0; v < o.positions.size(); ++v) {
            if (o.edges[v] != detail::kNoEdge) {
                const auto [it, inserted] = byEdge.emplace(o.edges[v], static_cast<uint32_t>(mesh.positions.size()));
                if (!inserted) {
                    remap[v] = it->second;
                    continue;
                }
            }
            remap[v] = static_cast<uint32_t>(mesh.positions.size());
            mesh.positions.push_back(o.positions[v]);
            if (options.normals) mesh.normals.push_back(o.normals[v]);
        }
        for (const auto& t : o.triangles) mesh.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
        o = detail::RunOutput{};
    }
    return mesh;
}

Result<TriangleMesh> openvdbVolumeToMesh(const SparseVolume& sparse, double level, double adaptivity) {
    using R = Result<TriangleMesh>;
    const auto& impl = sparse.impl();
    if (!impl.grid) return R::failure("no sparse grid to extract from");
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    try {
        openvdb::tools::volumeToMesh(*impl.grid, points, triangles, quads, level, std::clamp(adaptivity, 0.0, 1.0));
    } catch (const std::exception& e) {
        return R::failure(std::string("OpenVDB volumeToMesh failed: ") + e.what());
    }
    // volumeToMesh treats values below the level as inside (level sets); ours is the other side,
    // so the windings are reversed to face outward.
    return detail::meshFromPolygons(points, triangles, quads, true);
}

Result<SparseVolume> levelSetFromMesh(const TriangleMesh& mesh, double voxelSizeMm, double halfWidthVoxels, bool signedDistance) {
    using R = Result<SparseVolume>;
    if (!(voxelSizeMm > 0) || !std::isfinite(voxelSizeMm)) return R::failure("the level-set voxel size must be a positive number (mm)");
    if (!(halfWidthVoxels >= 1) || !std::isfinite(halfWidthVoxels)) return R::failure("the narrow band's half width must be at least 1 voxel");
    if (mesh.triangles.empty()) return R::failure("the mesh has no triangles");
    for (const auto& t : mesh.triangles)
        for (auto v : t)
            if (v >= mesh.positions.size()) return R::failure("the mesh has a triangle with an out-of-range vertex index");
    detail::initialiseOpenVdb();
    auto transform = openvdb::math::Transform::createLinearTransform(voxelSizeMm);
    std::vector<openvdb::Vec3s> points;
    points.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions) points.emplace_back(p[0], p[1], p[2]);
    std::vector<openvdb::Vec3I> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    auto impl = std::make_unique<SparseVolume::Impl>();
    try {
        if (signedDistance) {
            impl->grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*transform, points, triangles, float(halfWidthVoxels));
        } else {
            const std::vector<openvdb::Vec4I> quads;
            impl->grid = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(*transform, points, triangles, quads, float(halfWidthVoxels));
        }
    } catch (const std::exception& e) {
        return R::failure(std::string("OpenVDB meshToLevelSet failed: ") + e.what());
    }
    const openvdb::CoordBBox box = impl->grid->evalActiveVoxelBoundingBox();
    impl->geometry.spacingMm = {voxelSizeMm, voxelSizeMm, voxelSizeMm};
    impl->geometry.originMm = Vec3d{0, 0, 0};
    impl->dims = {box.max().x() + 1, box.max().y() + 1, box.max().z() + 1};
    impl->background = impl->grid->background();
    return SparseVolume(std::move(impl));
}

}  // namespace isolab::volume
