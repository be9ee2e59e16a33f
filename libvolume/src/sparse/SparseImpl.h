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

}  // namespace isolab::volume
