// bench_iso: isosurface extraction, Isolab against its peers, in one process, on the same voxels and
// level (DESIGN.md, "Performance"; issue 4, "Speed and memory"):
//   isolab-mc33   extractIsosurface, MC33 topology, Flying-Edges-style passes (1 and 2 threads)
//   isolab-mc     the reference marching cubes (Lorensen & Cline table; 2 threads)
//   vtk-fe        vtkFlyingEdges3D (1 and 2 threads, vtkSMPTools)
//   vtk-mc        vtkMarchingCubes (single-threaded)
// All compute normals and no scalars. The VTK filters see the same int16 buffer, wrapped without a
// copy. Every measurement runs in a fork()ed child so that its peak resident memory (VmHWM) is its
// own: the child's resident set before the call is subtracted, leaving what the method allocated.
// Runs alternate between the methods; medians are reported, with ratios to the peers.
//
//   bench_iso [--runs N] [--dims X Y Z] [--noise SIGMA] [--skip-vtk-mc]
//   bench_iso --profile clean|noisy [--runs N] [--threads T] [--dims X Y Z]
//
// --profile runs only Isolab's MC33 engine N times in this process (no fork, no peers), for
// `perf record` (where the time goes); it prints the median time of the extraction.
//
// Volumes: a data-synth CT torso (int16 HU) and the same with Gaussian noise (default sigma 100 HU),
// both at the torso's suggested level (−550 HU: body surface and lungs).

#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <thread>
#include <string>
#include <vector>


#include "VtkPeers.h"
#include "isolab/synth/Phantom.h"
#include "isolab/volume/MarchingCubes.h"

using namespace isolab;

namespace {

using Clock = std::chrono::steady_clock;

/// A field of /proc/self/status in kB ("VmRSS", "VmHWM").
long statusKb(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::size_t n = std::strlen(field);
    while (std::getline(in, line))
        if (line.compare(0, n, field) == 0 && line[n] == ':') return std::atol(line.c_str() + n + 1);
    return -1;
}

struct Measurement {
    double seconds = 0;
    long triangles = 0, vertices = 0;
    long rssBeforeKb = 0, peakKb = 0;  ///< child's resident set before the call, and its high-water mark after
    double outputBytes = 0;            ///< bytes of the mesh the method returns (its own representation)
    bool ok = false;
};

struct Method {
    std::string name;
    int threads;
    std::function<Measurement()> run;
};

/// Runs f in a child process and returns what it measured.
Measurement inChild(const std::function<Measurement()>& f) {
    int fds[2];
    if (pipe(fds) != 0) return {};
    const pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        Measurement m = f();
        m.peakKb = statusKb("VmHWM");
        const ssize_t written = write(fds[1], &m, sizeof m);
        _exit(written == static_cast<ssize_t>(sizeof m) ? 0 : 1);
    }
    close(fds[1]);
    Measurement m;
    const ssize_t got = read(fds[0], &m, sizeof m);
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (got != static_cast<ssize_t>(sizeof m) || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return {};
    return m;
}

Measurement runIsolab(const volume::Volume& v, double level, int threads, volume::IsoMethod method) {
    Measurement m;
    m.rssBeforeKb = statusKb("VmRSS");
    volume::IsoOptions options;
    options.level = level;
    options.threads = threads;
    options.method = method;
    const auto t0 = Clock::now();
    auto mesh = volume::extractIsosurface(v, options);
    m.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!mesh) return m;
    m.ok = true;
    m.triangles = static_cast<long>(mesh->triangleCount());
    m.vertices = static_cast<long>(mesh->vertexCount());
    m.outputBytes = double(mesh->vertexCount()) * 24.0 + double(mesh->triangleCount()) * 12.0;
    return m;
}

Measurement runVtk(const volume::Volume& v, double level, int threads, bool flyingEdges) {
    Measurement m;
    const auto& d = v.dims();
    VtkRun run;
    run.voxels = v.dataAs<int16_t>();
    run.dims = {static_cast<int>(d[0]), static_cast<int>(d[1]), static_cast<int>(d[2])};
    run.spacing = v.geometry.spacingMm;
    run.origin = {v.geometry.originMm.x, v.geometry.originMm.y, v.geometry.originMm.z};
    run.level = level;
    run.threads = threads;
    run.flyingEdges = flyingEdges;
    run.beforeUpdate = [&] { m.rssBeforeKb = statusKb("VmRSS"); };
    const VtkResult r = runVtkFilter(run);
    m.ok = true;
    m.seconds = r.seconds;
    m.triangles = r.triangles;
    m.vertices = r.vertices;
    m.outputBytes = r.outputBytes;
    return m;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Summary {
    double seconds = 0, mvoxelsPerSecond = 0, peakExtraMb = 0, outputMb = 0, peakOverVolumePlusOutput = 0;
    long triangles = 0, vertices = 0;
    int runs = 0;
};

void printVolume(const char* name, const volume::Volume& v, double level, int runs, bool withVtkMc, bool last) {
    const double voxels = double(v.voxelCount());
    const double volumeMb = double(v.sizeBytes()) / 1048576.0;
    std::vector<Method> methods{
        {"isolab-mc33", 1, [&] { return runIsolab(v, level, 1, volume::IsoMethod::MC33); }},
        {"isolab-mc33", 2, [&] { return runIsolab(v, level, 2, volume::IsoMethod::MC33); }},
        {"isolab-mc", 2, [&] { return runIsolab(v, level, 2, volume::IsoMethod::MarchingCubes); }},
        {"vtk-fe", 1, [&] { return runVtk(v, level, 1, true); }},
        {"vtk-fe", 2, [&] { return runVtk(v, level, 2, true); }},
    };
    if (withVtkMc) methods.push_back({"vtk-mc", 1, [&] { return runVtk(v, level, 1, false); }});
    std::vector<std::vector<Measurement>> results(methods.size());
    for (int r = 0; r < runs; ++r)
        for (std::size_t m = 0; m < methods.size(); ++m) {
            // The slow single-threaded peer: three runs are enough for a median.
            if (methods[m].name == "vtk-mc" && r >= 3) continue;
            const Measurement x = inChild(methods[m].run);
            if (x.ok) results[m].push_back(x);
            std::fprintf(stderr, "%s %s/%d run %d: %.3f s\n", name, methods[m].name.c_str(), methods[m].threads, r, x.seconds);
        }
    std::vector<Summary> summaries(methods.size());
    for (std::size_t m = 0; m < methods.size(); ++m) {
        std::vector<double> seconds, extra;
        Summary& s = summaries[m];
        for (const auto& x : results[m]) {
            seconds.push_back(x.seconds);
            extra.push_back(double(x.peakKb - x.rssBeforeKb) / 1024.0);
            s.triangles = x.triangles;
            s.vertices = x.vertices;
            s.outputMb = x.outputBytes / 1048576.0;
        }
        s.runs = static_cast<int>(results[m].size());
        s.seconds = median(seconds);
        s.mvoxelsPerSecond = s.seconds > 0 ? voxels / s.seconds / 1e6 : 0;
        s.peakExtraMb = median(extra);
        // Peak memory of the step (volume resident + what the method allocated) over volume + output.
        s.peakOverVolumePlusOutput = (volumeMb + s.peakExtraMb) / (volumeMb + s.outputMb);
    }
    auto find = [&](const char* n, int threads) -> const Summary* {
        for (std::size_t m = 0; m < methods.size(); ++m)
            if (methods[m].name == n && methods[m].threads == threads && summaries[m].runs > 0) return &summaries[m];
        return nullptr;
    };
    const auto& d = v.dims();
    std::printf("    \"%s\": {\n      \"dims\": [%lld, %lld, %lld], \"scalar_type\": \"int16\", \"level\": %g, \"volume_mb\": %.1f,\n", name,
                static_cast<long long>(d[0]), static_cast<long long>(d[1]), static_cast<long long>(d[2]), level, volumeMb);
    std::printf("      \"methods\": [\n");
    for (std::size_t m = 0; m < methods.size(); ++m) {
        const Summary& s = summaries[m];
        std::printf("        {\"name\": \"%s\", \"threads\": %d, \"runs\": %d, \"median_seconds\": %.4f, \"mvoxels_per_second\": %.1f, "
                    "\"triangles\": %ld, \"vertices\": %ld, \"output_mb\": %.1f, \"peak_extra_mb\": %.1f, "
                    "\"peak_over_volume_plus_output\": %.3f}%s\n",
                    methods[m].name.c_str(), methods[m].threads, s.runs, s.seconds, s.mvoxelsPerSecond, s.triangles, s.vertices,
                    s.outputMb, s.peakExtraMb, s.peakOverVolumePlusOutput, m + 1 < methods.size() ? "," : "");
    }
    std::printf("      ],\n      \"ratios\": {");
    const Summary* mc33One = find("isolab-mc33", 1);
    const Summary* mc33Two = find("isolab-mc33", 2);
    auto ratio = [](const Summary* peer, const Summary* ours) { return peer && ours && ours->seconds > 0 ? peer->seconds / ours->seconds : 0.0; };
    std::printf("\"vtk_fe_1t_over_mc33_1t\": %.2f, \"vtk_fe_2t_over_mc33_2t\": %.2f, \"isolab_mc_2t_over_mc33_2t\": %.2f",
                ratio(find("vtk-fe", 1), mc33One), ratio(find("vtk-fe", 2), mc33Two), ratio(find("isolab-mc", 2), mc33Two));
    if (withVtkMc)
        std::printf(", \"vtk_mc_over_mc33_1t\": %.2f, \"vtk_mc_over_mc33_2t\": %.2f", ratio(find("vtk-mc", 1), mc33One),
                    ratio(find("vtk-mc", 1), mc33Two));
    std::printf("}\n    }%s\n", last ? "" : ",");
}

/// The CT torso phantom of the bench, clean or with noise.
isolab::Result<synth::Phantom> torso(const volume::Dims& dims, double noise) {
    synth::PhantomOptions options;
    options.dims = dims;
    options.spacingMm = {0.8, 0.8, 1.0};
    options.type = volume::ScalarType::Int16;
    options.noiseSigma = noise;
    return synth::ctTorso(options);
}

/// --profile: the MC33 engine alone, repeated in this process.
int profile(const volume::Dims& dims, double noise, int runs, int threads) {
    auto phantom = torso(dims, noise);
    if (!phantom) {
        std::fprintf(stderr, "bench_iso: %s\n", phantom.errorText().c_str());
        return 3;
    }
    // Process CPU time besides wall time: on a loaded machine it is what the extraction itself
    // spent, not the time it waited for a core.
    auto cpuSeconds = [] {
        timespec t{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
        return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
    };
    std::vector<double> seconds, cpu;
    for (int r = 0; r < runs; ++r) {
        const double c0 = cpuSeconds();
        seconds.push_back(runIsolab(phantom->volume, phantom->suggestedLevel, threads, volume::IsoMethod::MC33).seconds);
        cpu.push_back(cpuSeconds() - c0);
    }
    std::printf("{\"benchmark\": \"iso-profile\", \"noise\": %g, \"threads\": %d, \"runs\": %d, \"median_seconds\": %.4f, "
                "\"median_cpu_seconds\": %.4f}\n", noise, threads, runs, median(seconds), median(cpu));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 5;
    volume::Dims dims{512, 512, 400};
    double noise = 100;
    bool vtkMc = true;
    std::string profileCase;
    int threads = 2;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--runs" && a + 1 < argc) runs = std::max(1, std::atoi(argv[++a]));
        else if (arg == "--dims" && a + 3 < argc) {
            for (int i = 0; i < 3; ++i) dims[static_cast<std::size_t>(i)] = std::atoll(argv[++a]);
        } else if (arg == "--noise" && a + 1 < argc) noise = std::atof(argv[++a]);
        else if (arg == "--skip-vtk-mc") vtkMc = false;
        else if (arg == "--profile" && a + 1 < argc) profileCase = argv[++a];
        else if (arg == "--threads" && a + 1 < argc) threads = std::max(1, std::atoi(argv[++a]));
        else {
            std::fprintf(stderr, "usage: bench_iso [--runs N] [--dims X Y Z] [--noise SIGMA] [--skip-vtk-mc]\n"
                                 "       bench_iso --profile clean|noisy [--runs N] [--threads T] [--dims X Y Z]\n");
            return 2;
        }
    }
    if (!profileCase.empty()) {
        if (profileCase != "clean" && profileCase != "noisy") {
            std::fprintf(stderr, "bench_iso: --profile takes clean or noisy, not '%s'\n", profileCase.c_str());
            return 2;
        }
        return profile(dims, profileCase == "clean" ? 0.0 : noise, runs, threads);
    }
    // Like with like: Isolab's default output (IsoOptions::normals) has gradient normals, and the
    // VTK filters are asked for them too (ComputeNormalsOn; no gradients, no scalars).
    std::printf("{\n  \"benchmark\": \"iso\",\n  \"hardware_threads\": %u,\n  \"vtk_smp_backend\": \"%s\",\n  \"runs\": %d,\n"
                "  \"outputs\": \"positions, triangles and gradient normals for every method (vtk: ComputeNormalsOn, "
                "ComputeGradientsOff, ComputeScalarsOff)\",\n  \"volumes\": {\n",
                std::thread::hardware_concurrency(), vtkSmpBackend(), runs);
    {
        // Build MC33's configuration table once, as an application would, before the children fork.
        auto tiny = volume::Volume::allocate({2, 2, 2}, volume::ScalarType::Int16);
        std::fill_n(tiny->dataAs<int16_t>(), 8, int16_t(0));
        tiny->dataAs<int16_t>()[0] = 1;
        volume::IsoOptions warm;
        warm.level = 0.5;
        (void)volume::extractIsosurface(*tiny, warm);
    }
    for (int pass = 0; pass < 2; ++pass) {
        auto phantom = torso(dims, pass == 0 ? 0.0 : noise);
        if (!phantom) {
            std::fprintf(stderr, "bench_iso: %s\n", phantom.errorText().c_str());
            return 3;
        }
        printVolume(pass == 0 ? "ct_torso" : "ct_torso_noisy", phantom->volume, phantom->suggestedLevel, runs, vtkMc, pass == 1);
    }
    std::printf("  }\n}\n");
    return 0;
}
