// bench_segment: a 512 x 512 x 400 int16 CT torso (data-synth, 0.8 x 0.8 x 1 mm).
//  1. Region growing of the soft tissue (-200..200 HU) from the body's centre: Isolab's
//     growConnectedThreshold (ITK's filter on the wrapped voxels, then the labels written into the
//     map) against itk::ConnectedThresholdImageFilter run alone on the same voxels.
//  2. The surfaces of two segments (that soft tissue and the bone above 200 HU): Isolab's
//     multi-label surface nets (unsmoothed and smoothed) against VTK 9.1's vtkDiscreteFlyingEdges3D,
//     which gives each label its own surface (neighbours do not share theirs).
// Prints JSON: median seconds of several runs and the ratios peer / Isolab.
//
//   bench_segment [--runs N] [--dims X,Y,Z]
#include <itkConnectedThresholdImageFilter.h>
#include <itkImage.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "BenchTiming.h"
#include "isolab/synth/Phantom.h"
#include "isolab/volume/LabelSurfaces.h"
#include "isolab/volume/Segmentation.h"

using namespace isolab;

void vtkDiscreteSurfaces(const uint16_t* voxels, const int dims[3], const double spacing[3], int count, int threads, double& seconds,
                         long& triangles);

int main(int argc, char** argv) {
    int runs = 3;
    volume::Dims dims{512, 512, 400};
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--dims") && i + 1 < argc) {
            long x = 0, y = 0, z = 0;
            if (std::sscanf(argv[++i], "%ld,%ld,%ld", &x, &y, &z) != 3 || x < 8 || y < 8 || z < 8) {
                std::fprintf(stderr, "bench_segment: --dims X,Y,Z (each at least 8)\n");
                return 2;
            }
            dims = {x, y, z};
        } else {
            std::fprintf(stderr, "usage: bench_segment [--runs N] [--dims X,Y,Z]\n");
            return 2;
        }
    }
    synth::PhantomOptions options;
    options.dims = dims;
    options.spacingMm = {0.8, 0.8, 1.0};
    options.type = volume::ScalarType::Int16;
    auto phantom = synth::ctTorso(options);
    if (!phantom) {
        std::fprintf(stderr, "bench_segment: %s\n", phantom.errorText().c_str());
        return 3;
    }
    const volume::Volume& image = phantom->volume;
    // The seed: the soft-tissue voxel nearest the grid's centre.
    const int16_t* v = image.dataAs<int16_t>();
    volume::Voxel seed{dims[0] / 2, dims[1] / 2, dims[2] / 2};
    for (int64_t r = 0; r < dims[0] / 2; ++r) {
        const int64_t n = image.index(seed[0] + r, seed[1], seed[2]);
        if (v[n] >= -200 && v[n] <= 200) {
            seed[0] += r;
            break;
        }
    }
    // 1. Region growing.
    auto labels = volume::makeLabelMap(image);
    if (!labels) return 3;
    using Image = itk::Image<int16_t, 3>;
    using Mask = itk::Image<uint8_t, 3>;
    auto wrapped = Image::New();
    Image::RegionType region;
    region.SetSize({{static_cast<itk::SizeValueType>(dims[0]), static_cast<itk::SizeValueType>(dims[1]), static_cast<itk::SizeValueType>(dims[2])}});
    wrapped->SetRegions(region);
    wrapped->GetPixelContainer()->SetImportPointer(const_cast<int16_t*>(v), static_cast<itk::SizeValueType>(image.voxelCount()), false);
    int64_t grown = 0, itkCount = 0;
    // Alternating, so neither side always runs on a warm cache.
    std::vector<double> isolabRuns, itkRuns;
    for (int r = 0; r < runs; ++r) {
        isolabRuns.push_back(bench::medianMs(1, [&] {
            std::memset(labels->data(), 0, labels->sizeBytes());
            grown = *volume::growConnectedThreshold(image, *labels, {seed}, -200, 200, 1);
        }));
        itkRuns.push_back(bench::medianMs(1, [&] {
            auto filter = itk::ConnectedThresholdImageFilter<Image, Mask>::New();
            filter->SetInput(wrapped);
            filter->SetLower(-200);
            filter->SetUpper(200);
            filter->SetReplaceValue(1);
            filter->AddSeed({{seed[0], seed[1], seed[2]}});
            filter->Update();
            const uint8_t* m = filter->GetOutput()->GetBufferPointer();
            itkCount = std::count(m, m + image.voxelCount(), uint8_t(1));
        }));
    }
    const double isolabGrow = bench::median(isolabRuns), itkGrow = bench::median(itkRuns);
    // 2. Two segments' surfaces.
    volume::thresholdInto(image, *labels, 200, 4000, 2, volume::Overwrite::Background);
    volume::LabelSurfaceOptions exact, smooth;
    exact.smoothingIterations = 0;
    exact.normals = false;
    smooth.smoothingIterations = 10;
    smooth.normals = false;
    std::size_t exactTriangles = 0, smoothTriangles = 0;
    const double isolabExact = bench::medianMs(runs, [&] {
        auto s = volume::labelSurfaces(*labels, exact);
        exactTriangles = 0;
        for (const auto& m : *s) exactTriangles += m.mesh.triangleCount();
    });
    const double isolabSmooth = bench::medianMs(runs, [&] {
        auto s = volume::labelSurfaces(*labels, smooth);
        smoothTriangles = 0;
        for (const auto& m : *s) smoothTriangles += m.mesh.triangleCount();
    });
    const int vtkDims[3] = {static_cast<int>(dims[0]), static_cast<int>(dims[1]), static_cast<int>(dims[2])};
    const double spacing[3] = {0.8, 0.8, 1.0};
    long vtkTriangles = 0;
    std::vector<double> vtk1, vtk2;
    for (int r = 0; r < runs; ++r) {
        double s = 0;
        vtkDiscreteSurfaces(labels->dataAs<uint16_t>(), vtkDims, spacing, 2, 1, s, vtkTriangles);
        vtk1.push_back(s * 1000);
        vtkDiscreteSurfaces(labels->dataAs<uint16_t>(), vtkDims, spacing, 2, 2, s, vtkTriangles);
        vtk2.push_back(s * 1000);
    }
    const double vtkOne = bench::median(vtk1), vtkTwo = bench::median(vtk2);
    std::printf("{\n  \"dims\": [%ld, %ld, %ld], \"runs\": %d,\n", long(dims[0]), long(dims[1]), long(dims[2]), runs);
    std::printf("  \"region_growing\": {\"voxels\": %ld, \"itk_voxels\": %ld, \"isolab_ms\": %.1f, \"itk_alone_ms\": %.1f, \"itk_over_isolab\": %.3f},\n",
                long(grown), long(itkCount), isolabGrow, itkGrow, itkGrow / isolabGrow);
    std::printf("  \"segment_surfaces\": {\"isolab_unsmoothed_ms\": %.1f, \"isolab_smoothed_ms\": %.1f, \"isolab_triangles\": %zu,\n"
                "    \"vtk_discrete_flying_edges_1t_ms\": %.1f, \"vtk_discrete_flying_edges_2t_ms\": %.1f, \"vtk_triangles\": %ld,\n"
                "    \"vtk_2t_over_isolab_unsmoothed\": %.3f, \"vtk_2t_over_isolab_smoothed\": %.3f}\n}\n",
                isolabExact, isolabSmooth, exactTriangles, vtkOne, vtkTwo, vtkTriangles, vtkTwo / isolabExact, vtkTwo / isolabSmooth);
    (void)smoothTriangles;
    return 0;
}
