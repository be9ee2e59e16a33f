// Adaptive supersampling (RenderOptions::adaptive, POV-Ray's method 1 idea): on a flat-shaded sphere
// against a flat background, only pixels on the silhouette are supersampled, those get exactly the
// full N×N pattern's value, and every other pixel equals the full render's (to 1e-12).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <mutex>
#include <numbers>

#include <nlohmann/json.hpp>

#include "Primitives.h"
#include "Renderer.h"
#include "RunProcess.h"
#include "TempDir.h"

using namespace isolab::raytracer;

namespace {

/// A sphere of radius 1 at the origin, seen from z = −6: ambient 1, diffuse 0, no lights, so every
/// ray that meets it has exactly the sphere's colour and every other ray the background's.
RenderScene flatSphere() {
    RenderScene scene;
    scene.camera = {{0, 0, -6}, {0, 0, 0}, {0, 1, 0}, 40};
    scene.background = {0.1, 0.1, 0.1};
    auto m = std::make_shared<Material>();
    m->colour = {0.8, 0.3, 0.2};
    m->ambient = 1;
    m->diffuse = 0;
    scene.add(std::make_shared<Sphere>(1), m);
    scene.prepare();
    return scene;
}

double channelDifference(const Rgb& a, const Rgb& b) { return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)}); }

}  // namespace

TEST_CASE("adaptive supersampling casts far fewer rays and differs from full N×N only at the silhouette", "[raytracer][adaptive]") {
    const RenderScene scene = flatSphere();
    constexpr int w = 64, h = 48, n = 4;
    RenderOptions full;
    full.width = w;
    full.height = h;
    full.samplesPerAxis = n;
    full.threads = 2;
    RenderOptions adaptive = full;
    adaptive.adaptive = true;
    RenderStats fullStats, adaptiveStats;
    const Image a = render(scene, full, fullStats);
    const Image b = render(scene, adaptive, adaptiveStats);

    CHECK(fullStats.primaryRays == std::uint64_t{w} * h * n * n);
    CHECK(fullStats.supersampledPixels == std::uint64_t{w} * h);
    // Every pixel corner once (the tiles share their edges' corners), plus N² for each supersampled
    // pixel; no secondary rays in this scene.
    CHECK(adaptiveStats.primaryRays == std::uint64_t{w + 1} * (h + 1) + adaptiveStats.supersampledPixels * n * n);
    CHECK(adaptiveStats.rays == adaptiveStats.primaryRays);
    CHECK(adaptiveStats.supersampledPixels > 0);
    CHECK(adaptiveStats.primaryRays * 4 < fullStats.primaryRays);

    // The silhouette is the cone of half-angle asin(1/6) about the view axis; one pixel spans
    // about 2 tan(20°)/64 radians.
    const double silhouette = std::asin(1.0 / 6.0);
    const double pixelAngle = 2 * std::tan(20 * std::numbers::pi / 180) / w;
    int differing = 0, nearEdge = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Ray r = primaryRay(scene.camera, w, h, x + 0.5, y + 0.5);
            const double angle = std::acos(std::clamp(r.direction.z, -1.0, 1.0));
            const bool edge = std::abs(angle - silhouette) < 1.5 * pixelAngle;
            nearEdge += edge;
            const double d = channelDifference(a.at(x, y), b.at(x, y));
            if (d <= 1e-12) continue;  // the same up to the rounding of the two averages
            ++differing;
            CAPTURE(x, y, angle, d);
            CHECK(edge);  // away from the silhouette the images are identical
            CHECK(d <= 0.7 + 1e-12);  // at most the sphere/background contrast
        }
    CHECK(nearEdge > 0);
    // A supersampled pixel has exactly the full pattern's value, so only pixels whose corners all
    // agree while a sub-sample disagrees (the silhouette bulging between corners) can differ.
    CHECK(differing < nearEdge);
    CHECK(adaptiveStats.supersampledPixels <= static_cast<std::uint64_t>(nearEdge));
}

TEST_CASE("adaptive supersampling hands every tile over once and is plain sampling at N = 1", "[raytracer][adaptive]") {
    const RenderScene scene = flatSphere();
    RenderOptions options;
    options.width = 40;
    options.height = 20;
    options.samplesPerAxis = 3;
    options.adaptive = true;
    options.threads = 2;
    std::vector<int> covered(40 * 20, 0);
    std::mutex m;
    options.onTile = [&](const Image&, int x0, int y0, int x1, int y1) {
        const std::lock_guard lock(m);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) ++covered[static_cast<std::size_t>(y * 40 + x)];
    };
    RenderStats stats;
    (void)render(scene, options, stats);
    for (int c : covered) CHECK(c == 1);

    RenderOptions one = options;
    one.onTile = {};
    one.samplesPerAxis = 1;
    RenderOptions plain = one;
    plain.adaptive = false;
    RenderStats s1, s2;
    const Image a = render(scene, one, s1);
    const Image b = render(scene, plain, s2);
    CHECK(s1.primaryRays == 40u * 20u);
    for (std::size_t i = 0; i < a.pixels.size(); ++i) CHECK(channelDifference(a.pixels[i], b.pixels[i]) <= 1e-12);
}

TEST_CASE("render verb: --adaptive reports fewer primary rays than --aa N alone, and a bad threshold is refused", "[raytracer][adaptive][cli]") {
    isolab::test::TempDir dir;
    const auto scene = dir / "scene.pov";
    std::ofstream(scene) << "camera { location <0, 0, -6> look_at <0, 0, 0> angle 40 }\n"
                            "background { color rgb <0.1, 0.1, 0.1> }\n"
                            "sphere { 0, 1 pigment { color rgb <0.8, 0.3, 0.2> } finish { ambient 1 diffuse 0 } }\n";
    auto run = [&](std::vector<std::string> extra) {
        std::vector<std::string> args{"render", scene.string(), "-o", (dir / "out.png").string(), "--width", "64", "--height", "48", "--aa", "3", "--threads", "2"};
        args.insert(args.end(), extra.begin(), extra.end());
        return isolab::test::runProcess(ISOLAB_CLI, args, {{"ISOLAB_PLUGIN_PATH", ISOLAB_RAYTRACER_PLUGIN_DIR}});
    };
    const auto full = run({});
    INFO(full.out << full.err);
    REQUIRE(full.status == 0);
    const auto adaptive = run({"--adaptive"});
    INFO(adaptive.out << adaptive.err);
    REQUIRE(adaptive.status == 0);
    const auto a = nlohmann::json::parse(full.out), b = nlohmann::json::parse(adaptive.out);
    CHECK(a["primary_rays"].get<std::int64_t>() == 64 * 48 * 9);
    CHECK(a["adaptive"] == false);
    CHECK(b["adaptive"] == true);
    CHECK(b["supersampled_pixels"].get<std::int64_t>() > 0);
    CHECK(b["primary_rays"].get<std::int64_t>() * 4 < a["primary_rays"].get<std::int64_t>());
    const auto bad = run({"--adaptive", "--aa-threshold", "-1"});
    CHECK(bad.status == 2);
    CHECK(bad.err.find("aa-threshold") != std::string::npos);
}
