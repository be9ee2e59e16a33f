#pragma once
/// @file VolumeGeometry.h
/// @brief Where each voxel is in the patient: LPS millimetres, exact for anisotropic spacing,
/// sheared (gantry-tilted) and gapped acquisitions. Nothing is resampled or averaged.
///
/// Voxel (i, j, k) is the centre of sample i along a row, j along a column, in slice k.
/// For a rectilinear or sheared grid the map is affine:
///   patient = origin + i·sx·d0 + j·sy·d1 + k·sz·d2
/// with d0, d1 the unit row and column directions and d2 the unit slice-step direction (d2 is not
/// orthogonal to d0×d1 when the gantry was tilted). When the slice positions are uneven (missing
/// slices), slicePositionsMm holds the exact position of voxel (0, 0, k) for every k, and
///   patient = slicePositionsMm[k] + i·sx·d0 + j·sy·d1
/// with linear interpolation in k between slices.

#include <array>
#include <cstdint>
#include <vector>

#include "isolab/geom/Math.h"

namespace isolab::volume {

using geom::Mat3d;
using geom::Vec3d;

struct VolumeGeometry {
    std::array<double, 3> spacingMm{1, 1, 1};  ///< row, column, nominal slice step (mm)
    Vec3d originMm;                             ///< patient position of voxel (0,0,0), LPS mm
    Mat3d direction;                            ///< columns: unit directions of i, j, k in LPS
    std::vector<Vec3d> slicePositionsMm;        ///< per-slice origin when slices are uneven; else empty

    /// True when one affine matrix maps voxels to the patient (no per-slice positions).
    bool isAffine() const { return slicePositionsMm.empty(); }

    /// Unit slice normal d0 × d1 (points towards increasing k when the grid is right-handed).
    Vec3d sliceNormal() const;

    /// Angle between the slice-step direction and the slice normal, degrees (gantry tilt).
    double tiltDegrees() const;

    /// Patient position (LPS mm) of continuous voxel coordinates. k is clamped to the slices
    /// when per-slice positions are used.
    Vec3d patientFromVoxel(double i, double j, double k) const;

    /// Patient position of voxel (0, 0, k) for integer k.
    Vec3d slicePosition(int64_t k, int64_t sliceCount) const;

    /// Derivatives of patientFromVoxel, columns d/di, d/dj, d/dk (mm per voxel), at slice k
    /// (central difference of the slice positions when they are uneven).
    Mat3d jacobian(int64_t k, int64_t sliceCount) const;

    /// Inverse of patientFromVoxel for affine grids (the caller checks isAffine()).
    Vec3d voxelFromPatient(const Vec3d& patientMm) const;
};

}  // namespace isolab::volume
