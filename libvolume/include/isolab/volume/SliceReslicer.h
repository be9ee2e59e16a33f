#pragma once
/// @file SliceReslicer.h
/// @brief Fast plane resampling for the viewer: the patient planes of SliceImage.h and arbitrary
/// (oblique) planes, trilinear, multithreaded over rows. Affine grids (rectilinear or sheared) take
/// an incremental path: the voxel position is linear along a row, so a row costs one matrix product;
/// grids with per-slice positions (gaps) fall back to the exact voxelFromPatient per pixel.
/// Output matches volume::reslice() (same extent, origin and samples, up to float rounding).

#include "isolab/geom/Result.h"
#include "isolab/volume/SliceImage.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume {

/// Same image as reslice(volume, axis, positionMm, pixelSizeMm), computed on `threads` threads
/// (0: hardware concurrency, at most 8).
Result<SliceImage> resliceFast(const Volume& volume, SliceAxis axis, double positionMm, double pixelSizeMm = 0, int threads = 0);

/// Samples the plane through centreMm spanned by rightDir (+x pixels) and downDir (+y pixels), both
/// LPS, normalised here and downDir made orthogonal to rightDir (they must not be parallel): width × height square pixels of
/// pixelSizeMm, pixel (width−1)/2, (height−1)/2 at centreMm. NaN outside the volume.
/// Fails on an empty volume, a bad size or parallel directions.
Result<SliceImage> resliceOblique(const Volume& volume, const Vec3d& centreMm, const Vec3d& rightDir, const Vec3d& downDir,
                                  double pixelSizeMm, int width, int height, int threads = 0);

/// Fills image.values from image's geometry (originMm, rightMm, downMm, pixelSizeMm, width, height).
void sampleSlice(const Volume& volume, SliceImage& image, int threads = 0);

}  // namespace isolab::volume
