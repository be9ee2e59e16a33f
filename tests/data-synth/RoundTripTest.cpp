// data-synth: phantoms written by libvolume read back with the same geometry and values.
#include <catch2/catch.hpp>

#include <filesystem>

#include <unistd.h>

#include "isolab/synth/Phantom.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using namespace isolab::synth;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("isolab-synth-test-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir / name;
}

void checkSame(const volume::Volume& a, const volume::Volume& b) {
    REQUIRE(a.dims() == b.dims());
    const auto& d = a.dims();
    for (int64_t k : {int64_t(0), d[2] / 2, d[2] - 1})
        for (int64_t j : {int64_t(0), d[1] - 1})
            for (int64_t i : {int64_t(0), d[0] - 1}) {
                CAPTURE(i, j, k);
                const Vec3d pa = a.geometry.patientFromVoxel(double(i), double(j), double(k));
                const Vec3d pb = b.geometry.patientFromVoxel(double(i), double(j), double(k));
                CHECK(norm(pa - pb) < 1e-3);
            }
    int64_t differ = 0;
    for (int64_t k = 0; k < d[2]; ++k)
        for (int64_t j = 0; j < d[1]; j += 3)
            for (int64_t i = 0; i < d[0]; i += 3)
                if (a.value(i, j, k) != b.value(i, j, k)) ++differ;
    CHECK(differ == 0);
}

}  // namespace

TEST_CASE("round trip: NIfTI and NRRD keep an anisotropic phantom", "[synth][io]") {
    PhantomOptions o;
    o.dims = {40, 36, 20};
    o.spacingMm = {0.6, 0.7, 2.5};
    o.centreMm = {10, -20, 30};
    auto p = sphere(o);
    REQUIRE(p);
    for (const char* name : {"rt.nii.gz", "rt.nrrd", "rt.mha"}) {
        CAPTURE(name);
        const fs::path path = scratch(name);
        REQUIRE(volume::writeVolume(p->volume, path));
        auto back = volume::readVolume(path);
        REQUIRE(back);
        checkSame(p->volume, back->volume);
        fs::remove(path);
    }
}

TEST_CASE("round trip: a tilted, gapped DICOM series keeps its slice positions", "[synth][io][dicom]") {
    PhantomOptions o;
    o.dims = {48, 40, 24};
    o.spacingMm = {0.8, 0.9, 2.0};
    o.tiltDegrees = 15;
    o.missingSlices = {7, 8, 15};
    auto s = sphere(o);
    REQUIRE(s);
    const fs::path folder = scratch("series");
    fs::remove_all(folder);
    REQUIRE(volume::writeDicomSeries(s->volume, folder));
    auto back = volume::readVolume(folder);
    REQUIRE(back);
    checkSame(s->volume, back->volume);
    CHECK(back->volume.report.tiltDegrees == Approx(15).margin(0.01));
    CHECK(back->volume.report.gaps.size() == 2);
    fs::remove_all(folder);
}

TEST_CASE("round trip: a CT torso as DICOM with rescale intercept -1024 keeps its HU", "[synth][io][dicom]") {
    PhantomOptions o = defaultOptions("ct-torso");
    o.dims = {64, 64, 40};
    o.spacingMm = {6, 6, 8};
    auto p = ctTorso(o);
    REQUIRE(p);
    const fs::path folder = scratch("torso");
    fs::remove_all(folder);
    volume::DicomWriteOptions dicom;
    dicom.rescaleIntercept = -1024;
    REQUIRE(volume::writeDicomSeries(p->volume, folder, dicom));
    auto back = volume::readVolume(folder);
    REQUIRE(back);
    checkSame(p->volume, back->volume);
    CHECK(back->volume.range()[0] == -1000);
    fs::remove_all(folder);
}
