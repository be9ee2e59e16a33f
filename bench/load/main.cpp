// bench_load: loading a DICOM series, Isolab against its peer (ITK 5.2's ImageSeriesReader with
// GDCMImageIO and GDCMSeriesFileNames), in one process, alternating, on the same files.
// Prints JSON with the median seconds of each and the ratios itk / isolab (DESIGN.md, "Performance").
//
//   bench_load [--data DIR] [--runs N] [--slices N]
//
// Without --data the series (512 x 512 x 400 int16, CT-like concentric shells) is written to a
// temporary folder and removed at the end; with --data DIR an existing series there is reused, or
// written there when DIR is missing or empty.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImage.h>
#include <itkImageSeriesReader.h>

#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

namespace fs = std::filesystem;
using namespace isolab;
using namespace isolab::volume;

namespace {

using Clock = std::chrono::steady_clock;
using ItkImage = itk::Image<short, 3>;

struct Options {
    fs::path data;
    int runs = 5;
    int64_t slices = 400;
};

[[noreturn]] void usage(const char* message) {
    std::fprintf(stderr, "bench_load: %s\nusage: bench_load [--data DIR] [--runs N] [--slices N]\n", message);
    std::exit(2);
}

Options parseArguments(int argc, char** argv) {
    Options options;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        const auto next = [&]() -> std::string {
            if (a + 1 >= argc) usage(("missing value after " + arg).c_str());
            return argv[++a];
        };
        if (arg == "--data") {
            options.data = next();
        } else if (arg == "--runs") {
            options.runs = std::atoi(next().c_str());
            if (options.runs < 1) usage("--runs needs a positive number");
        } else if (arg == "--slices") {
            options.slices = std::atoll(next().c_str());
            if (options.slices < 2) usage("--slices needs at least 2");
        } else {
            usage(("unknown argument " + arg).c_str());
        }
    }
    return options;
}

/// A CT-like phantom: air around a body of concentric shells alternating soft tissue and bone,
/// with a little deterministic texture so that no two neighbouring voxels are equal by construction.
Volume makePhantom(int64_t slices) {
    const Dims dims{512, 512, slices};
    auto allocated = Volume::allocate(dims, ScalarType::Int16);
    if (!allocated) {
        std::fprintf(stderr, "bench_load: %s\n", allocated.errorText().c_str());
        std::exit(3);
    }
    Volume volume = std::move(*allocated);
    volume.geometry.spacingMm = {0.7, 0.7, 1.0};
    volume.geometry.originMm = {-179.2, -179.2, -0.5 * static_cast<double>(slices)};
    int16_t* data = volume.dataAs<int16_t>();
    const double c = 255.5, ck = 0.5 * static_cast<double>(slices - 1);
    for (int64_t k = 0; k < dims[2]; ++k)
        for (int64_t j = 0; j < dims[1]; ++j)
            for (int64_t i = 0; i < dims[0]; ++i) {
                const double x = (static_cast<double>(i) - c) * 0.7, y = (static_cast<double>(j) - c) * 0.7;
                const double z = (static_cast<double>(k) - ck) * 1.0;
                const double r = std::sqrt(x * x + y * y + z * z);
                const int texture = static_cast<int>((i * 31 + j * 17 + k * 7) % 21) - 10;
                int value = -1000;
                if (r < 170) value = (static_cast<int>(r / 20) % 2 ? 60 : 700) + texture;
                data[volume.index(i, j, k)] = static_cast<int16_t>(value);
            }
    return volume;
}

bool hasFiles(const fs::path& folder) {
    std::error_code ec;
    return fs::is_directory(folder, ec) && !fs::is_empty(folder, ec);
}

double seconds(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Isolab: the whole load from the folder (scan, sort, read, rescale).
double timeIsolab(const fs::path& folder, int threads, Volume& out) {
    ReadOptions options;
    options.threads = threads;
    const auto start = Clock::now();
    auto loaded = readVolume(folder, options);
    const double t = seconds(start);
    if (!loaded) {
        std::fprintf(stderr, "bench_load: isolab: %s\n", loaded.errorText().c_str());
        std::exit(3);
    }
    out = std::move(loaded->volume);
    return t;
}

/// ITK: the plain series idiom, file names from GDCMSeriesFileNames included in the time.
double timeItk(const fs::path& folder, ItkImage::Pointer& out) {
    const auto start = Clock::now();
    auto names = itk::GDCMSeriesFileNames::New();
    names->SetDirectory(folder.string());
    const auto& uids = names->GetSeriesUIDs();
    if (uids.empty()) {
        std::fprintf(stderr, "bench_load: itk: no series in %s\n", folder.c_str());
        std::exit(3);
    }
    auto reader = itk::ImageSeriesReader<ItkImage>::New();
    reader->SetImageIO(itk::GDCMImageIO::New());
    reader->SetFileNames(names->GetFileNames(uids.front()));
    try {
        reader->Update();
    } catch (const itk::ExceptionObject& e) {
        std::fprintf(stderr, "bench_load: itk: %s\n", e.what());
        std::exit(3);
    }
    out = reader->GetOutput();
    return seconds(start);
}

/// Both loaders give the same voxels in the same order.
bool sameVoxels(const Volume& isolab, const ItkImage::Pointer& itk) {
    if (isolab.scalarType() != ScalarType::Int16) return false;
    const auto size = itk->GetLargestPossibleRegion().GetSize();
    if (static_cast<int64_t>(size[0]) != isolab.dims()[0] || static_cast<int64_t>(size[1]) != isolab.dims()[1] ||
        static_cast<int64_t>(size[2]) != isolab.dims()[2])
        return false;
    return std::memcmp(itk->GetBufferPointer(), isolab.data(), isolab.sizeBytes()) == 0;
}

}  // namespace

int main(int argc, char** argv) {
    const Options options = parseArguments(argc, argv);

    fs::path folder = options.data;
    bool temporary = false;
    if (folder.empty()) {
        std::random_device device;
        folder = fs::temp_directory_path() / ("isolab-bench-load-" + std::to_string(device()));
        temporary = true;
    }
    bool wrote = false;
    double writeSeconds = 0;
    if (!hasFiles(folder)) {
        const Volume phantom = makePhantom(options.slices);
        DicomWriteOptions write;
        write.rescaleIntercept = -1024;
        write.seriesDescription = "bench_load phantom";
        write.shuffleFileNames = true;
        const auto start = Clock::now();
        const Status written = writeDicomSeries(phantom, folder, write);
        writeSeconds = seconds(start);
        if (!written) {
            std::fprintf(stderr, "bench_load: %s\n", written.errorText().c_str());
            return 3;
        }
        wrote = true;
    }

    const int allThreads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::vector<double> isolabOne, isolabAll, itkTimes;
    bool agree = true;
    for (int run = 0; run < options.runs; ++run) {
        Volume a, b;
        ItkImage::Pointer c;
        isolabOne.push_back(timeIsolab(folder, 1, a));
        a = Volume();
        isolabAll.push_back(timeIsolab(folder, allThreads, b));
        itkTimes.push_back(timeItk(folder, c));
        if (run == 0) agree = sameVoxels(b, c);
        std::fprintf(stderr, "run %d: isolab 1 thread %.3f s, %d threads %.3f s, itk %.3f s\n", run + 1, isolabOne.back(),
                     allThreads, isolabAll.back(), itkTimes.back());
    }

    const double one = median(isolabOne), all = median(isolabAll), itk = median(itkTimes);
    std::printf("{\n");
    std::printf("  \"benchmark\": \"load\",\n");
    std::printf("  \"data\": \"%s\",\n", folder.c_str());
    std::printf("  \"dims\": [512, 512, %lld],\n", static_cast<long long>(options.slices));
    std::printf("  \"written\": %s,\n", wrote ? "true" : "false");
    if (wrote) std::printf("  \"write_seconds\": %.4f,\n", writeSeconds);
    std::printf("  \"runs\": %d,\n", options.runs);
    std::printf("  \"threads_all\": %d,\n", allThreads);
    std::printf("  \"median_seconds\": {\"isolab_threads_1\": %.4f, \"isolab_threads_all\": %.4f, \"itk\": %.4f},\n", one, all, itk);
    std::printf("  \"ratio_itk_over_isolab\": {\"threads_1\": %.3f, \"threads_all\": %.3f},\n", itk / one, itk / all);
    std::printf("  \"same_voxels\": %s\n", agree ? "true" : "false");
    std::printf("}\n");

    if (temporary) {
        std::error_code ec;
        fs::remove_all(folder, ec);
    }
    return agree ? 0 : 1;
}
