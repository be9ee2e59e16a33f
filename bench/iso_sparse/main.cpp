// bench_iso_sparse: Isolab's sparse path (the MC33 cells of the dense engine over the leaves of an
// OpenVDB grid) against openvdb::tools::volumeToMesh (adaptivity 0) on the same grid, side by side
// in one process, on three grids:
//
//  ct-band   the data-synth CT torso (512×512×400 int16 by default) thresholded to a narrow band:
//            values clamped to [level − 50, level + 50] HU, background level − 50, tolerance 0, so
//            only the band and the body's interior are active (the interior as leaf tiles);
//  blend     a level set of a large implicit blend (Wyvill points along a helix of blobs, polygonised
//            in a narrow band, then openvdb::tools::meshToLevelSet at --voxel mm, 3 voxels each
//            side), negated so that inside is ≥ 0, Isolab's convention;
//  ct        the torso as it is (background air, −1000 HU, tolerance 0): not sparse inside the body.
//
// Times are medians of --runs runs. The peer's time is its volumeToMesh call alone (without the
// conversion to Isolab's mesh); Isolab's is the whole extraction to a welded mesh, timed without
// normals (volumeToMesh computes none: the like-for-like ratio) and with them. Memory: the grid's
// (OpenVDB memUsage), Isolab's working memory besides grid and mesh (SparseIsoStatistics), and the
// peak heap growth of each extraction (operator new counted), output included.
// For the ct cases the dense engine (extractIsosurface, MC33) on the dense volume is timed too, and
// the sparse mesh checked against it (identical counts).
//
//   bench_iso_sparse [--dims X Y Z] [--runs N] [--threads N] [--level L] [--voxel MM] [--blobs N] [--case NAME]
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/ImplicitField.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/synth/Phantom.h"
#include "isolab/volume/ImplicitPolygonise.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/Sparse.h"

using namespace isolab;

namespace {

template <class F>
double medianSeconds(int runs, F&& f) {
    std::vector<double> t;
    for (int r = 0; r < runs; ++r) {
        const auto start = std::chrono::steady_clock::now();
        f();
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

// Heap accounting: every operator new of the process (Isolab's, OpenVDB's, the standard
// library's) counted by its usable size, so an extraction's peak working memory is measured alike
// for both extractors, output included.
std::atomic<uint64_t> g_heapNow{0}, g_heapPeak{0};

void* counted(void* p) {
    if (!p) throw std::bad_alloc();
    const uint64_t now = g_heapNow.fetch_add(malloc_usable_size(p), std::memory_order_relaxed) + malloc_usable_size(p);
    uint64_t peak = g_heapPeak.load(std::memory_order_relaxed);
    while (now > peak && !g_heapPeak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
    }
    return p;
}

void uncounted(void* p) {
    if (!p) return;
    g_heapNow.fetch_sub(malloc_usable_size(p), std::memory_order_relaxed);
    std::free(p);
}

/// Peak heap growth while f runs.
template <class F>
uint64_t peakGrowthBytes(F&& f) {
    const uint64_t before = g_heapNow.load();
    g_heapPeak.store(before);
    f();
    return g_heapPeak.load() - before;
}

struct Row {
    double seconds = 0;
    uint64_t peakBytes = 0;
    geom::TriangleMesh mesh;
};

void printMesh(const char* name, const Row& r, const char* extra) {
    const auto t = geom::analyseTopology(r.mesh);
    std::printf("    \"%s\": {\"seconds\": %.4f, \"triangles\": %zu, \"vertices\": %zu, \"watertight\": %s, \"manifold\": %s, \"area_mm2\": %.0f, "
                "\"peak_memory\": \"%s\"%s},\n",
                name, r.seconds, r.mesh.triangleCount(), r.mesh.vertexCount(), t.watertight() ? "true" : "false", t.manifold() ? "true" : "false",
                geom::surfaceAreaMm2(r.mesh), volume::formatBytes(r.peakBytes).c_str(), extra);
}

/// Both extractors on one grid; the dense engine too when a dense volume is given. Prints one case.
bool runCase(const char* name, const std::string& description, const volume::SparseVolume& grid, double buildSeconds, double level,
             const volume::Volume* dense, int runs, int threads, bool last) {
    volume::IsoOptions iso;
    iso.level = level;
    iso.threads = threads;
    iso.normals = false;
    Row ours, oursNormals, peer, engine;
    volume::SparseIsoStatistics stats;
    std::string error;
    auto extract = [&](Row& row, bool normals) {
        iso.normals = normals;
        row.peakBytes = peakGrowthBytes([&] {
            auto m = volume::sparseIsosurface(grid, iso, &stats);
            if (!m) error = m.errorText();
            else row.mesh = std::move(*m);
        });
        row.seconds = medianSeconds(runs, [&] { (void)volume::sparseIsosurface(grid, iso); });
    };
    extract(ours, false);
    extract(oursNormals, true);
    peer.peakBytes = peakGrowthBytes([&] {
        auto m = volume::openvdbVolumeToMesh(grid, level, 0);
        if (!m) error = m.errorText();
        else peer.mesh = std::move(*m);
    });
    {
        std::vector<double> t;
        for (int r = 0; r < runs; ++r) {
            double s = 0;
            (void)volume::openvdbVolumeToMesh(grid, level, 0, &s);
            t.push_back(s);
        }
        std::sort(t.begin(), t.end());
        peer.seconds = t[t.size() / 2];
    }
    if (!error.empty()) {
        std::fprintf(stderr, "%s: %s\n", name, error.c_str());
        return false;
    }
    if (dense) {
        iso.normals = false;
        engine.peakBytes = peakGrowthBytes([&] { engine.mesh = *volume::extractIsosurface(*dense, iso); });
        engine.seconds = medianSeconds(runs, [&] { (void)volume::extractIsosurface(*dense, iso); });
    }
    std::printf("  \"%s\": {\n    \"volume\": \"%s\", \"level\": %g,\n", name, description.c_str(), level);
    std::printf("    \"grid\": {\"build_seconds\": %.4f, \"dims\": [%lld, %lld, %lld], \"active_voxels\": %llu, \"leaves\": %llu, \"memory\": \"%s\"%s%s%s, \"blocks\": %llu, "
                "\"blocks_with_surface\": %llu},\n",
                buildSeconds, (long long)grid.dims()[0], (long long)grid.dims()[1], (long long)grid.dims()[2], (unsigned long long)grid.activeVoxelCount(),
                (unsigned long long)grid.leafCount(), volume::formatBytes(grid.memoryBytes()).c_str(), dense ? ", \"dense\": \"" : "",
                dense ? volume::formatBytes(dense->sizeBytes()).c_str() : "", dense ? "\"" : "", (unsigned long long)stats.blocks,
                (unsigned long long)stats.activeBlocks);
    const std::string working = ", \"working_memory\": \"" + volume::formatBytes(stats.workingBytes) + "\"";
    printMesh("isolab_sparse", ours, working.c_str());
    printMesh("isolab_sparse_normals", oursNormals, "");
    printMesh("openvdb_volumeToMesh", peer, "");
    if (dense) printMesh("isolab_dense_mc33", engine, "");
    std::printf("    \"ratios\": {\"openvdb_over_isolab_time\": %.2f, \"openvdb_over_isolab_normals_time\": %.2f, \"triangles_isolab_over_openvdb\": %.3f",
                peer.seconds / ours.seconds, peer.seconds / oursNormals.seconds, double(ours.mesh.triangleCount()) / double(peer.mesh.triangleCount()));
    if (dense)
        std::printf(", \"dense_over_sparse_time\": %.2f, \"isolab_identical_counts_to_dense\": %s", engine.seconds / ours.seconds,
                    ours.mesh.triangleCount() == engine.mesh.triangleCount() && ours.mesh.vertexCount() == engine.mesh.vertexCount() ? "true" : "false");
    std::printf("}\n  }%s\n", last ? "" : ",");
    return true;
}

/// Wyvill point sources along a helix whose neighbours overlap (one connected blob chain), in the
/// positive octant with a margin, so the level set's index coordinates are positive.
geom::ImplicitField helixBlend(int blobs) {
    std::vector<geom::ImplicitNode> sources;
    for (int b = 0; b < blobs; ++b) {
        const double a = 0.35 * b, z = 20 + 0.9 * b;
        geom::ImplicitSource s;
        s.kernel = geom::ImplicitKernel::Wyvill;
        s.centreMm = {70 + 45 * std::cos(a), 70 + 45 * std::sin(a), z};
        s.radiusMm = 9 + 3 * std::sin(1.7 * b);
        sources.push_back(geom::ImplicitNode::leaf(s));
    }
    return geom::ImplicitField(geom::ImplicitNode::combine(geom::ImplicitOp::Sum, std::move(sources)), 0.5);
}

}  // namespace

void* operator new(std::size_t n) { return counted(std::malloc(std::max<std::size_t>(n, 1))); }
void* operator new[](std::size_t n) { return counted(std::malloc(std::max<std::size_t>(n, 1))); }
void* operator new(std::size_t n, std::align_val_t a) {
    return counted(std::aligned_alloc(std::size_t(a), (std::max<std::size_t>(n, 1) + std::size_t(a) - 1) / std::size_t(a) * std::size_t(a)));
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { uncounted(p); }
void operator delete[](void* p) noexcept { uncounted(p); }
void operator delete(void* p, std::size_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::size_t) noexcept { uncounted(p); }
void operator delete(void* p, std::align_val_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::align_val_t) noexcept { uncounted(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { uncounted(p); }

int main(int argc, char** argv) {
    volume::Dims dims{512, 512, 400};
    int runs = 5, threads = 2, blobs = 160;
    double level = -550, voxel = 0.15;
    std::string only;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--dims" && a + 3 < argc) {
            for (auto& d : dims) d = std::atoll(argv[++a]);
        } else if (arg == "--runs" && a + 1 < argc) runs = std::max(1, std::atoi(argv[++a]));
        else if (arg == "--threads" && a + 1 < argc) threads = std::atoi(argv[++a]);
        else if (arg == "--level" && a + 1 < argc) level = std::atof(argv[++a]);
        else if (arg == "--voxel" && a + 1 < argc) voxel = std::atof(argv[++a]);
        else if (arg == "--blobs" && a + 1 < argc) blobs = std::max(1, std::atoi(argv[++a]));
        else if (arg == "--case" && a + 1 < argc) only = argv[++a];
        else {
            std::fprintf(stderr, "usage: bench_iso_sparse [--dims X Y Z] [--runs N] [--threads N] [--level L] [--voxel MM] [--blobs N] [--case ct-band|blend|ct]\n");
            return 2;
        }
    }
    if (!(voxel > 0) || dims[0] < 16 || dims[1] < 16 || dims[2] < 16) {
        std::fprintf(stderr, "--voxel needs a positive size in mm, --dims at least 16 each\n");
        return 2;
    }
    const std::vector<std::string> all{"ct-band", "blend", "ct"};
    if (!only.empty() && std::find(all.begin(), all.end(), only) == all.end()) {
        std::fprintf(stderr, "--case: one of ct-band, blend, ct\n");
        return 2;
    }
    auto wanted = [&](const char* c) { return only.empty() || only == c; };
    auto isLast = [&](const char* c) { return !only.empty() || std::string(c) == "ct"; };
    auto options = synth::defaultOptions("ct-torso");
    options.dims = dims;
    options.spacingMm = {400.0 / double(dims[0]), 400.0 / double(dims[1]), 1.0};
    Result<synth::Phantom> phantom = Result<synth::Phantom>::failure("not made");
    if (wanted("ct-band") || wanted("ct")) {
        phantom = synth::ctTorso(options);
        if (!phantom) {
            std::fprintf(stderr, "%s\n", phantom.errorText().c_str());
            return 3;
        }
    }
    const volume::Volume empty;
    const auto& v = phantom ? phantom->volume : empty;
    const std::string ctName = "ct-torso " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) + " int16";
    std::printf("{\n  \"threads\": %d, \"runs\": %d,\n", threads, runs);
    bool ok = true;

    if (wanted("ct-band")) {
        const double band = 50;
        volume::Volume clamped = v;
        auto* data = clamped.dataAs<int16_t>();
        for (int64_t n = 0; n < clamped.voxelCount(); ++n) data[n] = int16_t(std::clamp<double>(data[n], level - band, level + band));
        std::optional<volume::SparseVolume> grid;
        const double build = medianSeconds(runs, [&] { grid = *volume::toSparse(clamped, {.background = level - band, .tolerance = 0}); });
        ok = runCase("ct-band", ctName + " clamped to level ± 50 HU", *grid, build, level, &clamped, runs, threads, isLast("ct-band")) && ok;
    }
    if (wanted("blend")) {
        const auto field = helixBlend(blobs);
        volume::PolygoniseOptions polygonise;
        polygonise.resolutionMm = 0.5;
        polygonise.narrowBand = true;
        polygonise.normals = false;
        auto surface = volume::polygoniseImplicit(field, polygonise);
        if (!surface) {
            std::fprintf(stderr, "blend: %s\n", surface.errorText().c_str());
            return 3;
        }
        const auto start = std::chrono::steady_clock::now();
        auto sdf = volume::levelSetFromMesh(*surface, voxel, 3);
        const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!sdf) {
            std::fprintf(stderr, "blend: %s\n", sdf.errorText().c_str());
            return 3;
        }
        const auto density = volume::negated(*sdf);
        char description[160];
        std::snprintf(description, sizeof description, "level set of a %d-blob Wyvill blend, %g mm voxels, 3 voxels each side", blobs, voxel);
        ok = runCase("blend", description, density, build, 0, nullptr, runs, threads, isLast("blend")) && ok;
    }
    if (wanted("ct")) {
        std::optional<volume::SparseVolume> grid;
        const double build = medianSeconds(runs, [&] { grid = *volume::toSparse(v, {.background = -1000.0, .tolerance = 0}); });
        ok = runCase("ct", ctName + " as it is (air background)", *grid, build, level, &v, runs, threads, isLast("ct")) && ok;
    }
    std::printf("}\n");
    return ok ? 0 : 3;
}
