#pragma once
/// @file RegularGrid.h
/// @brief An explicit resampling of a gapped series (per-slice positions, VolumeGeometry.h) onto a
/// regular grid, for consumers that need one affine voxel-to-patient matrix (the 3-D view's volume
/// rendering). Affine grids, sheared (gantry tilt) ones included, need no resampling: their matrix
/// is exact. Nothing here is silent: regularGridPlan() says what is done, for the geometry report.

#include <cstdint>
#include <string>

#include "isolab/geom/Result.h"
#include "isolab/volume/MemoryBudget.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume {

/// What resampleOntoRegularGrid() does to a volume.
struct RegularGridPlan {
    bool resample = false;   ///< false: the volume's own (affine) grid is exact
    double stepMm = 0;       ///< the regular slice step (the finest step of the stack), mm
    int64_t slices = 0;      ///< slices of the regular grid
    /// One line for the geometry report, e.g. "resampled onto a regular 0.7 mm grid (gaps)" or
    /// "on the volume's own grid (affine, exact)".
    std::string description;
};

/// The plan for @p volume: a volume with per-slice positions is resampled along its stack at the
/// smallest distance between consecutive slices (so no acquired slice is undersampled).
RegularGridPlan regularGridPlan(const Volume& volume);

/// @p volume on a regular grid: the same rows and columns, slices every plan.stepMm along the line
/// from the first slice position to the last, values interpolated linearly in k between the two
/// acquired slices around each new one (the geometry's own interpolation, patientFromVoxel), rounded
/// to the nearest for integer types. The result is affine (no slicePositionsMm) and keeps the
/// metadata; its report says it was resampled. An affine volume comes back as it is (voxels shared).
/// @throw nothing; fails when the result is over @p budget or the slice positions repeat.
Result<Volume> resampleOntoRegularGrid(const Volume& volume, const MemoryBudget& budget = {});

}  // namespace isolab::volume
