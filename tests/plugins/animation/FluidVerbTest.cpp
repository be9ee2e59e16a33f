// The fluid verb as a user runs it: a dam break in a tank, its surface each frame from the
// isosurface engine, closed and holding the liquid's volume, the front reaching the far wall; a
// sphere in the scene is an obstacle the liquid stays out of; bad options fail writing nothing;
// the thread count changes nothing.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "RunProcess.h"
#include "SceneNodes.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;
using Catch::Matchers::WithinRel;

namespace {
test::ProcessRun cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args); }
}  // namespace

TEST_CASE("fluid verb: a dam break keeps its volume, its front reaches the far wall, and a sphere stays dry inside", "[animation][fluid][cli]") {
    test::TempDir dir;
    const auto frames = dir.path() / "frames";
    const auto run = cli({"fluid", "--tank", "400,200,300", "--cell", "20", "--liquid", "160,200,200", "--frames", "13", "--fps", "12", "--sequence", frames.string()});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(run.out);
    CHECK(report["frames"] == 13);
    CHECK(report["particles"] == 8 * 10 * 10 * 8);  // 2 x 2 x 2 per cell of the 8 x 10 x 10 cell column
    // The surface of the column encloses its volume (the splat rounds the corners), and the
    // liquid keeps it as it falls and spreads.
    const double column = 160.0 * 200 * 200;
    CHECK_THAT(report["volume_first_mm3"].get<double>(), WithinRel(column, 0.1));
    CHECK_THAT(report["volume_last_mm3"].get<double>(), WithinRel(report["volume_first_mm3"].get<double>(), 0.1));
    // Half a second in, the front has crossed the tank to the far wall (x = 400).
    auto half = geom::readMesh(frames / "frame_0006.ply");
    REQUIRE(half);
    double farthest = 0, highest0 = 0;
    for (const auto& p : half->positions) farthest = std::max(farthest, static_cast<double>(p[0]));
    CHECK(farthest > 360);
    auto first = geom::readMesh(frames / "frame_0000.ply");
    REQUIRE(first);
    for (const auto& p : first->positions) highest0 = std::max(highest0, static_cast<double>(p[2]));
    CHECK(highest0 > 180);  // the column stands 200 mm high at the start
    CHECK(geom::enclosedVolumeMm3(*half) > 0.9 * column);

    // A sphere of radius 60 on the floor in the liquid's path: an obstacle the surface wraps round.
    plugin::Scene scene;
    REQUIRE(scene.reset({test::sceneNode(1, "group", "Scene", {}, {2}),
                         test::sceneNode(2, "primitive", "rock", {{"shape", std::string("sphere")}, {"radius", 60.0},
                                                                  {"transform", plugin::transformValue(geom::Transform::translate({280, 100, 0}))}})},
                        1, 10));
    const auto scenePath = dir.path() / "rock.scene.json";
    REQUIRE(plugin::saveScene(scene, scenePath));
    const auto last = dir.path() / "last.ply";
    const auto around = cli({"fluid", scenePath.string(), "--tank", "400,200,300", "--cell", "20", "--liquid", "160,200,200", "--frames", "9", "--fps", "12",
                             "-o", last.string()});
    INFO(around.err);
    REQUIRE(around.status == 0);
    CHECK(nlohmann::json::parse(around.out)["obstacle_cells"].get<int>() > 10);
    auto wet = geom::readMesh(last);
    REQUIRE(wet);
    for (const auto& p : wet->positions) CHECK(std::hypot(p[0] - 280.0, p[1] - 100.0, p[2]) > 60 - 2 * 20);  // never deeper than the splat's reach
}

TEST_CASE("fluid verb: bad tanks and liquids fail with a message and write nothing", "[animation][fluid][cli]") {
    test::TempDir dir;
    const auto out = dir.path() / "out.ply";
    CHECK(cli({"fluid", "--tank", "400,200,300", "--cell", "500", "-o", out.string()}).status == 2);          // fewer than 2 cells: a bad --cell
    CHECK(cli({"fluid", "--tank", "400,200,300", "--cell", "20", "--max-memory", "1K", "-o", out.string()}).status == 3);  // over the budget
    CHECK(cli({"fluid", "--tank", "400,200,300", "--cell", "20"}).status == 2);                                 // nowhere to write
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("fluid verb: 1 and 2 threads write the same surface, byte for byte", "[animation][fluid][cli]") {
    test::TempDir dir;
    std::string bytes[2];
    for (int t = 1; t <= 2; ++t) {
        const auto out = dir.path() / ("threads" + std::to_string(t) + ".ply");
        const auto run = cli({"fluid", "--tank", "300,150,200", "--cell", "20", "--liquid", "120,150,150", "--frames", "5", "--fps", "12", "--threads",
                              std::to_string(t), "-o", out.string()});
        INFO(run.err);
        REQUIRE(run.status == 0);
        std::ifstream in(out, std::ios::binary);
        bytes[t - 1].assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    CHECK(bytes[0].size() > 1000);
    CHECK(bytes[0] == bytes[1]);
}
