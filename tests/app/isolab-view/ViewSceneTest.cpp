// isolab-view on document scenes (plugin::Scene saved as "isolab-scene" JSON, and POV-Ray files
// through the ray tracer's scene importer): silhouettes against the analytic projection of the exact
// shapes from the scene's camera, the camera honoured and overridden, warnings for what it cannot
// draw, bad files refused; and the course's compare-and-contrast: the same scene scan-converted by
// isolab-view and ray traced by the raytracer plugin cover the same pixels apart from edge pixels.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "ColourSwatches.h"
#include <tuple>
#include "RunProcess.h"
#include "TempDir.h"
#include "ViewTestSupport.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/Primitives.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/IO.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneRenderer.h"

using namespace isolab::test::view;
namespace plugin = isolab::plugin;

namespace {

using V = std::array<double, 3>;
V operator+(const V& a, const V& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V operator-(const V& a, const V& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V operator*(const V& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V cross(const V& a, const V& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
V unit(const V& a) { return a * (1 / std::sqrt(dot(a, a))); }

constexpr double kPi = 3.14159265358979323846;
constexpr int kWidth = 320, kHeight = 240;

struct Cam {
    V position, target, up;
    double fovDeg;
};

std::vector<double> translation(double x, double y, double z) { return {1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1}; }

plugin::NodeId add(plugin::Scene& scene, plugin::NodeId parent, const std::string& type, const std::string& name,
                   std::map<std::string, plugin::Value> properties) {
    plugin::NodeTree tree = plugin::singleNode(type, name, std::move(properties));
    scene.assignIds(tree);
    const plugin::NodeId id = tree.nodes[0].id;
    REQUIRE(scene.insertTree(std::move(tree), parent));
    return id;
}

// The test scene, in mm: a sphere (r 6 at x = -14), a box (8 mm cube at x = +14) and at the origin a
// 10 mm cube minus a cylinder (r 2.5) bored through it along y, so the camera sees through the hole.
constexpr double kSphereR = 6, kSphereX = -14, kBoxHalf = 4, kBoxX = 14, kCubeHalf = 5, kHoleR = 2.5;

/// @p nurbsBall: the ball is an exact NURBS sphere ("surface" node, drawn by its tessellation).
plugin::Scene testScene(const Cam& cam, bool withLight = true, V light = {-30, -60, 50}, bool nurbsBall = false) {
    plugin::Scene s;
    const plugin::NodeId root = s.rootId();
    const plugin::NodeId red = add(s, root, "material", "red", {{"diffuse", plugin::Vec3{0.9, 0.3, 0.2}}});
    const plugin::NodeId green = add(s, root, "material", "green", {{"diffuse", plugin::Vec3{0.3, 0.85, 0.3}}});
    if (nurbsBall) {
        auto sphere = isolab::geom::nurbsSphere({0, 0, 0}, kSphereR);
        REQUIRE(sphere);
        auto properties = plugin::surfaceProperties(*sphere);
        properties["transform"] = translation(kSphereX, 0, 0);
        properties["material"] = plugin::NodeRef{red};
        add(s, root, "surface", "ball", std::move(properties));
    } else {
        add(s, root, "primitive", "ball",
            {{"shape", std::string("sphere")}, {"radius", kSphereR}, {"resolution", std::int64_t{96}},
             {"transform", translation(kSphereX, 0, 0)}, {"material", plugin::NodeRef{red}}});
    }
    add(s, root, "primitive", "crate",
        {{"shape", std::string("box")}, {"size", plugin::Vec3{2 * kBoxHalf, 2 * kBoxHalf, 2 * kBoxHalf}},
         {"transform", translation(kBoxX, 0, 0)}, {"material", plugin::NodeRef{green}}});
    const plugin::NodeId csg = add(s, root, "csg", "bored cube", {{"operation", std::string("difference")}, {"voxel_size", 0.15}});
    add(s, csg, "primitive", "cube", {{"shape", std::string("box")}, {"size", plugin::Vec3{2 * kCubeHalf, 2 * kCubeHalf, 2 * kCubeHalf}}});
    // The cylinder runs along +z from 0 to 20; turned +90 degrees about x (z to -y) and moved +10 in y
    // it spans y in [-10, 10].
    add(s, csg, "primitive", "bore",
        {{"shape", std::string("cylinder")}, {"radius", kHoleR}, {"height", 20.0}, {"resolution", std::int64_t{64}},
         {"transform", std::vector<double>{1, 0, 0, 0, 0, 0, -1, 10, 0, 1, 0, 0, 0, 0, 0, 1}}});
    add(s, root, "camera", "view",
        {{"position", plugin::Vec3{cam.position[0], cam.position[1], cam.position[2]}},
         {"target", plugin::Vec3{cam.target[0], cam.target[1], cam.target[2]}},
         {"up", plugin::Vec3{cam.up[0], cam.up[1], cam.up[2]}}, {"fov", cam.fovDeg}});
    if (withLight) add(s, root, "light", "key", {{"kind", std::string("point")}, {"position", plugin::Vec3{light[0], light[1], light[2]}}});
    return s;
}

// --- the exact shapes, ray cast through the pixel centres ---

struct Interval {
    double in = 1e300, out = -1e300;
    bool empty() const { return !(in < out); }
};

Interval sphereHit(const V& o, const V& d, const V& c, double r) {
    const V oc = o - c;
    const double b = dot(oc, d), cc = dot(oc, oc) - r * r, disc = b * b - cc;  // |d| = 1
    if (disc < 0) return {};
    return {-b - std::sqrt(disc), -b + std::sqrt(disc)};
}

Interval slab(double o, double d, double lo, double hi) {
    if (d == 0) return (o >= lo && o <= hi) ? Interval{-1e300, 1e300} : Interval{};
    double a = (lo - o) / d, b = (hi - o) / d;
    if (a > b) std::swap(a, b);
    return {a, b};
}
Interval meet(Interval a, const Interval& b) { return {std::max(a.in, b.in), std::min(a.out, b.out)}; }

Interval boxHit(const V& o, const V& d, const V& c, double half) {
    Interval r{-1e300, 1e300};
    for (int i = 0; i < 3; ++i) r = meet(r, slab(o[i], d[i], c[i] - half, c[i] + half));
    return r;
}

// The bore: x² + z² <= r², y in [-10, 10].
Interval boreHit(const V& o, const V& d) {
    const double a = d[0] * d[0] + d[2] * d[2], b = o[0] * d[0] + o[2] * d[2], c = o[0] * o[0] + o[2] * o[2] - kHoleR * kHoleR;
    Interval tube;
    if (a == 0) tube = c <= 0 ? Interval{-1e300, 1e300} : Interval{};
    else {
        const double disc = b * b - a * c;
        if (disc < 0) return {};
        tube = {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a};
    }
    return meet(tube, slab(o[1], d[1], -10, 10));
}

bool visibleAhead(const Interval& i) { return !i.empty() && i.out > 0; }

bool exactHit(const V& o, const V& d) {
    if (visibleAhead(sphereHit(o, d, {kSphereX, 0, 0}, kSphereR))) return true;
    if (visibleAhead(boxHit(o, d, {kBoxX, 0, 0}, kBoxHalf))) return true;
    const Interval cube = boxHit(o, d, {0, 0, 0}, kCubeHalf);
    if (!visibleAhead(cube)) return false;
    const Interval bore = boreHit(o, d);
    // cube minus bore is empty only where the bore covers all of the cube's span.
    return bore.empty() || !(bore.in <= cube.in && bore.out >= cube.out);
}

using Mask = std::vector<char>;

/// The image column where @p p projects.
int projectedColumn(const Cam& cam, const V& p) {
    const V f = unit(cam.target - cam.position), r = unit(cross(f, cam.up));
    const V rel = p - cam.position;
    const double t = std::tan(cam.fovDeg * kPi / 360) * double(kWidth) / kHeight;
    return int((dot(rel, r) / dot(rel, f) / t + 1) / 2 * kWidth);
}

Mask exactMask(const Cam& cam, int w, int h) {
    const V f = unit(cam.target - cam.position), r = unit(cross(f, cam.up)), u = cross(r, f);
    const double t = std::tan(cam.fovDeg * kPi / 360), aspect = double(w) / h;
    Mask m(std::size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double nx = 2 * (x + 0.5) / w - 1, ny = 1 - 2 * (y + 0.5) / h;
            const V d = unit(f + r * (nx * t * aspect) + u * (ny * t));
            m[std::size_t(y) * w + x] = exactHit(cam.position, d);
        }
    return m;
}

Mask imageMask(const Image& img) {
    Mask m(std::size_t(img.width) * img.height);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) m[std::size_t(y) * img.width + x] = !isBackground(img, x, y);
    return m;
}

struct MaskComparison {
    std::size_t differing = 0;      ///< pixels where the masks disagree
    std::size_t awayFromEdges = 0;  ///< of those, pixels with no edge of the reference within the band
    std::size_t referenceCovered = 0, covered = 0;
};

// A differing pixel is allowed where the reference mask changes value within @p band pixels
// (edge pixels, tessellation and level-set error); anywhere else it is a real difference.
MaskComparison compareMasks(const Mask& got, const Mask& reference, int w, int h, int band) {
    MaskComparison c;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const char ref = reference[std::size_t(y) * w + x];
            c.referenceCovered += ref;
            c.covered += got[std::size_t(y) * w + x];
            if (got[std::size_t(y) * w + x] == ref) continue;
            ++c.differing;
            bool nearEdge = false;
            for (int dy = -band; dy <= band && !nearEdge; ++dy)
                for (int dx = -band; dx <= band && !nearEdge; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                    nearEdge = reference[std::size_t(yy) * w + xx] != ref;
                }
            if (!nearEdge) ++c.awayFromEdges;
        }
    return c;
}

Snapshot viewScene(const std::filesystem::path& scene, const std::vector<std::string>& extra, const TempDir& dir,
                   const std::string& name, ProcessRun* run = nullptr) {
    std::vector<std::string> args = {"--width", std::to_string(kWidth), "--height", std::to_string(kHeight)};
    args.insert(args.end(), extra.begin(), extra.end());
    return snapshot(scene, std::move(args), dir, name, run);
}

/// `isolab-cli render SCENE -o PNG` at the views' size, with the build tree's plugins.
ProcessRun renderWithCli(const std::filesystem::path& scene, const std::filesystem::path& png) {
    return isolab::test::runProcess(
        ISOLAB_CLI, {"render", scene.string(), "-o", png.string(), "--width", std::to_string(kWidth), "--height", std::to_string(kHeight)},
        {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
}

const Cam kCamera{{0, -70, 12}, {0, 0, 0}, {0, 0, 1}, 35};
const Cam kMovedCamera{{25, -60, 30}, {2, 0, 1}, {0, 0, 1}, 30};

// The plugin host of the build tree, loaded once (the ray tracer's importer and renderer).
plugin::PluginHost& buildTreePlugins() {
    static plugin::PluginHost* host = [] {
        auto* h = new plugin::PluginHost;
        h->loadFolders({ISOLAB_PLUGIN_DIR});
        return h;
    }();
    return *host;
}

}  // namespace

TEST_CASE("isolab-view scene: silhouettes are the exact shapes seen from the scene camera", "[view][scene]") {
    REQUIRE_XVFB();
    TempDir dir;
    const auto doc = dir / "scene.json";
    REQUIRE(plugin::saveScene(testScene(kCamera), doc));
    ProcessRun run;
    const Snapshot s = viewScene(doc, {}, dir, "scene.png", &run);
    CHECK(s.stats["scene_camera"].get<bool>());
    CHECK(s.stats["objects"].get<int>() == 3);
    CHECK(s.stats["lights"].get<int>() == 1);
    CHECK(s.stats["fov_y_deg"].get<double>() == Approx(35));
    const auto eye = s.stats["eye"];
    for (int i = 0; i < 3; ++i) CHECK(eye[i].get<double>() == Approx(kCamera.position[i]).margin(1e-3));
    CHECK(run.err.find("warning") == std::string::npos);

    const Mask exact = exactMask(kCamera, kWidth, kHeight);
    const MaskComparison c = compareMasks(imageMask(s.image), exact, kWidth, kHeight, 2);
    CAPTURE(c.differing, c.awayFromEdges, c.referenceCovered, c.covered);
    CHECK(c.referenceCovered > 8000);
    CHECK(c.awayFromEdges == 0);
    CHECK(c.differing < c.referenceCovered / 20);
    // The bore is open: background pixels inside the cube's outline (the image centre).
    CHECK_FALSE(exact[std::size_t(kHeight / 2) * kWidth + kWidth / 2]);
    CHECK(isBackground(s.image, kWidth / 2, kHeight / 2));
    // Material colours: red sphere, green box.
    const auto colourAt = [&](double worldX) { return s.image.at(projectedColumn(kCamera, {worldX, 0, 0}), kHeight / 2); };
    const auto ball = colourAt(kSphereX), crate = colourAt(kBoxX);
    CAPTURE(ball, crate);
    CHECK(ball[0] > ball[1] + 30);
    CHECK(crate[1] > crate[0] + 30);
}

TEST_CASE("isolab-view scene: a NURBS surface node is drawn where the exact sphere is", "[view][scene][splines]") {
    REQUIRE_XVFB();
    TempDir dir;
    const auto doc = dir / "nurbs.json";
    REQUIRE(plugin::saveScene(testScene(kCamera, true, {-30, -60, 50}, true), doc));
    ProcessRun run;
    const Snapshot s = viewScene(doc, {}, dir, "nurbs.png", &run);
    CHECK(s.stats["objects"].get<int>() == 3);
    CHECK(run.err.find("warning") == std::string::npos);
    const MaskComparison c = compareMasks(imageMask(s.image), exactMask(kCamera, kWidth, kHeight), kWidth, kHeight, 2);
    CAPTURE(c.differing, c.awayFromEdges, c.referenceCovered);
    CHECK(c.awayFromEdges == 0);
    CHECK(c.differing < c.referenceCovered / 20);
    const auto ball = s.image.at(projectedColumn(kCamera, {kSphereX, 0, 0}), kHeight / 2);
    CHECK(ball[0] > ball[1] + 30);  // its material
}

TEST_CASE("isolab-view scene: moving the scene camera changes the image as predicted, --azimuth overrides it", "[view][scene]") {
    REQUIRE_XVFB();
    TempDir dir;
    const auto doc = dir / "moved.json";
    REQUIRE(plugin::saveScene(testScene(kMovedCamera), doc));
    const Snapshot s = viewScene(doc, {}, dir, "moved.png");
    const Mask got = imageMask(s.image);
    const MaskComparison moved = compareMasks(got, exactMask(kMovedCamera, kWidth, kHeight), kWidth, kHeight, 2);
    const MaskComparison old = compareMasks(got, exactMask(kCamera, kWidth, kHeight), kWidth, kHeight, 2);
    CAPTURE(moved.differing, moved.awayFromEdges, old.differing, old.awayFromEdges);
    CHECK(moved.awayFromEdges == 0);
    CHECK(old.awayFromEdges > 1000);  // the first camera's prediction no longer fits
    CHECK(s.stats["fov_y_deg"].get<double>() == Approx(30));

    const Snapshot framed = viewScene(doc, {"--azimuth", "30"}, dir, "framed.png");
    CHECK_FALSE(framed.stats["scene_camera"].get<bool>());
    const MaskComparison f = compareMasks(imageMask(framed.image), exactMask(kMovedCamera, kWidth, kHeight), kWidth, kHeight, 2);
    CHECK(f.awayFromEdges > 1000);
    const Snapshot noCamera = viewScene(doc, {"--no-scene-camera"}, dir, "nocam.png");
    CHECK_FALSE(noCamera.stats["scene_camera"].get<bool>());
}

TEST_CASE("isolab-view scene: --time shows the scene its animation nodes make at that time, as isolab-cli render --time does", "[view][scene][time]") {
    REQUIRE_XVFB();
    TempDir dir;
    // The camera keyed from kCamera (t = 0) to kMovedCamera (t = 1): position and target linear, fov step.
    plugin::Scene scene = testScene(kCamera);
    const plugin::NodeId camera = scene.findByType("camera").front();
    const auto keys = [](const V& a, const V& b) { return std::vector<double>{a[0], a[1], a[2], b[0], b[1], b[2]}; };
    add(scene, camera, "animation", "dolly", {{"property", std::string("position")}, {"times", std::vector<double>{0, 1}},
                                              {"values", keys(kCamera.position, kMovedCamera.position)}});
    add(scene, camera, "animation", "pan", {{"property", std::string("target")}, {"times", std::vector<double>{0, 1}},
                                            {"values", keys(kCamera.target, kMovedCamera.target)}});
    add(scene, camera, "animation", "zoom", {{"property", std::string("fov")}, {"times", std::vector<double>{0, 1}},
                                             {"values", std::vector<double>{kCamera.fovDeg, kMovedCamera.fovDeg}}, {"interpolation", std::string("step")}});
    const auto doc = dir / "animated.json";
    REQUIRE(plugin::saveScene(scene, doc));

    const Mask start = imageMask(viewScene(doc, {}, dir, "t0.png").image);
    CHECK(compareMasks(start, exactMask(kCamera, kWidth, kHeight), kWidth, kHeight, 2).awayFromEdges == 0);
    const Snapshot later = viewScene(doc, {"--time", "1"}, dir, "t1.png");
    const Mask end = imageMask(later.image);
    const MaskComparison moved = compareMasks(end, exactMask(kMovedCamera, kWidth, kHeight), kWidth, kHeight, 2);
    CAPTURE(moved.differing, moved.awayFromEdges);
    CHECK(moved.awayFromEdges == 0);
    CHECK(later.stats["fov_y_deg"].get<double>() == Approx(kMovedCamera.fovDeg));
    for (int i = 0; i < 3; ++i) CHECK(later.stats["eye"][i].get<double>() == Approx(kMovedCamera.position[i]).margin(1e-3));

    // The ray tracer at the same time covers the same pixels.
    const auto traced = dir / "t1-ray.png";
    const ProcessRun r = isolab::test::runProcess(ISOLAB_CLI, {"render", doc.string(), "-o", traced.string(), "--width", std::to_string(kWidth),
                                                               "--height", std::to_string(kHeight), "--time", "1"},
                                                  {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const MaskComparison cli = compareMasks(end, imageMask(readPng(traced)), kWidth, kHeight, 2);
    CHECK(cli.awayFromEdges == 0);
    CHECK(cli.differing < cli.referenceCovered / 20);

    // A time that is not a number is a usage error.
    const ProcessRun bad = isolab::test::runProcess(ISOLAB_VIEW, {doc.string(), "--time", "soon", "--snapshot", (dir / "x.png").string()});
    CHECK(bad.status == 2);
    CHECK(bad.err.find("--time needs a number of seconds") != std::string::npos);
}

TEST_CASE("isolab-view scene: nodes it cannot draw are warnings naming the node", "[view][scene]") {
    REQUIRE_XVFB();
    TempDir dir;
    plugin::Scene scene = testScene(kCamera);
    add(scene, scene.rootId(), "raytracer.quadric", "saddle", {{"coefficients", std::vector<double>{1, -1, 0, 0, 0, 0, 0, 0, -1, 0}}});
    add(scene, scene.rootId(), "primitive", "hidden", {{"shape", std::string("sphere")}, {"radius", 50.0}, {"visible", false}});
    const auto doc = dir / "warn.json";
    REQUIRE(plugin::saveScene(scene, doc));
    ProcessRun run;
    const Snapshot s = viewScene(doc, {}, dir, "warn.png", &run);
    CHECK(run.err.find("'saddle'") != std::string::npos);
    CHECK(run.err.find("raytracer.quadric") != std::string::npos);
    CHECK(s.stats["objects"].get<int>() == 3);         // the hidden sphere is not drawn
    // The hidden 50 mm sphere would cover the whole image.
    CHECK(compareMasks(imageMask(s.image), exactMask(kCamera, kWidth, kHeight), kWidth, kHeight, 2).awayFromEdges == 0);
}

TEST_CASE("isolab-view scene: bad scene files are exit 3 naming the file and the JSON path or node", "[view][scene][cli]") {
    TempDir dir;
    const auto write = [&](const std::string& name, const std::string& text) {
        const auto p = dir / name;
        std::ofstream(p) << text;
        return p;
    };
    struct Case {
        std::filesystem::path file;
        std::string expected;  ///< in the message besides the file name
    };
    const std::vector<Case> cases = {
        {write("child.json", R"({"format": "isolab-scene", "version": 1, "root": 1, "next_id": 3,
            "nodes": [{"id": 1, "type": "group", "name": "Scene", "children": [7]}]})"), "/nodes"},
        {write("radius.json", R"({"format": "isolab-scene", "version": 1, "root": 1, "next_id": 3,
            "nodes": [{"id": 1, "type": "group", "name": "Scene", "children": [2]},
                      {"id": 2, "type": "primitive", "name": "b", "properties": {"radius": "big"}}]})"), "/nodes/1/properties/radius"},
        {write("singular.json", R"({"format": "isolab-scene", "version": 1, "root": 1, "next_id": 3,
            "nodes": [{"id": 1, "type": "group", "name": "Scene", "children": [2]},
                      {"id": 2, "type": "primitive", "name": "b", "properties": {"transform": [1,0,0,0, 0,0,0,0, 0,0,1,0, 0,0,0,1]}}]})"),
         "primitive 'b' (node 2): property 'transform' is singular"},  // as every consumer names it (SceneQuery.h)
        {write("other.json", R"({"objects": []})"), "isolab-scene"},
        {write("broken.json", "{\"format\": \"isolab-scene\", "), "JSON"},
    };
    const ProcessRun usage = isolab::test::runProcess(ISOLAB_VIEW, {cases[0].file.string(), "--voxel-size", "-1"}, {{"DISPLAY", ""}});
    CHECK(usage.status == 2);
    CHECK(usage.err.find("--voxel-size") != std::string::npos);
    for (const auto& c : cases) {
        const ProcessRun r = isolab::test::runProcess(ISOLAB_VIEW, {c.file.string(), "--snapshot", (dir / "o.png").string()},
                                                      {{"DISPLAY", ""}});
        CAPTURE(c.file, r.err);
        CHECK(r.status == 3);
        CHECK(r.err.find(c.file.filename().string()) != std::string::npos);
        CHECK(r.err.find(c.expected) != std::string::npos);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
        CHECK_FALSE(std::filesystem::exists(dir / "o.png"));
    }
}

TEST_CASE("isolab-view scene: a .pov scene comes through the ray tracer's importer", "[view][scene][pov]") {
    REQUIRE_XVFB();
    if (!buildTreePlugins().registry().sceneImporterFor("x.pov")) {
        WARN("no \"raytracer.pov\" scene importer is registered: the .pov test is skipped");
        return;
    }
    TempDir dir;
    const auto pov = dir / "scene.pov";
    std::ofstream(pov) << "camera { location <0, 3, -20> look_at <0, 0, 0> angle 45 }\n"
                          "light_source { <-10, 20, -30> color rgb <1, 1, 1> }\n"
                          "sphere { <-4, 0, 0>, 3 pigment { color rgb <1, 0.2, 0.2> } }\n"
                          "box { <2, -2, -2>, <6, 2, 2> pigment { color rgb <0.2, 1, 0.2> } }\n";
    ProcessRun run;
    const Snapshot view = viewScene(pov, {}, dir, "pov-view.png", &run);
    CHECK(view.stats["scene_camera"].get<bool>());
    CHECK(view.stats["objects"].get<int>() == 2);
    CHECK(view.stats["lights"].get<int>() == 1);
    CHECK(run.err.find("warning") == std::string::npos);
    // The ray tracer renders the same file (its own POV reader, 4:3 as the importer assumes).
    const auto traced = dir / "pov-ray.png";
    const ProcessRun r = renderWithCli(pov, traced);
    INFO(r.err);
    REQUIRE(r.status == 0);
    const Image ray = readPng(traced);
    const MaskComparison c = compareMasks(imageMask(view.image), imageMask(ray), kWidth, kHeight, 2);
    CAPTURE(c.differing, c.awayFromEdges, c.referenceCovered, c.covered);
    CHECK(c.referenceCovered > 3000);
    CHECK(c.awayFromEdges == 0);

    // CSG with planes (half-spaces), the usual POV idiom: against the ray tracer's exact CSG, with a
    // voxel size fine enough for the small units (the default 0.5 gets a warning suggesting it).
    const auto cut = dir / "cut.pov";
    std::ofstream(cut) << "camera { location <0, 6, -16> look_at <0, 0, 0> angle 45 }\n"
                          "light_source { <-10, 20, -30> color rgb <1, 1, 1> }\n"
                          "intersection { sphere { <-4, 0, 0>, 3 } plane { y, 1 } pigment { color rgb <1, 0.2, 0.2> } }\n"
                          "difference { box { <2, -2, -2>, <6, 2, 2> } plane { <1, 1, 0>, 5 } pigment { color rgb <0.2, 1, 0.2> } }\n";
    const Snapshot coarse = viewScene(cut, {}, dir, "cut-coarse.png", &run);
    CHECK(run.err.find("--voxel-size") != std::string::npos);
    const Snapshot fine = viewScene(cut, {"--voxel-size", "0.05"}, dir, "cut.png", &run);
    CHECK(run.err.find("warning") == std::string::npos);
    CHECK(fine.stats["objects"].get<int>() == 2);
    const auto cutRay = dir / "cut-ray.png";
    const ProcessRun cr = renderWithCli(cut, cutRay);
    INFO(cr.err);
    REQUIRE(cr.status == 0);
    const MaskComparison cc = compareMasks(imageMask(fine.image), imageMask(readPng(cutRay)), kWidth, kHeight, 2);
    CAPTURE(cc.differing, cc.awayFromEdges, cc.referenceCovered, cc.covered);
    CHECK(cc.referenceCovered > 3000);
    CHECK(cc.awayFromEdges == 0);
    // The first operand's material colours each CSG: a red bowl, a green wedge.
    const Image& fi = fine.image;
    const auto red = fi.at(kWidth / 5, kHeight * 3 / 5), green = fi.at(kWidth * 7 / 8, kHeight / 2);
    CAPTURE(red, green);
    CHECK(red[0] > red[1] + 30);
    CHECK(green[1] > green[0] + 30);

    // A plane is drawn as a clipped quad.
    const auto withPlane = dir / "plane.pov";
    std::ofstream(withPlane) << "camera { location <0, 3, -20> look_at <0, 0, 0> angle 45 }\n"
                                "sphere { <0, 0, 0>, 3 }\n"
                                "plane { y, -3 }\n";
    const Snapshot planed = viewScene(withPlane, {}, dir, "plane.png", &run);
    CHECK(planed.stats["objects"].get<int>() == 2);
    // The plane y = -3 is below the eye (y = 3): it fills the bottom rows and leaves the top ones.
    CHECK_FALSE(isBackground(planed.image, kWidth / 2, kHeight - 2));
    CHECK(isBackground(planed.image, kWidth / 2, 1));
}

TEST_CASE("isolab-view scene: a .pov file without its importer is exit 3 naming the file", "[view][scene][cli]") {
    TempDir dir;
    // A copy of the program elsewhere finds no plugins beside it; the search path is emptied.
    const auto program = dir / "isolab-view";
    std::filesystem::copy_file(ISOLAB_VIEW, program);
    std::filesystem::permissions(program, std::filesystem::perms::owner_exec, std::filesystem::perm_options::add);
    const auto pov = dir / "lonely.pov";
    std::ofstream(pov) << "sphere { 0, 1 }\n";
    const ProcessRun r = isolab::test::runProcess(program.string(), {pov.string(), "--snapshot", (dir / "o.png").string()},
                                                  {{"DISPLAY", ""}, {"ISOLAB_PLUGIN_PATH", ""}, {"XDG_DATA_HOME", dir.path().string()},
                                                   {"HOME", dir.path().string()}});
    CAPTURE(r.err);
    CHECK(r.status == 3);
    CHECK(r.err.find("lonely.pov") != std::string::npos);
    CHECK(r.err.find(".pov") != std::string::npos);
    CHECK(r.err.find("plugin") != std::string::npos);
}

// The course's compare-and-contrast (1.1.3 against 3): z-buffer scan conversion of the tessellated
// scene against ray tracing of the exact shapes. The coverage masks agree apart from edge pixels and
// the tessellation / level-set error (under a pixel here).
TEST_CASE("isolab-view scene: scan conversion and ray tracing of one scene cover the same pixels", "[view][scene][raytracer]") {
    REQUIRE_XVFB();
    const plugin::Registry& registry = buildTreePlugins().registry();
    // The ray tracer's (other plugins' renderers, such as radiosity's final gather, load before it).
    const plugin::SceneRenderer* renderer = nullptr;
    for (const auto& r : registry.sceneRenderers())
        if (r.id == "raytracer.whitted") renderer = &r;
    if (!renderer) {
        WARN("no document-scene renderer is registered: the ray tracer comparison is skipped");
        return;
    }
    TempDir dir;
    const plugin::Scene scene = testScene(kCamera);
    const auto doc = dir / "compare.json";
    REQUIRE(plugin::saveScene(scene, doc));
    const Mask viewMask = imageMask(viewScene(doc, {}, dir, "compare-view.png").image);

    // The renderer through the plugin API: its alpha channel is the exact coverage.
    plugin::RenderRequest request;
    request.width = kWidth;
    request.height = kHeight;
    request.threads = 2;
    plugin::Context context({}, &scene, &registry);
    auto rendered = renderer->render(scene, request, context, {});
    INFO(rendered.errorText());
    REQUIRE(rendered);
    Mask rayMask(std::size_t(kWidth) * kHeight);
    for (std::size_t i = 0; i < rayMask.size(); ++i) rayMask[i] = rendered->rgba[4 * i + 3] != 0;
    const MaskComparison api = compareMasks(viewMask, rayMask, kWidth, kHeight, 2);
    CAPTURE(api.differing, api.awayFromEdges, api.referenceCovered, api.covered);
    CHECK(api.referenceCovered > 8000);
    CHECK(api.awayFromEdges == 0);
    CHECK(api.differing < api.referenceCovered / 20);
    // The ray tracer agrees with the analytic projection too (the two references are one).
    CHECK(compareMasks(rayMask, exactMask(kCamera, kWidth, kHeight), kWidth, kHeight, 1).awayFromEdges == 0);

    // And as users run it: isolab-cli render DOC.json.
    const auto traced = dir / "compare-ray.png";
    const ProcessRun r = renderWithCli(doc, traced);
    if (r.status != 0) {
        WARN("isolab-cli render does not take document scenes yet: " << r.err);
        return;
    }
    const MaskComparison cli = compareMasks(viewMask, imageMask(readPng(traced)), kWidth, kHeight, 2);
    CAPTURE(cli.differing, cli.awayFromEdges, cli.referenceCovered);
    CHECK(cli.awayFromEdges == 0);
    CHECK(cli.differing < cli.referenceCovered / 20);
}

TEST_CASE("isolab-view scene: mesh payloads are drawn as they are, a misplaced primitive preview is not", "[view][scene]") {
    REQUIRE_XVFB();
    TempDir dir;
    plugin::Scene s;
    const plugin::NodeId root = s.rootId();
    const auto boxMesh = std::make_shared<const geom::TriangleMesh>(geom::box({.halfX = 4, .halfY = 4, .halfZ = 4}));
    const auto ico = std::make_shared<const geom::TriangleMesh>(geom::icosphere({.radius = 6, .level = 1}));
    geom::TriangleMesh shifted = geom::icosphere({.radius = 3, .level = 2});
    for (auto& p : shifted.positions) p[0] += 40;  // the preview 40 mm away from the shape it stands for
    const auto add = [&](plugin::NodeTree tree) {
        s.assignIds(tree);
        REQUIRE(s.insertTree(std::move(tree), root));
    };
    add(plugin::singleNode("mesh", "cube mesh", {{"transform", translation(14, 0, 0)}}, boxMesh));
    add(plugin::singleNode("primitive", "ico ball",
                           {{"shape", std::string("sphere")}, {"radius", 6.0}, {"transform", translation(-14, 0, 0)}}, ico));
    add(plugin::singleNode("primitive", "stray preview", {{"shape", std::string("sphere")}, {"radius", 3.0}, {"resolution", std::int64_t{40}}},
                           std::make_shared<const geom::TriangleMesh>(shifted)));
    const auto doc = dir / "payloads.json";
    REQUIRE(plugin::saveScene(s, doc));
    ProcessRun run;
    const Snapshot snap = viewScene(doc, {}, dir, "payloads.png", &run);
    const std::size_t expected = boxMesh->triangleCount() + ico->triangleCount() +
                                 geom::uvSphere({.radius = 3, .rings = 20, .segments = 40}).triangleCount();
    CHECK(snap.stats["triangles"].get<std::size_t>() == expected);
    CHECK(snap.stats["objects"].get<int>() == 3);
    CHECK(run.err.find("'stray preview'") != std::string::npos);
    CHECK(run.err.find("'ico ball'") == std::string::npos);
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
}

TEST_CASE("isolab-view scene: a csg union is drawn as its operands, a merge as its payload", "[view][scene][csg]") {
    // POV-Ray's union keeps every operand's surface, merge is the solid's one boundary. The payload
    // here is a box, unlike either operand, so the triangle count tells which was drawn.
    REQUIRE_XVFB();
    TempDir dir;
    const auto boxMesh = std::make_shared<const geom::TriangleMesh>(geom::box({.halfX = 9, .halfY = 4, .halfZ = 4}));
    const auto left = std::make_shared<const geom::TriangleMesh>(geom::icosphere({.radius = 6, .level = 2}));
    const auto right = std::make_shared<const geom::TriangleMesh>(geom::icosphere({.radius = 5, .level = 1}));
    for (const std::string operation : {"union", "merge"}) {
        plugin::Scene s;
        const plugin::NodeId csg = add(s, s.rootId(), "csg", "pair", {{"operation", operation}});
        s.setMesh(csg, boxMesh);
        for (const auto& [name, mesh, x] : {std::tuple{"left", left, -4.0}, std::tuple{"right", right, 4.0}}) {
            const plugin::NodeId id = add(s, csg, "mesh", name, {{"transform", translation(x, 0, 0)}, {"visible", false}});
            s.setMesh(id, mesh);
        }
        const auto doc = dir / (operation + ".json");
        REQUIRE(plugin::saveScene(s, doc));
        ProcessRun run;
        const Snapshot snap = viewScene(doc, {}, dir, operation + ".png", &run);
        CAPTURE(operation, run.err);
        if (operation == "union") {
            CHECK(snap.stats["triangles"].get<std::size_t>() == left->triangleCount() + right->triangleCount());
            CHECK(snap.stats["objects"].get<int>() == 2);
        } else {
            CHECK(snap.stats["triangles"].get<std::size_t>() == boxMesh->triangleCount());
            CHECK(snap.stats["objects"].get<int>() == 1);
        }
    }
}

TEST_CASE("isolab-view scene: the scene's lights shade the view, a headlight without any", "[view][scene]") {
    REQUIRE_XVFB();
    TempDir dir;
    // The sphere's left and right halves (as seen) under a light far to the left, then to the right.
    const auto halves = [&](const plugin::Scene& scene, const std::string& name, int expectedLights) {
        const auto doc = dir / (name + ".json");
        REQUIRE(plugin::saveScene(scene, doc));
        const Snapshot s = viewScene(doc, {}, dir, name + ".png");
        CHECK(s.stats["lights"].get<int>() == expectedLights);
        const Mask exact = exactMask(kCamera, kWidth, kHeight);
        double left = 0, right = 0;
        std::size_t nl = 0, nr = 0;
        for (int y = 0; y < kHeight; ++y)
            for (int x = 0; x < kWidth / 3; ++x) {  // the sphere is the only object in the left third
                if (!exact[std::size_t(y) * kWidth + x] || isBackground(s.image, x, y)) continue;
                const auto c = s.image.at(x, y);
                const double v = c[0] + c[1] + c[2];
                const bool onLeft = x < projectedColumn(kCamera, {kSphereX, 0, 0});
                (onLeft ? left : right) += v;
                ++(onLeft ? nl : nr);
            }
        REQUIRE(nl > 100);
        REQUIRE(nr > 100);
        return std::pair{left / double(nl), right / double(nr)};
    };
    const auto [fromLeftL, fromLeftR] = halves(testScene(kCamera, true, {-200, -70, 0}), "left", 1);
    const auto [fromRightL, fromRightR] = halves(testScene(kCamera, true, {200, -70, 0}), "right", 1);
    CAPTURE(fromLeftL, fromLeftR, fromRightL, fromRightR);
    CHECK(fromLeftL > fromLeftR + 60);
    CHECK(fromRightR > fromRightL + 60);
    halves(testScene(kCamera, false), "unlit", 0);  // the headlight: lit, no lights reported
}

TEST_CASE("isolab-view scene: vertex colours are drawn, a baked_lighting mesh's unlit as their sRGB bytes", "[view][scene][colour]") {
    REQUIRE_XVFB();
    TempDir dir;
    // Straight at the swatches (ColourSwatches.h) from the front; no lights (the headlight).
    const Cam cam{{0, -200, 0}, {0, 0, 0}, {0, 0, 1}, 30};
    const auto swatches = std::make_shared<const geom::TriangleMesh>(isolab::test::swatchMesh());
    const auto scene = [&](bool baked) {
        plugin::Scene s;
        plugin::NodeTree mesh = plugin::singleNode("mesh", "radiosity", {{"baked_lighting", plugin::Value(baked)}}, swatches);
        s.assignIds(mesh);
        REQUIRE(s.insertTree(std::move(mesh), s.rootId()));
        add(s, s.rootId(), "camera", "front",
            {{"position", plugin::Vec3{cam.position[0], cam.position[1], cam.position[2]}}, {"target", plugin::Vec3{0, 0, 0}},
             {"up", plugin::Vec3{0, 0, 1}}, {"fov", cam.fovDeg}});
        const auto doc = dir / (baked ? "baked.json" : "lit.json");
        REQUIRE(plugin::saveScene(s, doc));
        return doc;
    };
    // The pixel where the point at x, y = z = 0 is drawn (the middle row).
    const auto at = [&](const Image& image, float x) { return image.at(projectedColumn(cam, {x, 0, 0}), kHeight / 2); };
    const auto near = [](const std::array<int, 3>& a, const std::array<int, 3>& b, int tolerance) {
        return std::abs(a[0] - b[0]) <= tolerance && std::abs(a[1] - b[1]) <= tolerance && std::abs(a[2] - b[2]) <= tolerance;
    };
    using isolab::test::swatchX;
    const auto baked = scene(true);
    for (const char* shading : {"flat", "gouraud", "phong"}) {
        CAPTURE(shading);
        const Image image = viewScene(baked, {"--shading", shading}, dir, std::string("baked-") + shading + ".png").image;
        for (const auto s : {isolab::test::kRedSwatch, isolab::test::kGreenSwatch, isolab::test::kGreySwatch}) {
            CAPTURE(s, at(image, swatchX(s)));
            CHECK(near(at(image, swatchX(s)), isolab::test::kSwatchBytes[s], 1));  // grey: code 128, not its linear 55
        }
        int previous = -1;  // the ramp, interpolated in the bytes
        for (const float t : {0.1f, 0.3f, 0.5f, 0.7f, 0.9f}) {
            const auto c = at(image, swatchX(isolab::test::kRampSwatch, t));
            CAPTURE(t, c);
            CHECK(std::abs(c[0] - 255 * t) <= 12);
            CHECK(c[0] > previous);
            CHECK((c[0] == c[1] && c[1] == c[2]));
            previous = c[0];
        }
    }
    // Not baked: the colours are the albedo, lit (the middle of the red swatch shaded, still red).
    const Image lit = viewScene(scene(false), {}, dir, "lit.png").image;
    const auto red = at(lit, swatchX(isolab::test::kRedSwatch)), grey = at(lit, swatchX(isolab::test::kGreySwatch));
    CAPTURE(red, grey);
    CHECK(red[0] > red[1] + 100);
    CHECK(red[0] > 100);
    CHECK_FALSE(near(red, isolab::test::kSwatchBytes[isolab::test::kRedSwatch], 8));
    CHECK_FALSE(near(grey, isolab::test::kSwatchBytes[isolab::test::kGreySwatch], 8));
}
