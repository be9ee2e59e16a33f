// The pipeline's choice between the dense engine and the sparse OpenVDB path (IsoPipeline.h).
//
// Why Auto takes the dense engine for a volume in memory: the sparse path must first copy every
// voxel into the grid (tools::copyFromDense), and that pass alone costs more than the whole dense
// extraction, whose first pass reads each voxel once and skips untouched runs of rows (Flying
// Edges' trimming): bench_iso_sparse on the 512×512×400 CT torso thresholded to a narrow band, 2
// threads, 0.9 % of bricks active: grid 0.37 s, its extraction 0.20 s, the dense engine 0.11 s.
// The sparse path pays where the data is a grid already (Sparse.h), not in this pipeline. The
// estimate of active bricks is reported either way, so a user sees what the data looked like.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "iso/LevelCheck.h"
#include "isolab/volume/IsoPipeline.h"
#include "isolab/volume/Sparse.h"

namespace isolab::volume {

const char* isoPathName(IsoPath path) {
    switch (path) {
        case IsoPath::Auto: return "auto";
        case IsoPath::Dense: return "dense";
        case IsoPath::Sparse: return "sparse";
    }
    return "auto";
}

double estimateActiveBrickFraction(const Volume& volume, double level, uint64_t* sampled, uint64_t maxBricks) {
    if (sampled) *sampled = 0;
    if (volume.empty()) return 0;
    const auto& d = volume.dims();
    int64_t bricks[3];
    for (int a = 0; a < 3; ++a) bricks[a] = std::max<int64_t>(1, (d[static_cast<std::size_t>(a)] - 1 + 7) / 8);
    // A regular lattice of bricks, every stride-th along each axis from the middle of the first stride.
    auto first = [&](int a, int64_t stride) { return std::min(stride / 2, bricks[a] - 1); };
    auto lattice = [&](int64_t stride) {
        double n = 1;
        for (int a = 0; a < 3; ++a) n *= double((bricks[a] - first(a, stride) + stride - 1) / stride);
        return n;
    };
    int64_t stride = 1;
    while (lattice(stride) > double(std::max<uint64_t>(1, maxBricks))) ++stride;
    uint64_t count = 0, active = 0;
    volume.visit([&](const auto* data) {
        for (int64_t bz = first(2, stride); bz < bricks[2]; bz += stride)
            for (int64_t by = first(1, stride); by < bricks[1]; by += stride)
                for (int64_t bx = first(0, stride); bx < bricks[0]; bx += stride) {
                    bool in = false, out = false;
                    const int64_t x1 = std::min(8 * bx + 8, d[0] - 1), y1 = std::min(8 * by + 8, d[1] - 1), z1 = std::min(8 * bz + 8, d[2] - 1);
                    for (int64_t k = 8 * bz; k <= z1 && !(in && out); ++k)
                        for (int64_t j = 8 * by; j <= y1 && !(in && out); ++j)
                            for (int64_t i = 8 * bx; i <= x1; ++i) (static_cast<double>(data[volume.index(i, j, k)]) >= level ? in : out) = true;
                    ++count;
                    active += (in && out) ? 1 : 0;
                }
    });
    if (sampled) *sampled = count;
    return count ? double(active) / double(count) : 0;
}

namespace {

std::string percent(double fraction) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, fraction < 0.1 ? "%.1f%%" : "%.0f%%", 100 * fraction);
    return buffer;
}

/// Whether every sample of a volume of @p type and @p range is a float32 exactly (the sparse grid's type).
bool exactInFloat(ScalarType type, const std::array<double, 2>& range) {
    if (type == ScalarType::Float64) return false;
    if (type != ScalarType::Int32) return true;
    return std::abs(range[0]) <= 16777216.0 && std::abs(range[1]) <= 16777216.0;
}

}  // namespace

Result<geom::TriangleMesh> extractIsosurfaceAlong(const Volume& volume, const IsoOptions& options, IsoPath path, IsoPathReport* report) {
    using R = Result<geom::TriangleMesh>;
    IsoPathReport r;
    r.forced = path != IsoPath::Auto;
    r.activeBrickFraction = estimateActiveBrickFraction(volume, options.level, &r.sampledBricks);
    const std::string estimate = "about " + percent(r.activeBrickFraction) + " of 8³ bricks straddle the level";
    if (path != IsoPath::Sparse) {
        r.taken = IsoPath::Dense;
        r.line = "isosurface path: dense (" +
                 (r.forced ? "asked for; " + estimate
                           : "auto: " + estimate + "; a volume in memory runs faster on the dense engine than copied into an OpenVDB grid") +
                 ")";
        if (report) *report = r;
        return extractIsosurface(volume, options);
    }
    // The sparse path: the dense engine's checks first, so that both paths fail alike.
    if (auto reason = detail::invalidIsoInputReason(volume, options.level)) return R::failure(*reason);
    if (auto reason = detail::degenerateSliceReason(volume)) return R::failure(*reason);
    if (auto reason = detail::emptySurfaceReason(volume, options.level)) return R::failure(*reason);
    // Per-slice positions (uneven slices, gaps) have no one grid transform: the dense engine
    // places each slice where it lies.
    if (!volume.geometry.isAffine()) {
        r.taken = IsoPath::Dense;
        r.line = "isosurface path: dense (the sparse path was asked for, but the slices have per-slice positions, which an OpenVDB grid cannot hold)";
        if (report) *report = r;
        return extractIsosurface(volume, options);
    }
    const auto range = volume.range();
    // The background (inactive voxels) must lie off the level: the minimum, or the maximum when
    // the level is the minimum. A volume all at the level has no surface but around NaN voxels:
    // the dense engine handles that alone.
    if (range[0] == range[1]) {
        r.taken = IsoPath::Dense;
        r.line = "isosurface path: dense (the sparse path was asked for, but every voxel has one value)";
        if (report) *report = r;
        return extractIsosurface(volume, options);
    }
    // At tolerance 0 the grid may hold every voxel as a float32 (leaves are whole 8³ buffers).
    if (auto ok = options.budget.check(static_cast<uint64_t>(volume.voxelCount()), sizeof(float), "the sparse grid"); !ok) return R::failureFrom(ok);
    const double background = range[0] < options.level ? range[0] : range[1];
    auto grid = toSparse(volume, {.background = background, .tolerance = 0});
    if (!grid) return R::failure("the sparse path: " + grid.errorText());
    r.taken = IsoPath::Sparse;
    r.gridBytes = grid->memoryBytes();
    r.line = "isosurface path: sparse (asked for; OpenVDB grid of " + formatBytes(r.gridBytes) + ", " + estimate +
             (exactInFloat(volume.scalarType(), range) ? "" : "; samples held as float32") + ")";
    if (report) *report = r;
    return sparseIsosurface(*grid, options);
}

}  // namespace isolab::volume
