// The cloth verb as a user runs it: a cloth dropped onto a scene's sphere drapes over it (never
// inside it, its centre resting on top at the sphere's radius plus the thickness, its corners
// hanging below the top), every frame is written as a sequence, and a time step too large for
// the explicit integrator is reported as a divergence with nothing written.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "RunProcess.h"
#include "SceneNodes.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

using namespace isolab;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {

test::ProcessRun cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args); }

/// A scene with one sphere of radius 200 mm at the origin.
std::filesystem::path sphereScene(const std::filesystem::path& dir) {
    plugin::Scene scene;
    REQUIRE(scene.reset({test::sceneNode(1, "group", "Scene", {}, {2}),
                         test::sceneNode(2, "primitive", "ball", {{"shape", std::string("sphere")}, {"radius", 200.0}, {"resolution", std::int64_t{32}}})},
                        1, 10));
    const auto path = dir / "ball.scene.json";
    REQUIRE(plugin::saveScene(scene, path));
    return path;
}

}  // namespace

TEST_CASE("cloth verb: a cloth dropped on a sphere drapes over it and rests on its top", "[animation][cloth][cli]") {
    test::TempDir dir;
    const auto scene = sphereScene(dir.path());
    const auto draped = dir.path() / "draped.ply", frames = dir.path() / "frames";
    const auto run = cli({"cloth", scene.string(), "--size", "800", "--particles", "21", "--frames", "49", "--fps", "24", "--substeps", "8",
                          "--thickness", "5", "--threads", "2", "-o", draped.string(), "--sequence", frames.string()});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(run.out);
    CHECK(report["particles"] == 441);
    CHECK(report["obstacles"] == 1);
    CHECK(report["frames"] == 49);
    CHECK(std::filesystem::exists(frames / "frame_0000.ply"));
    CHECK(std::filesystem::exists(frames / "frame_0048.ply"));
    auto mesh = geom::readMesh(draped);
    REQUIRE(mesh);
    REQUIRE(mesh->vertexCount() == 441);
    double closest = 1e300;
    for (const auto& p : mesh->positions) closest = std::min(closest, static_cast<double>(std::hypot(p[0], p[1], p[2])));
    CHECK(closest > 200 + 5 - 1);  // never inside the sphere and its thickness
    // The middle particle (10, 10) rests on the top, the corners hang down the sides.
    const auto& middle = mesh->positions[10 + 21 * 10];
    CHECK_THAT(middle[2], WithinAbs(205, 3));
    CHECK_THAT(middle[0], WithinAbs(0, 3));
    CHECK(mesh->positions[0][2] < 100);
    CHECK(mesh->positions[440][2] < 100);
    // The first frame is the flat cloth 100 mm over the sphere.
    auto first = geom::readMesh(frames / "frame_0000.ply");
    REQUIRE(first);
    CHECK_THAT(first->positions[0][2], WithinAbs(300, 1e-3));
}

TEST_CASE("cloth verb: a divergent step is reported and nothing is written, bad options are usage errors", "[animation][cloth][cli]") {
    test::TempDir dir;
    const auto out = dir.path() / "out.ply";
    const auto diverged = cli({"cloth", "--pin", "corners", "--integrator", "explicit", "--stiffness", "1000000", "--substeps", "1", "--fps", "24",
                               "--frames", "10", "--particles", "11", "-o", out.string()});
    CHECK(diverged.status == 3);
    CHECK_THAT(diverged.err, Contains("diverged"));
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(cli({"cloth", "--floor", "0", "--particles", "1", "-o", out.string()}).status == 2);
    CHECK(cli({"cloth", "--floor", "0", "--mass", "-1", "-o", out.string()}).status == 2);
    CHECK(cli({"cloth", "--floor", "0"}).status == 2);  // nowhere to put the result
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("cloth verb: added to the document, the bake is a mesh sequence with exactly one frame shown at any time", "[animation][cloth][cli]") {
    test::TempDir dir;
    const auto doc = sphereScene(dir.path());
    const auto frames = dir.path() / "frames";
    const auto run = cli({"cloth", "--scene", doc.string(), "--add-to-scene", "--size", "600", "--particles", "9", "--frames", "7", "--fps", "6",
                          "--sequence", frames.string()});
    INFO(run.err);
    REQUIRE(run.status == 0);
    auto scene = plugin::loadScene(doc);
    REQUIRE(scene);
    std::vector<plugin::NodeId> meshes;
    for (plugin::NodeId id : scene->nodeIds())
        if (scene->node(id).type == "mesh") meshes.push_back(id);
    REQUIRE(meshes.size() == 7);
    for (int k = 0; k < 7; ++k) {
        const double t = k / 6.0 + 0.01;
        auto at = plugin::sceneAtTime(*scene, t);
        REQUIRE(at);
        std::vector<plugin::NodeId> shown;
        for (plugin::NodeId id : meshes)
            if (plugin::shownInScene(*at, id)) shown.push_back(id);
        CAPTURE(k);
        REQUIRE(shown.size() == 1);
        // The frame shown is the sequence's frame k.
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04d.ply", k);
        auto file = geom::readMesh(frames / name);
        REQUIRE(file);
        const auto& shownMesh = *at->node(shown.front()).mesh;
        REQUIRE(shownMesh.vertexCount() == file->vertexCount());
        for (std::size_t v = 0; v < file->vertexCount(); v += 5) CHECK_THAT(shownMesh.positions[v][2], WithinAbs(file->positions[v][2], 1e-3));
    }
}
