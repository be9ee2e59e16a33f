// bench_iso_large: an isosurface of a volume larger than the memory budget, streamed from disk.
//
// Writes a synthetic uint16 volume (default 2048×2048×1024, 8 GiB) slab by slab as NRRD raw (never
// whole in memory): three balls with a linear 8-voxel ramp, so the level-500 surface is three
// spheres of known radius. Then extracts it with streamedIsosurface under --max-memory (default 2G)
// and reports time, triangles, area and volume against the analytic spheres, and the peak resident
// memory (VmHWM). The file is deleted at the end unless --keep.
//
//   bench_iso_large [--folder DIR] [--dims X Y Z] [--max-memory 2G] [--threads N] [--keep] [--check]
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/StreamedIso.h"

using namespace isolab;
namespace fs = std::filesystem;

namespace {

double seconds(std::chrono::steady_clock::time_point t) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count(); }

/// VmHWM or VmRSS from /proc/self/status, bytes.
uint64_t procStatus(const char* key) {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) return std::strtoull(line.c_str() + std::strlen(key), nullptr, 10) * 1024;
    return 0;
}

struct Ball {
    double ci, cj, ck, radius;  // voxels
};

constexpr double kRamp = 8;  // voxels from 0 to 1000

}  // namespace

int main(int argc, char** argv) {
    fs::path folder = fs::temp_directory_path() / ("isolab-iso-large-" + std::to_string(::getpid()));
    volume::Dims dims{2048, 2048, 1024};
    std::string budgetText = "2G";
    int threads = 0;
    bool keep = false, check = false;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--folder" && a + 1 < argc) folder = argv[++a];
        else if (arg == "--dims" && a + 3 < argc) {
            for (auto& d : dims) d = std::atoll(argv[++a]);
        } else if (arg == "--max-memory" && a + 1 < argc) budgetText = argv[++a];
        else if (arg == "--threads" && a + 1 < argc) threads = std::atoi(argv[++a]);
        else if (arg == "--keep") keep = true;
        else if (arg == "--check") check = true;
        else {
            std::fprintf(stderr, "usage: bench_iso_large [--folder DIR] [--dims X Y Z] [--max-memory 2G] [--threads N] [--keep] [--check]\n");
            return 2;
        }
    }
    auto budget = volume::parseMemorySize(budgetText);
    if (!budget) {
        std::fprintf(stderr, "%s\n", budget.errorText().c_str());
        return 2;
    }
    std::error_code ec;
    fs::create_directories(folder, ec);
    const fs::path path = folder / "large.nrrd";
    const std::array<double, 3> spacing{0.5, 0.5, 0.5};
    // Balls scaled to the grid (their centres and radii for 2048×2048×1024 scaled by dims).
    const double sx = double(dims[0]) / 2048, sy = double(dims[1]) / 2048, sz = double(dims[2]) / 1024, s = std::min({sx, sy, sz});
    const std::vector<Ball> balls{{700 * sx, 800 * sy, 400 * sz, 340 * s}, {1350 * sx, 1200 * sy, 600 * sz, 400 * s}, {1500 * sx, 500 * sy, 300 * sz, 200 * s}};

    // --- write, one slice at a time ---
    const auto writeStart = std::chrono::steady_clock::now();
    {
        const std::string header = "NRRD0004\n# bench_iso_large: three balls, level 500\ntype: ushort\ndimension: 3\nspace: left-posterior-superior\nsizes: " +
                                   std::to_string(dims[0]) + " " + std::to_string(dims[1]) + " " + std::to_string(dims[2]) +
                                   "\nspace directions: (0.5,0,0) (0,0.5,0) (0,0,0.5)\nkinds: domain domain domain\nendian: little\nencoding: raw\nspace origin: (-512,-512,-256)\n\n";
        const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0) {
            std::fprintf(stderr, "%s: cannot create: %s\n", path.c_str(), std::strerror(errno));
            return 3;
        }
        auto writeAll = [&](const void* p, std::size_t n) {
            const auto* b = static_cast<const char*>(p);
            while (n > 0) {
                const ssize_t w = ::write(fd, b, n);
                if (w < 0 && errno == EINTR) continue;
                if (w <= 0) return false;
                b += w;
                n -= static_cast<std::size_t>(w);
            }
            return true;
        };
        if (!writeAll(header.data(), header.size())) return 3;
        const int64_t slicesPerWrite = std::max<int64_t>(1, (16 << 20) / (dims[0] * dims[1] * 2));
        std::vector<uint16_t> buffer(static_cast<std::size_t>(dims[0] * dims[1] * slicesPerWrite));
        for (int64_t k0 = 0; k0 < dims[2]; k0 += slicesPerWrite) {
            const int64_t n = std::min(slicesPerWrite, dims[2] - k0);
            std::fill(buffer.begin(), buffer.end(), uint16_t(0));
            for (int64_t kk = 0; kk < n; ++kk)
                for (const Ball& b : balls) {
                    const double dk = double(k0 + kk) - b.ck, reach = b.radius + kRamp / 2;
                    if (std::abs(dk) > reach) continue;
                    for (int64_t j = 0; j < dims[1]; ++j) {
                        const double dj = double(j) - b.cj, rest = reach * reach - dk * dk - dj * dj;
                        if (rest <= 0) continue;
                        const double half = std::sqrt(rest);
                        const int64_t i0 = std::max<int64_t>(0, int64_t(std::floor(b.ci - half))), i1 = std::min<int64_t>(dims[0] - 1, int64_t(std::ceil(b.ci + half)));
                        uint16_t* row = buffer.data() + (kk * dims[1] + j) * dims[0];
                        for (int64_t i = i0; i <= i1; ++i) {
                            const double di = double(i) - b.ci, d = std::sqrt(di * di + dj * dj + dk * dk);
                            const double v = std::round(1000 * std::clamp(0.5 + (b.radius - d) / kRamp, 0.0, 1.0));
                            row[i] = std::max(row[i], static_cast<uint16_t>(v));
                        }
                    }
                }
            if (!writeAll(buffer.data(), static_cast<std::size_t>(n * dims[0] * dims[1]) * 2)) {
                std::fprintf(stderr, "%s: write failed: %s\n", path.c_str(), std::strerror(errno));
                ::close(fd);
                return 3;
            }
        }
        ::fsync(fd);
        ::close(fd);
    }
    const double writeSeconds = seconds(writeStart);
    const uint64_t fileBytes = fs::file_size(path, ec);
    const uint64_t rssAfterWrite = procStatus("VmHWM:");

    // --- stream ---
    volume::IsoOptions options;
    options.level = 500;
    options.threads = threads;
    options.budget.bytes = *budget;
    volume::StreamingReport report;
    auto needs = volume::needsStreaming(path, options.budget, threads);
    const auto start = std::chrono::steady_clock::now();
    auto mesh = volume::streamedIsosurface(path, options, {}, &report);
    const double streamSeconds = seconds(start);
    const uint64_t peak = procStatus("VmHWM:");
    if (!mesh) {
        std::fprintf(stderr, "%s\n", mesh.errorText().c_str());
        if (!keep) fs::remove_all(folder, ec);
        return 3;
    }
    double areaTruth = 0, volumeTruth = 0;
    for (const Ball& b : balls) {
        const double r = b.radius * spacing[0];
        areaTruth += 4 * geom::kPi * r * r;
        volumeTruth += 4.0 / 3.0 * geom::kPi * r * r * r;
    }
    const double area = geom::surfaceAreaMm2(*mesh), enclosed = geom::enclosedVolumeMm3(*mesh);
    std::printf("{\n  \"dims\": [%lld, %lld, %lld], \"type\": \"uint16\", \"file\": \"%s\", \"file_bytes\": %llu,\n", (long long)dims[0], (long long)dims[1],
                (long long)dims[2], path.c_str(), (unsigned long long)fileBytes);
    std::printf("  \"write_seconds\": %.1f, \"write_MiB_per_s\": %.0f,\n", writeSeconds, double(fileBytes) / (1 << 20) / writeSeconds);
    std::printf("  \"budget\": \"%s\", \"needs_streaming\": %s, \"slab_layers\": %lld, \"slabs\": %lld,\n", volume::formatBytes(*budget).c_str(),
                needs && *needs ? "true" : "false", (long long)report.plan.slabLayers, (long long)report.plan.slabCount);
    std::printf("  \"stream_seconds\": %.1f, \"read_seconds\": %.1f, \"extract_seconds\": %.1f, \"assemble_seconds\": %.2f, \"read_MiB_per_s\": %.0f,\n",
                streamSeconds, report.readSeconds, report.extractSeconds, report.assembleSeconds, double(report.bytesRead) / (1 << 20) / report.readSeconds);
    std::printf("  \"Mvoxels_per_s\": %.1f,\n", double(dims[0]) * double(dims[1]) * double(dims[2]) / 1e6 / streamSeconds);
    std::printf("  \"triangles\": %zu, \"vertices\": %zu,\n", mesh->triangleCount(), mesh->vertexCount());
    std::printf("  \"area_mm2\": %.1f, \"area_truth_mm2\": %.1f, \"area_error\": %.5f,\n", area, areaTruth, area / areaTruth - 1);
    std::printf("  \"volume_mm3\": %.1f, \"volume_truth_mm3\": %.1f, \"volume_error\": %.5f,\n", enclosed, volumeTruth, enclosed / volumeTruth - 1);
    std::printf("  \"peak_rss_bytes\": %llu, \"peak_rss\": \"%s\", \"peak_rss_within_budget\": %s, \"peak_rss_after_write\": \"%s\",\n",
                (unsigned long long)peak, volume::formatBytes(peak).c_str(), peak <= *budget ? "true" : "false", volume::formatBytes(rssAfterWrite).c_str());
    std::printf("  \"accounted_peak\": \"%s\"", volume::formatBytes(report.peakAccountedBytes).c_str());
    if (check) {
        const auto topology = geom::analyseTopology(*mesh);
        std::printf(",\n  \"watertight\": %s, \"components\": %zu, \"euler\": %lld", topology.watertight() ? "true" : "false", topology.components,
                    topology.eulerCharacteristic);
    }
    std::printf("\n}\n");
    if (!keep) fs::remove_all(folder, ec);
    return peak <= *budget ? 0 : 1;
}
