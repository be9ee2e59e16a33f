// isolab-view's command-line contract and its snapshots: silhouettes against the projected size of
// libgeom's tessellated sphere, shading models told apart, line modes, back-face colour, statistics.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "ColourSwatches.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "ViewTestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/Primitives.h"
#include "isolab/geom/Srgb.h"
#include "isolab/geom/VertexCache.h"

using namespace isolab::test::view;

TEST_CASE("isolab-view: --help and --version need no display", "[view][cli]") {
    for (const char* option : {"--help", "--version"}) {
        const ProcessRun r = isolab::test::runProcess(ISOLAB_VIEW, {option}, {{"DISPLAY", ""}});
        CAPTURE(option, r.err);
        CHECK(r.status == 0);
        CHECK(r.out.find("isolab-view") != std::string::npos);
    }
    const ProcessRun help = isolab::test::runProcess(ISOLAB_VIEW, {"--help"});
    CHECK(help.out.find("--snapshot") != std::string::npos);
    CHECK(help.out.find("hidden-line") != std::string::npos);
    CHECK(help.out.find("keys:") != std::string::npos);
}

TEST_CASE("isolab-view: an unreadable mesh is one line naming the file, exit 3", "[view][cli]") {
    TempDir dir;
    const auto garbage = dir / "garbage.ply";
    std::ofstream(garbage) << "this is not a PLY file\n";
    for (const auto& path : {garbage, dir / "missing.stl", dir / "mesh.xyz"}) {
        const ProcessRun r = isolab::test::runProcess(ISOLAB_VIEW, {path.string(), "--snapshot", (dir / "o.png").string()},
                                                      {{"DISPLAY", ""}});
        CAPTURE(path, r.err);
        CHECK(r.status == 3);
        CHECK(r.err.find(path.filename().string()) != std::string::npos);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
        CHECK_FALSE(std::filesystem::exists(dir / "o.png"));
    }
}

TEST_CASE("isolab-view: no display is exit 1 with the remedy", "[view][cli]") {
    TempDir dir;
    const auto mesh = writeTestMesh(geom::icosphere({.radius = 1, .level = 1}), dir, "s.ply");
    const ProcessRun r = isolab::test::runProcess(ISOLAB_VIEW, {mesh.string()}, {{"DISPLAY", ""}});
    CAPTURE(r.err);
    CHECK(r.status == 1);
    CHECK(r.err.find("xvfb-run") != std::string::npos);
    CHECK(r.err.find("LIBGL_ALWAYS_SOFTWARE=1") != std::string::npos);
}

TEST_CASE("isolab-view: sphere silhouette has the projected size", "[view][snapshot]") {
    REQUIRE_XVFB();
    TempDir dir;
    const double r = 10;
    const auto mesh = geom::uvSphere({.radius = r, .rings = 48, .segments = 96});
    const auto path = writeTestMesh(mesh, dir, "sphere.ply");
    const int size = 240;
    SECTION("orthographic: diameter × pixels per mm") {
        const auto s = snapshot(path, {"--width", "240", "--height", "240", "--projection", "orthographic"}, dir);
        const double halfHeight = s.stats["ortho_half_height"].get<double>();
        CHECK(halfHeight == Approx(r * 1.1).epsilon(0.01));
        const double expected = 2 * r * (size / 2.0) / halfHeight;
        const Coverage c = coverage(s.image);
        CAPTURE(expected, c.width(), c.height());
        CHECK(std::abs(c.width() - expected) <= 3);
        CHECK(std::abs(c.height() - expected) <= 3);
        CHECK(std::abs((c.minX + c.maxX) / 2.0 - size / 2.0) <= 2);
        CHECK(std::abs((c.minY + c.maxY) / 2.0 - size / 2.0) <= 2);
        // A disc, not a square: the covered area is π/4 of the bounding box.
        CHECK(double(c.pixels) / (double(c.width()) * c.height()) == Approx(3.14159 / 4).epsilon(0.03));
    }
    SECTION("perspective: the tangent cone from the eye") {
        const auto s = snapshot(path, {"--width", "240", "--height", "240"}, dir);
        const double d = s.stats["distance"].get<double>();
        const double fov = s.stats["fov_y_deg"].get<double>() * 3.14159265358979 / 180;
        const double expected = 2 * (size / 2.0) * std::tan(std::asin(r / d)) / std::tan(fov / 2);
        const Coverage c = coverage(s.image);
        CAPTURE(expected, c.width(), c.height());
        CHECK(std::abs(c.width() - expected) <= 3);
        CHECK(std::abs(c.height() - expected) <= 3);
    }
}

TEST_CASE("isolab-view: statistics match the mesh", "[view][snapshot]") {
    REQUIRE_XVFB();
    TempDir dir;
    const auto a = geom::torus({.majorRadius = 3, .minorRadius = 1, .majorSegments = 40, .minorSegments = 20});
    const auto b = geom::icosphere({.radius = 1, .level = 2});
    const auto pa = writeTestMesh(a, dir, "torus.off"), pb = writeTestMesh(b, dir, "ball.stl");
    const auto png = dir / "two.png";
    const ProcessRun r = runView({pa.string(), pb.string(), "--snapshot", png.string(), "--width", "64", "--height", "48"}, dir);
    INFO(r.err);
    REQUIRE(r.status == 0);
    const auto stats = nlohmann::json::parse(r.out);
    const std::size_t triangles = a.triangleCount() + b.triangleCount();
    CHECK(stats["triangles"].get<std::size_t>() == triangles);
    CHECK(stats["indices"].get<std::size_t>() == 3 * triangles);
    CHECK(stats["vertices"].get<std::size_t>() == a.vertexCount() + b.vertexCount());
    const double sent = stats["vertices_sent"].get<double>();
    // Every vertex is transformed at least once; the cache keeps it well below 3 per triangle.
    CHECK(sent >= double(a.vertexCount() + b.vertexCount()));
    CHECK(sent < 1.2 * double(triangles));
    CHECK(stats["fps_estimate"].get<double>() > 0);
    const Image img = readPng(png);
    CHECK(img.width == 64);
    CHECK(img.height == 48);

    // --no-reorder reports the files' own order through the same cache model.
    const ProcessRun plain = runView({pa.string(), "--snapshot", png.string(), "--no-reorder"}, dir);
    REQUIRE(plain.status == 0);
    const auto torusMesh = geom::readMesh(pa);
    REQUIRE(torusMesh);
    const double expected = geom::verticesPerTriangle(torusMesh->triangles, torusMesh->vertexCount()) *
                            double(torusMesh->triangleCount());
    CHECK(nlohmann::json::parse(plain.out)["vertices_sent"].get<double>() == Approx(expected).margin(1));
}

TEST_CASE("isolab-view: flat faces are constant, Gouraud and Phong are smooth and differ", "[view][snapshot]") {
    REQUIRE_XVFB();
    TempDir dir;
    const auto mesh = geom::uvSphere({.radius = 1, .rings = 8, .segments = 16});
    const auto path = writeTestMesh(mesh, dir, "coarse.ply");
    std::map<std::string, Image> images;
    for (const char* shading : {"flat", "gouraud", "phong"})
        images[shading] = snapshot(path, {"--width", "200", "--height", "200", "--shading", shading}, dir,
                                   std::string(shading) + ".png").image;
    auto distinctColours = [](const Image& img) {
        std::set<std::array<int, 3>> colours;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                if (!isBackground(img, x, y)) colours.insert(img.at(x, y));
        return colours.size();
    };
    const std::size_t flat = distinctColours(images["flat"]);
    const std::size_t gouraud = distinctColours(images["gouraud"]);
    const std::size_t phong = distinctColours(images["phong"]);
    CAPTURE(flat, gouraud, phong, mesh.triangleCount());
    // At most one colour per triangle (about half are visible), few more for rounding.
    CHECK(flat <= mesh.triangleCount());
    CHECK(gouraud > 4 * flat);
    CHECK(phong > 4 * flat);
    // Same silhouette, different interior.
    CHECK(coverage(images["flat"]).pixels == coverage(images["phong"]).pixels);
    double diff = 0;
    const Image& g = images["gouraud"];
    const Image& p = images["phong"];
    int maxG = 0, maxP = 0;
    for (std::size_t i = 0; i < g.rgb.size(); ++i) {
        diff += std::abs(int(g.rgb[i]) - int(p.rgb[i]));
        maxG = std::max<int>(maxG, g.rgb[i]);
        maxP = std::max<int>(maxP, p.rgb[i]);
    }
    diff /= double(coverage(g).pixels * 3);
    CAPTURE(diff, maxG, maxP);
    CHECK(diff > 1.0);
    // Per-pixel lighting keeps the specular peak that per-vertex lighting smears across faces.
    CHECK(maxP >= maxG);
}

TEST_CASE("isolab-view: wireframe is mostly background, hidden-line draws fewer edges", "[view][snapshot]") {
    REQUIRE_XVFB();
    TempDir dir;
    const auto path = writeTestMesh(geom::torus({.majorRadius = 2, .minorRadius = 0.6, .majorSegments = 24, .minorSegments = 12}),
                                    dir, "torus.ply");
    const auto solid = snapshot(path, {"--width", "256", "--height", "256"}, dir, "solid.png");
    const auto wire = snapshot(path, {"--width", "256", "--height", "256", "--mode", "wireframe"}, dir, "wire.png");
    const auto hidden = snapshot(path, {"--width", "256", "--height", "256", "--mode", "hidden-line"}, dir, "hidden.png");
    const double total = 256.0 * 256.0;
    const std::size_t wirePixels = coverage(wire.image).pixels, hiddenPixels = coverage(hidden.image).pixels;
    CAPTURE(coverage(solid.image).pixels, wirePixels, hiddenPixels);
    CHECK(wirePixels > 500);
    CHECK(wirePixels < 0.5 * coverage(solid.image).pixels);
    CHECK(total - double(wirePixels) > 0.8 * total);
    CHECK(hiddenPixels > 300);
    CHECK(hiddenPixels < wirePixels);
}

TEST_CASE("isolab-view: back faces of an open mesh have their own colour", "[view][snapshot]") {
    REQUIRE_XVFB();
    TempDir dir;
    const auto path = writeTestMesh(geom::disc({.radius = 1, .segments = 48}), dir, "disc.ply");
    auto meanColour = [](const Image& img) {
        std::array<double, 3> sum{0, 0, 0};
        std::size_t n = 0;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                if (!isBackground(img, x, y)) {
                    const auto c = img.at(x, y);
                    for (int i = 0; i < 3; ++i) sum[i] += c[i];
                    ++n;
                }
        REQUIRE(n > 1000);
        for (auto& s : sum) s /= double(n);
        return sum;
    };
    for (const char* shading : {"flat", "gouraud", "phong"}) {
        CAPTURE(shading);
        const auto above = meanColour(snapshot(path, {"--width", "160", "--height", "160", "--elevation", "60", "--shading", shading}, dir).image);
        const auto below = meanColour(snapshot(path, {"--width", "160", "--height", "160", "--elevation", "-60", "--shading", shading}, dir).image);
        const auto plain = meanColour(snapshot(path, {"--width", "160", "--height", "160", "--elevation", "-60", "--shading", shading,
                                                      "--no-back-colour"}, dir).image);
        CAPTURE(above, below, plain);
        CHECK(above[2] > above[0]);         // front: blue-grey
        CHECK(below[0] > below[2] + 60);    // back: orange
        CHECK(plain[2] > plain[0]);         // back faces in the front colour on request
    }
}

TEST_CASE("isolab-view: a snapshot that cannot be written is exit 4 and leaves nothing", "[view][snapshot]") {
    REQUIRE_XVFB();
    TempDir dir;
    const auto path = writeTestMesh(geom::icosphere({.radius = 1, .level = 1}), dir, "s.ply");
    const ProcessRun r = runView({path.string(), "--snapshot", (dir / "no" / "such" / "dir.png").string()}, dir);
    CAPTURE(r.err);
    CHECK(r.status == 4);
    CHECK(r.err.find("dir.png") != std::string::npos);
}

TEST_CASE("isolab-view: a PLY file's vertex colours are drawn, lit, their sRGB bytes as the albedo", "[view][snapshot][colour]") {
    REQUIRE_XVFB();
    TempDir dir;
    // The swatches (ColourSwatches.h) from the front, orthographic: each pixel column is one x.
    const geom::TriangleMesh swatches = isolab::test::swatchMesh();
    const auto path = writeTestMesh(swatches, dir, "swatches.ply");  // 8-bit sRGB red, green, blue
    const std::vector<std::string> front = {"--width", "400", "--height", "400", "--projection", "orthographic",
                                            "--azimuth", "0", "--elevation", "0"};
    const Snapshot s = snapshot(path, front, dir, "swatches.png");
    const double centreX = s.stats["centre"][0].get<double>(), halfWidth = s.stats["ortho_half_height"].get<double>();
    const auto at = [&](const Image& image, float x) { return image.at(int(200 + (x - centreX) / halfWidth * 200), 200); };
    using isolab::test::swatchX;
    // Lit by the headlight, in linear light, written sRGB-encoded: the face straight on (view-space
    // normal +z, orthographic eye +z), so every swatch's linear colour is its linear albedo (the
    // file's bytes decoded) times the ambient + diffuse factor f, plus the same faint highlight h.
    // Lighting the bytes instead (no gamma) would give red 199 and grey 100 where these give 229, 114.
    const double nl = 1 / std::sqrt(0.4 * 0.4 + 0.5 * 0.5 + 1.0);  // n . l, l = normalize(-0.4, 0.5, 1)
    const double f = 0.15 + 0.75 * nl, h = 0.45 * std::pow(nl, 40.0);  // r . v = 2 (n . l) - n . l
    const auto shown = [&](double linearAlbedo) { return 255 * geom::srgbFromLinear(linearAlbedo * f + h); };
    const auto red = at(s.image, swatchX(isolab::test::kRedSwatch)), green = at(s.image, swatchX(isolab::test::kGreenSwatch));
    const auto grey = at(s.image, swatchX(isolab::test::kGreySwatch));
    CAPTURE(red, green, grey, f, h);
    CHECK(red[0] == Approx(shown(1.0)).margin(2));
    CHECK(red[1] == red[2]);
    CHECK(red[1] == Approx(shown(0.0)).margin(2));
    CHECK(green[1] == Approx(red[0]).margin(1));
    CHECK(green[0] < 10);
    CHECK(grey[0] == Approx(shown(geom::linearFromSrgbByte(128))).margin(2));  // the grey's albedo: code 128
    CHECK((grey[0] == grey[1] && grey[1] == grey[2]));
    int previous = -1;  // the ramp, interpolated in the file's bytes, then decoded and lit
    for (const float t : {0.1f, 0.3f, 0.5f, 0.7f, 0.9f}) {
        const auto c = at(s.image, swatchX(isolab::test::kRampSwatch, t));
        CAPTURE(t, c);
        CHECK(c[0] == Approx(shown(geom::linearFromSrgb(t))).margin(12));
        CHECK(c[0] > previous);
        previous = c[0];
    }

    // The same file without colours: the viewer's own front colour (pale blue-grey) everywhere.
    geom::TriangleMesh plain = swatches;
    plain.colours.clear();
    const Snapshot p = snapshot(writeTestMesh(plain, dir, "plain.ply"), front, dir, "plain.png");
    const auto a = at(p.image, swatchX(isolab::test::kRedSwatch)), b = at(p.image, swatchX(isolab::test::kGreenSwatch));
    CAPTURE(a, b);
    CHECK(a == b);
    CHECK(a[2] > a[0]);
}
