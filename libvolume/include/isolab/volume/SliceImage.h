#pragma once
/// @file SliceImage.h
/// @brief Slices through a volume in patient planes, resampled in true physical proportions
/// (square pixels in mm) from the exact geometry, so tilted and gapped series look right.
///
/// Display convention (radiological, as in clinical viewers):
///  - axial: looking from the feet; screen right = patient left (+L), screen down = posterior (+P);
///  - coronal: looking from the front; screen right = patient left (+L), screen down = inferior (−S);
///  - sagittal: looking from the patient's left; screen right = posterior (+P), screen down = inferior (−S).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume {

enum class SliceAxis { Axial, Coronal, Sagittal };
const char* sliceAxisName(SliceAxis axis);  ///< "axial", "coronal", "sagittal"

/// Unit normal of a patient plane in LPS: axial +S (0,0,1), coronal +P (0,1,0), sagittal +L (1,0,0).
Vec3d sliceAxisNormal(SliceAxis axis);
/// Screen directions in LPS for +x (right) and +y (down) pixels, per the convention above.
std::array<Vec3d, 2> sliceAxisScreen(SliceAxis axis);

/// Orientation labels at the left, right, top and bottom edges ("R", "L", "A", "P", "S", "I").
std::array<const char*, 4> sliceAxisLabels(SliceAxis axis);

struct SliceImage {
    int width = 0, height = 0;
    double pixelSizeMm = 1;   ///< square pixels
    Vec3d originMm;           ///< patient position of the centre of pixel (0, 0)
    Vec3d rightMm, downMm;    ///< unit LPS directions of +x and +y pixels
    std::vector<float> values;  ///< row-major, NaN outside the volume
    /// Colour volumes: R, G, B bytes a pixel, row-major, sampled like `values` (black outside the
    /// volume); empty for scalar volumes. `values` then holds the luminance.
    std::vector<uint8_t> rgb;

    float at(int x, int y) const { return values[static_cast<std::size_t>(y) * width + x]; }
    Vec3d patientAt(double x, double y) const { return originMm + rightMm * (x * pixelSizeMm) + downMm * (y * pixelSizeMm); }
};

/// Range of the volume's voxel centres along a patient axis normal (min, max), LPS mm.
std::array<double, 2> patientExtentAlong(const Volume& volume, const Vec3d& normal);

/// Voxel coordinates (continuous) of a patient point, exact also for per-slice positions;
/// returns false when the point lies outside the slice stack.
bool voxelFromPatient(const Volume& volume, const Vec3d& patientMm, Vec3d& voxel);

/// Trilinear sample at continuous voxel coordinates; NaN outside the volume.
double sampleTrilinear(const Volume& volume, const Vec3d& voxel);

/// The frame of the plane through `positionMm` (LPS coordinate along the axis normal): the volume's
/// bounding box in that plane with square pixels of pixelSizeMm (0: the smallest in-plane spacing).
/// Values are allocated and set to NaN; reslice() and the fast resliceFast() fill them.
Result<SliceImage> sliceFrame(const Volume& volume, SliceAxis axis, double positionMm, double pixelSizeMm = 0);

/// Resamples the plane through `positionMm` (LPS coordinate along the axis normal) covering the
/// volume's bounding box, with square pixels of pixelSizeMm (0: the smallest in-plane spacing).
Result<SliceImage> reslice(const Volume& volume, SliceAxis axis, double positionMm, double pixelSizeMm = 0);

/// Fills image.rgb from the colour channels of a colour volume, each sampled by `sample` (which
/// fills a SliceImage of image's frame from a scalar volume); clears it for scalar volumes.
template <class Sample>
void sampleColour(const Volume& volume, SliceImage& image, Sample&& sample);

/// Writes an 8-bit PNG with the given window/level (NaN pixels black), atomically: greyscale, or
/// RGB for colour slices (the window/level applied to each channel).
Status writeSlicePng(const SliceImage& image, double window, double level, const std::filesystem::path& path);

template <class Sample>
void sampleColour(const Volume& volume, SliceImage& image, Sample&& sample) {
    image.rgb.clear();
    if (!volume.colour) return;
    const std::size_t count = image.values.size();
    image.rgb.assign(3 * count, 0);
    SliceImage channel = image;
    channel.rgb.clear();
    for (std::size_t c = 0; c < 3; ++c) {
        // The channel shares its voxels; the geometry is always the scalar volume's.
        Volume shared = volume.colour->rgb[c];
        shared.geometry = volume.geometry;
        sample(shared, channel);
        for (std::size_t n = 0; n < count && n < channel.values.size(); ++n) {
            const float v = channel.values[n];
            image.rgb[3 * n + c] = v == v ? static_cast<uint8_t>(v <= 0 ? 0 : (v >= 255 ? 255 : static_cast<int>(v + 0.5f))) : uint8_t{0};
        }
    }
}

}  // namespace isolab::volume
