// A .pov file imported into a document (the raytracer.pov importer) renders the same image as the
// .pov itself, and the registered importer reports POV errors at their line.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "DocumentScene.h"
#include "DocumentSceneSupport.h"
#include "PovImport.h"
#include "PovParser.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab;
using namespace isolab::test::docscene;  // with isolab::raytracer and the plugin scene types

TEST_CASE("pov import: the imported document renders the same image as the .pov itself", "[raytracer][document][pov]") {
    const std::string pov = R"(
        camera { location <1, 2, -7> look_at <0, 0.3, 0> angle 55 }
        light_source { <5, 10, -5> color rgb <1, 1, 1> }
        light_source { <-6, 4, -3> color rgb <0.4, 0.5, 0.6> }
        plane { <0, 1, 0>, -1 pigment { color rgb <0.8, 0.8, 0.8> } finish { reflection 0.2 } }
        difference {
          sphere { <0, 0.2, 0>, 1 pigment { color rgb <1, 0.2, 0.2> } finish { phong 0.8 } }
          cylinder { <0, 0, -2>, <0, 0, 2>, 0.4 pigment { color rgb 1 } }
          rotate <0, 30, 0>
        }
        torus { 1.5, 0.2 rotate <20, 0, 0> translate <0, 0.2, 0> pigment { color rgb <0.2, 0.2, 1> } }
        cone { <-2, -1, 0>, 0.6, <-2, 0.8, 0.5>, 0 pigment { color rgb <0, 1, 0> } }
        box { <1.5, -1, -1>, <2.5, 0.2, 0> rotate <0, 15, 0> pigment { color rgb <1, 1, 0> } }
        cylinder { <2.8, -1, 1>, <2.8, 1, 1>, 0.3 open pigment { color rgb <0, 1, 1> } }
        polygon { 4, <-3, -1, 2>, <-1, -1, 2>, <-1, 1, 2>, <-3, 1, 2> pigment { color rgb <1, 0.5, 0> } }
        sphere { <-0.9, -0.5, -1.8>, 0.4 pigment { color rgb <1, 1, 1> } finish { reflection 0.6 } }
        // A transparent union shows its inner surfaces (POV-Ray's union), a merge does not.
        union { sphere { <-2.3, 1.7, -1>, 0.55 } sphere { <-1.6, 1.7, -1>, 0.55 } pigment { color rgbt <1, 0.6, 0.3, 0.6> } finish { phong 0.6 } }
        merge { sphere { <1.4, 1.7, -1>, 0.55 } sphere { <2.1, 1.7, -1>, 0.55 } pigment { color rgbt <0.3, 0.6, 1, 0.6> } finish { phong 0.6 } }
    )";
    auto direct = parseScenePov(pov, ".");
    INFO(firstError(direct.diagnostics()));
    REQUIRE(direct);
    plugin::Context context;
    auto tree = importPovText(pov, ".", "scene", context);
    INFO(firstError(tree.diagnostics()));
    REQUIRE(tree);
    for (const auto& w : context.warnings()) UNSCOPED_INFO(w.text());
    CHECK(context.warnings().empty());
    REQUIRE(plugin::checkTreeShape(*tree));
    Scene scene;
    plugin::NodeTypes types;
    for (auto& t : plugin::coreNodeTypes()) REQUIRE(types.add(t));
    for (auto& t : raytracerNodeTypes()) REQUIRE(types.add(t));
    scene.setNodeTypes(&types);
    scene.assignIds(*tree);
    REQUIRE(scene.insertTree(std::move(*tree), scene.rootId()));
    // The document saves and loads with its types (valid properties), and still renders the same.
    auto reloaded = plugin::sceneFromJson(plugin::sceneToJson(scene), "doc", &types);
    INFO(firstError(reloaded.diagnostics()));
    REQUIRE(reloaded);
    CHECK(reloaded->findByType("primitive").size() == 11);  // six spheres, two cylinders, cone, box, torus
    CHECK(reloaded->findByType("raytracer.plane").size() == 1);
    CHECK(reloaded->findByType("raytracer.polygon").size() == 1);
    CHECK(reloaded->findByType("csg").size() == 3);
    for (NodeId id : reloaded->findByType("primitive")) CHECK(reloaded->node(id).mesh);

    const int w = 80, h = 60;  // 4:3, POV-Ray's default aspect the import assumes
    RenderOptions options;
    options.width = w;
    options.height = h;
    options.threads = 2;
    RenderStats stats;
    const Image image = render(**direct, options, stats);
    auto document = renderDocument(*reloaded, request(w, h), context, {});
    INFO(firstError(document.diagnostics()));
    REQUIRE(document);
    int worst = 0, differing = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Rgb& p = image.at(x, y);
            const std::uint8_t* q = pixel(document->image, x, y);
            const int d = std::max({std::abs(linearToSrgb8(p.r) - q[0]), std::abs(linearToSrgb8(p.g) - q[1]), std::abs(linearToSrgb8(p.b) - q[2])});
            worst = std::max(worst, d);
            differing += d > 0;
        }
    CAPTURE(differing);
    CHECK(worst <= 1);
}

TEST_CASE("pov import: the registered importer reads files, and reports POV errors at their line", "[raytracer][document][pov]") {
    test::TempDir dir;
    std::ofstream(dir / "ok.pov") << "camera { location <0, 0, -5> look_at 0 }\n"
                                     "light_source { <2, 4, -3> color rgb <2, 1, 0.5> }\n"
                                     "difference { box { <-1, -1, -1>, <1, 1, 1> } sphere { 0, 1.3 } pigment { color rgb <1, 0, 0> } }\n";
    std::ofstream(dir / "bad.pov") << "camera { location <0, 0, -5> }\nsphere { 0, -1 }\n";
    const plugin::SceneImporter importer = makePovImporter();
    plugin::Context context;
    auto tree = importer.read(dir / "ok.pov", context);
    INFO(firstError(tree.diagnostics()));
    REQUIRE(tree);
    CHECK(tree->nodes[0].type == "group");
    CHECK(tree->nodes[0].name == "ok");
    int lights = 0, csg = 0, materials = 0;
    for (const plugin::Node& n : tree->nodes) {
        if (n.type == "light") {
            ++lights;
            // A colour brighter than 1 keeps its product: colour × intensity.
            CHECK(std::get<Vec3>(n.properties.at("color"))[0] == Approx(1));
            CHECK(std::get<double>(n.properties.at("intensity")) == Approx(2));
        }
        csg += n.type == "csg";
        materials += n.type == "material";
    }
    CHECK(lights == 1);
    CHECK(csg == 1);
    CHECK(materials == 1);
    auto bad = importer.read(dir / "bad.pov", context);
    REQUIRE_FALSE(bad);
    CHECK_THAT(bad.diagnostics().front().location, Catch::Contains("bad.pov:2:"));
    CHECK_THAT(bad.diagnostics().front().message, Catch::Contains("radius"));
    // What a document cannot hold is a warning at the POV statement.
    std::ofstream(dir / "lossy.pov") << "camera { location <0, 0, -5> look_at 0 }\n"
                                        "disc { 0, <0, 0, -1>, 1, 0.5 pigment { color rgb 1 } }\n";
    plugin::Context warned;
    REQUIRE(importer.read(dir / "lossy.pov", warned));
    REQUIRE(warned.warnings().size() == 1);
    CHECK_THAT(warned.warnings()[0].message, Catch::Contains("hole"));
    CHECK_THAT(warned.warnings()[0].location, Catch::Contains("lossy.pov:2:"));
    auto missing = importer.read(dir / "none.pov", context);
    REQUIRE_FALSE(missing);
    CHECK_THAT(missing.diagnostics().front().message, Catch::Contains("cannot open"));
}
