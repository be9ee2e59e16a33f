#pragma once
/// @file GeometryReport.h
/// @brief What a load found about the acquisition geometry: spacing, gaps, tilt and warnings.
/// Computed from slice positions (ImagePositionPatient) projected on the slice normal, never from
/// SliceThickness or GantryDetectorTilt.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Math.h"

namespace isolab::volume {

struct SpacingBin {
    double spacingMm = 0;  ///< distance between neighbouring slices along the normal
    int64_t count = 0;     ///< how many neighbour pairs have it (within 1 %)
};

struct SliceGap {
    int64_t afterSlice = 0;        ///< the gap lies between this slice and the next
    double spacingMm = 0;          ///< the distance there
    double missingSlices = 0;      ///< (spacing / nominal) - 1, rounded
};

/// A preview read at reduced resolution because the volume is over the memory budget
/// (readVolumePreview, VolumePreview.h): the volume in memory is not the file's full grid.
struct PreviewReport {
    int64_t factor = 1;                     ///< k: one preview voxel per k voxels along each axis
    std::array<int64_t, 3> factors{1, 1, 1};  ///< per axis: k, or the axis's length when it is shorter
    std::array<int64_t, 3> fullDims{0, 0, 0}; ///< the file's grid
    uint64_t fullBytes = 0;                 ///< the whole volume in memory (what a full read would hold)
    uint64_t budgetBytes = 0;               ///< the memory budget it is over
    bool averaged = true;                   ///< each voxel is the mean of its k-block; else every k-th voxel
};

struct GeometryReport {
    bool uniform = true;               ///< one slice spacing, no tilt
    double nominalSliceSpacingMm = 0;  ///< the median slice spacing along the normal
    double tiltDegrees = 0;            ///< angle between slice step and slice normal
    std::vector<SpacingBin> spacingHistogram;
    std::vector<SliceGap> gaps;
    std::vector<std::string> warnings;
    /// Which of the file's transforms placed the voxels: NIfTI "sform", "qform", "none (NIfTI method 1)"
    /// or "none (Analyze 7.5)"; NRRD "space directions (<space>)" or "none (NRRD spacings)"; MetaImage
    /// "TransformMatrix"; empty when the reader does not say (DICOM: ImageOrientationPatient).
    std::string orientationSource;
    int64_t volumeCount = 1;  ///< 3-D volumes in the file (more than 1 for 4-D images: fMRI, diffusion, phases)
    int64_t volumeIndex = 0;  ///< the one read (0-based)
    /// False for 2-D images without a position in the patient (secondary captures, X-ray,
    /// ultrasound, photos): the grid is the image's pixel grid, spacing from PixelSpacing or
    /// ImagerPixelSpacing (else 1 mm), and nothing 3-D (isosurfaces, measurements in LPS) applies.
    bool placedInPatientSpace = true;
    /// Set when the volume is a downsampled preview of a file over the memory budget (its
    /// warnings then start with "Preview at 1/k resolution: ...").
    std::optional<PreviewReport> preview;
};

/// Analyses slice origins (voxel (0,0,k) in LPS mm, in stack order) against the slice normal.
/// Duplicated positions, reversed steps and uneven spacing become warnings; tilt is measured.
GeometryReport analyseSlicePositions(const std::vector<geom::Vec3d>& slicePositionsMm, const geom::Vec3d& sliceNormal);

}  // namespace isolab::volume
