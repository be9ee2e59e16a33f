#pragma once
/// @file SurfaceSource.h
/// @brief Where the application's isosurfaces come from: the volume in memory, or, when the
/// document holds a downsampled preview of a file over the memory budget (volume::readVolumeWithinBudget,
/// GeometryReport::preview), the file itself, streamed at full resolution by the one isosurface
/// pipeline (volume::isosurfacePipeline(path, ...)), so the triangles are those of
/// `isolab-cli iso FILE --level L --max-memory SIZE`. Qt-free apart from the job's progress.

#include <filesystem>
#include <string>

#include "Document.h"
#include "isolab/volume/IsoPipeline.h"

namespace isolab::app {

/// The pipeline options of the application's surfaces: the level, kSurfaceMethod, gradient
/// normals, the post-processing, and the job's progress and cancel.
volume::IsoPipelineOptions surfacePipelineOptions(double level, const SurfacePostProcessing& post, JobContext* job);

/// What a surface job reads (copied to the worker thread; the voxels are shared, not copied).
struct SurfaceSource {
    volume::Volume volume;        ///< the document's volume (a preview when fromFile)
    bool fromFile = false;        ///< extract from the file, streamed, instead of from volume
    std::filesystem::path file;   ///< the data file (fromFile)
    volume::ReadOptions read;     ///< the budget and the 4-D volume index (fromFile)
};

/// The source of the data's surfaces under the application's memory budget.
SurfaceSource surfaceSource(const LoadedData& data, const volume::MemoryBudget& budget);

/// The isosurface of the source at a level (worker thread safe); from the file, failures name it.
Result<Surface> extractSurface(const SurfaceSource& source, double level, const SurfacePostProcessing& post = {}, JobContext* job = nullptr);

/// The status-bar line of a preview (the first warning of its report, "Preview at 1/k resolution:
/// ..."); empty when the data is the whole volume.
std::string previewNote(const LoadedData& data);

}  // namespace isolab::app
