#pragma once
/// @file Segmentation.h
/// @brief Label maps and the segmentation tools that edit them: threshold, spherical and disc
/// brushes in patient millimetres, region growing (ITK's connected threshold and confidence
/// connected), islands, morphological open and close, fill between slices, and statistics from the
/// true geometry.
///
/// A label map is a uint16 Volume of its image's dims with the image's geometry (same origin,
/// direction, spacing and per-slice positions): label 0 is background, 1..65535 are segments. Every
/// edit computes on a copy of what it changes and returns the changed voxels' count; callers keep
/// the previous map for undo (label maps share voxels on copy, so edits go through editable()).

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume {

using Label = uint16_t;

/// A zero (background) uint16 label map for @p image: its dims and geometry, checked against the
/// budget before allocating.
Result<Volume> makeLabelMap(const Volume& image, const MemoryBudget& budget = {});

/// Whether @p labels can be the label map of @p image (uint16, same dims, same geometry to 1e-6 mm);
/// the failure says what differs.
Status checkLabelMap(const Volume& image, const Volume& labels);

/// A label map read from a file (any integer type; ITK-SNAP and Slicer write uint8, int16...) as
/// uint16 for @p image: fails when a value is negative, above 65535 or not an integer, or when the
/// geometry differs from the image's (checkLabelMap).
Result<Volume> asLabelMap(const Volume& read, const Volume& image, const MemoryBudget& budget = {});

/// Writes a label map (NIfTI, NRRD or MetaImage by extension, atomically): with its geometry when
/// it is affine; a gapped image's map (which none of these formats holds) on a unit grid, its
/// geometry coming back from the image when read with readLabelMap. @p unitGrid says which.
Status writeLabelMap(const Volume& labels, const std::filesystem::path& path, bool* unitGrid = nullptr);
/// Reads a label map for @p image (asLabelMap: integer labels, the image's dims and geometry; a
/// unit-grid map of a gapped image takes the image's geometry).
Result<Volume> readLabelMap(const std::filesystem::path& path, const Volume& image, const MemoryBudget& budget = {});

/// A copy of @p labels with its own voxel buffer (label maps share voxels on copy): the map an
/// edit changes while the caller keeps the old one for undo.
Result<Volume> editable(const Volume& labels, const MemoryBudget& budget = {});

/// How an edit treats voxels that already carry another label.
enum class Overwrite {
    All,         ///< every voxel the tool covers becomes the label
    Background,  ///< only background voxels change (segments already drawn are kept)
};

/// Labels every voxel whose intensity lies in [lower, upper] (NaN never does). Returns the count
/// of voxels changed.
int64_t thresholdInto(const Volume& image, Volume& labels, double lower, double upper, Label label,
                      Overwrite overwrite = Overwrite::All);

/// A brush stroke: the voxels whose centres lie within radiusMm of centreMm (patient LPS mm, so
/// the brush is round on anisotropic and tilted grids). With a plane (the slice view's normal), a
/// disc: only voxels within half a voxel step of the plane through centreMm along that normal.
struct Brush {
    Vec3d centreMm;
    double radiusMm = 5;
    std::optional<Vec3d> planeNormal;  ///< unit; set for the 2-D brush of a slice view
};

/// Paints @p label under the brush (label 0 erases). With @p onlyLabel set, erasing clears only
/// that label. Returns the count of voxels changed.
int64_t paint(Volume& labels, const Brush& brush, Label label, Overwrite overwrite = Overwrite::All,
              std::optional<Label> onlyLabel = std::nullopt);

using Voxel = std::array<int64_t, 3>;

/// The voxel whose centre is nearest @p patientMm (the nearest slice along the slice normal, then
/// the nearest sample in it; exact on tilted and gapped grids); nullopt when the point lies more
/// than half a voxel outside the volume.
std::optional<Voxel> nearestVoxel(const Volume& volume, const Vec3d& patientMm);

/// Connected threshold region growing (itk::ConnectedThresholdImageFilter, face connectivity):
/// the voxels in [lower, upper] connected to a seed. Fails when a seed is outside the volume.
/// Returns the count of voxels changed.
Result<int64_t> growConnectedThreshold(const Volume& image, Volume& labels, const std::vector<Voxel>& seeds, double lower,
                                       double upper, Label label, Overwrite overwrite = Overwrite::All);

/// Confidence connected region growing (itk::ConfidenceConnectedImageFilter): the interval is the
/// mean ± multiplier·σ of the seeds' neighbourhoods (radius voxels), re-estimated iterations times.
struct ConfidenceOptions {
    double multiplier = 2.5;
    int iterations = 4;
    int radius = 2;
};
Result<int64_t> growConfidenceConnected(const Volume& image, Volume& labels, const std::vector<Voxel>& seeds,
                                        const ConfidenceOptions& options, Label label, Overwrite overwrite = Overwrite::All);

/// Connected components of one label (face connectivity, itk::ConnectedComponentImageFilter):
/// keeps the largest island (by voxel count) and clears the others; or clears the islands smaller
/// than minVoxels. Returns the count of voxels cleared.
int64_t keepLargestIsland(Volume& labels, Label label);
int64_t removeSmallIslands(Volume& labels, Label label, int64_t minVoxels);
/// Islands of one label, largest first (voxel counts).
std::vector<int64_t> islandSizes(const Volume& labels, Label label);

/// Binary morphological opening or closing of one label with an ellipsoidal structuring element of
/// radius radiusMm in patient millimetres (so many voxels along each axis as the spacing gives, at
/// least one). Closing fills only background voxels (other segments are kept). Returns the count of
/// voxels changed.
int64_t openLabel(Volume& labels, Label label, double radiusMm);
int64_t closeLabel(Volume& labels, Label label, double radiusMm);

/// Fills the slices between drawn slices of one label (along k, the acquisition axis) by
/// shape-based interpolation: the signed distance maps (mm, in-plane) of the two nearest drawn
/// slices interpolated linearly by slice position, their zero set filled (Raya & Udupa). Only
/// background voxels change. Returns the count of voxels filled.
int64_t fillBetweenSlices(Volume& labels, Label label);

/// One segment's statistics, from the true geometry (each voxel's volume is |det J| at its slice,
/// so gapped and tilted series measure right).
struct SegmentStatistics {
    Label label = 0;
    int64_t voxels = 0;
    double volumeMm3 = 0;
    double volumeMl() const { return volumeMm3 / 1000.0; }
    double mean = 0, min = 0, max = 0, stddev = 0;  ///< image intensities (NaN voxels ignored)
    Vec3d centroidMm;                                ///< patient LPS mm
    Voxel firstVoxel{0, 0, 0}, lastVoxel{0, 0, 0};  ///< index bounding box (inclusive)
};
/// Statistics of every label present (ascending), or of @p only.
std::vector<SegmentStatistics> segmentStatistics(const Volume& image, const Volume& labels,
                                                 std::optional<Label> only = std::nullopt);

/// The labels present in the map (ascending, background excluded).
std::vector<Label> labelsPresent(const Volume& labels);

}  // namespace isolab::volume
