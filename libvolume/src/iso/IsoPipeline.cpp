// The one isosurface pipeline (IsoPipeline.h): extraction, streamed or in memory, then the
// post-processing steps in their fixed order.
#include "isolab/volume/IsoPipeline.h"

#include <chrono>
#include <cmath>

#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/MeshPostProcess.h"
#include "isolab/volume/RawVolumeFile.h"
#include "isolab/volume/StreamedIso.h"

namespace isolab::volume {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// The share of the pipeline's progress that extraction takes (post-processing gets the rest).
double extractShare(const MeshPostOptions& post) { return post.any() ? 0.7 : 1.0; }

/// Runs the post-processing after an extraction, with progress mapped after the extraction's share.
Status finish(IsoPipelineResult& out, const IsoPipelineOptions& options) {
    if (!options.post.any()) return Ok{};
    const double share = extractShare(options.post);
    std::function<bool(double, const char*)> progress;
    if (options.progress)
        progress = [&options, share](double f, const char* stage) { return options.progress(share + (1 - share) * f, stage); };
    auto processed = postProcessMesh(std::move(out.mesh), options.post, &out.post, progress);
    if (!processed) return Status::failureFrom(processed);
    out.mesh = std::move(*processed);
    return Ok{};
}

IsoOptions isoWithProgress(const IsoPipelineOptions& options, double offset, double share) {
    IsoOptions iso = options.iso;
    iso.progress = nullptr;
    if (options.progress) iso.progress = [&options, offset, share](double f) { return options.progress(offset + share * f, "extracting"); };
    return iso;
}

}  // namespace

Status checkMeshPostOptions(const MeshPostOptions& post) {
    if (post.smoothIterations < 0 || post.smoothIterations > 10000) return Status::failure("--smooth needs a whole number of iterations from 0 to 10000");
    if (!(post.decimateFraction > 0 && post.decimateFraction <= 1)) return Status::failure("--decimate needs a fraction in (0, 1]");
    return Ok{};
}

Result<geom::TriangleMesh> postProcessMesh(geom::TriangleMesh mesh, const MeshPostOptions& post, MeshPostReport* report,
                                           const std::function<bool(double, const char*)>& progress) {
    using R = Result<geom::TriangleMesh>;
    if (auto ok = checkMeshPostOptions(post); !ok) return R::failureFrom(ok);
    MeshPostReport steps;
    const auto stage = [&](double f, const char* name) { return !progress || progress(f, name); };
    if (post.largest) {
        if (!stage(0, "largest component")) return R::failure("cancelled");
        const std::size_t before = mesh.triangleCount();
        mesh = geom::largestComponent(mesh);
        steps.largest = MeshPostReport::Largest{before, mesh.triangleCount()};
    }
    if (post.smoothIterations > 0) {
        if (!stage(0.1, "smoothing")) return R::failure("cancelled");
        geom::TaubinOptions taubin;
        taubin.iterations = post.smoothIterations;
        const double before = geom::enclosedVolumeMm3(mesh);
        auto smoothed = geom::smoothTaubin(mesh, taubin);
        if (!smoothed) return R::failureFrom(smoothed);
        mesh = std::move(*smoothed);
        steps.smooth = MeshPostReport::Smooth{post.smoothIterations, before, geom::enclosedVolumeMm3(mesh)};
    }
    if (post.decimateFraction < 1) {
        if (!stage(0.5, "decimating")) return R::failure("cancelled");
        geom::DecimateOptions decimate;
        decimate.targetFraction = post.decimateFraction;
        const std::size_t before = mesh.triangleCount();
        auto decimated = geom::decimateQuadric(mesh, decimate);
        if (!decimated) return R::failureFrom(decimated);
        mesh = std::move(*decimated);
        steps.decimate = MeshPostReport::Decimate{post.decimateFraction, before, mesh.triangleCount()};
    }
    if (!stage(1, "done")) return R::failure("cancelled");
    if (report) *report = steps;
    return mesh;
}

Result<IsoPipelineResult> isosurfacePipeline(const Volume& volume, const IsoPipelineOptions& options) {
    using R = Result<IsoPipelineResult>;
    if (auto ok = checkMeshPostOptions(options.post); !ok) return R::failureFrom(ok);
    if (!volume.report.placedInPatientSpace)
        return R::failure("a 2-D image not placed in patient space (no ImagePositionPatient/ImageOrientationPatient) has no isosurface");
    const auto start = Clock::now();
    IsoPipelineResult out;
    auto mesh = extractIsosurfaceAlong(volume, isoWithProgress(options, 0, extractShare(options.post)), options.path, &out.path);
    if (!mesh) return R::failureFrom(mesh);
    out.mesh = std::move(*mesh);
    if (auto ok = finish(out, options); !ok) return R::failureFrom(ok);
    out.extractSeconds = secondsSince(start);
    return out;
}

std::optional<RawVolumeLayout> streamingLayout(const std::filesystem::path& path, const ReadOptions& read) {
    // One volume of a 4-D file streams from its layout when the volume alone is over the budget.
    if (read.volumeIndex >= 0)
        if (auto layout = readRawVolumeLayout(path, read.volumeIndex); layout && layout->volumeCount > 1) {
            if (layout->volumeMemoryBytes() > read.budget.limit()) return std::move(*layout);
            return std::nullopt;
        }
    auto layout = readRawVolumeLayout(path);
    if (!layout || !needsStreaming(*layout, read.budget, read.threads)) return std::nullopt;
    return std::move(*layout);
}

Result<IsoPipelineResult> isosurfacePipeline(const std::filesystem::path& path, const ReadOptions& read, const IsoPipelineOptions& options) {
    using R = Result<IsoPipelineResult>;
    if (auto ok = checkMeshPostOptions(options.post); !ok) return R::failureFrom(ok);
    const auto start = Clock::now();
    IsoPipelineResult out;
    const double share = extractShare(options.post);
    if (auto layout = streamingLayout(path, read)) {
        if (options.path == IsoPath::Sparse)
            return R::failure(path.string() + ": the sparse path needs the volume in memory, and it is over the memory budget (it would be streamed in slabs)");
        out.streamed = true;
        out.path.forced = options.path == IsoPath::Dense;
        out.path.line = "isosurface path: dense, streamed from the file in slabs (the volume is over the memory budget)";
        out.warnings = layout->warnings;
        IsoOptions iso = isoWithProgress(options, 0, share);
        iso.budget = read.budget;
        iso.threads = read.threads;
        auto mesh = streamedIsosurface(*layout, iso);
        if (!mesh) return R::failureFrom(mesh);  // the streamer names the file
        out.mesh = std::move(*mesh);
    } else {
        ReadOptions withProgress = read;
        if (options.progress && !withProgress.progress)
            withProgress.progress = [&options, share](double f, const char*) { return options.progress(0.3 * share * f, "reading"); };
        auto loaded = readVolume(path, withProgress);
        if (!loaded) return R::failureFrom(loaded);
        out.warnings = loaded->volume.report.warnings;
        out.loadSeconds = secondsSince(start);
        if (!loaded->volume.report.placedInPatientSpace)
            return R::failure(path.string() + ": a 2-D image not placed in patient space (no ImagePositionPatient/ImageOrientationPatient) has no isosurface");
        IsoOptions iso = isoWithProgress(options, options.progress ? 0.3 * share : 0, options.progress ? 0.7 * share : share);
        iso.budget = read.budget;
        iso.threads = read.threads;
        auto mesh = extractIsosurfaceAlong(loaded->volume, iso, options.path, &out.path);
        if (!mesh) return R::failure(path.string() + ": " + mesh.errorText());
        out.mesh = std::move(*mesh);
    }
    if (auto ok = finish(out, options); !ok) return R::failure(path.string() + ": " + ok.errorText());
    out.extractSeconds = secondsSince(start) - out.loadSeconds;
    return out;
}

}  // namespace isolab::volume
