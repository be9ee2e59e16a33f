#pragma once
/// @file MarchingSquares.h
/// @brief Contours of a 2-D scalar image at a level (course notes 8.3.3, exercise 3), for the
/// viewer's isosurface overlay on slice views. Ambiguous squares are decided the same way as the
/// 3-D engine decides ambiguous cube faces, so a contour on a slice plane through voxel centres
/// matches the isosurface's intersection with that plane.

#include <array>
#include <cstdint>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/volume/SliceImage.h"

namespace isolab::volume {

/// How ambiguous squares (diagonal corners on the same side) are split.
enum class SaddleRule {
    JoinInside,         ///< the two inside corners are connected (the reference MC's face rule)
    AsymptoticDecider,  ///< by the bilinear interpolant's saddle value (MC33's face test)
};

/// Polylines in pixel coordinates of the image (x right, y down); closed polylines repeat their
/// first point at the end. "Inside" is value >= level; contours run counter-clockwise around
/// inside regions as seen on screen with y down (i.e. inside on the left when walking).
struct Contours {
    std::vector<std::vector<std::array<double, 2>>> polylines;
};

/// Contours of `values` (width × height, row-major; NaN counts as outside) at `level`.
Contours marchingSquares(const float* values, int width, int height, double level, SaddleRule rule = SaddleRule::JoinInside);

/// Contours of a resliced image, in its pixel coordinates (use SliceImage::patientAt for LPS mm).
Contours marchingSquares(const SliceImage& image, double level, SaddleRule rule = SaddleRule::JoinInside);

}  // namespace isolab::volume
