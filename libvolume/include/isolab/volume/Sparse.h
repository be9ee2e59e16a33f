#pragma once
/// @file Sparse.h
/// @brief Sparse volumes through OpenVDB: a dense Volume becomes a float VDB grid whose voxels
/// within a tolerance of the background are inactive; isosurfaces are extracted from the grid by
/// Isolab's marching cubes over the active leaf nodes (and the rims of active tiles), welded by
/// global edge id, so that with tolerance 0 the surface is the dense marchingCubes surface;
/// narrow-band level sets are made from meshes (openvdb::tools::meshToLevelSet). OpenVDB stays
/// inside the .cpp files: SparseVolume is an opaque handle.
///
/// Grids are in voxel index space; the volume's affine geometry (spacing, origin, direction, tilt)
/// is kept beside them and also set as the grid's transform, so world space is LPS mm. Grids with
/// per-slice positions (uneven slices) are refused.

#include <cstdint>
#include <memory>
#include <optional>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume {

struct SparseOptions {
    std::optional<double> background;  ///< the value of inactive voxels (default: the volume's minimum)
    double tolerance = 0;              ///< voxels with |value - background| ≤ tolerance are inactive (≥ 0)
};

/// A sparse float grid with its patient geometry (shared, immutable once made).
class SparseVolume {
public:
    SparseVolume();
    ~SparseVolume();
    SparseVolume(const SparseVolume&);
    SparseVolume& operator=(const SparseVolume&);
    SparseVolume(SparseVolume&&) noexcept;
    SparseVolume& operator=(SparseVolume&&) noexcept;

    const Dims& dims() const;                 ///< extent of the dense grid it came from (index space [0, dims))
    const VolumeGeometry& geometry() const;   ///< affine, LPS mm
    double background() const;
    double tolerance() const;
    uint64_t activeVoxelCount() const;
    uint64_t leafCount() const;               ///< leaf nodes (8³ voxels) allocated
    uint64_t memoryBytes() const;             ///< the tree's memory (OpenVDB's memUsage)
    /// Trilinear value at a patient position (LPS mm); the background outside the active set.
    double sampleAtPatient(const Vec3d& patientMm) const;

    struct Impl;
    const Impl& impl() const { return *m_impl; }
    explicit SparseVolume(std::unique_ptr<Impl> impl);

private:
    std::shared_ptr<const Impl> m_impl;
};

/// Dense → sparse. Fails on an empty volume, per-slice geometry, NaN/negative tolerance or a
/// non-finite background. Float64 samples are held as float32.
Result<SparseVolume> toSparse(const Volume& volume, const SparseOptions& options = {});

/// What sparseIsosurface visited and held.
struct SparseIsoStatistics {
    uint64_t blocks = 0;        ///< 8³ blocks of points read (around the leaves, tiles' rims dropped)
    uint64_t activeBlocks = 0;  ///< blocks with at least one vertex
    uint64_t workingBytes = 0;  ///< working memory besides the grid and the output mesh
};

/// Isosurface of a sparse grid by the dense engine's cells (options.method: Marching Cubes 33 by
/// default, or the reference table) over 8³ blocks around the leaves, read straight from the leaf
/// buffers; vertices in LPS mm, gradient normals, outward winding, welded. With tolerance 0 it is
/// the surface extractIsosurface (same method) gives on the dense volume, ties at the level
/// included (MarchingCubes.h: decided as at level − ε), for any thread count. Fails like
/// extractIsosurface, and when the level is within the tolerance of the background (the surface
/// would run through dropped voxels). Assumes, as grids made by toSparse and narrow-band level sets
/// ensure, that inactive voxels lie on the background's side of the level.
Result<geom::TriangleMesh> sparseIsosurface(const SparseVolume& grid, const IsoOptions& options);
Result<geom::TriangleMesh> sparseIsosurface(const SparseVolume& grid, const IsoOptions& options, SparseIsoStatistics* statistics);

/// The peer: openvdb::tools::volumeToMesh (dual contouring on the same grid), quads split into
/// triangles, wound outward for Isolab's convention (inside ≥ level). adaptivity in [0, 1].
/// @param volumeToMeshSeconds  optional: the time of the OpenVDB call alone (without the conversion)
Result<geom::TriangleMesh> openvdbVolumeToMesh(const SparseVolume& grid, double level, double adaptivity = 0, double* volumeToMeshSeconds = nullptr);

/// A level set's sign turned over (every value and the background negated): a narrow-band signed
/// distance, negative inside, becomes a density, inside ≥ 0, Isolab's convention.
SparseVolume negated(const SparseVolume& grid);

/// Narrow-band signed distance (mm, negative inside) of a closed mesh (openvdb::tools::meshToLevelSet)
/// on a grid of cubic voxels of voxelSizeMm, halfWidthVoxels either side of the surface; with
/// signedDistance false, the unsigned distance (meshToUnsignedDistanceField; any mesh, no inside).
/// Index coordinates of such a grid may be negative; dims() is the active bounding box's upper end + 1.
Result<SparseVolume> levelSetFromMesh(const geom::TriangleMesh& mesh, double voxelSizeMm, double halfWidthVoxels = 3, bool signedDistance = true);

}  // namespace isolab::volume
