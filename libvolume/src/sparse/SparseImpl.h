#pragma once
// Internal: what a SparseVolume holds (OpenVDB stays inside libvolume's sparse sources).
#include <openvdb/openvdb.h>

#include "isolab/volume/Sparse.h"

namespace isolab::volume {

struct SparseVolume::Impl {
    openvdb::FloatGrid::Ptr grid;
    Dims dims{0, 0, 0};
    VolumeGeometry geometry;
    double background = 0, tolerance = 0;
};

/// Internal: a SparseVolume around a grid built elsewhere in libvolume, in index space [0, dims)
/// with leaves at multiples of 8, whose inactive voxels are the background (tolerance 0) or
/// constant tiles; the grid's transform is set from the affine geometry (world = LPS mm).
SparseVolume sparseVolumeFromGrid(openvdb::FloatGrid::Ptr grid, const Dims& dims, const VolumeGeometry& geometry);

}  // namespace isolab::volume
