// The document scene (plugin::Scene) rendered by the ray tracer: primitive nodes trace where the
// primitives plugin's tessellation lies, the analytic silhouette of a sphere, a CSG difference,
// material mapping, the raytracer.whitted SceneRenderer from the real plugin's registry (tiles,
// cancel), clear failures for bad documents (a .pov imported into a document: PovDocumentTest.cpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "DocumentScene.h"
#include "DocumentSceneSupport.h"
#include "MeshShape.h"
#include "PovImport.h"
#include "PovParser.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab;
using namespace isolab::raytracer;
using plugin::Node;
using plugin::NodeId;
using plugin::NodeRef;
using plugin::Scene;
using plugin::Value;
using plugin::Vec3;
using namespace isolab::test::docscene;

TEST_CASE("document scene: primitive nodes trace where the primitives plugin's tessellation lies", "[raytracer][document]") {
    struct Kind {
        std::vector<std::string> args;
        double tolerance;  ///< the tessellation's chord error, with room
    };
    const std::vector<Kind> kinds = {
        {{"--kind", "sphere", "--radius", "10"}, 0.05},
        {{"--kind", "cylinder", "--radius", "5", "--height", "20"}, 0.03},
        {{"--kind", "cylinder", "--radius", "5", "--height", "20", "--no-caps"}, 0.03},
        {{"--kind", "cone", "--radius", "6", "--height", "15"}, 0.03},
        {{"--kind", "box", "--size", "10,20,30"}, 1e-4},
        {{"--kind", "torus", "--major", "20", "--minor", "5"}, 0.12},
        {{"--kind", "disc", "--radius", "8"}, 0.02},
        {{"--kind", "superquadric", "--radii", "10,8,6", "--ns-exponent", "0.5", "--ew-exponent", "1.5"}, 0.35},
    };
    for (const Kind& kind : kinds) {
        CAPTURE(kind.args);
        test::TempDir dir;
        const auto doc = dir / "doc.json";
        REQUIRE(plugin::saveScene(Scene{}, doc));
        std::vector<std::string> args = {"primitive", "--add-to-scene", "--scene", doc.string()};
        args.insert(args.end(), kind.args.begin(), kind.args.end());
        const auto run = test::runProcess(ISOLAB_CLI, args, {{"ISOLAB_PLUGIN_PATH", ISOLAB_RAYTRACER_PLUGIN_DIR}});
        INFO(run.out << run.err);
        REQUIRE(run.status == 0);
        auto loaded = plugin::loadScene(doc);
        REQUIRE(loaded);
        Scene& scene = *loaded;
        const auto primitives = scene.findByType("primitive");
        REQUIRE(primitives.size() == 1);
        const NodeId id = primitives[0];
        const auto mesh = scene.node(id).mesh;
        REQUIRE(mesh);
        REQUIRE(mesh->triangleCount() > 0);
        // Place it under a group, both with transforms, so the composition is exercised too.
        const Transform parent = Transform::translate({5, -3, 2}) * Transform::rotateY(0.4);
        const Transform local = Transform::translate({1, 2, 3}) * Transform::rotateX(0.7) * Transform::scale(1.2, 0.9, 1.1);
        const NodeId group = add(scene, "group", {{"transform", rowMajor(parent)}});
        REQUIRE(scene.move(id, group));
        REQUIRE(scene.setProperty(id, "transform", Value(rowMajor(local))));
        plugin::Context context;
        auto built = buildDocumentScene(scene, context);
        INFO(firstError(built.diagnostics()));
        REQUIRE(built);
        const Transform world = parent * local;
        Aabb box;
        for (const auto& p : mesh->positions) box.extend(world(Point3{p[0], p[1], p[2]}));
        const Point3 centre = box.centre();
        const double radius = 0.5 * length(box.max - box.min);
        int hits = 0, checked = 0;
        std::uint64_t seed = 12345;
        const auto uniform = [&seed] {
            seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
            return static_cast<double>(seed >> 11) * 0x1.0p-53;
        };
        for (int i = 0; i < 150; ++i) {
            const double z = 2 * uniform() - 1, phi = 2 * std::numbers::pi * uniform(), s = std::sqrt(1 - z * z);
            const Point3 from = centre + Vector3{s * std::cos(phi), s * std::sin(phi), z} * (3 * radius);
            const Point3 to = centre + Vector3{uniform() - 0.5, uniform() - 0.5, uniform() - 0.5} * (0.6 * radius);
            const auto hit = built->scene->intersect(Ray{from, to - from}, 0);
            ++checked;
            if (!hit) continue;
            ++hits;
            const Point3 p = Ray{from, to - from}.at(hit->t);
            CHECK(distanceToMesh(p, *mesh, world) <= kind.tolerance * 1.2);
        }
        CHECK(hits > checked / 4);
    }
}

TEST_CASE("document scene: a lit sphere primitive covers exactly its projected disc", "[raytracer][document]") {
    Scene scene;
    const double r = 10, distance = 100, fov = 30;
    add(scene, "primitive", {{"shape", std::string("sphere")}, {"radius", r}});
    add(scene, "light", {{"kind", std::string("point")}, {"position", Vec3{50, 50, 100}}});
    // A small marker sphere up and to the right: right-handed, +y up at the top, +x on the right.
    add(scene, "primitive", {{"shape", std::string("sphere")}, {"radius", 1.0}, {"transform", rowMajor(Transform::translate({20, 14, 0}))}});
    addCamera(scene, {0, 0, distance}, fov);
    const int w = 96, h = 72;
    plugin::Context context;
    auto done = renderDocument(scene, request(w, h), context, {});
    INFO(firstError(done.diagnostics()));
    REQUIRE(done);
    const auto& image = done->image;
    REQUIRE(image.width == w);
    REQUIRE(image.rgba.size() == static_cast<std::size_t>(w * h * 4));
    const double silhouette = std::asin(r / distance);  // the angular radius of the disc
    int inside = 0, outside = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double angle = std::acos(std::clamp(-pixelDirection(distance, fov, w, h, x + 0.5, y + 0.5).z, -1.0, 1.0));
            if (std::abs(angle - silhouette) < 1e-3) continue;  // on the edge
            if (x > w * 3 / 4 && y < h / 3) continue;          // the marker's corner
            if (angle < silhouette) {
                CHECK(alphaAt(image, x, y) == 255);
                CHECK(int(pixel(image, x, y)[0]) > 0);
                ++inside;
            } else {
                CHECK(alphaAt(image, x, y) == 0);
                CHECK(int(pixel(image, x, y)[0]) == 0);
                ++outside;
            }
        }
    CHECK(inside > 300);
    CHECK(outside > 3000);
    // The marker at (20, 14, 0) projects to the upper right.
    int marker = 0;
    for (int y = 0; y < h / 3; ++y)
        for (int x = w * 3 / 4; x < w; ++x) marker += alphaAt(image, x, y) == 255;
    CHECK(marker > 0);
    int mirrored = 0;
    for (int y = 0; y < h / 3; ++y)
        for (int x = 0; x < w / 4; ++x) mirrored += alphaAt(image, x, y) == 255;
    CHECK(mirrored == 0);
}

TEST_CASE("document scene: a CSG difference node removes its second operand", "[raytracer][document][csg]") {
    Scene scene;
    // Sphere minus the slab y > 0: seen from +z, the lower half disc.
    const NodeId csg = add(scene, "csg", {{"operation", std::string("difference")}});
    add(scene, "primitive", {{"shape", std::string("sphere")}, {"radius", 10.0}}, csg);
    add(scene, "primitive", {{"shape", std::string("box")}, {"size", Vec3{40, 20, 40}}, {"transform", rowMajor(Transform::translate({0, 10, 0}))}}, csg);
    addCamera(scene, {0, 0, 100});
    const int w = 64, h = 64;
    plugin::Context context;
    auto done = renderDocument(scene, request(w, h), context, {});
    INFO(firstError(done.diagnostics()));
    REQUIRE(done);
    const double silhouette = std::asin(10.0 / 100);
    int kept = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Vector3 d = pixelDirection(100, 30, w, h, x + 0.5, y + 0.5);
            const double angle = std::acos(-d.z);
            if (std::abs(angle - silhouette) < 1e-3 || std::abs(d.y) < 2e-3) continue;
            const bool expected = angle < silhouette && d.y < 0;
            CHECK(alphaAt(done->image, x, y) == (expected ? 255 : 0));
            kept += expected;
        }
    CHECK(kept > 100);
    // The operands are drawn only through the CSG, hidden or not.
    REQUIRE(scene.setProperty(scene.node(csg).children[1], "visible", Value(false)));
    auto again = renderDocument(scene, request(w, h), context, {});
    REQUIRE(again);
    CHECK(again->image.rgba == done->image.rgba);
}

TEST_CASE("document scene: materials map onto the Phong terms, the nearest ancestor's when a node has none", "[raytracer][document][material]") {
    Scene scene;
    const NodeId red = add(scene, "material", {{"diffuse", Vec3{0.8, 0.2, 0.4}}, {"specular", Vec3{0.3, 0.3, 0.3}}});
    const NodeId blue = add(scene, "material", {{"diffuse", Vec3{0.1, 0.2, 0.9}}});
    const NodeId group = add(scene, "group", {{"material", NodeRef{red}}});
    // Left: inherits red from the group; right: its own blue.
    add(scene, "primitive", {{"shape", std::string("sphere")}, {"radius", 4.0}, {"transform", rowMajor(Transform::translate({-6, 0, 0}))}}, group);
    add(scene, "primitive", {{"shape", std::string("sphere")}, {"radius", 4.0}, {"material", NodeRef{blue}}, {"transform", rowMajor(Transform::translate({6, 0, 0}))}}, group);
    addCamera(scene, {0, 0, 100}, 20);
    plugin::RenderRequest req = request(64, 32);
    // The light sits at the camera (the headlight: the scene has none): at the centre of each
    // sphere's image N·L = 1 and R·V = 1 nearly, so the pixel is colour × (0.1 + 0.6) + specular.
    plugin::Context context;
    auto done = renderDocument(scene, req, context, {});
    INFO(firstError(done.diagnostics()));
    REQUIRE(done);
    const auto expected = [](double c) { return static_cast<int>(linearToSrgb8(c)); };
    // The analytic Whitted colour of pixel (x, 16): the ray from the camera meets the sphere about
    // @p cx at p; colour × (0.1 + 0.6 N·L) + phong (R·V)^shininess, L = V towards the camera.
    const auto shade = [&](int x, double cx, Vec3 colour, double phong) {
        const Point3 eye{0, 0, 100}, centre{cx, 0, 0};
        const Vector3 d = pixelDirection(100, 20, 64, 32, x + 0.5, 16.5);
        const Vector3 oc = eye - centre;
        const double b = dot(oc, d), c = lengthSquared(oc) - 16, disc = b * b - c;
        REQUIRE(disc > 0);
        const Point3 p = eye + d * (-b - std::sqrt(disc));
        const Vector3 n = (p - centre) / 4, l = normalized(eye - p);
        const double nl = dot(n, l), rv = std::max(0.0, dot(n * (2 * nl) - l, -d));
        std::array<int, 3> out{};
        for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(k)] = expected(colour[static_cast<std::size_t>(k)] * (0.1 + 0.6 * nl) + phong * std::pow(rv, 32));
        return out;
    };
    for (const auto& [x, cx, colour, phong] : {std::tuple{26, -6.0, Vec3{0.8, 0.2, 0.4}, 0.3}, std::tuple{37, 6.0, Vec3{0.1, 0.2, 0.9}, 0.0}}) {
        CAPTURE(x);
        const auto want = shade(x, cx, colour, phong);
        const std::uint8_t* got = pixel(done->image, x, 16);
        for (int k = 0; k < 3; ++k) CHECK(std::abs(int(got[k]) - want[static_cast<std::size_t>(k)]) <= 1);
    }
    const auto centreOf = [](double x) { return x < 0 ? 26 : 37; };
    // Without light (headlight off) only the ambient 0.1 × colour is left, everywhere on the sphere.
    req.headlightWhenUnlit = false;
    auto dark = renderDocument(scene, req, context, {});
    REQUIRE(dark);
    const std::uint8_t* l = pixel(dark->image, centreOf(-6), 16);
    CHECK(int(l[0]) == expected(0.08));
    CHECK(int(l[1]) == expected(0.02));
    CHECK(int(l[2]) == expected(0.04));
    // A mirror: reflectivity 1, black diffuse, reflects the red sphere beside it.
    const NodeId mirror = add(scene, "material", {{"diffuse", Vec3{0, 0, 0}}, {"reflectivity", 1.0}});
    REQUIRE(scene.setProperty(scene.node(group).children[1], "material", Value(NodeRef{mirror})));
    auto mirrored = renderDocument(scene, req, context, {});
    REQUIRE(mirrored);
    int reddish = 0;
    for (int x = 33; x < 42; ++x) reddish += pixel(mirrored->image, x, 16)[0] > pixel(mirrored->image, x, 16)[2];
    CHECK(reddish > 0);
}

TEST_CASE("document scene: the raytracer.whitted renderer from the plugin's registry tiles the image exactly once", "[raytracer][document][renderer]") {
    plugin::PluginHost host;
    REQUIRE(host.loadPlugin(std::filesystem::path(ISOLAB_RAYTRACER_PLUGIN_DIR) / "raytracer.so"));
    const plugin::SceneRenderer* renderer = host.registry().sceneRenderer("raytracer.whitted");
    REQUIRE(renderer);
    CHECK(renderer->label == "Ray tracer (Whitted)");
    for (const char* type : {"raytracer.plane", "raytracer.polygon", "raytracer.quadric"}) CHECK(host.registry().nodeTypes().find(type));
    REQUIRE(host.registry().sceneImporterFor("a/b.POV"));
    CHECK(host.registry().sceneImporterFor("a/b.pov")->id == "raytracer.pov");

    Scene scene;
    scene.setNodeTypes(&host.registry().nodeTypes());
    add(scene, "primitive", {{"shape", std::string("torus")}, {"radius", 10.0}, {"minor_radius", 3.0}, {"transform", rowMajor(Transform::rotateX(1.0))}});
    add(scene, "raytracer.plane", {{"normal", Vec3{0, 1, 0}}, {"distance", -12.0}});
    addCamera(scene, {0, 10, 80});
    plugin::RenderRequest req = request(37, 23);  // not a multiple of the tile size
    req.samplesPerAxis = 2;
    req.background = {0.2, 0.3, 0.4};
    std::vector<int> covered(37 * 23, 0);
    std::vector<std::uint8_t> composed(37 * 23 * 4, 7);
    int tiles = 0;
    plugin::Context context;
    auto done = renderer->render(scene, req, context, [&](const plugin::RenderTile& t) {
        ++tiles;
        REQUIRE(t.x >= 0);
        REQUIRE(t.y >= 0);
        REQUIRE(t.x + t.width <= 37);
        REQUIRE(t.y + t.height <= 23);
        for (int y = 0; y < t.height; ++y)
            for (int x = 0; x < t.width; ++x) {
                const std::size_t i = static_cast<std::size_t>(t.y + y) * 37 + static_cast<std::size_t>(t.x + x);
                ++covered[i];
                for (int c = 0; c < 4; ++c) composed[i * 4 + c] = t.rgba[(static_cast<std::size_t>(y) * t.width + x) * 4 + c];
            }
    });
    INFO(firstError(done.diagnostics()));
    REQUIRE(done);
    CHECK(tiles >= 6);
    CHECK(std::all_of(covered.begin(), covered.end(), [](int c) { return c == 1; }));
    CHECK(composed == done->rgba);
    // Background pixels: the background colour, transparent; the torus and plane opaque.
    int transparent = 0, opaque = 0;
    for (std::size_t i = 0; i < covered.size(); ++i) {
        const std::uint8_t* p = &done->rgba[i * 4];
        if (p[3] == 0) {
            ++transparent;
            CHECK(int(p[0]) == linearToSrgb8(0.2));
            CHECK(int(p[2]) == linearToSrgb8(0.4));
        }
        opaque += p[3] == 255;
    }
    CHECK(transparent > 0);
    CHECK(opaque > 0);
}

TEST_CASE("document scene: a cancelled render fails with the cancelled diagnostic", "[raytracer][document][renderer]") {
    Scene scene;
    add(scene, "primitive", {{"shape", std::string("sphere")}, {"radius", 10.0}});
    addCamera(scene, {0, 0, 100});
    const plugin::SceneRenderer renderer = makeWhittedRenderer();
    SECTION("cancelled before it starts") {
        plugin::Context context;
        context.cancel();
        auto done = renderer.render(scene, request(64, 64), context, {});
        REQUIRE_FALSE(done);
        CHECK(done.diagnostics().front().message == plugin::cancelledDiagnostic("raytracer.whitted").message);
        CHECK(done.diagnostics().front().location == "raytracer.whitted");
    }
    SECTION("cancelled through the progress callback once a tile is done") {
        std::atomic<int> tiles{0};
        plugin::Context context([&](double, std::string_view) { return tiles.load() == 0; });
        auto done = renderer.render(scene, request(256, 256), context, [&](const plugin::RenderTile&) { ++tiles; });
        REQUIRE_FALSE(done);
        CHECK(done.diagnostics().front().message == "cancelled");
        CHECK(tiles.load() >= 1);
    }
    SECTION("cancelled by the host from a tile callback") {
        plugin::Context context;
        auto done = renderer.render(scene, request(64, 64), context, [&](const plugin::RenderTile&) { context.cancel(); });
        REQUIRE_FALSE(done);
        CHECK(done.diagnostics().front().location == "raytracer.whitted");
    }
}

TEST_CASE("document scene: bad documents fail with clear messages", "[raytracer][document]") {
    plugin::Context context;
    SECTION("no camera: a default camera frames the scene from the front, with a warning") {
        Scene scene;
        add(scene, "primitive", {{"shape", std::string("sphere")}, {"transform", std::vector<double>{1, 0, 0, 5, 0, 1, 0, -3, 0, 0, 1, 2, 0, 0, 0, 1}}});
        plugin::Context framed;
        auto done = renderDocument(scene, request(40, 30), framed, {});
        REQUIRE(done);
        REQUIRE_FALSE(framed.warnings().empty());
        CHECK_THAT(framed.warnings().front().message, Catch::Contains("no visible camera node"));
        // The sphere is in the middle and wholly inside the picture.
        const auto alpha = [&](int x, int y) { return done->image.rgba[static_cast<std::size_t>(4 * (y * 40 + x) + 3)]; };
        CHECK(alpha(20, 15) == 255);
        int border = 0, covered = 0;
        for (int y = 0; y < 30; ++y)
            for (int x = 0; x < 40; ++x) {
                covered += alpha(x, y) == 255;
                if (x == 0 || y == 0 || x == 39 || y == 29) border += alpha(x, y) != 0;
            }
        CHECK(border == 0);
        CHECK(covered > 40 * 30 / 10);
        // A hidden camera is no camera (the default camera again); named explicitly it is used.
        const NodeId cam = addCamera(scene, {0, 0, 10});
        REQUIRE(scene.setProperty(cam, "visible", Value(false)));
        plugin::Context hidden;
        CHECK(renderDocument(scene, request(8, 8), hidden, {}));
        CHECK_FALSE(hidden.warnings().empty());
        plugin::Context named;
        CHECK(renderDocument(scene, request(8, 8), named, {}, cam));
        CHECK(named.warnings().empty());
        // Nothing bounded to frame (only a plane): an error.
        Scene planeOnly;
        add(planeOnly, "raytracer.plane", {{"normal", Vec3{0, 0, 1}}, {"distance", 0.0}});
        auto none = renderDocument(planeOnly, request(8, 8), context, {});
        REQUIRE_FALSE(none);
        CHECK_THAT(none.diagnostics().front().message, Catch::Contains("no visible camera node and nothing bounded"));
    }
    SECTION("a camera id that is not a camera") {
        Scene scene;
        const NodeId sphere = add(scene, "primitive", {{"shape", std::string("sphere")}});
        auto done = renderDocument(scene, request(8, 8), context, {}, sphere);
        REQUIRE_FALSE(done);
        CHECK_THAT(done.diagnostics().front().message, Catch::Contains("is not a camera node"));
        auto missing = renderDocument(scene, request(8, 8), context, {}, 999);
        REQUIRE_FALSE(missing);
        CHECK_THAT(missing.diagnostics().front().message, Catch::Contains("no node 999"));
    }
    SECTION("a material reference to a non-material node, or to no node") {
        Scene scene;
        const NodeId cam = addCamera(scene, {0, 0, 10});
        add(scene, "primitive", {{"shape", std::string("sphere")}, {"material", NodeRef{cam}}});
        auto done = renderDocument(scene, request(8, 8), context, {});
        REQUIRE_FALSE(done);
        CHECK_THAT(done.diagnostics().front().message, Catch::Contains("not a material node"));
        CHECK_THAT(done.diagnostics().front().location, Catch::Contains("primitive"));
        Scene other;
        addCamera(other, {0, 0, 10});
        add(other, "primitive", {{"shape", std::string("sphere")}, {"material", NodeRef{4242}}});
        auto dangling = renderDocument(other, request(8, 8), context, {});
        REQUIRE_FALSE(dangling);
        CHECK_THAT(dangling.diagnostics().front().message, Catch::Contains("node 4242, which is not in the scene"));
    }
    SECTION("a non-solid CSG operand and a singular transform") {
        Scene scene;
        addCamera(scene, {0, 0, 10});
        const NodeId csg = add(scene, "csg", {{"operation", std::string("union")}});
        add(scene, "primitive", {{"shape", std::string("disc")}}, csg);
        auto done = renderDocument(scene, request(8, 8), context, {});
        REQUIRE_FALSE(done);
        CHECK_THAT(done.diagnostics().front().message, Catch::Contains("must be a solid"));
        Scene flat;
        addCamera(flat, {0, 0, 10});
        add(flat, "primitive", {{"shape", std::string("sphere")}, {"transform", std::vector<double>{1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}});
        auto singular = renderDocument(flat, request(8, 8), context, {});
        REQUIRE_FALSE(singular);
        CHECK_THAT(singular.diagnostics().front().message, Catch::Contains("singular"));
    }
    SECTION("skipped nodes are named in warnings") {
        Scene scene;
        addCamera(scene, {0, 0, 10});
        // A valid curve (checkScene refuses one without points since curves are NURBS).
        add(scene, "curve", {{"points", std::vector<double>{0, 0, 0, 1, 0, 0}}});
        add(scene, "light", {{"kind", std::string("spot")}});
        plugin::Context warned;
        REQUIRE(renderDocument(scene, request(8, 8), warned, {}));
        REQUIRE(warned.warnings().size() == 2);
        CHECK_THAT(warned.warnings()[0].message, Catch::Contains("curve"));
        CHECK_THAT(warned.warnings()[1].message, Catch::Contains("spot light"));
    }
}

TEST_CASE("render verb: a document scene file renders through the same code, with --camera", "[raytracer][document][cli]") {
    test::TempDir dir;
    Scene scene;
    add(scene, "primitive", {{"shape", std::string("sphere")}, {"radius", 10.0}});
    const NodeId far = addCamera(scene, {0, 0, 1000});
    addCamera(scene, {0, 0, 50});
    const auto doc = dir / "doc.json";
    REQUIRE(plugin::saveScene(scene, doc));
    const auto run = [&](std::vector<std::string> extra) {
        std::vector<std::string> args = {"render", doc.string(), "-o", (dir / "out.png").string(), "--width", "32", "--height", "24", "--threads", "2"};
        args.insert(args.end(), extra.begin(), extra.end());
        return test::runProcess(ISOLAB_CLI, args, {{"ISOLAB_PLUGIN_PATH", ISOLAB_RAYTRACER_PLUGIN_DIR}});
    };
    const auto first = run({});
    INFO(first.out << first.err);
    REQUIRE(first.status == 0);
    const auto report = nlohmann::json::parse(first.out);
    CHECK(report["objects"] == 1);
    CHECK(report["lights"] == 1);  // the headlight
    CHECK(std::filesystem::file_size(dir / "out.png") > 0);
    CHECK(run({"--camera", std::to_string(far)}).status == 0);
    const auto bad = run({"--camera", "1"});  // the root group
    CHECK(bad.status != 0);
    CHECK_THAT(bad.err, Catch::Contains("is not a camera node"));
    // --camera is for document scenes only.
    std::ofstream(dir / "rt.json") << R"({"camera": {"location": [0, 0, -5]}, "objects": []})";
    const auto other = test::runProcess(ISOLAB_CLI, {"render", (dir / "rt.json").string(), "-o", (dir / "o.png").string(), "--camera", "3"},
                                        {{"ISOLAB_PLUGIN_PATH", ISOLAB_RAYTRACER_PLUGIN_DIR}});
    CHECK(other.status != 0);
    CHECK_THAT(other.err, Catch::Contains("document scenes"));
}

TEST_CASE("document scene: an animated node renders where its track puts it at the request's time", "[raytracer][document][time]") {
    // A sphere of radius 5 keyed from x = -20 at t = 0 to x = +20 at t = 2 (linear), seen from +z:
    // its disc's centroid lies where x(t) projects, and outside the keys it holds the end value.
    Scene scene;
    const double distance = 100, fov = 30;
    const NodeId ball = add(scene, "primitive", {{"shape", std::string("sphere")}, {"radius", 5.0}});
    std::vector<double> keys = rowMajor(Transform::translate({-20, 0, 0}));
    const std::vector<double> end = rowMajor(Transform::translate({20, 0, 0}));
    keys.insert(keys.end(), end.begin(), end.end());
    add(scene, "animation", {{"property", std::string("transform")}, {"times", std::vector<double>{0, 2}}, {"values", keys}}, ball);
    add(scene, "light", {{"kind", std::string("point")}, {"position", Vec3{0, 0, 100}}});
    addCamera(scene, {0, 0, distance}, fov);
    const int w = 160, h = 120;
    const auto centroidX = [&](double time) {
        plugin::RenderRequest r = request(w, h);
        r.time = time;
        plugin::Context context;
        auto done = renderDocument(scene, r, context, {});
        INFO(firstError(done.diagnostics()));
        REQUIRE(done);
        double sum = 0;
        int count = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if (alphaAt(done->image, x, y) == 255) {
                    sum += x + 0.5;
                    ++count;
                }
        REQUIRE(count > 0);
        return sum / count;
    };
    // Pixel column of a point at x on the z = 0 plane: the camera's half width is tan(fov/2)·w/h at distance 1.
    const double halfWidth = std::tan(fov * std::numbers::pi / 360) * w / h;
    const auto column = [&](double x) { return (x / distance / halfWidth + 1) * w / 2; };
    CHECK(std::abs(centroidX(0) - column(-20)) < 1.0);
    CHECK(std::abs(centroidX(1) - column(0)) < 1.0);
    CHECK(std::abs(centroidX(1.5) - column(10)) < 1.0);
    CHECK(std::abs(centroidX(5) - column(20)) < 1.0);
    CHECK(std::abs(centroidX(-1) - column(-20)) < 1.0);
    // The document itself is not changed by rendering it at a time.
    CHECK(scene.node(ball).property("transform") == nullptr);
}
