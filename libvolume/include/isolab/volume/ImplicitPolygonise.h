#pragma once
/// @file ImplicitPolygonise.h
/// @brief Polygonising implicit fields (geom/ImplicitField.h) with the project's isosurface engine,
/// densely on a grid or sparsely in a narrow band (an OpenVDB grid, sparse MC33), and blending them
/// with a volume's isosurface seen as a signed distance field (course notes 8.3.1 and 8.3.2;
/// exercise 8.3.3.2: an implicit surface converted to voxels, and voxels seen as an implicit surface).
///
/// The sample grid is axis-aligned in LPS with cubic voxels of resolutionMm, aligned to multiples
/// of the resolution, and padded by two voxels beyond ImplicitField::bounds(), so the surface never
/// touches the grid border and closed surfaces come out watertight. Meshes are in LPS mm, wound
/// counter-clockwise seen from outside (outside = field below the level).

#include <functional>
#include <memory>

#include "isolab/geom/ImplicitField.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume {

struct PolygoniseOptions {
    double resolutionMm = 0.5;  ///< voxel size of the sample grid, mm (> 0)
    /// Sample only blocks of 8³ voxels near the surface into an OpenVDB grid and mesh them with
    /// sparseIsosurface (Sparse.h: Marching Cubes 33 over the leaves; where the band covers the
    /// surface, the dense grid's mesh), instead of a dense grid meshed by extractIsosurface (also
    /// Marching Cubes 33). Memory and time then grow with the surface area rather than the bounding
    /// volume. Features smaller than about one block (8 voxels) that cross no edge of the coarse
    /// block lattice and lie far from other surface may be missed, the usual limit of hierarchical
    /// sampling.
    bool narrowBand = false;
    int threads = 0;            ///< 0: all cores
    bool normals = true;        ///< vertex normals (dense: the sampled grid's gradient; narrow band: the field's gradient)
    MemoryBudget budget;        ///< checked before the grid is allocated
};

/// Sampling statistics of a polygonisation.
struct PolygoniseStats {
    geom::Bounds boundsMm;             ///< the field's bounds (before padding)
    std::array<int64_t, 3> gridDims{}; ///< samples along L, P, S of the (padded) grid
    int64_t samples = 0;               ///< field evaluations
    int64_t activeBlocks = 0;          ///< narrow band: 8³ blocks sampled densely
};

/// Samples the field at the centres of a grid covering @p boundsMm padded by @p padVoxels voxels:
/// a float32 Volume whose geometry is that grid (spacing resolutionMm, identity direction).
Result<Volume> sampleImplicitField(const geom::ImplicitField& field, const geom::Bounds& boundsMm, double resolutionMm,
                                   int padVoxels = 2, int threads = 0, const MemoryBudget& budget = {});

/// The surface value == level of the field, as one mesh. Fails on an invalid or unbounded field,
/// an empty surface, a grid over the budget, or (narrow band) a mesh that is not watertight.
Result<geom::TriangleMesh> polygoniseImplicit(const geom::ImplicitField& field, const PolygoniseOptions& options = {},
                                              PolygoniseStats* stats = nullptr);

struct VolumeDistanceOptions {
    double level = 0;          ///< iso value of the volume's surface, in its units (HU for CT)
    double voxelSizeMm = 0;    ///< voxel size of the distance grid, mm (0: the finest volume spacing)
    double bandMm = 0;         ///< exact distances at least this far from the surface (besides 3 voxels)
    int threads = 0;
    MemoryBudget budget;
};

/// The isosurface of @p volume at options.level as a signed distance field (mm, positive inside),
/// usable as an ImplicitOp::External leaf. The surface is extracted by extractIsosurface (MC33; closed at the
/// volume border: voxels outside the volume count as outside), then converted to a narrow-band
/// level set by openvdb::tools::meshToLevelSet; beyond the band the distance is clamped to ±band.
/// Fails like extractIsosurface (NaN-only volume, level outside the data range...).
Result<std::shared_ptr<const geom::DistanceFunction>> volumeDistanceField(const Volume& volume, const VolumeDistanceOptions& options);

/// The volume's isosurface (at @p volumeLevel) united with the field's surface: max, or with
/// blendRadius > 0 the smooth union smoothMax (blend in field units; the volume contributes
/// field.level() + gain·distance with gain = 1 per mm). One watertight mesh in LPS mm.
Result<geom::TriangleMesh> uniteWithVolumeSurface(const Volume& volume, double volumeLevel, const geom::ImplicitField& field,
                                                  double blendRadius, const PolygoniseOptions& options = {});

}  // namespace isolab::volume
