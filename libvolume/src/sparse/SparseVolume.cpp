// Sparse volumes through OpenVDB (Museth 2013, "VDB: High-resolution sparse volumes with dynamic
// topology"). Dense → grid with tools::copyFromDense (tolerance against the background); the
// peer's dual contouring (tools::volumeToMesh) and narrow-band level sets of meshes. Isolab's own
// isosurface of a grid is in SparseIso.cpp.
#include "sparse/SparseImpl.h"

#include <openvdb/tools/Dense.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/Statistics.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "iso/PolygonSoup.h"

namespace isolab::volume {
using geom::TriangleMesh;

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

}  // namespace
}  // namespace detail

SparseVolume sparseVolumeFromGrid(openvdb::FloatGrid::Ptr grid, const Dims& dims, const VolumeGeometry& geometry) {
    auto impl = std::make_unique<SparseVolume::Impl>();
    grid->setTransform(detail::transformOf(geometry));
    impl->background = grid->background();
    impl->grid = std::move(grid);
    impl->dims = dims;
    impl->geometry = geometry;
    return SparseVolume(std::move(impl));
}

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

Result<TriangleMesh> openvdbVolumeToMesh(const SparseVolume& sparse, double level, double adaptivity, double* volumeToMeshSeconds) {
    using R = Result<TriangleMesh>;
    const auto& impl = sparse.impl();
    if (!impl.grid) return R::failure("no sparse grid to extract from");
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    try {
        const auto start = std::chrono::steady_clock::now();
        openvdb::tools::volumeToMesh(*impl.grid, points, triangles, quads, level, std::clamp(adaptivity, 0.0, 1.0));
        if (volumeToMeshSeconds) *volumeToMeshSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } catch (const std::exception& e) {
        return R::failure(std::string("OpenVDB volumeToMesh failed: ") + e.what());
    }
    // volumeToMesh treats values below the level as inside (level sets); ours is the other side,
    // so the windings are reversed to face outward.
    return detail::meshFromPolygons(points, triangles, quads, true);
}

SparseVolume negated(const SparseVolume& sparse) {
    const auto& impl = sparse.impl();
    auto out = std::make_unique<SparseVolume::Impl>(impl);
    if (impl.grid) {
        // Values and background together: tools::foreach over all values, tiles and inactive ones too.
        out->grid = impl.grid->deepCopy();
        for (auto it = out->grid->tree().beginValueAll(); it; ++it) it.setValue(-*it);
        out->grid->tree().root().setBackground(-impl.grid->background(), false);
    }
    out->background = -impl.background;
    return SparseVolume(std::move(out));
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
