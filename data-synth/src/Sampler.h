#pragma once
// Private to isolab_synth: the sampling grid of a phantom and the multithreaded rasteriser.

#include <cstdint>
#include <string>
#include <vector>

#include "isolab/synth/Phantom.h"
#include "isolab/synth/Shapes.h"
#include "isolab/volume/GeometryReport.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeGeometry.h"

namespace isolab::synth::detail {

/// The full grid (see Phantom.h for the conventions) and the slices kept from it.
struct Grid {
    volume::Dims fullDims{0, 0, 0};
    std::array<double, 3> spacingMm{1, 1, 1};  ///< row, column, along the normal
    double tiltRad = 0;
    double stepMm = 1;                         ///< slice step along d2 = spacingMm[2] / cos t
    Vec3d d0{1, 0, 0}, d1{0, 1, 0}, d2{0, 0, 1};
    Vec3d normal{0, 0, 1};
    Vec3d fullOriginMm;                        ///< voxel (0,0,0) of the full grid
    Vec3d centreMm;
    std::vector<int64_t> kept;                 ///< full-grid indices of the stored slices
    std::vector<int64_t> missing;              ///< sorted, distinct
    std::vector<Vec3d> sliceOriginsMm;         ///< voxel (0,0,k) of each stored slice
    double edgeHalfWidthMm = 1.5;              ///< w = 1.5 × longest voxel edge (gaps included)
    bool uneven = false;                       ///< the stored slices are not equally spaced

    volume::Dims storedDims() const { return {fullDims[0], fullDims[1], static_cast<int64_t>(kept.size())}; }
    /// Extents of the box inscribed in the full grid: row, column (perpendicular to the step), normal.
    std::array<double, 3> inscribedExtentsMm() const;
};

/// Validates the grid options (dims, spacing, tilt, missing slices, noise, threads).
Result<Grid> makeGrid(const PhantomOptions& options);

volume::VolumeGeometry geometryOf(const Grid& grid);
volume::GeometryReport reportOf(const Grid& grid);
GeometryTruth geometryTruthOf(const Grid& grid);

/// Whether a shape plus a margin lies inside the sampled region (first to last stored slice).
bool containsShape(const Grid& grid, const Shape& shape, double marginMm);

/// One structure to draw: value = lerp(value, structure value, edgeCoverage(d, w)).
struct Layer {
    Shape shape;
    double value = 0;
};

/// Fills the volume (already allocated with the stored dims) by sampling the layers over the
/// background at every voxel's patient position, adds noise, rounds and clamps to the type.
void rasterise(volume::Volume& volume, const Grid& grid, double background, const std::vector<Layer>& layers,
               double noiseSigma, uint32_t seed, int threads);

}  // namespace isolab::synth::detail
