// The primitives plugin through isolab-cli: each primitive's volume against analytic truth, the
// CSG verb's sphere minus cylinder within its stated voxel error, strict spec validation (one line
// naming the JSON path, exit 3, no output) and the scene change of --add-to-scene.
#include <cmath>
#include <numbers>

#include "SpecPluginSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
constexpr double kPi = std::numbers::pi;
}

TEST_CASE("isolab-cli plugins: primitives and sweeps load with their verbs, nothing fails", "[plugins][primitives][sweeps]") {
    const auto r = test::runCli({"plugins"});
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    std::map<std::string, json> plugins;
    for (const auto& p : j["plugins"]) plugins[p["name"].get<std::string>()] = p;
    REQUIRE(plugins.count("primitives"));
    REQUIRE(plugins.count("sweeps"));
    CHECK(plugins["primitives"]["verbs"] == json::array({"primitive", "csg"}));
    CHECK(plugins["sweeps"]["verbs"] == json::array({"sweep", "extrude", "revolve", "sweep-curves"}));
    for (const auto& f : j["failed"]) {
        const std::string stem = fs::path(f["path"].get<std::string>()).stem().string();
        CHECK(stem != "primitives");
        CHECK(stem != "sweeps");
    }
}

TEST_CASE("primitive: torus converges to 2 pi^2 R r^2 and is watertight", "[plugins][primitives]") {
    test::TempDir dir;
    const auto out = dir / "t.ply";
    const int segments = GENERATE(48, 256);
    CAPTURE(segments);
    const auto v = test::runVerb({"primitive", "--kind", "torus", "--major", "20", "--minor", "5", "--segments", std::to_string(segments),
                                  "--rings", std::to_string(segments / 2), "-o", out.string()});
    REQUIRE(v.run.status == 0);
    const double truth = 2 * kPi * kPi * 20 * 5 * 5;
    CHECK(v.report["exact_volume_mm3"].get<double>() == Approx(truth));
    CHECK(v.report["watertight"] == true);
    auto mesh = geom::readMesh(out);
    REQUIRE(mesh);
    CHECK(geom::analyseTopology(*mesh).watertight());
    const double volume = geom::enclosedVolumeMm3(*mesh);
    // Inscribed polygons: below the truth, by about (1 - sinc) of each of the two angles.
    CHECK(volume < truth);
    CHECK(volume == Approx(truth).epsilon(segments == 48 ? 0.02 : 0.0006));
    CHECK(geom::surfaceAreaMm2(*mesh) == Approx(4 * kPi * kPi * 20 * 5).epsilon(segments == 48 ? 0.02 : 0.0006));
}

TEST_CASE("primitive: box, sphere, cylinder, cone and superquadric volumes", "[plugins][primitives]") {
    test::TempDir dir;
    const auto out = dir / "p.stl";
    struct Case {
        std::vector<std::string> args;
        double truth, epsilon;
    };
    const double r = 10, h = 20;
    const Case c = GENERATE_COPY(
        Case{{"--kind", "box", "--size", "20,30,40"}, 24000.0, 1e-9},
        Case{{"--kind", "sphere", "--radius", "10", "--segments", "256", "--rings", "128"}, 4 * kPi * r * r * r / 3, 0.001},
        Case{{"--kind", "icosphere", "--radius", "10", "--level", "5"}, 4 * kPi * r * r * r / 3, 0.001},
        Case{{"--kind", "cylinder", "--radius", "10", "--height", "20", "--segments", "256"}, kPi * r * r * h, 0.0005},
        Case{{"--kind", "cone", "--radius", "10", "--top-radius", "5", "--height", "20", "--segments", "256"}, kPi * h * (100 + 50 + 25) / 3, 0.0005},
        Case{{"--kind", "superquadric", "--radii", "10,10,10", "--ns-exponent", "1", "--ew-exponent", "1", "--segments", "256", "--rings", "128"},
             4 * kPi * r * r * r / 3, 0.001});
    CAPTURE(c.args);
    std::vector<std::string> args{"primitive", "-o", out.string()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto v = test::runVerb(args);
    REQUIRE(v.run.status == 0);
    CHECK(v.report["watertight"] == true);
    CHECK(v.report["exact_volume_mm3"].get<double>() == Approx(c.truth).epsilon(1e-9));
    CHECK(v.report["volume_mm3"].get<double>() == Approx(c.truth).epsilon(c.epsilon));
    auto mesh = geom::readMesh(out);
    REQUIRE(mesh);
    CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(c.truth).epsilon(c.epsilon + 1e-6));
}

TEST_CASE("primitive: the disc is open, bad parameters exit 2, nothing to do exits 3", "[plugins][primitives]") {
    test::TempDir dir;
    const auto disc = test::runVerb({"primitive", "--kind", "disc", "--radius", "5", "-o", (dir / "d.obj").string()});
    REQUIRE(disc.run.status == 0);
    CHECK(disc.report["watertight"] == false);
    CHECK(disc.report["boundary_edges"] == 48);
    CHECK(disc.report["area_mm2"].get<double>() == Approx(48 * 25 * std::sin(2 * kPi / 48) / 2));

    const auto negative = test::runCli({"primitive", "--kind", "sphere", "--radius", "-1", "-o", (dir / "s.ply").string()});
    CHECK(negative.status == 2);
    CHECK_THAT(negative.err, Catch::Contains("radius"));
    const auto kind = test::runCli({"primitive", "--kind", "teapot", "-o", (dir / "s.ply").string()});
    CHECK(kind.status == 2);
    const auto thick = test::runCli({"primitive", "--kind", "torus", "--major", "5", "--minor", "6", "-o", (dir / "s.ply").string()});
    CHECK(thick.status == 3);
    CHECK_THAT(thick.err, Catch::Contains("minor"));
    const auto nothing = test::runCli({"primitive", "--kind", "box"});
    CHECK(nothing.status == 3);
    CHECK_FALSE(fs::exists(dir / "s.ply"));
}

TEST_CASE("primitive --add-to-scene: a primitive node with its tessellation, saved in the document", "[plugins][primitives]") {
    test::TempDir dir;
    const auto doc = dir / "doc.json";
    REQUIRE(plugin::saveScene(plugin::Scene{}, doc));
    const auto v = test::runVerb({"primitive", "--kind", "torus", "--major", "20", "--minor", "5", "--centre", "1,2,3", "--add-to-scene", "--scene", doc.string()});
    REQUIRE(v.run.status == 0);
    CHECK(v.report["scene_changed"] == true);
    const json saved = json::parse(std::ifstream(doc));
    CHECK(saved.dump().find("\"torus\"") != std::string::npos);
    CHECK(saved.dump().find("\"primitive\"") != std::string::npos);
    // The payload is in the node's coordinates (about its origin); the transform alone puts it at
    // the centre, so the mesh is not moved twice.
    const auto scene = plugin::loadScene(doc);
    REQUIRE(scene);
    const auto nodes = scene->findByType("primitive");
    REQUIRE(nodes.size() == 1);
    const plugin::Node& node = scene->node(nodes.front());
    REQUIRE(node.mesh);
    const auto box = geom::bounds(*node.mesh);
    CHECK(box.min.x == Approx(-25).margin(1e-3));
    CHECK(box.max.x == Approx(25).margin(1e-3));
    CHECK(box.min.z == Approx(-5).margin(1e-3));
    const auto& t = std::get<std::vector<double>>(*node.property("transform"));
    CHECK(t[3] == 1);
    CHECK(t[7] == 2);
    CHECK(t[11] == 3);
}

TEST_CASE("csg: sphere minus cylinder within the stated voxel error", "[plugins][primitives][csg]") {
    test::TempDir dir;
    const double R = 10, a = 4;
    test::writeText(dir / "napkin.json", R"({
      "voxel_mm": 1.0,
      "root": {"op": "difference", "children": [
        {"primitive": "sphere", "radius": 10},
        {"primitive": "cylinder", "radius": 4, "height": 30, "transform": {"translate": [0, 0, -15]}}
      ]}
    })");
    const double voxel = GENERATE(0.5, 0.25);
    CAPTURE(voxel);
    const auto out = dir / "napkin.ply";
    const auto v = test::runVerb({"csg", (dir / "napkin.json").string(), "-o", out.string(), "--voxel", std::to_string(voxel)});
    REQUIRE(v.run.status == 0);
    const double bound = v.report["error_bound_mm"].get<double>();
    CHECK(bound >= std::sqrt(3.0) / 2 * voxel);  // half a voxel diagonal, plus the leaves' chord error
    CHECK(bound <= voxel);
    CHECK(v.report["voxel_mm"].get<double>() == Approx(voxel));
    CHECK(v.report["watertight"] == true);
    CHECK(v.report["leaves"] == 2);
    // The napkin ring: V = pi L^3 / 6 with L = 2 sqrt(R^2 - a^2); its surface (sphere zone and bore)
    // is 2 pi L (R + a). Every surface point within the bound moves the volume by at most area x bound.
    const double L = 2 * std::sqrt(R * R - a * a);
    const double truth = kPi * L * L * L / 6;
    const double area = 2 * kPi * L * (R + a);
    auto mesh = geom::readMesh(out);
    REQUIRE(mesh);
    CHECK(geom::analyseTopology(*mesh).watertight());
    CHECK(std::abs(geom::enclosedVolumeMm3(*mesh) - truth) <= area * bound);
    const geom::Bounds b = geom::bounds(*mesh);
    CHECK(b.max.x == Approx(R).margin(bound));
    CHECK(b.max.z == Approx(L / 2).margin(bound));
}

TEST_CASE("csg: a mesh-file leaf, placed by a transform", "[plugins][primitives][csg]") {
    test::TempDir dir;
    REQUIRE(test::runCli({"primitive", "--kind", "box", "--size", "10,10,10", "-o", (dir / "cube.ply").string()}).status == 0);
    test::writeText(dir / "two.json", R"({"voxel_mm": 0.25, "root": {"op": "union", "children": [
        {"mesh": "cube.ply"}, {"mesh": "cube.ply", "transform": {"translate": [20, 0, 0]}}]}})");
    const auto v = test::runVerb({"csg", (dir / "two.json").string(), "-o", (dir / "two.ply").string()});
    REQUIRE(v.run.status == 0);
    CHECK(v.report["volume_mm3"].get<double>() == Approx(2000).epsilon(0.05));
}

TEST_CASE("csg: bad specs are one line naming the JSON path, exit 3, no output", "[plugins][primitives][csg]") {
    test::TempDir dir;
    struct Case {
        std::string spec, path;
    };
    const Case c = GENERATE(
        Case{R"({"root": {"primitive": "sphere", "radius": -2}})", "/root/radius"},
        Case{R"({"root": {"primitive": "sphere", "radius": 2, "colour": 3}})", "/root/colour"},
        Case{R"({"root": {"op": "union", "children": [{"primitive": "sphere", "radius": 1}, {"primitive": "box", "size": [1, 2]}]}})", "/root/children/1/size"},
        Case{R"({"root": {"op": "xor", "children": []}})", "/root/op"},
        Case{R"({"root": {"op": "union", "children": [{"primitive": "sphere", "radius": 1}]}})", "/root/children"},
        Case{R"({"root": {"primitive": "torus", "major_radius": 2, "minor_radius": 3}})", "/root/minor_radius"},
        Case{R"({"root": {"primitive": "sphere", "radius": 1, "transform": {"scale": 0}}})", "/root/transform/scale"},
        Case{R"({"root": {"primitive": "sphere", "radius": 1, "transform": {"rotate": {"axis": [0, 0, 1]}}}})", "/root/transform/rotate"},
        Case{R"({"voxel_mm": "fine", "root": {"primitive": "sphere", "radius": 1}})", "/voxel_mm"},
        Case{R"({"root": {"mesh": "missing.ply"}})", "/root/mesh"},
        Case{R"({"root": {"primitive": "sphere", "mesh": "a.ply"}})", "/root"},
        Case{R"({"root": {"sweep": {"kind": "extrusion", "section": {"circle": {"radius": 1}}, "height": 0}}})", "/root/sweep/height"},
        Case{R"({"rot": {}})", "/: missing required key \"root\""},
        Case{R"({"root": )", "not valid JSON"});
    test::checkBadSpecRefused("csg", c.spec, c.path, dir.path());
}
