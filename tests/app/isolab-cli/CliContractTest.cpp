// The headless contract of isolab-cli (DESIGN.md): exit codes 0/2/3, one-line errors naming the
// file, JSON keys on stdout. Runs the real binary.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "RunProcess.h"
#include "TestSupport.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using nlohmann::json;

namespace {

using Run = test::ProcessRun;

Run cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args); }

std::filesystem::path writeSphere(const test::TempDir& dir, const std::string& name) {
    auto v = volume::Volume::allocate({40, 40, 16}, volume::ScalarType::Int16);
    REQUIRE(v);
    v->geometry.spacingMm = {0.6, 0.7, 2.5};
    v->geometry.originMm = {-12, -14, -20};
    test::fillFromPatient<int16_t>(*v, [](const geom::Vec3d& p) { return test::smoothSphere(p, {0, 0, 0}, 9, 3.75); });
    const auto path = dir / name;
    REQUIRE(volume::writeVolume(*v, path));
    return path;
}

int lineCount(const std::string& s) {
    int lines = 0;
    for (char c : s) lines += c == '\n' ? 1 : 0;
    return lines;
}

}  // namespace

TEST_CASE("isolab-cli: info prints the contract's JSON keys", "[cli]") {
    test::TempDir dir;
    const auto path = writeSphere(dir, "sphere.nii.gz");
    const Run r = cli({"info", path.string()});
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    for (const char* key : {"format", "dims", "spacing", "origin", "direction", "scalar_type", "range", "geometry", "warnings"})
        CHECK(j.contains(key));
    CHECK(j["format"] == "nifti");
    CHECK(j["dims"] == json::array({40, 40, 16}));
    CHECK(j["spacing"][2].get<double>() == Approx(2.5));
    CHECK(j["scalar_type"] == "int16");
    CHECK(j["geometry"]["uniform"] == true);
    CHECK(j["geometry"]["tilt_degrees"].get<double>() == Approx(0).margin(1e-6));
    CHECK(j["geometry"]["gaps"].empty());
}

TEST_CASE("isolab-cli: iso writes a watertight mesh and reports it", "[cli]") {
    test::TempDir dir;
    const auto path = writeSphere(dir, "sphere.nrrd");
    for (const char* ext : {".ply", ".stl", ".obj"}) {
        CAPTURE(ext);
        const auto out = dir / (std::string("mesh") + ext);
        const Run r = cli({"iso", path.string(), "--level", "500", "-o", out.string(), "--threads", "2"});
        REQUIRE(r.status == 0);
        const json j = json::parse(r.out);
        for (const char* key : {"triangles", "vertices", "area_mm2", "volume_mm3", "watertight", "seconds"}) CHECK(j.contains(key));
        for (const char* key : {"load", "extract", "write"}) CHECK(j["seconds"].contains(key));
        CHECK(j["watertight"] == true);
        CHECK(j["volume_mm3"].get<double>() == Approx(4.0 / 3.0 * geom::kPi * 9 * 9 * 9).epsilon(0.02));
        CHECK(std::filesystem::file_size(out) > 1000);
    }
}

TEST_CASE("isolab-cli: usage errors exit 2", "[cli]") {
    CHECK(cli({}).status == 2);
    CHECK(cli({"frobnicate"}).status == 2);
    CHECK(cli({"info"}).status == 2);
    CHECK(cli({"iso", "x.nii"}).status == 2);  // --level is required
    CHECK(cli({"iso", "x.nii", "--level", "abc"}).status == 2);
    CHECK(cli({"iso", "x.nii", "--level", "1", "--bogus"}).status == 2);
    CHECK(cli({"iso", "x.nii", "--level", "1", "-o", "out.xyz"}).status == 2);
    CHECK(cli({"info", "x.nii", "--max-memory", "lots"}).status == 2);
    for (const char* verb : {"info", "iso", "slice"}) {
        const Run help = cli({verb, "--help"});
        CHECK(help.status == 0);
        CHECK_THAT(help.out, Catch::Contains(std::string("usage: isolab-cli ") + verb));
    }
    CHECK(cli({"--help"}).status == 0);
    CHECK(cli({"--version"}).status == 0);
}

TEST_CASE("isolab-cli: bad input exits 3 with one line naming the file", "[cli]") {
    test::TempDir dir;
    test::writeBytes(dir / "empty.nii", "");
    test::writeBytes(dir / "random.nii.gz", test::randomBytes(5000, 3));
    test::writeBytes(dir / "random.nrrd", test::randomBytes(5000, 4));
    test::writeBytes(dir / "random.mha", test::randomBytes(5000, 5));
    std::filesystem::create_directory(dir / "no-images");
    test::writeBytes(dir / "no-images" / "notes.txt", "hello");
    for (const char* name : {"empty.nii", "random.nii.gz", "random.nrrd", "random.mha", "missing.nii", "no-images"}) {
        CAPTURE(name);
        const auto path = (dir / name).string();
        const Run r = cli({"info", path});
        CHECK(r.status == 3);
        CHECK(lineCount(r.err) == 1);
        CHECK_THAT(r.err, Catch::Contains(name));
        CHECK(r.out.empty());
    }
    // Budget: a sphere volume under a 1 KiB budget.
    const auto sphere = writeSphere(dir, "sphere.mha");
    const Run budget = cli({"info", sphere.string(), "--max-memory", "1K"});
    CHECK(budget.status == 3);
    CHECK_THAT(budget.err, Catch::Contains("budget"));
    // A level outside the data: no file is left behind.
    const auto out = dir / "never.ply";
    const Run level = cli({"iso", sphere.string(), "--level", "5000", "-o", out.string()});
    CHECK(level.status == 3);
    CHECK_THAT(level.err, Catch::Contains("outside the data range"));
    CHECK_FALSE(std::filesystem::exists(out));
}
