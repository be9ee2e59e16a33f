#pragma once
/// @file Phantom.h
/// @brief Synthetic volumes with analytic truth: sphere, ellipsoid, torus, 3D Shepp–Logan head and
/// a CT-like torso, sampled on an exact (optionally tilted, gapped, noisy) patient geometry.
///
/// Sampling. Every voxel holds the analytic phantom evaluated at its true patient position
/// (the position volume.geometry.patientFromVoxel(i, j, k) returns), with a smooth edge:
///   value = v + (inside − v)·clamp(0.5 − d/(2w), 0, 1)
/// for each structure in drawing order (v: the value so far, d: the structure's signed distance,
/// negative inside), w = 1.5 × the longest voxel edge (row, column or slice step, gaps included).
/// The level (inside + around)/2 therefore lies on the analytic surface wherever d is locally
/// linear, so interpolating an isosurface finds the boundary to a small fraction of a voxel. This
/// holds while structures are at least 2w apart; the layered phantoms are laid out that way for
/// their default sizes (Truth::notes says when it is not the case).
///
/// Geometry (LPS mm). Grid of options.dims, centred on centreMm:
///   row direction      d0 = (1, 0, 0), spacing sx
///   column direction   d1 = (0, cos t, −sin t), spacing sy         (t = gantry tilt)
///   slice step         d2 = (0, 0, 1), step sz / cos t along the table
/// so the slice normal is d0 × d1 = (0, sin t, cos t), the slices are sz apart along it, and the
/// angle between the step and the normal is t (VolumeGeometry::tiltDegrees()). The volume's
/// geometry.spacingMm is {sx, sy, sz / cos t} and geometry.direction has columns d0, d1, d2.
/// Missing slices are removed from the stack: the remaining slices keep their true positions,
/// geometry.slicePositionsMm then lists voxel (0,0,k) of every stored slice (uneven steps) and
/// the stored dims[2] is dims[2] − (number of distinct missing indices).
///
/// Noise: additive Gaussian, sigma in stored units, from std::mt19937 seeded per slice of the full
/// grid from (seed, k) and a Box–Muller transform written here, so a seed gives the same voxels
/// on every standard library and for any thread count.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Math.h"
#include "isolab/geom/Result.h"
#include "isolab/synth/Truth.h"
#include "isolab/volume/MemoryBudget.h"
#include "isolab/volume/Volume.h"

namespace isolab::synth {

using geom::Vec3d;

/// Options shared by all phantoms. Shape parameters come first so that designated initialisers
/// read naturally: sphere({.radiusMm = 20, .spacingMm = {0.6, 0.7, 2.5}}).
struct PhantomOptions {
    // --- shape parameters (unset: chosen from the field of view) ---
    std::optional<double> radiusMm{};                  ///< sphere radius (default 0.35 × smallest extent)
    std::optional<std::array<double, 3>> radiiMm{};    ///< ellipsoid semi-axes along x, y, z (default 0.4/0.3/0.25 × extents)
    std::optional<double> majorRadiusMm{};             ///< torus centre-circle radius (default 0.28 × smallest in-plane extent)
    std::optional<double> minorRadiusMm{};             ///< torus tube radius (default 0.4 × major, capped by the z extent)
    std::optional<Vec3d> shapeCentreMm{};              ///< primitive centre, LPS mm (default centreMm)
    std::optional<double> insideValue{};               ///< primitives: inside (default 1000; 200 for uint8)
    std::optional<double> outsideValue{};              ///< primitives: outside (default 0)
    bool contrast = false;                             ///< ct-torso: contrast-enhanced blood in the heart (300 HU)

    // --- grid ---
    volume::Dims dims{128, 128, 128};                  ///< full grid, before missing slices are removed
    std::array<double, 3> spacingMm{1, 1, 1};          ///< row, column, slice spacing along the normal (mm)
    double tiltDegrees = 0;                            ///< gantry tilt, |t| ≤ 60
    std::vector<int64_t> missingSlices{};              ///< indices k of the full grid to remove
    Vec3d centreMm{};                                  ///< LPS centre of the full grid

    // --- intensities ---
    double noiseSigma = 0;                             ///< Gaussian noise, stored units (≥ 0)
    uint32_t seed = 1;
    volume::ScalarType type = volume::ScalarType::Int16;

    // --- resources ---
    volume::MemoryBudget budget{};                     ///< checked before the voxels are allocated
    int threads = 0;                                   ///< 0: all hardware threads
};

struct Phantom {
    volume::Volume volume;      ///< geometry and geometry report filled
    Truth truth;
    double suggestedLevel = 0;  ///< isolates truth's object (same as truth.suggestedLevel)
};

/// Sphere at shapeCentreMm; inside/outside 1000/0 by default, level 500. Exact signed distance.
Result<Phantom> sphere(const PhantomOptions& options);

/// Axis-aligned ellipsoid; area by numerical integration (ellipsoidAreaMm2).
Result<Phantom> ellipsoid(const PhantomOptions& options);

/// Torus with its axis along LPS z; volume 2π²Rr², area 4π²Rr. Requires minor < major.
Result<Phantom> torus(const PhantomOptions& options);

/// The 3D Shepp–Logan head: the Kak & Slaney ellipsoid set (Principles of Computerized
/// Tomographic Imaging, 1988, p. 102) with the modified (Yu–Ye–Wang) contrasts as absolute values
/// ×1000 (skull 1000, brain 200, ventricles 0, ...). Phantom units are scaled to the volume: x and y
/// by half the smaller in-plane extent, z by half the z extent; phantom +y (top of the image) is
/// anterior (−y LPS). Level 100: the head minus the ventricles. Not for uint8.
Result<Phantom> sheppLogan3d(const PhantomOptions& options);

/// A CT-like torso in HU (stored as is, no rescaling): air −1000; body an elliptic cylinder with
/// flat ends, subcutaneous fat −100 over soft tissue 40; lungs −850; heart 40 (300 with contrast);
/// vertebral bodies 700 separated by discs; a sternum 800 and rib arcs 700. Anatomy scaled by the
/// smaller in-plane extent / 400 mm; the body fills the z extent. Level −550: body minus lungs.
/// Needs a signed type (int16, int32, float32, float64).
Result<Phantom> ctTorso(const PhantomOptions& options);

/// By name: "sphere", "ellipsoid", "torus", "shepp-logan", "ct-torso". Unknown names fail.
Result<Phantom> makePhantom(const std::string& kind, const PhantomOptions& options);

/// The phantom names makePhantom knows, in the order above.
const std::vector<std::string>& phantomKinds();

/// Default grid for a kind when the user gives none (ct-torso: 256×256×160 at 1.5×1.5×2 mm).
PhantomOptions defaultOptions(const std::string& kind);

}  // namespace isolab::synth
