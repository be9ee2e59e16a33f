#pragma once
/// @file VolumePreview.h
/// @brief A downsampled preview of a volume file that is over the memory budget, read slab by
/// slab from disk (the files RawVolumeFile.h streams: uncompressed NIfTI, raw NRRD, raw MetaImage),
/// so that a program can show a volume it cannot hold. Isosurfaces are still extracted at full
/// resolution from the file (isosurfacePipeline(path, ...), IsoPipeline.h).
///
/// The preview keeps one voxel per k voxels along each axis (the factor per axis is k, or the
/// axis's length when that is shorter). Averaging (the default) makes each preview voxel the mean
/// of its k-block of file voxels (NaN when the block holds one); its centre is the block's centre,
/// so the geometry stays exact in patient space:
///   spacing' = spacing·k, direction' = direction, origin' = patientFromVoxel((k−1)/2, (k−1)/2, (k−1)/2)
/// (per axis factor); the trailing n mod k voxels of an axis, which fill no whole block, are left
/// out (dims' = n / k). Striding keeps voxel (k·i, k·j, k·m) as it is (dims' = ⌈n / k⌉, origin' = origin).
/// Averaged previews are float32 (float64 for float64 files), strided ones keep the file's type.

#include <cstdint>
#include <filesystem>

#include "isolab/geom/Result.h"
#include "isolab/volume/RawVolumeFile.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::volume {

enum class PreviewSampling { Average, Stride };

struct PreviewOptions {
    MemoryBudget budget;          ///< all the reading holds: the preview, one slab of slices, scratch
    double budgetFraction = 0.25; ///< the preview itself fits in this fraction of the budget, (0, 1]
    PreviewSampling sampling = PreviewSampling::Average;
    int64_t factor = 0;           ///< k ≥ 1; 0: the smallest k whose preview fits
    ProgressFn progress;          ///< fraction read, stage "reading preview"; false cancels
};

/// What a preview of @p layout at factor k holds, before anything is read.
struct PreviewPlan {
    int64_t factor = 1;
    std::array<int64_t, 3> factors{1, 1, 1};
    Dims dims{0, 0, 0};             ///< the preview's grid
    ScalarType type = ScalarType::Float32;
    uint64_t previewBytes = 0;      ///< the preview volume
    uint64_t workingBytes = 0;      ///< besides it, while reading: one slab, the block sums, a conversion buffer
    int64_t slabSlices = 1;         ///< file slices read at once
};

/// The plan at options.factor, or, when it is 0, at the smallest k whose preview fits in
/// budgetFraction of the budget and whose reading fits in the budget. Fails with a message naming
/// the sizes when none does, or when the given factor does not fit.
Result<PreviewPlan> planVolumePreview(const RawVolumeLayout& layout, const PreviewOptions& options);

/// Reads the preview of one volume of a file (its layout from readRawVolumeLayout) within
/// options.budget. The volume's report is the file's (orientation source, warnings, volume count)
/// for the preview's grid, with GeometryReport::preview set and, first among its warnings,
/// "Preview at 1/k resolution: the volume (X) is over the memory budget (Y); isosurfaces are
/// extracted at full resolution from the file". Fails on the file's read errors (naming the
/// slice), on cancel ("cancelled") and as planVolumePreview does.
Result<Volume> readVolumePreview(const RawVolumeLayout& layout, const PreviewOptions& options);

/// What a program with a memory budget opens: the whole volume (readVolume) when the isosurface
/// pipeline would read it whole (streamingLayout, IsoPipeline.h), else its averaged preview
/// within options.budget. A volume over the budget that cannot be streamed (compressed, DICOM)
/// fails with readVolume's message naming its size and the budget, and why it cannot be previewed.
Result<LoadedVolume> readVolumeWithinBudget(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace isolab::volume
