// The radiosity verb as a user runs it (isolab-cli with the real plugin): the Cornell box scene
// baked into a coloured PLY and rendered by final gather; the document scene read as surfaces
// (primitives without payloads, lights, materials); and bad input: a clear message, exit status
// 3, nothing written.
#include <catch2/catch.hpp>

#include <fstream>

#include <nlohmann/json.hpp>

#include "PluginTestSupport.h"
#include "PngImage.h"
#include "RadiosityModel.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab;
namespace fs = std::filesystem;

namespace {

const fs::path kCornell = fs::path(ISOLAB_SOURCE_DIR) / "data-synth/scenes/cornell-box.scene.json";

plugin::NodeId add(plugin::Scene& scene, plugin::NodeTree tree, plugin::NodeId parent = plugin::kNoNode) {
    scene.assignIds(tree);
    const plugin::NodeId id = tree.nodes.front().id;
    REQUIRE(scene.insertTree(std::move(tree), parent == plugin::kNoNode ? scene.rootId() : parent));
    return id;
}

}  // namespace

TEST_CASE("radiosity: the Cornell box baked into a coloured PLY and rendered by final gather", "[radiosity][cli]") {
    test::TempDir dir;
    const auto ply = dir / "box.ply", png = dir / "box.png";
    const auto run = test::runCli({"radiosity", kCornell.string(), "--solver", "gauss-seidel", "--element-size", "150", "-o", ply.string(),
                                   "--image", png.string(), "--width", "40", "--height", "30", "--gather-rays", "4"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(run.out);
    CHECK(report["solver"] == "gauss-seidel");
    CHECK(report["surfaces"] == 8);
    CHECK(report["converged"] == true);
    CHECK(report["residual"].get<double>() <= 0.01);
    CHECK(report["elements"].get<int>() > 100);
    CHECK(report["surface_radiosity"].size() == 8);
    CHECK(report["seconds"].contains("solve"));
    auto mesh = geom::readMesh(ply);
    REQUIRE(mesh);
    CHECK(mesh->triangleCount() == report["elements"].get<std::size_t>());
    REQUIRE(mesh->colours.size() == mesh->vertexCount());
    test::PngImage image;
    std::string error;
    REQUIRE(test::readPngImage(png, image, error));
    CHECK(image.width == 40);
    CHECK(image.height == 30);
}

TEST_CASE("radiosity: primitives without payloads, point lights and materials are read from the document", "[radiosity][scene]") {
    plugin::Scene scene;
    const plugin::NodeId white = add(scene, plugin::singleNode("material", "white", {{"diffuse", plugin::Vec3{0.5, 0.5, 0.5}}}));
    add(scene, plugin::singleNode("primitive", "ball", {{"shape", std::string("sphere")}, {"radius", 10.0}, {"resolution", 16.0},
                                                        {"material", plugin::NodeRef{white}}}));
    add(scene, plugin::singleNode("light", "lamp", {{"position", plugin::Vec3{0, 0, 100}}, {"intensity", 2.0}}));
    add(scene, plugin::singleNode("curve", "path", {{"points", std::vector<double>{0, 0, 0, 1, 1, 1}}}));
    plugin::Context context;
    auto model = radiosity::modelFromScene(scene, {.maxElementSize = 0}, context);
    INFO(model.errorText());
    REQUIRE(model);
    REQUIRE(model->surfaces.size() == 1);
    CHECK(model->surfaces[0].name == "ball");
    CHECK(model->surfaces[0].reflectance.r == 0.5);
    CHECK(model->size() == 16 * 8 * 2 - 2 * 16);  // a UV sphere: quads, and triangles at the poles
    REQUIRE(model->sources.size() == 1);
    CHECK(model->sources[0].irradiance.r == 2.0);
    CHECK(model->sources[0].position.z == 100);
    CHECK(context.warnings().empty());
}

TEST_CASE("radiosity: bad input gives a clear message, exit status 3 and no file", "[radiosity][cli][bad-input]") {
    test::TempDir dir;
    const auto out = dir / "out.ply";
    const auto expectFailure = [&](const std::vector<std::string>& args, const std::string& message) {
        const auto run = test::runCli(args);
        INFO(run.err);
        CHECK(run.status == 3);
        CHECK_THAT(run.err, Catch::Contains(message));
        CHECK_FALSE(fs::exists(out));
    };
    // A scene of its own: one inward box, one material.
    const auto write = [&](double diffuse, double emission, bool camera) {
        plugin::Scene scene;
        const plugin::NodeId m = add(scene, plugin::singleNode("material", "paint", {{"diffuse", plugin::Vec3{diffuse, diffuse, diffuse}},
                                                                                   {"emission", plugin::Vec3{emission, emission, emission}}}));
        add(scene, plugin::singleNode("primitive", "room", {{"shape", std::string("box")}, {"size", plugin::Vec3{100, 100, 100}},
                                                            {"material", plugin::NodeRef{m}}}));
        if (camera) add(scene, plugin::singleNode("camera", "eye", {{"position", plugin::Vec3{0, 0, 500}}}));
        const auto file = dir / "scene.json";
        REQUIRE(plugin::saveScene(scene, file));
        return file.string();
    };
    expectFailure({"radiosity", write(1.0, 0.5, false), "-o", out.string()}, "outside [0, 1)");
    expectFailure({"radiosity", write(0.5, 0.0, false), "-o", out.string()}, "nothing emits light");
    expectFailure({"radiosity", write(0.5, 0.5, false), "-o", out.string(), "--image", (dir / "i.png").string()}, "no camera");
    expectFailure({"radiosity", write(0.5, 0.5, false), "-o", out.string(), "--element-size", "0.01", "--max-memory", "64M"}, "budget");
    expectFailure({"radiosity", (dir / "missing.json").string(), "-o", out.string()}, "missing.json");
    {
        plugin::Scene empty;
        add(empty, plugin::singleNode("camera", "eye", {}));
        REQUIRE(plugin::saveScene(empty, dir / "empty.json"));
    }
    expectFailure({"radiosity", (dir / "empty.json").string(), "-o", out.string()}, "no visible surface");
    std::ofstream(dir / "broken.json") << "{\"format\": \"isolab-scene\", \"version\": 1, \"nodes\": [";
    expectFailure({"radiosity", (dir / "broken.json").string(), "-o", out.string()}, "broken.json");
    // Usage errors: exit status 2.
    const auto usage = test::runCli({"radiosity", kCornell.string(), "--solver", "magic"});
    CHECK(usage.status == 2);
}

TEST_CASE("radiosity: --substructure warns where it does not apply", "[radiosity][cli]") {
    test::TempDir dir;
    const auto hierarchical = test::runCli({"radiosity", kCornell.string(), "--substructure", "--element-size", "200", "-o", (dir / "h.ply").string()});
    INFO(hierarchical.err);
    CHECK(hierarchical.status == 0);
    CHECK_THAT(hierarchical.err, Catch::Contains("applies to the progressive solver only") && Catch::Contains("hierarchical"));
    const auto hemicube = test::runCli({"radiosity", kCornell.string(), "--solver", "progressive", "--substructure", "--form-factors", "hemicube",
                                        "--element-size", "200", "-o", (dir / "p.ply").string()});
    INFO(hemicube.err);
    CHECK(hemicube.status == 0);
    CHECK_THAT(hemicube.err, Catch::Contains("the hemicube is not used"));
    CHECK(fs::exists(dir / "p.ply"));
}
