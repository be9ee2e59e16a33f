// "surface" nodes in document scenes: a NURBS sphere written as a node's properties, rendered by the
// real isolab-cli render, covers the pixels of a primitive sphere of the same radius (masks equal
// but at the silhouette, shading within a grey level on average); a moved surface node renders
// where its transform puts it; a bad knot vector is refused naming the node; a surface is not a
// CSG operand.
#include <catch2/catch.hpp>

#include <cmath>

#include "DocumentScene.h"
#include "DocumentSceneSupport.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/PngFile.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;
using namespace isolab::raytracer;
using namespace isolab::test::docscene;

namespace {

using plugin::surfaceProperties;

/// The scene: one sphere of radius 10 at the origin (as @p ball's node), a camera on +z, a light.
Scene sphereScene(const std::string& type, std::map<std::string, Value> ball) {
    Scene scene;
    add(scene, type, std::move(ball));
    addCamera(scene, {0, 0, 60});
    add(scene, "light", {{"kind", std::string("point")}, {"position", Vec3{30, 40, 80}}});
    return scene;
}

geom::PngImage renderWithCli(const Scene& scene, const std::filesystem::path& dir, const std::string& name) {
    const auto doc = dir / (name + ".json");
    REQUIRE(plugin::saveScene(scene, doc));
    const auto png = dir / (name + ".png");
    const auto run = test::runProcess(ISOLAB_CLI, {"render", doc.string(), "-o", png.string(), "--width", "96", "--height", "96", "--threads", "2"},
                                      {{"ISOLAB_PLUGIN_PATH", ISOLAB_RAYTRACER_PLUGIN_DIR}});
    INFO(run.out << run.err);
    REQUIRE(run.status == 0);
    auto image = geom::readPng(png, 3);
    REQUIRE(image);
    return *image;
}

}  // namespace

TEST_CASE("document scene: a NURBS surface node renders as the primitive sphere it is", "[raytracer][document][nurbs][cli]") {
    const auto sphere = geom::nurbsSphere({0, 0, 0}, 10);
    REQUIRE(sphere);
    test::TempDir dir;
    // The camera looks down the sphere's axis: the pole (a collapsed row) is in the middle.
    const auto exact = renderWithCli(sphereScene("surface", surfaceProperties(*sphere)), dir.path(), "nurbs");
    const auto primitive = renderWithCli(sphereScene("primitive", {{"shape", std::string("sphere")}, {"radius", 10.0}}), dir.path(), "primitive");
    REQUIRE(exact.width == primitive.width);
    const auto covered = [](const geom::PngImage& im, int x, int y) {
        const std::uint8_t* p = im.at(x, y);
        return p[0] + p[1] + p[2] > 0;  // the background is black, the ambient term is not
    };
    int objectPixels = 0, maskDifferences = 0, offSilhouette = 0;
    double sumDifference = 0;
    int largest = 0, shared = 0;
    for (int y = 0; y < exact.height; ++y)
        for (int x = 0; x < exact.width; ++x) {
            const bool a = covered(exact, x, y), b = covered(primitive, x, y);
            objectPixels += b;
            if (a != b) {
                ++maskDifferences;
                // A silhouette pixel has a neighbour of the other kind in the primitive's mask.
                bool edge = false;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                        edge |= x + dx >= 0 && y + dy >= 0 && x + dx < exact.width && y + dy < exact.height && covered(primitive, x + dx, y + dy) != b;
                offSilhouette += !edge;
                continue;
            }
            if (!a) continue;
            ++shared;
            for (int c = 0; c < 3; ++c) {
                const int d = std::abs(exact.at(x, y)[c] - primitive.at(x, y)[c]);
                sumDifference += d;
                largest = std::max(largest, d);
            }
        }
    const double meanDifference = sumDifference / (3.0 * shared);
    WARN("NURBS vs primitive sphere, 96 x 96: " << objectPixels << " object pixels, " << maskDifferences << " mask differences ("
                                               << offSilhouette << " off the silhouette); shading mean |diff| " << meanDifference
                                               << " levels, largest " << largest);
    CHECK(objectPixels > 1500);
    CHECK(offSilhouette == 0);
    CHECK(maskDifferences <= 2);
    CHECK(meanDifference < 0.05);
    CHECK(largest <= 1);
}

TEST_CASE("document scene: a surface node is placed by its transform and takes its material", "[raytracer][document][nurbs]") {
    const auto sphere = geom::nurbsSphere({0, 0, 0}, 4);
    REQUIRE(sphere);
    Scene scene;
    const NodeId red = add(scene, "material", {{"diffuse", Vec3{1, 0, 0}}, {"specular", Vec3{0, 0, 0}}});
    auto props = surfaceProperties(*sphere);
    props["transform"] = rowMajor(Transform::translate({8, 0, 0}));
    props["material"] = plugin::NodeRef{red};
    add(scene, "surface", props);
    addCamera(scene, {0, 0, 60});
    plugin::Context context;
    const auto r = renderDocument(scene, request(64, 64), context, {});
    INFO(firstError(r.diagnostics()));
    REQUIRE(r);
    // x = 8 projects to the right of the centre (a right-handed camera on +z, up +y): covered there, not at the centre.
    const double half = std::tan(30 * std::numbers::pi / 360) * 60;
    const int column = static_cast<int>(std::lround(32 + 32 * 8 / half));
    CHECK(alphaAt(r->image, column, 32) == 255);
    CHECK(alphaAt(r->image, 32, 32) == 0);
    const std::uint8_t* p = pixel(r->image, column, 32);
    CHECK(p[0] > 0);
    CHECK(p[1] == 0);
    CHECK(p[2] == 0);
}

TEST_CASE("document scene: a surface with a bad knot vector is refused naming the node", "[raytracer][document][nurbs]") {
    const auto sphere = geom::nurbsSphere({0, 0, 0}, 4);
    REQUIRE(sphere);
    auto props = surfaceProperties(*sphere);
    auto knots = sphere->knotsU;
    knots[5] = knots[4] - 0.25;  // decreasing
    props["knots_u"] = knots;
    Scene scene;
    const NodeId id = add(scene, "surface", props);
    REQUIRE(scene.rename(id, "Ball"));
    addCamera(scene, {0, 0, 60});
    plugin::Context context;
    const auto r = renderDocument(scene, request(16, 16), context, {});
    REQUIRE_FALSE(r);
    CHECK_THAT(firstError(r.diagnostics()), Catch::Contains("knots_u") && Catch::Contains("surface 'Ball' (node " + std::to_string(id) + ")"));
}

TEST_CASE("document scene: a surface is not a CSG operand", "[raytracer][document][nurbs][csg]") {
    const auto sphere = geom::nurbsSphere({0, 0, 0}, 4);
    REQUIRE(sphere);
    Scene scene;
    const NodeId csg = add(scene, "csg", {{"operation", std::string("difference")}});
    add(scene, "primitive", {{"shape", std::string("box")}, {"size", Vec3{6, 6, 6}}}, csg);
    const NodeId operand = add(scene, "surface", surfaceProperties(*sphere), csg);
    addCamera(scene, {0, 0, 60});
    plugin::Context context;
    const auto r = renderDocument(scene, request(16, 16), context, {});
    REQUIRE_FALSE(r);
    CHECK_THAT(firstError(r.diagnostics()), Catch::Contains("cannot be a CSG operand") && Catch::Contains("node " + std::to_string(operand)));
}
