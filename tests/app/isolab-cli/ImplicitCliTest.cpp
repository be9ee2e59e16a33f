// isolab-cli implicit: the documented spec end to end (analytic truth), and bad specs rejected with
// the JSON path, exit 3 and no output file. Runs the real binary.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "RunProcess.h"
#include "TestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

using Run = test::ProcessRun;

Run cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args); }

std::filesystem::path writeSpec(const test::TempDir& dir, const std::string& name, const std::string& text) {
    const auto path = dir / name;
    std::ofstream(path) << text;
    return path;
}

}  // namespace

TEST_CASE("isolab-cli implicit: a Wyvill sphere at its analytic iso-radius", "[cli][implicit]") {
    test::TempDir dir;
    const auto spec = writeSpec(dir, "sphere.json", R"({
        "level": 0.5,
        "sources": [{"type": "point", "centre": [1, 2, 3], "radius": 10, "kernel": "wyvill"}]
    })");
    const auto out = dir / "sphere.ply";
    for (bool band : {false, true}) {
        CAPTURE(band);
        std::vector<std::string> args{"implicit", spec.string(), "-o", out.string(), "--resolution", "0.4"};
        if (band) args.push_back("--narrow-band");
        const Run r = cli(args);
        INFO(r.err);
        REQUIRE(r.status == 0);
        const json j = json::parse(r.out);
        for (const char* key : {"triangles", "vertices", "area_mm2", "volume_mm3", "watertight", "seconds"}) CHECK(j.contains(key));
        CHECK(j["watertight"] == true);
        const double truth = 4.0 / 3.0 * kPi * 125;  // r = R/2 = 5
        CHECK(j["volume_mm3"].get<double>() == Approx(truth).epsilon(0.01));
        auto mesh = geom::readMesh(out);
        REQUIRE(mesh);
        CHECK(mesh->triangleCount() == j["triangles"].get<std::size_t>());
        const auto c = geom::enclosedCentroidMm(*mesh);
        CHECK(c.x == Approx(1).margin(0.02));
        CHECK(c.z == Approx(3).margin(0.02));
    }
}

TEST_CASE("isolab-cli implicit: intersection of two distance spheres is the lens, with post-processing", "[cli][implicit]") {
    test::TempDir dir;
    const auto spec = writeSpec(dir, "lens.json", R"({
        "level": 0, "resolution": 0.25,
        "sources": [{"type": "point", "centre": [0, 0, 0], "radius": 5, "kernel": "distance"},
                    {"type": "point", "centre": [4, 0, 0], "radius": 5, "kernel": "distance", "name": "second"}],
        "combine": {"op": "intersection", "of": [0, 1]}
    })");
    const Run r = cli({"implicit", spec.string(), "--smooth", "5", "--decimate", "0.5", "--largest"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    const double lens = kPi * 4 * 4 + kPi * (4 * 5 + 4) * 36 / 12 - kPi * 16;  // pi (4R + d)(2R - d)^2 / 12 = 226.2
    CHECK(lens == Approx(kPi * 24 * 36 / 12));
    CHECK(j["volume_mm3"].get<double>() == Approx(kPi * 24 * 36 / 12).epsilon(0.02));
    CHECK(j["watertight"] == true);
    CHECK(j["manifold"] == true);
    CHECK(j["postprocess"].contains("decimate"));
}

TEST_CASE("isolab-cli implicit: blends a sphere into a volume's isosurface", "[cli][implicit]") {
    test::TempDir dir;
    auto v = volume::Volume::allocate({40, 40, 20}, volume::ScalarType::Int16);
    REQUIRE(v);
    v->geometry.spacingMm = {0.5, 0.5, 1.0};
    v->geometry.originMm = {-10, -10, -10};
    test::fillFromPatient<int16_t>(*v, [](const geom::Vec3d& p) { return test::smoothSphere(p, {0, 0, 0}, 7, 2); });
    REQUIRE(volume::writeVolume(*v, dir / "ct.nii.gz"));
    const auto spec = writeSpec(dir, "blend.json", R"({
        "level": 0, "resolution": 0.4,
        "sources": [{"type": "point", "centre": [12, 0, 0], "radius": 4, "kernel": "distance"}],
        "combine": {"op": "smooth-union", "blend": 3, "of": [0, "volume"]},
        "volume": {"path": "ct.nii.gz", "level": 500}
    })");
    const auto out = dir / "blend.stl";
    const Run r = cli({"implicit", spec.string(), "-o", out.string()});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    CHECK(j["watertight"] == true);
    CHECK(j["components"] == 1);  // the spheres are 1 mm apart: only the blend bridges them
    const double separate = 4.0 / 3.0 * kPi * (343 + 64);
    CHECK(j["volume_mm3"].get<double>() > separate);  // the bridge adds volume
    CHECK(j["volume_mm3"].get<double>() < 1.2 * separate);
    CHECK(std::filesystem::exists(out));
    // Without a blend (the default combination: union with the volume) they stay apart.
    const auto plain = writeSpec(dir, "plain.json", R"({
        "level": 0, "resolution": 0.4,
        "sources": [{"type": "point", "centre": [12, 0, 0], "radius": 4, "kernel": "distance"}],
        "volume": {"path": "ct.nii.gz", "level": 500}
    })");
    const Run u = cli({"implicit", plain.string()});
    INFO(u.err);
    REQUIRE(u.status == 0);
    const json ju = json::parse(u.out);
    CHECK(ju["components"] == 2);
    CHECK(ju["watertight"] == true);
    CHECK(ju["volume_mm3"].get<double>() == Approx(separate).epsilon(0.02));
}

TEST_CASE("isolab-cli implicit: bad specs fail with the JSON path, exit 3, and write nothing", "[cli][implicit]") {
    test::TempDir dir;
    struct Case {
        std::string spec, expected;
    };
    const Case c = GENERATE(
        Case{R"({"sources": [{"type": "point", "centre": [0,0,0], "radius": 5, "kernel": "gaussian"}]})",
             "/sources/0/kernel: unknown kernel \"gaussian\""},
        Case{R"({"sources": [{"type": "point", "centre": [0,0,0], "radius": 5, "kernel": "wyvill"},
                             {"type": "point", "centre": [0,0,0], "radius": 5, "kernel": "wyvill"},
                             {"type": "point", "centre": [0,0,0], "radius": -2, "kernel": "wyvill"}]})",
             "/sources/2/radius: must be positive"},
        Case{R"({"sources": [{"type": "point", "center": [0,0,0], "radius": 5, "kernel": "wyvill"}]})",
             "/sources/0/center: unknown key"},
        Case{R"({"level": 0.5, "colour": "red", "sources": []})", "/colour: unknown key"},
        Case{R"({"sources": [{"type": "point", "centre": [0,"x",0], "radius": 5, "kernel": "wyvill"}]})",
             "/sources/0/centre/1: must be a number, not a string"},
        Case{R"({"sources": [{"type": "point", "centre": [0,0,0], "radius": 5, "kernel": "wyvill"}],
                 "combine": {"op": "union", "of": [0, 3]}})",
             "/combine/of/1: source index 3 is out of range"},
        Case{R"({"sources": [{"type": "point", "centre": [0,0,0], "radius": 5, "kernel": "wyvill"}],
                 "combine": {"op": "smooth-union", "of": [0, 0], "blend": -1}})",
             "/combine/blend: must be positive"},
        Case{R"({"sources": [{"type": "point", "centre": [0,0,0], "radius": 5, "kernel": "wyvill"}],
                 "combine": {"op": "xor", "of": [0]}})",
             "/combine/op: unknown operator \"xor\""},
        Case{R"({"sources": [{"type": "ellipsoid", "centre": [0,0,0], "axes": [1,0,2], "kernel": "blinn"}]})",
             "/sources/0/axes/1: must be positive"},
        Case{R"({"sources": [{"type": "point", "centre": [0,0,0], "radius": 5, "kernel": "wyvill", "blobbiness": 2}]})",
             "/sources/0/blobbiness: unknown key"},
        Case{R"({"volume": {"path": "missing.nii.gz", "level": 100, "gain": 0}})", "/volume/gain: must be positive"},
        Case{R"({"level": 0, "sources": [{"type": "point", "centre": [0,0,0], "radius": 5, "kernel": "wyvill"}]})",
             "level <= 0"},
        Case{R"({"level": 2, "sources": [{"type": "point", "centre": [0,0,0], "radius": 5, "kernel": "wyvill"}]})", "empty"},
        Case{R"({"sources": [ {"type": "point",, } ]})", "not valid JSON"});
    CAPTURE(c.spec);
    const auto spec = writeSpec(dir, "bad.json", c.spec);
    const auto out = dir / "out.ply";
    const Run r = cli({"implicit", spec.string(), "-o", out.string()});
    CHECK(r.status == 3);
    CHECK_THAT(r.err, Catch::Contains(spec.string() + ": "));
    CHECK_THAT(r.err, Catch::Contains(c.expected));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(r.out.empty());
}

TEST_CASE("isolab-cli implicit: a missing spec or volume is exit 3, bad options exit 2", "[cli][implicit]") {
    test::TempDir dir;
    Run r = cli({"implicit", (dir / "nope.json").string()});
    CHECK(r.status == 3);
    CHECK_THAT(r.err, Catch::Contains("nope.json"));
    const auto spec = writeSpec(dir, "vol.json", R"({"volume": {"path": "absent.nii.gz", "level": 100}})");
    r = cli({"implicit", spec.string(), "-o", (dir / "o.ply").string()});
    CHECK(r.status == 3);
    CHECK_THAT(r.err, Catch::Contains("absent.nii.gz"));
    CHECK_FALSE(std::filesystem::exists(dir / "o.ply"));
    r = cli({"implicit", spec.string(), "--resolution", "-1"});
    CHECK(r.status == 2);
    r = cli({"implicit", spec.string(), "--decimate", "2"});
    CHECK(r.status == 2);
    r = cli({"implicit", "--help"});
    CHECK(r.status == 0);
    CHECK_THAT(r.out + r.err, Catch::Contains("docs/implicit-spec.md"));
}
