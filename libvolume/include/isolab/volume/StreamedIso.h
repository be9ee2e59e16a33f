#pragma once
/// @file StreamedIso.h
/// @brief Out-of-core isosurfaces: a volume larger than the memory budget is read from disk in
/// slabs of slices (uncompressed NIfTI, NRRD raw, MetaImage raw; see RawVolumeFile.h) and each slab
/// goes through the engine IsoOptions::method names (MC33 by default, or the reference marching
/// cubes). Slabs overlap by one slice; the vertices on a shared slice are identified by their
/// global grid edge and welded, exactly as marchingCubes welds its per-thread chunks, so the
/// output is extractIsosurface's in-core surface for that method: the same triangles and vertices
/// (positions equal up to float rounding), no duplicates at seams, no missing triangles. Gradient
/// normals on seam slices use the neighbouring slices (one halo slice each side), as in memory.
/// IsoOptions::statistics, when set, sums the MC33 counters over the slabs.
///
/// Resident memory stays within IsoOptions::budget: one slab, two halo slices, the engine's
/// working memory and the output mesh. The output mesh must fit too; when it does not, extraction
/// fails with a message naming the size so far (nothing partial is returned).

#include <cstdint>
#include <filesystem>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/RawVolumeFile.h"

namespace isolab::volume {

struct StreamingOptions {
    /// Cube layers per slab (a slab holds slabLayers + 1 slices); 0: the most a quarter of the
    /// budget holds. 1 is the smallest (two-slice slabs).
    int64_t slabLayers = 0;
};

/// What a stream of one file needs, before anything is read.
struct StreamingPlan {
    uint64_t volumeBytes = 0;   ///< the whole volume in memory (what an in-core extraction holds)
    uint64_t minimumBytes = 0;  ///< the least a stream can run in: a two-slice slab, two halo slices, engine working memory
    uint64_t slabBytes = 0;     ///< one slab of slabLayers + 1 slices
    uint64_t fixedBytes = 0;    ///< halos, conversion buffer and engine working memory (besides the slab)
    int64_t slabLayers = 0;     ///< cube layers per slab chosen for the budget
    int64_t slabCount = 0;
};

/// Figures of one streamed extraction (for benchmarks and logs).
struct StreamingReport {
    StreamingPlan plan;
    uint64_t bytesRead = 0;          ///< voxel bytes read from disk (slabs and halos)
    uint64_t peakAccountedBytes = 0; ///< the most memory the stream held by its own accounting
    double readSeconds = 0, extractSeconds = 0, assembleSeconds = 0;
};

/// The memory plan for streaming a file's layout under options.budget (threads from options).
/// Fails with a message naming the needed size when the budget is below StreamingPlan::minimumBytes
/// ("...: streaming needs at least 50.1 MiB (two 2048x2048 uint16 slices, ...), over the 16 MiB budget"),
/// or when streamingOptions.slabLayers is given and its slab does not fit.
Result<StreamingPlan> planStreaming(const RawVolumeLayout& layout, const IsoOptions& options, const StreamingOptions& streamingOptions = {});

/// True when the file can be streamed and its volume (with the engine's working memory) is over
/// the budget, so an in-core load would fail; false when it fits. Fails when the file cannot be
/// streamed (compressed, DICOM, bad header): the caller then reads it in memory, which reports the
/// problem or copes with the format.
Result<bool> needsStreaming(const std::filesystem::path& path, const MemoryBudget& budget, int threads = 0);

/// The same for a layout already read: its volume and the engine's working memory over the budget.
bool needsStreaming(const RawVolumeLayout& layout, const MemoryBudget& budget, int threads = 0);

/// The isosurface of a volume file, read slab by slab within options.budget. Same checks and
/// messages as marchingCubes (level outside the data range, NaN-only data, cancel), plus: the
/// budget too small for two slices (names the need), the mesh over the budget, a file truncated or
/// unreadable mid-stream (names the slice).
Result<geom::TriangleMesh> streamedIsosurface(const std::filesystem::path& path, const IsoOptions& options,
                                              const StreamingOptions& streamingOptions = {}, StreamingReport* report = nullptr);

/// The same from a layout already read with readRawVolumeLayout.
Result<geom::TriangleMesh> streamedIsosurface(const RawVolumeLayout& layout, const IsoOptions& options,
                                              const StreamingOptions& streamingOptions = {}, StreamingReport* report = nullptr);

}  // namespace isolab::volume
