#include "SurfaceSource.h"

#include <cstdint>

#include "BackgroundJob.h"

namespace isolab::app {

volume::IsoPipelineOptions surfacePipelineOptions(double level, const SurfacePostProcessing& post, JobContext* job) {
    volume::IsoPipelineOptions options;
    options.iso.level = level;
    options.iso.method = kSurfaceMethod;
    options.iso.normals = true;
    options.post = post;
    if (job) options.progress = [job](double fraction, const char* stage) { return job->progress(fraction, stage); };
    return options;
}

SurfaceSource surfaceSource(const LoadedData& data, const volume::MemoryBudget& budget) {
    SurfaceSource source;
    source.volume = data.loaded.volume;
    source.fromFile = data.loaded.volume.report.preview.has_value();
    if (!source.fromFile) return source;
    source.file = data.path;
    // The preview stays in memory while a surface streams from the file: the extraction gets what
    // the budget leaves, so the two together stay within it (0: the available memory, as given).
    source.read.budget = budget;
    const std::uint64_t preview = source.volume.sizeBytes();
    if (budget.bytes > 0) source.read.budget.bytes = budget.bytes > preview ? budget.bytes - preview : 1;
    source.read.volumeIndex = static_cast<int>(data.loaded.volume.report.volumeIndex);
    source.read.seriesUid = data.loaded.selectedSeries;
    return source;
}

Result<Surface> extractSurface(const SurfaceSource& source, double level, const SurfacePostProcessing& post, JobContext* job) {
    if (!source.fromFile) return extractSurface(source.volume, level, post, job);
    auto done = volume::isosurfacePipeline(source.file, source.read, surfacePipelineOptions(level, post, job));
    if (!done) return Result<Surface>::failureFrom(done);
    return Surface{std::move(done->mesh), level};
}

std::string previewNote(const LoadedData& data) {
    const auto& report = data.loaded.volume.report;
    if (!report.preview || report.warnings.empty()) return {};
    return report.warnings.front();
}

}  // namespace isolab::app
