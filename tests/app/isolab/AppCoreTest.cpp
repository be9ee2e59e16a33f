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
#include "core/PatientInfo.h"
#include "core/SliceNavigation.h"
#include "vtk/VtkAdaptors.h"
#include "isolab/geom/Primitives.h"
#include "isolab/volume/SliceReslicer.h"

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

TEST_CASE("polyDataFromMesh: a box's crease vertices are split so every corner has its face's normal", "[app][vtk]") {
    const geom::TriangleMesh box = geom::box({.halfX = 1, .halfY = 2, .halfZ = 3, .subdivisions = 1});
    REQUIRE(box.hasCornerNormals());
    const auto polyData = polyDataFromMesh(box);
    // The mesh's 8 vertices (first, as they are) and a copy of each per face it is on: 8 + 24.
    CHECK(polyData->GetNumberOfPoints() == 8 + 24);
    REQUIRE(polyData->GetNumberOfPolys() == static_cast<vtkIdType>(box.triangleCount()));
    auto* normals = polyData->GetPointData()->GetNormals();
    REQUIRE(normals);
    auto* polys = polyData->GetPolys();
    polys->InitTraversal();
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    for (std::size_t t = 0; polys->GetNextCell(n, ids); ++t) {
        REQUIRE(n == 3);
        double a[3], b[3], c[3];
        polyData->GetPoint(ids[0], a);
        polyData->GetPoint(ids[1], b);
        polyData->GetPoint(ids[2], c);
        const Vec3d face = normalized(cross(Vec3d{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, Vec3d{c[0] - a[0], c[1] - a[1], c[2] - a[2]}));
        for (int k = 0; k < 3; ++k) {
            const double* nk = normals->GetTuple3(ids[k]);
            CHECK(dot(Vec3d{nk[0], nk[1], nk[2]}, face) == Approx(1).epsilon(1e-6));
            // Same positions as the mesh's corner.
            double p[3];
            polyData->GetPoint(ids[k], p);
            const auto& q = box.positions[box.triangles[t][static_cast<std::size_t>(k)]];
            CHECK(p[0] == q[0]);
            CHECK(p[1] == q[1]);
            CHECK(p[2] == q[2]);
        }
    }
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

TEST_CASE("dicomInfoRows: patient, study and series, hidden details leave no name, ID or birth date", "[app][privacy]") {
    LoadedData data;
    data.loaded.volume.metadata = {{"PatientName", "Doe^Jane"},      {"PatientID", "PID-4711"},
                                   {"PatientBirthDate", "19610203"}, {"PatientSex", "F"},
                                   {"StudyDescription", "Thorax for Jane Doe"}, {"StudyDate", "20240131"},
                                   {"SeriesDescription", "lung 1mm"}, {"Modality", "CT"},
                                   {"SeriesInstanceUID", "1.2.3.4"}};
    auto text = [](const std::vector<InfoRow>& rows) {
        std::string all;
        for (const auto& r : rows) all += r.group + "/" + r.field + "=" + r.value + "\n";
        return all;
    };
    const std::string shown = text(dicomInfoRows(data, false));
    CHECK_THAT(shown, Catch::Contains("Patient/Name=Doe^Jane"));
    CHECK_THAT(shown, Catch::Contains("Patient/ID=PID-4711"));
    CHECK_THAT(shown, Catch::Contains("Patient/Birth date=1961-02-03"));
    CHECK_THAT(shown, Catch::Contains("Study/Date=2024-01-31"));
    CHECK_THAT(shown, Catch::Contains("Series/Modality=CT"));
    CHECK(patientLine(data, false) == "Doe^Jane  ID PID-4711  born 1961-02-03");
    CHECK(seriesLine(data, false) == "CT  lung 1mm  2024-01-31");

    const std::string hidden = text(dicomInfoRows(data, true));
    CHECK_THAT(hidden, Catch::Contains("Patient/Name=hidden"));
    CHECK_THAT(hidden, Catch::Contains("Series/Description=lung 1mm"));
    for (const char* secret : {"Doe", "Jane", "PID-4711", "1961", "19610203"}) {
        CAPTURE(secret);
        CHECK_THAT(hidden, !Catch::Contains(secret, Catch::CaseSensitive::No));
    }
    CHECK(patientLine(data, true).empty());
    CHECK(redactPatient("/data/DOE_JANE/PID-4711 scan", data) == "/data/***_***/*** scan");
}

TEST_CASE("obliquePlane: orthonormal, the angles tip right and down towards the normal", "[app][oblique]") {
    for (auto axis : {volume::SliceAxis::Axial, volume::SliceAxis::Coronal, volume::SliceAxis::Sagittal}) {
        const auto base = obliquePlane(axis, 0, 0);
        const auto screen = volume::sliceAxisScreen(axis);
        CHECK(geom::norm(base.rightMm - screen[0]) < 1e-12);
        CHECK(geom::norm(base.downMm - screen[1]) < 1e-12);
        CHECK(geom::norm(base.normalMm - volume::sliceAxisNormal(axis)) < 1e-12);
        const auto p = obliquePlane(axis, 30, -20);
        CHECK(geom::dot(p.rightMm, p.downMm) == Approx(0).margin(1e-12));
        CHECK(geom::norm(p.rightMm) == Approx(1));
        CHECK(geom::norm(p.downMm) == Approx(1));
        CHECK(geom::dot(p.rightMm, volume::sliceAxisNormal(axis)) == Approx(std::sin(30 * M_PI / 180)));
        CHECK(geom::dot(p.downMm, volume::sliceAxisNormal(axis)) == Approx(std::sin(-20 * M_PI / 180) * std::cos(30 * M_PI / 180)));
    }
}

TEST_CASE("resliceOblique on obliquePlane: a volume of value = L mm has the analytic gradient", "[app][oblique]") {
    auto v = makeVolume({40, 40, 30}, {1.0, 1.0, 2.0}, volume::ScalarType::Float32);
    test::fillFromPatient<float>(v, [](const geom::Vec3d& p) { return static_cast<float>(p.x); });
    const geom::Vec3d centre = v.geometry.patientFromVoxel(19.5, 19.5, 14.5);
    const double a = 25, b = -35;
    const auto plane = obliquePlane(volume::SliceAxis::Sagittal, a, b);
    auto slice = volume::resliceOblique(v, centre, plane.rightMm, plane.downMm, 0.5, 21, 21);
    REQUIRE(slice);
    const double rad = M_PI / 180;
    // Sagittal: normal +L, so d value / d right = sin a, d value / d down = sin b cos a (per mm).
    const double perPixelX = 0.5 * std::sin(a * rad), perPixelY = 0.5 * std::sin(b * rad) * std::cos(a * rad);
    auto at = [&](int x, int y) { return double(slice->values[static_cast<std::size_t>(y * slice->width + x)]); };
    CHECK(at(10, 10) == Approx(centre.x).margin(1e-3));
    CHECK(at(15, 10) - at(5, 10) == Approx(10 * perPixelX).margin(1e-3));
    CHECK(at(10, 15) - at(10, 5) == Approx(10 * perPixelY).margin(1e-3));
}
