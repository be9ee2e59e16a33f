// bench_iso_sparse: Isolab's sparse path (marching cubes over the active leaves of an OpenVDB grid)
// against openvdb::tools::volumeToMesh on the same grid, side by side in one process.
//
// Data: the data-synth CT torso (512×512×400 int16 by default), background air (-1000 HU),
// tolerance 0, level -550 (body minus lungs). Reports, for both, the median time of several runs,
// triangles, watertightness, the minimum triangle angle and the distance of their vertices to the
// dense marching-cubes reference surface (sampled from a narrow-band level set of the reference,
// made with levelSetFromMesh), and the ratios.
//
//   bench_iso_sparse [--dims X Y Z] [--runs N] [--threads N] [--level L]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "isolab/geom/MeshMetrics.h"
#include "isolab/synth/Phantom.h"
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

double minAngleDegrees(const geom::TriangleMesh& m) {
    double best = 180;
    for (const auto& t : m.triangles) {
        geom::Vec3d p[3];
        for (int c = 0; c < 3; ++c) p[c] = {m.positions[t[std::size_t(c)]][0], m.positions[t[std::size_t(c)]][1], m.positions[t[std::size_t(c)]][2]};
        for (int c = 0; c < 3; ++c) {
            const geom::Vec3d a = p[(c + 1) % 3] - p[c], b = p[(c + 2) % 3] - p[c];
            const double na = geom::norm(a), nb = geom::norm(b);
            if (na == 0 || nb == 0) return 0;
            best = std::min(best, geom::degreesFromRadians(std::acos(std::clamp(geom::dot(a, b) / (na * nb), -1.0, 1.0))));
        }
    }
    return best;
}

struct Quality {
    double maxDistance = 0, meanDistance = 0;
};

Quality distanceTo(const volume::SparseVolume& referenceSdf, const geom::TriangleMesh& m) {
    Quality q;
    for (const auto& p : m.positions) {
        const double d = std::abs(referenceSdf.sampleAtPatient({p[0], p[1], p[2]}));
        q.maxDistance = std::max(q.maxDistance, d);
        q.meanDistance += d;
    }
    q.meanDistance /= double(std::max<std::size_t>(1, m.positions.size()));
    return q;
}

}  // namespace

int main(int argc, char** argv) {
    volume::Dims dims{512, 512, 400};
    int runs = 5, threads = 2;
    double level = -550;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--dims" && a + 3 < argc) {
            for (auto& d : dims) d = std::atoll(argv[++a]);
        } else if (arg == "--runs" && a + 1 < argc) runs = std::max(1, std::atoi(argv[++a]));
        else if (arg == "--threads" && a + 1 < argc) threads = std::atoi(argv[++a]);
        else if (arg == "--level" && a + 1 < argc) level = std::atof(argv[++a]);
        else {
            std::fprintf(stderr, "usage: bench_iso_sparse [--dims X Y Z] [--runs N] [--threads N] [--level L]\n");
            return 2;
        }
    }
    auto options = synth::defaultOptions("ct-torso");
    options.dims = dims;
    options.spacingMm = {400.0 / double(dims[0]), 400.0 / double(dims[1]), 1.0};
    auto phantom = synth::ctTorso(options);
    if (!phantom) {
        std::fprintf(stderr, "%s\n", phantom.errorText().c_str());
        return 3;
    }
    const auto& v = phantom->volume;
    volume::IsoOptions iso;
    iso.level = level;
    iso.threads = threads;

    auto reference = volume::marchingCubes(v, iso);
    if (!reference) return 3;
    const double denseSeconds = medianSeconds(runs, [&] { (void)volume::marchingCubes(v, iso); });

    std::optional<volume::SparseVolume> grid;
    const double buildSeconds = medianSeconds(std::max(1, runs / 2), [&] { grid = *volume::toSparse(v, {.background = -1000.0, .tolerance = 0}); });

    geom::TriangleMesh ours, peer;
    const double oursSeconds = medianSeconds(runs, [&] { ours = *volume::sparseIsosurface(*grid, iso); });
    const double peerSeconds = medianSeconds(runs, [&] { peer = *volume::openvdbVolumeToMesh(*grid, level, 0); });

    const double voxel = std::min({v.geometry.spacingMm[0], v.geometry.spacingMm[1], v.geometry.spacingMm[2]}) / 2;
    auto sdf = volume::levelSetFromMesh(*reference, voxel, 4, false);  // unsigned: lungs inside the body confuse no sign
    if (!sdf) {
        std::fprintf(stderr, "%s\n", sdf.errorText().c_str());
        return 3;
    }
    const auto qo = distanceTo(*sdf, ours), qp = distanceTo(*sdf, peer);
    const auto to = geom::analyseTopology(ours), tp = geom::analyseTopology(peer);
    const double ao = minAngleDegrees(ours), ap = minAngleDegrees(peer);
    std::printf("{\n  \"volume\": \"ct-torso %lldx%lldx%lld int16\", \"level\": %g, \"threads\": %d, \"runs\": %d,\n", (long long)dims[0],
                (long long)dims[1], (long long)dims[2], level, threads, runs);
    std::printf("  \"grid\": {\"build_seconds\": %.3f, \"active_voxels\": %llu, \"leaves\": %llu, \"memory\": \"%s\", \"dense\": \"%s\"},\n", buildSeconds,
                (unsigned long long)grid->activeVoxelCount(), (unsigned long long)grid->leafCount(), volume::formatBytes(grid->memoryBytes()).c_str(),
                volume::formatBytes(v.sizeBytes()).c_str());
    std::printf("  \"dense_marching_cubes\": {\"seconds\": %.3f, \"triangles\": %zu},\n", denseSeconds, reference->triangleCount());
    auto row = [&](const char* name, double s, const geom::TriangleMesh& m, const geom::MeshTopology& t, double angle, const Quality& q, bool last) {
        std::printf("  \"%s\": {\"seconds\": %.3f, \"triangles\": %zu, \"vertices\": %zu, \"watertight\": %s, \"manifold\": %s, \"min_angle_deg\": %.4f, "
                    "\"max_distance_mm\": %.4f, \"mean_distance_mm\": %.5f, \"area_mm2\": %.0f}%s\n",
                    name, s, m.triangleCount(), m.vertexCount(), t.watertight() ? "true" : "false", t.manifold() ? "true" : "false", angle, q.maxDistance,
                    q.meanDistance, geom::surfaceAreaMm2(m), last ? "" : ",");
    };
    row("isolab_sparse", oursSeconds, ours, to, ao, qo, false);
    row("openvdb_volumeToMesh", peerSeconds, peer, tp, ap, qp, false);
    std::printf("  \"ratios\": {\"time_isolab_over_openvdb\": %.2f, \"triangles_isolab_over_openvdb\": %.2f, \"isolab_sparse_over_dense_time\": %.2f, "
                "\"isolab_identical_counts_to_dense\": %s}\n}\n",
                oursSeconds / peerSeconds, double(ours.triangleCount()) / double(peer.triangleCount()), oursSeconds / denseSeconds,
                ours.triangleCount() == reference->triangleCount() && ours.vertexCount() == reference->vertexCount() ? "true" : "false");
    return 0;
}
