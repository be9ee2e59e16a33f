#include <catch2/catch.hpp>

#include "TempDir.h"
#include "isolab/synth/Phantom.h"
#include "isolab/volume/IsoPipeline.h"
#include "isolab/volume/VolumePreview.h"

using namespace isolab;
using geom::Vec3d;
using Catch::Matchers::Contains;

namespace {

/// The gantry tilt of the phantom written as @p name: NIfTI cannot hold a sheared grid.
double tiltFor(const std::string& name) { return name.find(".nii") != std::string::npos ? 0.0 : 15.0; }

/// A noisy sphere on an anisotropic grid, tilted (sheared) 15 degrees except for NIfTI, whose dims
/// no small factor divides: 37 × 41 × 23 int16 voxels (68 KiB).
volume::Volume phantomVolume(const std::string& name) {
    auto phantom = synth::sphere({.dims = {37, 41, 23},
                                  .spacingMm = {0.7, 0.9, 2.5},
                                  .tiltDegrees = tiltFor(name),
                                  .centreMm = {3, -5, 7},
                                  .noiseSigma = 40,
                                  .seed = 7,
                                  .type = volume::ScalarType::Int16});
    REQUIRE(phantom);
    return std::move(phantom->volume);
}

std::filesystem::path written(const volume::Volume& v, const test::TempDir& dir, const std::string& name) {
    const auto path = dir / name;
    const auto ok = volume::writeVolume(v, path);
    INFO(ok.errorText());
    REQUIRE(ok);
    return path;
}

void requireClose(const Vec3d& a, const Vec3d& b) {
    CHECK(a.x == Approx(b.x).margin(1e-9));
    CHECK(a.y == Approx(b.y).margin(1e-9));
    CHECK(a.z == Approx(b.z).margin(1e-9));
}

}  // namespace

TEST_CASE("readVolumePreview: an averaged voxel is the mean of its block and sits at the block's centre", "[libvolume][preview]") {
    // writeVolume compresses .nrrd and .mha: the raw files are .nii, .nhdr + .raw and .mhd + .raw.
    const std::string name = GENERATE(std::string("p.nii"), std::string("p.nhdr"), std::string("p.mhd"));
    const int64_t k = GENERATE(int64_t(2), int64_t(3), int64_t(4));
    CAPTURE(name, k);
    test::TempDir dir;
    const volume::Volume full = phantomVolume(name);
    auto layout = volume::readRawVolumeLayout(written(full, dir, name));
    REQUIRE(layout);
    volume::PreviewOptions options;
    options.factor = k;
    auto preview = volume::readVolumePreview(*layout, options);
    REQUIRE(preview);
    const auto& d = full.dims();
    REQUIRE(preview->dims() == volume::Dims{d[0] / k, d[1] / k, d[2] / k});
    CHECK(preview->scalarType() == volume::ScalarType::Float32);
    // The file's geometry (NIfTI stores its transform in float32: the phantom's to 1e-5 mm).
    for (int a = 0; a < 3; ++a) {
        CHECK(preview->geometry.spacingMm[std::size_t(a)] == Approx(layout->geometry.spacingMm[std::size_t(a)] * double(k)));
        CHECK(layout->geometry.spacingMm[std::size_t(a)] == Approx(full.geometry.spacingMm[std::size_t(a)]).epsilon(1e-6));
        requireClose(preview->geometry.direction.column(a), layout->geometry.direction.column(a));
        CHECK(geom::norm(layout->geometry.direction.column(a) - full.geometry.direction.column(a)) < 1e-6);
    }
    int mismatches = 0;
    for (int64_t m = 0; m < preview->dims()[2]; ++m)
        for (int64_t j = 0; j < preview->dims()[1]; ++j)
            for (int64_t i = 0; i < preview->dims()[0]; ++i) {
                double sum = 0;
                Vec3d centre{0, 0, 0};
                for (int64_t c = 0; c < k; ++c)
                    for (int64_t b = 0; b < k; ++b)
                        for (int64_t a = 0; a < k; ++a) {
                            sum += full.value(i * k + a, j * k + b, m * k + c);
                            centre = centre + layout->geometry.patientFromVoxel(double(i * k + a), double(j * k + b), double(m * k + c));
                        }
                const double blocks = double(k * k * k);
                if (preview->value(i, j, m) != Approx(sum / blocks).margin(1e-3)) ++mismatches;
                const Vec3d at = preview->geometry.patientFromVoxel(double(i), double(j), double(m));
                if (geom::norm(at - centre / blocks) > 1e-9) ++mismatches;
            }
    CHECK(mismatches == 0);
}

TEST_CASE("readVolumePreview: a strided voxel is the file's voxel at k times its index, at its position", "[libvolume][preview]") {
    const std::string name = GENERATE(std::string("p.nii"), std::string("p.mhd"));
    CAPTURE(name);
    test::TempDir dir;
    const volume::Volume full = phantomVolume(name);
    auto layout = volume::readRawVolumeLayout(written(full, dir, name));
    REQUIRE(layout);
    volume::PreviewOptions options;
    options.factor = 3;
    options.sampling = volume::PreviewSampling::Stride;
    auto preview = volume::readVolumePreview(*layout, options);
    REQUIRE(preview);
    REQUIRE(preview->dims() == volume::Dims{13, 14, 8});  // ⌈37/3⌉, ⌈41/3⌉, ⌈23/3⌉
    CHECK(preview->scalarType() == volume::ScalarType::Int16);
    int mismatches = 0;
    for (int64_t m = 0; m < 8; ++m)
        for (int64_t j = 0; j < 14; ++j)
            for (int64_t i = 0; i < 13; ++i) {
                if (preview->value(i, j, m) != full.value(3 * i, 3 * j, 3 * m)) ++mismatches;
                const Vec3d at = preview->geometry.patientFromVoxel(double(i), double(j), double(m));
                if (geom::norm(at - layout->geometry.patientFromVoxel(3.0 * double(i), 3.0 * double(j), 3.0 * double(m))) > 1e-9) ++mismatches;
            }
    CHECK(mismatches == 0);
    REQUIRE(preview->report.preview);
    CHECK_FALSE(preview->report.preview->averaged);
}

TEST_CASE("planVolumePreview: the smallest factor whose preview fits the budget's share", "[libvolume][preview]") {
    test::TempDir dir;
    auto layout = volume::readRawVolumeLayout(written(phantomVolume("p.nii"), dir, "p.nii"));
    REQUIRE(layout);
    const uint64_t budget = GENERATE(uint64_t(16) << 10, uint64_t(48) << 10, uint64_t(200) << 10);
    CAPTURE(budget);
    volume::PreviewOptions options;
    options.budget.bytes = budget;
    auto plan = volume::planVolumePreview(*layout, options);
    REQUIRE(plan);
    CHECK(double(plan->previewBytes) <= 0.25 * double(budget));
    CHECK(plan->previewBytes + plan->workingBytes <= budget);
    CHECK(plan->previewBytes == uint64_t(plan->dims[0] * plan->dims[1] * plan->dims[2]) * 4);
    if (plan->factor > 1) {
        options.factor = plan->factor - 1;
        const auto smaller = volume::planVolumePreview(*layout, options);
        REQUIRE_FALSE(smaller);
        CHECK_THAT(smaller.errorText(), Contains("over the") && Contains("memory budget"));
    }
    auto preview = volume::readVolumePreview(*layout, volume::PreviewOptions{.budget = options.budget, .progress = {}});
    REQUIRE(preview);
    CHECK(preview->sizeBytes() == plan->previewBytes);
    CHECK(preview->report.preview->factor == plan->factor);
}

TEST_CASE("planVolumePreview: a budget below one slice is refused, naming the sizes", "[libvolume][preview]") {
    test::TempDir dir;
    auto layout = volume::readRawVolumeLayout(written(phantomVolume("p.nii"), dir, "p.nii"));
    REQUIRE(layout);
    volume::PreviewOptions options;
    options.budget.bytes = 2000;  // one 37 × 41 int16 slice is 2.96 KiB
    const auto plan = volume::planVolumePreview(*layout, options);
    REQUIRE_FALSE(plan);
    CHECK_THAT(plan.errorText(), Contains("p.nii") && Contains("2.96 KiB") && Contains("1.95 KiB memory budget"));
}

TEST_CASE("readVolumeWithinBudget: a streamable file over the budget opens as a preview, one within it whole", "[libvolume][preview]") {
    const std::string name = GENERATE(std::string("p.nii"), std::string("p.nhdr"), std::string("p.mhd"));
    CAPTURE(name);
    test::TempDir dir;
    const volume::Volume full = phantomVolume(name);
    const auto path = written(full, dir, name);
    volume::ReadOptions options;
    options.budget.bytes = 48 << 10;
    REQUIRE(volume::streamingLayout(path, options));
    auto small = volume::readVolumeWithinBudget(path, options);
    REQUIRE(small);
    const auto& report = small->volume.report;
    REQUIRE(report.preview);
    CHECK(report.preview->factor == 3);
    CHECK(report.preview->fullDims == full.dims());
    CHECK(report.preview->fullBytes == full.sizeBytes());
    CHECK(report.preview->budgetBytes == 48u << 10);
    CHECK(small->volume.sizeBytes() <= (12u << 10));
    REQUIRE_FALSE(report.warnings.empty());
    CHECK_THAT(report.warnings.front(), Contains("Preview at 1/3 resolution: the volume (68.1 KiB") &&
                                            Contains("is over the memory budget (48.0 KiB); isosurfaces are extracted at full resolution from the file"));
    CHECK(report.uniform == (tiltFor(name) == 0));  // tilted as the file
    CHECK(report.tiltDegrees == Approx(tiltFor(name)).margin(1e-6));

    options.budget.bytes = 1 << 30;
    REQUIRE_FALSE(volume::streamingLayout(path, options));
    auto whole = volume::readVolumeWithinBudget(path, options);
    REQUIRE(whole);
    CHECK_FALSE(whole->volume.report.preview);
    CHECK(whole->volume.dims() == full.dims());
}

TEST_CASE("readVolumeWithinBudget: a compressed file over the budget is refused naming its size and the budget", "[libvolume][preview]") {
    const std::string name = GENERATE(std::string("p.nii.gz"), std::string("p.nrrd"));  // gzip, as writeVolume writes .nrrd
    CAPTURE(name);
    test::TempDir dir;
    const auto path = written(phantomVolume(name), dir, name);
    volume::ReadOptions options;
    options.budget.bytes = 48 << 10;
    const auto result = volume::readVolumeWithinBudget(path, options);
    REQUIRE_FALSE(result);
    CHECK_THAT(result.errorText(), Contains(name) && Contains("68.1 KiB") && Contains("48.0 KiB") && Contains("cannot be opened as a preview") &&
                                       (Contains("compressed") || Contains("encoding 'gzip'")));
}

TEST_CASE("readVolumePreview: cancel stops the reading", "[libvolume][preview]") {
    test::TempDir dir;
    auto layout = volume::readRawVolumeLayout(written(phantomVolume("p.nii"), dir, "p.nii"));
    REQUIRE(layout);
    int calls = 0;
    volume::PreviewOptions options;
    options.factor = 2;
    options.progress = [&](double, const char*) { return ++calls < 3; };
    const auto preview = volume::readVolumePreview(*layout, options);
    REQUIRE_FALSE(preview);
    CHECK_THAT(preview.errorText(), Contains("cancelled"));
    CHECK(calls == 3);
}
