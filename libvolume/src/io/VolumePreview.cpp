// Downsampled previews of volume files over the memory budget (VolumePreview.h): the plan (factor,
// grid, memory), the slab-by-slab reading (block means or strides) and the open-within-budget rule.
#include "isolab/volume/VolumePreview.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "io/ReadReport.h"
#include "isolab/volume/IsoPipeline.h"

namespace isolab::volume {

namespace {

constexpr const char* kStage = "reading preview";

std::string dimsText(const Dims& d) { return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]); }

PreviewPlan planAt(const RawVolumeLayout& layout, int64_t k, PreviewSampling sampling, int64_t slabSlices) {
    const bool average = sampling == PreviewSampling::Average;
    PreviewPlan plan;
    plan.factor = k;
    uint64_t voxels = 1;
    for (std::size_t a = 0; a < 3; ++a) {
        const int64_t n = layout.dims[a], f = std::min(k, n);
        plan.factors[a] = f;
        plan.dims[a] = average ? n / f : (n + f - 1) / f;
        voxels *= static_cast<uint64_t>(plan.dims[a]);
    }
    plan.type = !average ? layout.volumeType : layout.volumeType == ScalarType::Float64 ? ScalarType::Float64 : ScalarType::Float32;
    plan.previewBytes = voxels * bytesPerVoxel(plan.type);
    plan.slabSlices = std::clamp<int64_t>(slabSlices, 1, plan.factors[2]);
    const uint64_t sums = average ? static_cast<uint64_t>(plan.dims[0]) * static_cast<uint64_t>(plan.dims[1]) * sizeof(double) : 0;
    const uint64_t conversion = layout.needsConversion() ? layout.sliceFileBytes() : 0;
    plan.workingBytes = layout.sliceMemoryBytes() * static_cast<uint64_t>(plan.slabSlices) + sums + conversion;
    return plan;
}

bool fits(const PreviewPlan& plan, uint64_t limit, double fraction) {
    return static_cast<double>(plan.previewBytes) <= fraction * static_cast<double>(limit) && plan.previewBytes + plan.workingBytes <= limit;
}

}  // namespace

Result<PreviewPlan> planVolumePreview(const RawVolumeLayout& layout, const PreviewOptions& options) {
    using R = Result<PreviewPlan>;
    const std::string where = layout.headerFile.string();
    if (!(options.budgetFraction > 0 && options.budgetFraction <= 1)) return R::failure("the preview's share of the budget must be in (0, 1]", where);
    if (options.factor < 0) return R::failure("the preview factor must be at least 1", where);
    const uint64_t limit = options.budget.limit();
    const double fraction = options.budgetFraction;
    const int64_t largest = std::max({layout.dims[0], layout.dims[1], layout.dims[2]});
    // A whole block of slices at once when it fits, else one slice at a time.
    const auto best = [&](int64_t k) {
        const PreviewPlan whole = planAt(layout, k, options.sampling, options.sampling == PreviewSampling::Average ? k : 1);
        return fits(whole, limit, fraction) ? whole : planAt(layout, k, options.sampling, 1);
    };
    const auto refusal = [&](const PreviewPlan& plan) {
        return R::failure("a preview of the " + dimsText(layout.dims) + " " + scalarTypeName(layout.volumeType) + " volume (" +
                              formatBytes(layout.volumeMemoryBytes()) + ") at 1/" + std::to_string(plan.factor) + " needs " +
                              formatBytes(plan.previewBytes) + " and " + formatBytes(plan.workingBytes) +
                              " to read it (one slice of the file is " + formatBytes(layout.sliceMemoryBytes()) + "), over the " +
                              formatBytes(limit) + " memory budget",
                          where);
    };
    if (options.factor > 0) {
        const PreviewPlan plan = best(options.factor);
        if (!fits(plan, limit, fraction)) return refusal(plan);
        return plan;
    }
    // Both the preview and the reading shrink as k grows: the smallest k that fits, by bisection.
    if (!fits(planAt(layout, largest, options.sampling, 1), limit, fraction)) return refusal(planAt(layout, largest, options.sampling, 1));
    int64_t lo = 1, hi = largest;  // hi fits
    while (lo < hi) {
        const int64_t mid = lo + (hi - lo) / 2;
        if (fits(planAt(layout, mid, options.sampling, 1), limit, fraction)) hi = mid;
        else lo = mid + 1;
    }
    return best(hi);
}

Result<Volume> readVolumePreview(const RawVolumeLayout& layout, const PreviewOptions& options) {
    using R = Result<Volume>;
    const std::string where = layout.headerFile.string();
    if (!layout.geometry.isAffine()) return R::failure("a preview needs an affine grid (no per-slice positions)", where);
    auto planned = planVolumePreview(layout, options);
    if (!planned) return R::failureFrom(planned);
    const PreviewPlan plan = *planned;
    const bool average = options.sampling == PreviewSampling::Average;
    auto preview = Volume::allocate(plan.dims, plan.type, options.budget);
    if (!preview) return R::failure(preview.errorText(), where);
    auto slab = Volume::allocate({layout.dims[0], layout.dims[1], plan.slabSlices}, layout.volumeType, options.budget);
    if (!slab) return R::failure(slab.errorText(), where);
    const int64_t nx = layout.dims[0], ny = layout.dims[1];
    const int64_t px = plan.dims[0], py = plan.dims[1], pz = plan.dims[2];
    const int64_t fx = plan.factors[0], fy = plan.factors[1], fz = plan.factors[2];
    std::vector<double> sums(average ? static_cast<std::size_t>(px * py) : 0);
    std::vector<unsigned char> fileBuffer;
    const double blockVoxels = static_cast<double>(fx * fy * fz);
    for (int64_t m = 0; m < pz; ++m) {
        if (options.progress && !options.progress(static_cast<double>(m) / static_cast<double>(pz), kStage)) return R::failure("cancelled", where);
        const int64_t first = m * fz, end = average ? first + fz : first + 1;
        std::fill(sums.begin(), sums.end(), 0.0);
        for (int64_t z = first; z < end; z += plan.slabSlices) {
            const int64_t n = std::min(plan.slabSlices, end - z);
            if (auto ok = readRawSlices(layout, z, n, slab->data(), fileBuffer); !ok) return R::failureFrom(ok);
            slab->visit([&](const auto* in) {
                if (!average) {
                    preview->visitMutable([&](auto* out) {
                        using Out = std::remove_pointer_t<decltype(out)>;
                        for (int64_t j = 0; j < py; ++j)
                            for (int64_t i = 0; i < px; ++i) out[i + px * (j + py * m)] = static_cast<Out>(in[i * fx + nx * (j * fy)]);
                    });
                    return;
                }
                for (int64_t s = 0; s < n; ++s)
                    for (int64_t j = 0; j < py * fy; ++j) {
                        const auto* row = in + nx * (j + ny * s);
                        double* acc = sums.data() + px * (j / fy);
                        for (int64_t i = 0; i < px * fx; ++i) acc[i / fx] += static_cast<double>(row[i]);
                    }
            });
        }
        if (average)
            preview->visitMutable([&](auto* out) {
                using Out = std::remove_pointer_t<decltype(out)>;
                for (int64_t p = 0; p < px * py; ++p) out[p + px * py * m] = static_cast<Out>(sums[static_cast<std::size_t>(p)] / blockVoxels);
            });
    }
    if (options.progress && !options.progress(1.0, kStage)) return R::failure("cancelled", where);

    preview->geometry = layout.geometry;
    for (std::size_t a = 0; a < 3; ++a) preview->geometry.spacingMm[a] *= static_cast<double>(plan.factors[a]);
    // An averaged voxel stands for its block: its centre is the block's centre.
    if (average)
        preview->geometry.originMm =
            layout.geometry.patientFromVoxel(double(fx - 1) / 2, double(fy - 1) / 2, double(fz - 1) / 2);
    const uint64_t limit = options.budget.limit();
    GeometryReport fromReader;
    fromReader.orientationSource = layout.orientationSource;
    fromReader.volumeCount = layout.volumeCount;
    fromReader.volumeIndex = layout.volumeIndex;
    fromReader.preview = PreviewReport{plan.factor, plan.factors, layout.dims, layout.volumeMemoryBytes(), limit, average};
    const bool voxelsOver = layout.volumeMemoryBytes() > limit;
    fromReader.warnings.push_back("Preview at 1/" + std::to_string(plan.factor) + " resolution: the volume (" + formatBytes(layout.volumeMemoryBytes()) +
                                  ", " + dimsText(layout.dims) + (voxelsOver ? ")" : ", with the isosurface engine's working memory)") +
                                  " is over the memory budget (" + formatBytes(limit) +
                                  "); isosurfaces are extracted at full resolution from the file");
    fromReader.warnings.insert(fromReader.warnings.end(), layout.warnings.begin(), layout.warnings.end());
    preview->report = detail::affineReadReport(*preview, std::move(fromReader));
    return std::move(*preview);
}

Result<LoadedVolume> readVolumeWithinBudget(const std::filesystem::path& path, const ReadOptions& options) {
    using R = Result<LoadedVolume>;
    if (auto layout = streamingLayout(path, options)) {
        PreviewOptions preview;
        preview.budget = options.budget;
        preview.progress = options.progress;
        auto volume = readVolumePreview(*layout, preview);
        if (!volume) return R::failureFrom(volume);
        LoadedVolume loaded;
        loaded.volume = std::move(*volume);
        loaded.format = layout->format;
        return loaded;
    }
    auto loaded = readVolume(path, options);
    if (loaded || loaded.errorText().find("budget") == std::string::npos) return loaded;
    // Over the budget and not streamable: say why it does not open as a preview either.
    auto layout = readRawVolumeLayout(path, options.volumeIndex);
    if (layout) return loaded;
    std::string reason = layout.diagnostics().empty() ? std::string("it cannot be streamed") : layout.diagnostics().front().message;
    std::vector<Diagnostic> diagnostics = loaded.diagnostics();
    for (auto& d : diagnostics)
        if (d.severity == Severity::Error) {
            d.message += "; it cannot be opened as a preview either (only uncompressed NIfTI, raw NRRD and raw MetaImage can): " + reason;
            break;
        }
    return R::failure(std::move(diagnostics));
}

}  // namespace isolab::volume
