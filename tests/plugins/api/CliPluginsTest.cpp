// isolab-cli with plugins: `plugins` lists the example plugin and the failed ones as JSON; the
// example's verb, generated from its parameter table, runs with the contract's exit codes.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "isolab/plugin/Version.h"
#include "PluginTestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab;
using nlohmann::json;

TEST_CASE("isolab-cli plugins: lists the example plugin and the skipped ones with reasons", "[plugins][cli]") {
    const auto r = test::runCli({"plugins"}, ISOLAB_FIXTURE_PLUGIN_DIR);
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    CHECK(j["api_version"] == isolab::plugin::apiVersionText(isolab::plugin::kApiVersionMajor, isolab::plugin::kApiVersionMinor));
    std::map<std::string, json> plugins;
    for (const auto& p : j["plugins"]) plugins[p["name"].get<std::string>()] = p;
    REQUIRE(plugins.count("example"));
    REQUIRE(plugins.count("fixture-good"));
    const json& example = plugins["example"];
    CHECK(example["version"] == "1.0.0");
    CHECK(example["api_version"] == isolab::plugin::apiVersionText(isolab::plugin::kApiVersionMajor, isolab::plugin::kApiVersionMinor));
    CHECK(example["verbs"] == json::array({"scale-mesh"}));
    REQUIRE(example["algorithms"].size() == 1);
    CHECK(example["algorithms"][0]["id"] == "example.scale-mesh");
    const json& factor = example["algorithms"][0]["parameters"][2];
    CHECK(factor["name"] == "factor");
    CHECK(factor["type"] == "double");
    CHECK(factor["default"] == 2.0);
    CHECK(factor["exclusive_minimum"] == true);

    std::map<std::string, std::string> failed;
    for (const auto& f : j["failed"]) failed[std::filesystem::path(f["path"].get<std::string>()).stem().string()] = f["reason"];
    REQUIRE(failed.size() == 4);
    CHECK_THAT(failed["fixture_wrong_api"], Catch::Contains("built for plugin API 2.0"));
    CHECK_THAT(failed["fixture_no_entry"], Catch::Contains("no entry point"));
    CHECK_THAT(failed["fixture_throws"], Catch::Contains("fails on purpose"));
    // In the CLI, "info" is also a built-in verb the fixture may not take.
    CHECK_THAT(failed["fixture_invalid"], Catch::Contains("verb 'info' is a built-in isolab-cli verb") &&
                                              Catch::Contains("invalid default"));
    // The other verbs still work beside the failures.
    const auto help = test::runCli({"--help"}, ISOLAB_FIXTURE_PLUGIN_DIR);
    CHECK(help.status == 0);
    CHECK_THAT(help.out, Catch::Contains("scale-mesh") && Catch::Contains("fixture-add") && Catch::Contains("info"));
}

TEST_CASE("isolab-cli scale-mesh: the written mesh matches the analytic scaling", "[plugins][cli]") {
    test::TempDir dir;
    const auto input = dir / "tetra.obj";
    REQUIRE(geom::writeMesh(test::tetrahedron(), input));
    const auto output = dir / "out.ply";
    const auto r = test::runCli({"scale-mesh", input.string(), "-o", output.string(), "--factor", "3"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    CHECK(j["volume_after_mm3"].get<double>() == Approx(27.0 * 27.0).epsilon(1e-5));
    CHECK(j["vertices"] == 4);
    CHECK(j["scene_changed"] == false);
    auto mesh = geom::readMesh(output);
    REQUIRE(mesh);
    const std::array<double, 3> c{0.75, 1.5, 2.25};
    const auto original = test::tetrahedron();
    for (std::size_t i = 0; i < 4; ++i)
        for (std::size_t k = 0; k < 3; ++k) CHECK(mesh->positions[i][k] == Approx(c[k] + 3.0 * (original.positions[i][k] - c[k])).margin(1e-5));
    CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(729.0).epsilon(1e-5));
}

TEST_CASE("isolab-cli scale-mesh: --help comes from the parameter table", "[plugins][cli]") {
    const auto r = test::runCli({"scale-mesh", "--help"});
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("usage: isolab-cli scale-mesh INPUT --output PATH [--factor X] [--about centroid|bounds|origin]"));
    CHECK_THAT(r.out, Catch::Contains("range (0, 1e+06]; default 2"));
    CHECK_THAT(r.out, Catch::Contains("[--add-to-scene]"));
    CHECK(test::runCli({"help", "scale-mesh"}).out == r.out);
}

TEST_CASE("isolab-cli scale-mesh: exit 2 for bad parameters, 3 for bad input", "[plugins][cli]") {
    test::TempDir dir;
    const auto input = dir / "tetra.ply";
    REQUIRE(geom::writeMesh(test::tetrahedron(), input));
    const std::string out = (dir / "o.ply").string();
    const std::string vtk = (dir / "o.vtk").string();
    struct Case {
        std::vector<std::string> args;
        int status;
        std::string message;
    };
    const auto c = GENERATE_COPY(
        Case{{"--factor", "-2"}, 2, "parameter 'factor' -2 is outside the range (0, 1e+06]"},
        Case{{"--factor", "big"}, 2, "parameter 'factor' needs a number, not 'big'"},
        Case{{"--about", "middle"}, 2, "parameter 'about' 'middle' is not one of centroid, bounds, origin"},
        Case{{"--fator", "2"}, 2, "unknown option '--fator' for 'scale-mesh'"},
        Case{{"-o", vtk}, 2, "needs the extension .ply, .stl, .obj"});
    CAPTURE(c.args);
    std::vector<std::string> args{"scale-mesh", input.string()};
    if (c.args.front() != "-o") args.insert(args.end(), {"-o", out});
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = test::runCli(args);
    CHECK(r.status == c.status);
    CHECK_THAT(r.err, Catch::Contains(c.message));
    CHECK(r.out.empty());
    CHECK_FALSE(std::filesystem::exists(out));

    const auto missing = test::runCli({"scale-mesh", (dir / "nope.ply").string(), "-o", out});
    CHECK(missing.status == 3);
    CHECK_THAT(missing.err, Catch::StartsWith("isolab-cli: ") && Catch::Contains("nope.ply"));
    CHECK(test::runCli({"scale-mesh", input.string()}).status == 2);  // --output is required
}

TEST_CASE("isolab-cli scale-mesh --add-to-scene: the document change is saved to --scene", "[plugins][cli]") {
    test::TempDir dir;
    const auto input = dir / "tetra.ply";
    REQUIRE(geom::writeMesh(test::tetrahedron(), input));
    const auto scenePath = dir / "doc.json";
    REQUIRE(plugin::saveScene(plugin::Scene(), scenePath));
    const auto r = test::runCli({"scale-mesh", input.string(), "-o", (dir / "big.ply").string(), "--add-to-scene", "--scene",
                                 scenePath.string()});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(json::parse(r.out)["scene_changed"] == true);
    auto scene = plugin::loadScene(scenePath);
    REQUIRE(scene);
    const auto meshes = scene->findByType("mesh");
    REQUIRE(meshes.size() == 1);
    CHECK(geom::enclosedVolumeMm3(*scene->node(meshes[0]).mesh) == Approx(216.0).epsilon(1e-5));

    // An unreadable scene: exit 3 naming it, nothing written.
    const auto bad = test::runCli({"scale-mesh", input.string(), "-o", (dir / "x.ply").string(), "--scene", (dir / "none.json").string()});
    CHECK(bad.status == 3);
    CHECK_THAT(bad.err, Catch::Contains("none.json"));
}

TEST_CASE("isolab-cli fixture-add: a second plugin's verb runs beside the broken ones", "[plugins][cli]") {
    const auto r = test::runCli({"fixture-add", "--a", "1.5", "--b", "-4"}, ISOLAB_FIXTURE_PLUGIN_DIR);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(json::parse(r.out)["sum"] == -2.5);
    CHECK(test::runCli({"fixture-add", "--a", "1", "--b", "11"}, ISOLAB_FIXTURE_PLUGIN_DIR).status == 2);
}
