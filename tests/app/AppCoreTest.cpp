// The application's layers without a window: command line, display defaults, slice navigation,
// VTK adaptors.
#include <catch2/catch.hpp>

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>

#include <cmath>
#include <limits>

#include "TestSupport.h"
#include "core/CommandLine.h"
#include "core/DisplayDefaults.h"
#include "core/SliceNavigation.h"
#include "vtk/VtkAdaptors.h"

using namespace isolab;
using namespace isolab::app;

namespace {

volume::Volume makeVolume(const volume::Dims& dims, std::array<double, 3> spacing, volume::ScalarType type = volume::ScalarType::Int16) {
    auto v = volume::Volume::allocate(dims, type);
    REQUIRE(v);
    v->geometry.spacingMm = spacing;
    return std::move(*v);
}

}  // namespace

TEST_CASE("parseCommandLine: path and options in any order", "[app][cli]") {
    const auto cl = parseCommandLine({"--level", "250.5", "scan.nii.gz", "--screenshot=out.png"});
    REQUIRE(cl);
    CHECK(cl->path == "scan.nii.gz");
    CHECK(cl->screenshot == "out.png");
    REQUIRE(cl->level);
    CHECK(*cl->level == 250.5);
    CHECK_FALSE(cl->help);
    CHECK(parseCommandLine({"--level", "-300"})->level == -300);
    CHECK(parseCommandLine({"--version"})->version);
    CHECK(parseCommandLine({"-h"})->help);
}

TEST_CASE("parseCommandLine: usage errors are values with a message", "[app][cli]") {
    CHECK_FALSE(parseCommandLine({"--frobnicate"}));
    CHECK_FALSE(parseCommandLine({"--level"}));
    CHECK_THAT(parseCommandLine({"--level", "abc"}).errorText(), Catch::Contains("abc"));
    CHECK_FALSE(parseCommandLine({"a.nii", "b.nii"}));
    CHECK_FALSE(parseCommandLine({"--screenshot"}));
    CHECK_THAT(versionText(), Catch::StartsWith("isolab "));
    CHECK_THAT(usageText(), Catch::Contains("--screenshot"));
}

TEST_CASE("displayDefaults: CT gets 400/40 and a 300 HU surface", "[app][defaults]") {
    auto v = makeVolume({20, 20, 20}, {1, 1, 1});
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) { return p.x < 10 ? -1000.0 : (p.x < 15 ? 40.0 : 1000.0); });
    const auto d = displayDefaults(v);
    CHECK(d.ct);
    CHECK(d.window == 400);
    CHECK(d.level == 40);
    CHECK(d.isoLevel == 300);
    CHECK(d.stats.min == -1000);
    CHECK(d.stats.max == 1000);

    // The Modality tag decides when present.
    v.metadata["Modality"] = "MR";
    CHECK_FALSE(displayDefaults(v).ct);
    auto positive = makeVolume({8, 8, 8}, {1, 1, 1});
    test::fillFromPatient<int16_t>(positive, [](const geom::Vec3d& p) { return 100 + p.x; });
    positive.metadata["Modality"] = "CT";
    CHECK(displayDefaults(positive).ct);
    CHECK(displayDefaults(positive).isoLevel != 300);  // 300 HU is outside 100..107: fall back
}

TEST_CASE("displayDefaults: other data use the 1st-99th percentile range", "[app][defaults]") {
    auto v = makeVolume({100, 10, 10}, {1, 1, 1}, volume::ScalarType::Float32);
    // Values 0..99 along x, plus two outliers the percentiles must ignore.
    test::fillFromPatient<float>(v, [](const geom::Vec3d& p) { return p.x; });
    v.dataAs<float>()[0] = -500;  // not down to air: not taken for CT
    v.dataAs<float>()[1] = 9000;
    v.dataAs<float>()[2] = std::numeric_limits<float>::quiet_NaN();
    const auto d = displayDefaults(v);
    CHECK_FALSE(d.ct);
    CHECK(d.stats.min == -500);
    CHECK(d.stats.max == 9000);
    CHECK(d.stats.p1 == Approx(1).margin(1));
    CHECK(d.stats.p99 == Approx(98).margin(1));
    CHECK(d.window == Approx(97).margin(2));
    CHECK(d.level == Approx(49.5).margin(1));
    CHECK(d.isoLevel == Approx(d.level));
}

TEST_CASE("sliceRange: one step is one voxel along each patient axis", "[app][slices]") {
    auto v = makeVolume({96, 96, 40}, {0.6, 0.7, 2.5});
    v.geometry.originMm = {-10, -20, -30};
    const auto axial = sliceRange(v, volume::SliceAxis::Axial);
    CHECK(axial.stepMm == Approx(2.5));
    CHECK(axial.count == 40);
    CHECK(axial.minMm == Approx(-30));
    CHECK(axial.positionMm(39) == Approx(-30 + 39 * 2.5));
    CHECK(axial.indexOf(-30 + 7 * 2.5 + 0.4) == 7);
    CHECK(axial.positionMm(1000) == Approx(axial.maxMm));
    const auto coronal = sliceRange(v, volume::SliceAxis::Coronal);
    CHECK(coronal.stepMm == Approx(0.7));
    CHECK(coronal.count == 96);
    const auto sagittal = sliceRange(v, volume::SliceAxis::Sagittal);
    CHECK(sagittal.stepMm == Approx(0.6));
    CHECK(sagittal.count == 96);
    CHECK(sliceCaption(volume::SliceAxis::Axial, axial, 12) == "axial 13/40  z = 0.0 mm");
    CHECK(sliceCaption(volume::SliceAxis::Coronal, coronal, 0) == "coronal 1/96  y = -20.0 mm");
}

TEST_CASE("polyDataFromMesh: positions, normals and triangles are copied", "[app][vtk]") {
    geom::TriangleMesh mesh;
    mesh.positions = {{0, 0, 0}, {10, 0, 0}, {0, 20, 0}, {0, 0, 30}};
    mesh.normals = {{0, 0, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    const auto polyData = polyDataFromMesh(mesh);
    REQUIRE(polyData->GetNumberOfPoints() == 4);
    REQUIRE(polyData->GetNumberOfPolys() == 4);
    double p[3];
    polyData->GetPoint(2, p);
    CHECK(p[1] == 20);
    polyData->GetPoint(3, p);
    CHECK(p[2] == 30);
    auto* normals = polyData->GetPointData()->GetNormals();
    REQUIRE(normals);
    CHECK(normals->GetTuple3(1)[0] == 1);
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    auto* polys = polyData->GetPolys();
    polys->InitTraversal();
    polys->GetNextCell(n, ids);  // triangle 0
    polys->GetNextCell(n, ids);  // triangle 1
    REQUIRE(n == 3);
    CHECK(ids[0] == 0);
    CHECK(ids[1] == 1);
    CHECK(ids[2] == 3);

    mesh.normals.clear();
    CHECK(polyDataFromMesh(mesh)->GetPointData()->GetNormals() == nullptr);
}

TEST_CASE("imageDataFromSlice: the top screen row becomes the highest y", "[app][vtk]") {
    volume::SliceImage slice;
    slice.width = 3;
    slice.height = 2;
    slice.pixelSizeMm = 0.5;
    slice.values = {1, 2, 3, 4, 5, std::numeric_limits<float>::quiet_NaN()};
    const auto image = imageDataFromSlice(slice);
    int dims[3];
    image->GetDimensions(dims);
    CHECK(dims[0] == 3);
    CHECK(dims[1] == 2);
    CHECK(dims[2] == 1);
    CHECK(image->GetSpacing()[0] == 0.5);
    CHECK(image->GetSpacing()[1] == 0.5);
    CHECK(image->GetScalarComponentAsDouble(0, 1, 0, 0) == 1);  // top-left of the screen
    CHECK(image->GetScalarComponentAsDouble(2, 1, 0, 0) == 3);
    CHECK(image->GetScalarComponentAsDouble(0, 0, 0, 0) == 4);  // bottom-left
    CHECK(std::isnan(image->GetScalarComponentAsDouble(2, 0, 0, 0)));
}
