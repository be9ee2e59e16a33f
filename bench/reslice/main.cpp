// bench_reslice: 512 x 512 output slices from a 512 x 512 x 400 int16 volume (0.7 x 0.7 x 1 mm),
// axial and oblique, trilinear, Isolab's resliceFast / resliceOblique against VTK 9.1's
// vtkImageReslice (linear, float output, same output size and spacing) on the same voxels, in one
// process, alternating. Prints JSON: median ms per slice and the ratios vtk / isolab; then the time
// from "open" (read the NIfTI file) to the first slice resampled (the app adds one render).
//
//   bench_reslice [--slices N] [--threads N] [--no-open]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>

#include "isolab/volume/SliceImage.h"
#include "isolab/volume/SliceReslicer.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using namespace isolab::volume;
using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

constexpr int kN = 512, kSlices = 400, kOut = 512;
constexpr double kSpacingXY = 0.7, kSpacingZ = 1.0;

/// CT-like: body ellipse (40 HU) with bone rings (700 HU) in air (−1000).
Volume makeVolume() {
    auto allocated = Volume::allocate({kN, kN, kSlices}, ScalarType::Int16);
    if (!allocated) {
        std::fprintf(stderr, "bench_reslice: %s\n", allocated.errorText().c_str());
        std::exit(3);
    }
    Volume v = std::move(*allocated);
    v.geometry.spacingMm = {kSpacingXY, kSpacingXY, kSpacingZ};
    v.geometry.originMm = {-0.5 * (kN - 1) * kSpacingXY, -0.5 * (kN - 1) * kSpacingXY, -0.5 * (kSlices - 1) * kSpacingZ};
    auto* data = v.dataAs<int16_t>();
    for (int k = 0; k < kSlices; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i) {
                const double x = (i - kN / 2) * kSpacingXY, y = (j - kN / 2) * kSpacingXY, z = (k - kSlices / 2) * kSpacingZ;
                const double body = (x / 160) * (x / 160) + (y / 120) * (y / 120);
                const double r = std::sqrt(x * x + y * y + 0.2 * z * z);
                int16_t value = body < 1 ? int16_t(40 + int(10 * std::sin(0.05 * z))) : int16_t(-1000);
                if (body < 1 && std::fmod(r, 40.0) < 4) value = 700;
                data[v.index(i, j, k)] = value;
            }
    return v;
}

struct Plane {
    geom::Vec3d centre, right, down;
};

}  // namespace

int main(int argc, char** argv) {
    int slices = 40, threads = 0;
    bool open = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--slices" && i + 1 < argc) slices = std::max(3, std::atoi(argv[++i]));
        else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
        else if (a == "--no-open") open = false;
        else {
            std::fprintf(stderr, "usage: bench_reslice [--slices N] [--threads N] [--no-open]\n");
            return 2;
        }
    }
    const int hw = static_cast<int>(std::thread::hardware_concurrency());
    const int useThreads = threads > 0 ? threads : std::max(1, hw);

    const auto t0 = Clock::now();
    const Volume volume = makeVolume();
    std::fprintf(stderr, "bench_reslice: volume %dx%dx%d int16 made in %.0f ms\n", kN, kN, kSlices, ms(t0, Clock::now()));

    // VTK sees the same voxels (no copy).
    vtkNew<vtkImageData> image;
    image->SetDimensions(kN, kN, kSlices);
    image->SetSpacing(kSpacingXY, kSpacingXY, kSpacingZ);
    image->SetOrigin(volume.geometry.originMm.x, volume.geometry.originMm.y, volume.geometry.originMm.z);
    vtkNew<vtkShortArray> scalars;
    scalars->SetArray(const_cast<int16_t*>(volume.dataAs<int16_t>()), volume.voxelCount(), 1);
    image->GetPointData()->SetScalars(scalars);

    vtkNew<vtkImageReslice> reslice;
    reslice->SetInputData(image);
    reslice->SetInterpolationModeToLinear();
    reslice->SetOutputScalarType(VTK_FLOAT);
    reslice->SetOutputDimensionality(2);
    reslice->SetOutputSpacing(kSpacingXY, kSpacingXY, 1);
    reslice->SetOutputOrigin(-0.5 * (kOut - 1) * kSpacingXY, -0.5 * (kOut - 1) * kSpacingXY, 0);
    reslice->SetOutputExtent(0, kOut - 1, 0, kOut - 1, 0, 0);
    reslice->SetBackgroundLevel(std::nan(""));
    reslice->SetNumberOfThreads(useThreads);

    auto vtkSlice = [&](const Plane& p) {
        const geom::Vec3d n = geom::cross(p.right, p.down);
        vtkNew<vtkMatrix4x4> axes;
        for (int r = 0; r < 3; ++r) {
            axes->SetElement(r, 0, p.right[r]);
            axes->SetElement(r, 1, p.down[r]);
            axes->SetElement(r, 2, n[r]);
            axes->SetElement(r, 3, p.centre[r]);
        }
        reslice->SetResliceAxes(axes);
        reslice->Update();
        return reslice->GetOutput()->GetPointData()->GetScalars()->GetNumberOfTuples();
    };

    const double a1 = 30 * M_PI / 180, a2 = 20 * M_PI / 180;
    const geom::Vec3d obliqueRight = geom::normalized({std::cos(a2), std::sin(a2), 0});
    const geom::Vec3d obliqueDown = geom::normalized(geom::Vec3d{-std::sin(a2), std::cos(a2), 0} * std::cos(a1) + geom::Vec3d{0, 0, -1} * std::sin(a1));

    std::vector<double> isoAxial, vtkAxial, isoOblique, vtkOblique;
    double checksumIso = 0, checksumVtk = 0;
    for (int s = 0; s < slices; ++s) {
        const double z = -150 + 300.0 * s / (slices - 1);
        const Plane axial{{0, 0, z}, {1, 0, 0}, {0, 1, 0}};
        const Plane oblique{{0, 0, z * 0.5}, obliqueRight, obliqueDown};

        auto t = Clock::now();
        auto a = resliceFast(volume, SliceAxis::Axial, z, kSpacingXY, useThreads);
        isoAxial.push_back(ms(t, Clock::now()));
        if (!a || a->width != kOut || a->height != kOut) {
            std::fprintf(stderr, "bench_reslice: unexpected axial slice size\n");
            return 1;
        }
        checksumIso += a->values[static_cast<std::size_t>(kOut * kOut / 2 + kOut / 2)];

        t = Clock::now();
        const auto n = vtkSlice(axial);
        vtkAxial.push_back(ms(t, Clock::now()));
        if (n != kOut * kOut) return 1;
        checksumVtk += reslice->GetOutput()->GetPointData()->GetScalars()->GetTuple1(kOut * kOut / 2 + kOut / 2);

        t = Clock::now();
        auto o = resliceOblique(volume, oblique.centre, oblique.right, oblique.down, kSpacingXY, kOut, kOut, useThreads);
        isoOblique.push_back(ms(t, Clock::now()));
        if (!o) return 1;

        t = Clock::now();
        vtkSlice(oblique);
        vtkOblique.push_back(ms(t, Clock::now()));
    }

    double openMs = -1, readMs = -1, firstSliceMs = -1;
    if (open) {
        const auto path = std::filesystem::temp_directory_path() / ("bench_reslice_" + std::to_string(::getpid()) + ".nii");
        if (auto status = writeVolume(volume, path); !status) {
            std::fprintf(stderr, "bench_reslice: %s\n", status.errorText().c_str());
        } else {
            const auto o0 = Clock::now();
            auto loaded = readVolume(path);
            const auto o1 = Clock::now();
            if (loaded) {
                const auto& v = loaded->volume;
                const auto ext = patientExtentAlong(v, sliceAxisNormal(SliceAxis::Axial));
                auto first = resliceFast(v, SliceAxis::Axial, 0.5 * (ext[0] + ext[1]), 0, useThreads);
                const auto o2 = Clock::now();
                readMs = ms(o0, o1);
                firstSliceMs = ms(o1, o2);
                openMs = ms(o0, o2);
                if (!first) openMs = -1;
            }
            std::filesystem::remove(path);
        }
    }

    const double ia = median(isoAxial), va = median(vtkAxial), io = median(isoOblique), vo = median(vtkOblique);
    std::printf("{\n  \"volume\": \"%dx%dx%d int16, %.1fx%.1fx%.1f mm\", \"output\": \"%dx%d float, %.1f mm pixels, trilinear\",\n", kN, kN,
                kSlices, kSpacingXY, kSpacingXY, kSpacingZ, kOut, kOut, kSpacingXY);
    std::printf("  \"threads\": %d, \"hardware_threads\": %d, \"slices\": %d,\n", useThreads, hw, slices);
    std::printf("  \"axial_ms\": {\"isolab\": %.3f, \"vtkImageReslice\": %.3f, \"ratio_vtk_over_isolab\": %.2f},\n", ia, va, va / ia);
    std::printf("  \"oblique_ms\": {\"isolab\": %.3f, \"vtkImageReslice\": %.3f, \"ratio_vtk_over_isolab\": %.2f},\n", io, vo, vo / io);
    std::printf("  \"targets\": {\"axial_le_4ms\": %s, \"oblique_le_8ms\": %s, \"faster_than_vtk\": %s},\n", ia <= 4 ? "true" : "false",
                io <= 8 ? "true" : "false", (ia < va && io < vo) ? "true" : "false");
    std::printf("  \"centre_checksum\": {\"isolab\": %.1f, \"vtk\": %.1f},\n", checksumIso, checksumVtk);
    std::printf("  \"open_to_first_slice_ms\": {\"read\": %.1f, \"first_axial_slice\": %.2f, \"total\": %.1f}\n}\n", readMs, firstSliceMs, openMs);
    return 0;
}
