#pragma once
/// @file VolumeRenderingSettings.h
/// @brief What the 3-D view's direct volume rendering shows (VolumeRendering.h draws it): on/off,
/// render mode, shading, the transfer functions (scalar opacity and colour, gradient opacity), a
/// crop box and clip planes in patient LPS mm, and the interactive quality. Presets named as users
/// know them (3D Slicer's, OsiriX's): CT bone, CT soft tissue, CT lung, CT MIP, MR default, MR MIP.
/// Saved per dataset in the session's workspace ("volumeRendering", Session.h). No VTK.

#include <QJsonObject>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"

namespace isolab::app {

/// One point of the scalar transfer function: at @p value (volume units, HU for CT) the opacity
/// per unit length and the colour (display RGB, 0..1).
struct TransferPoint {
    double value = 0;
    double opacity = 0;
    std::array<double, 3> colour{1, 1, 1};
    bool operator==(const TransferPoint&) const = default;
};

/// One point of the gradient opacity function: at gradient magnitude @p magnitude (volume units
/// per mm) the opacity factor (0..1).
struct GradientPoint {
    double magnitude = 0;
    double opacity = 1;
    bool operator==(const GradientPoint&) const = default;
};

/// A clip plane: what lies on the side @p normal points to is kept (LPS mm).
struct ClipPlane {
    std::array<double, 3> originMm{0, 0, 0};
    std::array<double, 3> normal{0, 0, 1};
    bool operator==(const ClipPlane&) const = default;
};

enum class VolumeRenderMode { Composite, MaximumIntensity, MinimumIntensity };
const char* renderModeName(VolumeRenderMode mode);  ///< "composite", "mip", "minip"
std::optional<VolumeRenderMode> renderModeFromName(const std::string& name);

struct VolumeRenderingSettings {
    bool enabled = false;
    std::string preset = "CT bone";  ///< the preset the transfer functions came from ("" after edits)
    VolumeRenderMode mode = VolumeRenderMode::Composite;
    bool shading = true;
    double ambient = 0.2, diffuse = 0.8, specular = 0.3, specularPower = 20;
    std::vector<TransferPoint> points;           ///< sorted by value; at least two
    std::vector<GradientPoint> gradientOpacity;  ///< sorted by magnitude; empty: no gradient opacity
    bool cropping = false;
    std::array<double, 6> cropMm{-100, 100, -100, 100, -100, 100};  ///< xmin, xmax, ymin, ymax, zmin, zmax (LPS mm)
    std::vector<ClipPlane> clipPlanes;
    /// Lower quality while the camera moves: the sample distance times interactiveFactor and
    /// vtkSmartVolumeMapper's interactive adjustment (fewer rays at the interactor's update rate),
    /// full quality when it stops.
    bool interactiveQuality = true;
    double interactiveFactor = 4;
    double sampleDistanceMm = 0;  ///< 0: half the smallest voxel spacing
    bool operator==(const VolumeRenderingSettings&) const = default;
};

/// The preset names, in menu order.
const std::vector<std::string>& volumeRenderingPresetNames();
/// Whether @p name is a CT preset (values in HU) or an MR one (values relative to the data range).
bool isCtPreset(const std::string& name);
/// The transfer functions, mode and shading of preset @p name (enabled, crop and clip from
/// @p base). MR presets spread over @p rangeLow..rangeHigh (the 1st–99th percentile); CT ones are
/// in HU. nullopt for an unknown name.
std::optional<VolumeRenderingSettings> volumeRenderingPreset(const std::string& name, double rangeLow, double rangeHigh,
                                                             const VolumeRenderingSettings& base = {});
/// Default settings of a dataset: off, CT bone for CT, MR default otherwise; the crop box
/// @p boundsMm (the volume's, volumeBoundsMm) when given.
VolumeRenderingSettings defaultVolumeRendering(bool ct, double rangeLow, double rangeHigh,
                                               const std::optional<std::array<double, 6>>& boundsMm = std::nullopt);
/// The LPS bounds (xmin, xmax, ymin, ymax, zmin, zmax, mm) of @p volume's voxel centres, on its
/// true geometry (the corners of every slice, for per-slice positions).
std::array<double, 6> volumeBoundsMm(const volume::Volume& volume);

/// The scalar transfer function at @p value: opacity and colour interpolated linearly between
/// points, clamped outside them.
TransferPoint evaluateTransfer(const std::vector<TransferPoint>& points, double value);

QJsonObject volumeRenderingToJson(const VolumeRenderingSettings& settings);
/// Fails with a message naming the field on a bad value; absent fields keep their defaults.
Result<VolumeRenderingSettings> volumeRenderingFromJson(const QJsonObject& object);

}  // namespace isolab::app
