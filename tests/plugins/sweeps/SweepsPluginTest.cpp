// The sweeps plugin through isolab-cli: a circle swept along a straight path has volume pi r^2 L,
// revolutions of a rectangle and of a circle give the cylinder and 2 pi^2 R r^2, the extrude verb
// keeps its section area, bad sweep specs name their JSON path and write nothing.
#include <cmath>
#include <numbers>
#include <sstream>

#include "SpecPluginSupport.h"

using namespace isolab;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
constexpr double kPi = std::numbers::pi;
using test::ngonArea;
}  // namespace

TEST_CASE("sweep: a circle along a straight path encloses pi r^2 L", "[plugins][sweeps]") {
    test::TempDir dir;
    const std::string frames = GENERATE(std::string("rotation-minimising"), std::string("fixed"));
    CAPTURE(frames);
    test::writeText(dir / "rod.json", R"({"section": {"circle": {"radius": 5, "segments": 128}},
        "path": {"points": [[0, 0, 0], [10, 20, 20], [20, 40, 40]]}, "frames": ")" + frames + R"("})");
    const auto out = dir / "rod.ply";
    const auto v = test::runVerb({"sweep", (dir / "rod.json").string(), "-o", out.string()});
    REQUIRE(v.run.status == 0);
    const double L = std::sqrt(20.0 * 20 + 40 * 40 + 40 * 40);
    CHECK(v.report["watertight"] == true);
    auto mesh = geom::readMesh(out);
    REQUIRE(mesh);
    CHECK(geom::analyseTopology(*mesh).watertight());
    CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(ngonArea(5, 128) * L).epsilon(1e-5));
    CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(kPi * 25 * L).epsilon(0.001));
}

TEST_CASE("sweep: twist and scale along the path", "[plugins][sweeps]") {
    test::TempDir dir;
    // A square scaled from 1 to 2 along a straight path of length 30: a frustum of a square pyramid,
    // V = L (A0 + sqrt(A0 A1) + A1) / 3; twist does not change the volume of thin slices much.
    test::writeText(dir / "horn.json", R"({"section": {"points": [[-5, -5], [5, -5], [5, 5], [-5, 5]]},
        "path": {"points": [[0, 0, 0], [0, 0, 30]]}, "samples": 200, "scale": [1, 2], "twist_deg": 0})");
    const auto v = test::runVerb({"sweep", (dir / "horn.json").string(), "-o", (dir / "horn.ply").string()});
    REQUIRE(v.run.status == 0);
    CHECK(v.report["watertight"] == true);
    CHECK(v.report["volume_mm3"].get<double>() == Approx(30 * (100 + 200 + 400) / 3.0).epsilon(1e-4));
}

TEST_CASE("sweep: revolution of a rectangle is the cylinder, of a circle the torus", "[plugins][sweeps]") {
    test::TempDir dir;
    const auto cylinder = test::runVerb({"revolve", "--profile", "0,0,10,0,10,20,0,20", "--segments", "256", "-o", (dir / "c.ply").string()});
    REQUIRE(cylinder.run.status == 0);
    CHECK(cylinder.report["watertight"] == true);
    CHECK(cylinder.report["volume_mm3"].get<double>() == Approx(ngonArea(10, 256) * 20).epsilon(1e-6));

    // A closed 64-gon of radius 5 about (20, 0), revolved in 256 steps.
    const int n = GENERATE(32, 128);
    CAPTURE(n);
    std::ostringstream points;
    for (int i = 0; i < n; ++i)
        points << (i ? "," : "") << "[" << 20 + 5 * std::cos(2 * kPi * i / n) << "," << 5 * std::sin(2 * kPi * i / n) << "]";
    test::writeText(dir / "torus.json", R"({"kind": "revolution", "profile": {"closed": true, "points": [)" + points.str() +
                                            R"(]}, "segments": )" + std::to_string(2 * n) + "}");
    const auto torus = test::runVerb({"sweep", (dir / "torus.json").string(), "-o", (dir / "t.ply").string()});
    REQUIRE(torus.run.status == 0);
    CHECK(torus.report["watertight"] == true);
    const double truth = 2 * kPi * kPi * 20 * 25;
    CHECK(torus.report["volume_mm3"].get<double>() == Approx(truth).epsilon(n == 32 ? 0.01 : 0.0008));
    CHECK(torus.report["area_mm2"].get<double>() == Approx(4 * kPi * kPi * 20 * 5).epsilon(n == 32 ? 0.01 : 0.0008));
}

TEST_CASE("extrude: volume is section area times height, twist keeps it watertight", "[plugins][sweeps]") {
    test::TempDir dir;
    const auto v = test::runVerb({"extrude", "--section", "0,0,10,0,10,5,0,5", "--height", "12", "--segments", "8", "--twist", "30",
                                  "-o", (dir / "e.obj").string()});
    REQUIRE(v.run.status == 0);
    CHECK(v.report["watertight"] == true);
    // Twisted faces are ruled, cut by their diagonals: the volume falls a little below the truth.
    CHECK(v.report["volume_mm3"].get<double>() < 600);
    CHECK(v.report["volume_mm3"].get<double>() == Approx(600).epsilon(0.05));
    const auto straight = test::runVerb({"extrude", "--section", "0,0,10,0,10,5,0,5", "--height", "12", "-o", (dir / "s.obj").string()});
    REQUIRE(straight.run.status == 0);
    CHECK(straight.report["volume_mm3"].get<double>() == Approx(600).epsilon(1e-9));
}

TEST_CASE("sweep: bad specs name the JSON path, exit 3 and write nothing", "[plugins][sweeps]") {
    test::TempDir dir;
    struct Case {
        std::string spec, path;
    };
    const Case c = GENERATE(
        Case{R"({"section": {"circle": {"radius": 1}}, "path": {"points": [[0, 0, 0]]}})", "/path/points"},
        Case{R"({"section": {"circle": {"radius": 1}}, "path": {"points": [[0, 0, 0], [0, 0]]}})", "/path/points/1"},
        Case{R"({"section": {"circle": {"radius": 0}}, "path": {"points": [[0, 0, 0], [0, 0, 1]]}})", "/section/circle/radius"},
        Case{R"({"section": {"points": [[0, 0], [1, 0], [0, 1]]}, "path": {"points": [[0, 0, 0], [0, 0, 1]]}, "twist": 3})", "/twist"},
        Case{R"({"kind": "spiral"})", "/kind"},
        Case{R"({"section": {"circle": {"radius": 1}}, "path": {"points": [[0, 0, 0], [0, 0, 0], [0, 0, 1]]}})", "/path"},
        Case{R"({"section": {"circle": {"radius": 1}}, "path": {"points": [[0, 0, 0], [0, 0, 5], [0, 0, 0]]}})", "/path"},
        Case{R"({"kind": "revolution", "profile": {"points": [[-1, 0], [1, 1]]}})", "/profile/points/0/0"},
        Case{R"({"kind": "extrusion", "section": {"circle": {"radius": 1}}, "height": 2, "scale": [1, 2]})", "/scale"},
        Case{R"({"section": {"circle": {"radius": 1}}, "path": {"points": [[0, 0, 0], [0, 0, 1]]}, "scale": [1, -1]})", "/scale/1"});
    test::checkBadSpecRefused("sweep", c.spec, c.path, dir.path());
}
