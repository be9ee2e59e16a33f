// Image regression of Isolab's ray tracer against POV-Ray 3.7, the peer program: small scenes of the
// POV subset (docs/raytracer-pov-subset.md) rendered by `povray` (a child process) and by
// `isolab-cli render`, both 120×90, one sample per pixel, one thread. Each scene is rendered twice
// by each program:
//  - flat: every object in its own palette colour with ambient 1 and diffuse 0 on a black
//    background, so each pixel names the object seen there (or none). The two object-ID maps must be
//    equal at every pixel that is not next to an ID edge in either image (an edge may move by one
//    pixel: the programs find the same surface with different arithmetic);
//  - shaded: the scene's own finish, lights, shadows, reflection and refraction. On the pixels not
//    next to an ID edge the 8-bit sRGB channels are compared with the tolerance below.
//
// Set ISOLAB_POVRAY_COMPARE_KEEP=DIR to keep the scenes, images and logs in DIR.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/PngFile.h"

namespace fs = std::filesystem;
using namespace isolab;

namespace {

constexpr int kWidth = 120, kHeight = 90;

// The colour tolerance on interior pixels (8-bit sRGB, per channel), from the measured agreement
// (docs/raytracer-pov-subset.md, "Agreement with POV-Ray 3.7"): both programs evaluate POV-Ray
// 3.7's shading formulas in double precision and quantise the same way, so 8 of the 9 scenes agree
// to the level nearly everywhere (mean 0 to 0.011, every interior pixel within 1 level). What is
// left are pixels where a shadow, reflected or refracted edge (not an object edge, so not excluded)
// passes a pixel centre that the two programs put on opposite sides, and in "defaults_tir" POV-Ray's
// default camera, whose picture is 0.25% taller than Isolab's (right 1.33 over up 1 at 4:3): 0.22%
// of its interior off by more than 1 level, mean 0.072. The bounds leave 3× (mean) and 4×
// (outliers) of headroom, and each shading fault found so far failed one of them: highlights dimmed
// by transparency (glass: mean 0.31, 1.5% outliers), specular as phong_size 5 (quadrics: 1.5%
// outliers), total internal reflection filtered (defaults_tir: mean 0.47, 4.2% outliers).
constexpr double kMeanTolerance = 0.25;     // mean |difference| over interior pixel channels
constexpr double kCloseFraction = 0.99;     // at least this share of interior pixels ...
constexpr int kCloseLevels = 1;             // ... has every channel within this many levels
constexpr double kMaskInteriorShare = 0.5;  // sanity: most pixels are not ID edges

struct Rgb8 {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // rows top to bottom
    const std::uint8_t* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

/// Reads the PNGs isolab-cli writes (libpng, through libgeom's readPng) as 8-bit RGB.
Rgb8 readPng(const fs::path& path) {
    auto png = geom::readPng(path, 3);
    INFO(png.errorText());
    REQUIRE(png);
    return {png->width, png->height, std::move(png->pixels)};
}

/// Decodes POV-Ray's +FP8 output: binary PPM (P6), maxval 255, '#' comment lines in the header.
Rgb8 readPpm(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    INFO(path.string());
    REQUIRE(in);
    auto skip = [&] {
        for (int c = in.peek(); c == '#' || std::isspace(c); c = in.peek()) {
            if (c == '#') {
                std::string comment;
                std::getline(in, comment);
            } else {
                in.get();
            }
        }
    };
    std::string magic;
    in >> magic;
    REQUIRE(magic == "P6");
    Rgb8 image;
    int maxval = 0;
    skip();
    in >> image.width;
    skip();
    in >> image.height;
    skip();
    in >> maxval;
    in.get();
    REQUIRE(in);
    REQUIRE(maxval == 255);
    image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
    in.read(reinterpret_cast<char*>(image.rgb.data()), static_cast<std::streamsize>(image.rgb.size()));
    REQUIRE(in.gcount() == static_cast<std::streamsize>(image.rgb.size()));
    return image;
}

/// One object: POV text with "$M" where the material goes (inside its braces).
struct Object {
    std::string text;
    std::string material;
};

struct Scene {
    std::string name;
    std::string settings;  // camera, lights, global_settings, background
    std::vector<Object> objects;
};

/// Flat palette colours, components in {0, 0.5, 1}; black (0) is the background.
std::array<double, 3> paletteColour(std::size_t id) {
    const int code = static_cast<int>(id);  // base-3 digits, 1..26
    return {(code % 3) * 0.5, (code / 3 % 3) * 0.5, (code / 9 % 3) * 0.5};
}

std::string povText(const Scene& scene, bool flat) {
    std::string s = "#version 3.7;\n";
    if (flat) s += "global_settings { assumed_gamma 1.0 }\nbackground { color rgb 0 }\n";
    std::istringstream settings(scene.settings);
    for (std::string line; std::getline(settings, line);)
        if (!flat || line.rfind("camera", 0) == 0) s += line + "\n";
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        std::string material = scene.objects[i].material;
        if (flat) {
            const auto c = paletteColour(i + 1);
            std::ostringstream m;
            m << "pigment { color rgb <" << c[0] << ", " << c[1] << ", " << c[2] << "> } finish { ambient 1 diffuse 0 }";
            material = m.str();
        }
        std::string text = scene.objects[i].text;
        const auto at = text.find("$M");
        REQUIRE(at != std::string::npos);
        s += text.replace(at, 2, material) + "\n";
    }
    return s;
}

/// The object ID at each pixel of a flat render: the nearest palette colour (0: background); -1
/// when no palette colour is within 3 levels per channel.
std::vector<int> objectIds(const Rgb8& image, std::size_t objects) {
    std::vector<std::array<int, 3>> palette{{0, 0, 0}};
    auto srgb8 = [](double v) { return v == 0 ? 0 : v == 1 ? 255 : 188; };  // sRGB of 0.5 is 187.5
    for (std::size_t i = 1; i <= objects; ++i) {
        const auto c = paletteColour(i);
        palette.push_back({srgb8(c[0]), srgb8(c[1]), srgb8(c[2])});
    }
    std::vector<int> ids(static_cast<std::size_t>(image.width) * image.height, -1);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* p = image.at(x, y);
            for (std::size_t k = 0; k < palette.size(); ++k) {
                bool near = true;
                for (int c = 0; c < 3; ++c) near = near && std::abs(p[c] - palette[k][c]) <= 3;
                if (near) ids[static_cast<std::size_t>(y) * image.width + x] = static_cast<int>(k);
            }
        }
    return ids;
}

/// Pixels with an 8-neighbour of another ID.
std::vector<bool> edges(const std::vector<int>& ids) {
    std::vector<bool> edge(ids.size(), false);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int u = x + dx, v = y + dy;
                    if (u < 0 || v < 0 || u >= kWidth || v >= kHeight) continue;
                    if (ids[static_cast<std::size_t>(v) * kWidth + u] != ids[static_cast<std::size_t>(y) * kWidth + x])
                        edge[static_cast<std::size_t>(y) * kWidth + x] = true;
                }
    return edge;
}

struct Renders {
    Rgb8 flat, shaded;
};

Renders renderWithPovray(const Scene& scene, const fs::path& dir) {
    Renders out;
    for (const bool flat : {true, false}) {
        const std::string base = scene.name + (flat ? ".flat" : "");
        std::ofstream(dir / (base + ".pov")) << povText(scene, flat);
        // POV-Ray 3.7 as a peer: run in the scene folder (its default I/O restrictions permit
        // writing there), HOME there too so no user's ~/.povray settings apply; binary PPM with sRGB
        // file gamma (assumed_gamma 1.0: linear colours, like Isolab), no display, antialiasing
        // off, one render thread, bounded in time. -V: not verbose (the log keeps any error).
        const std::string command = "cd " + test::shellQuote(dir.string()) + " && HOME=" + test::shellQuote(dir.string()) +
                                    " timeout 120 " + test::shellQuote(ISOLAB_POVRAY) + " +I" + test::shellQuote(base + ".pov") +
                                    " +O" + test::shellQuote(base + ".povray.ppm") + " +FP8 +W" + std::to_string(kWidth) + " +H" +
                                    std::to_string(kHeight) + " -D -A +WT1 -V File_Gamma=sRGB >" + test::shellQuote(base + ".povray.log") +
                                    " 2>&1";
        const test::ProcessRun run = test::runProcess("/bin/sh", {"-c", command});
        std::ifstream log(dir / (base + ".povray.log"));
        const std::string logText((std::istreambuf_iterator<char>(log)), {});
        INFO("povray log:\n" << logText);
        REQUIRE(run.status == 0);
        (flat ? out.flat : out.shaded) = readPpm(dir / (base + ".povray.ppm"));
    }
    return out;
}

Renders renderWithIsolab(const Scene& scene, const fs::path& dir) {
    Renders out;
    for (const bool flat : {true, false}) {
        const std::string base = scene.name + (flat ? ".flat" : "");
        const fs::path png = dir / (base + ".isolab.png");
        const test::ProcessRun run = test::runProcess(ISOLAB_CLI, {"render", (dir / (base + ".pov")).string(), "-o", png.string(), "--width",
                                                                   std::to_string(kWidth), "--height", std::to_string(kHeight), "--aa", "1",
                                                                   "--threads", "1"},
                                                   {{"ISOLAB_PLUGIN_PATH", ISOLAB_RAYTRACER_PLUGIN_DIR}});
        INFO(run.out << run.err);
        REQUIRE(run.status == 0);
        (flat ? out.flat : out.shaded) = readPng(png);
    }
    return out;
}

void compareWithPovray(const Scene& scene) {
    test::TempDir temp;
    const char* keepDir = std::getenv("ISOLAB_POVRAY_COMPARE_KEEP");
    const fs::path dir = keepDir ? fs::path(keepDir) : temp.path();
    fs::create_directories(dir);
    const Renders pov = renderWithPovray(scene, dir);
    const Renders iso = renderWithIsolab(scene, dir);
    for (const Rgb8* image : {&pov.flat, &pov.shaded, &iso.flat, &iso.shaded}) {
        REQUIRE(image->width == kWidth);
        REQUIRE(image->height == kHeight);
    }

    // (a) Coverage: the object-ID maps agree away from ID edges.
    const std::vector<int> povIds = objectIds(pov.flat, scene.objects.size()), isoIds = objectIds(iso.flat, scene.objects.size());
    const std::vector<bool> povEdges = edges(povIds), isoEdges = edges(isoIds);
    std::size_t interior = 0, idMismatches = 0, unclassified = 0, firstMismatch = 0;
    std::vector<std::size_t> seen(scene.objects.size() + 1, 0);
    std::vector<bool> isInterior(povIds.size(), false);
    for (std::size_t i = 0; i < povIds.size(); ++i) {
        if (povIds[i] < 0 || isoIds[i] < 0) ++unclassified;
        if (povEdges[i] || isoEdges[i]) continue;
        isInterior[i] = true;
        ++interior;
        if (povIds[i] != isoIds[i]) {
            if (idMismatches++ == 0) firstMismatch = i;
        } else if (povIds[i] >= 0) {
            ++seen[static_cast<std::size_t>(povIds[i])];
        }
    }

    // (b) Colour on the interior pixels.
    double sum = 0;
    int worst = 0;
    std::size_t close = 0, worstPixel = 0;
    for (std::size_t i = 0; i < isInterior.size(); ++i) {
        if (!isInterior[i]) continue;
        int pixelWorst = 0;
        for (std::size_t c = 0; c < 3; ++c) {
            const int d = std::abs(int(pov.shaded.rgb[3 * i + c]) - int(iso.shaded.rgb[3 * i + c]));
            sum += d;
            pixelWorst = std::max(pixelWorst, d);
        }
        if (pixelWorst <= kCloseLevels) ++close;
        if (pixelWorst > worst) {
            worst = pixelWorst;
            worstPixel = i;
        }
    }
    const double mean = interior ? sum / (3.0 * interior) : 0;
    const double closeShare = interior ? static_cast<double>(close) / interior : 0;
    std::ostringstream figures;
    figures << scene.name << ": interior " << interior << " of " << povIds.size() << " pixels, ID mismatches " << idMismatches;
    if (idMismatches)
        figures << " (first at x " << firstMismatch % kWidth << ", y " << firstMismatch / kWidth << ": povray " << povIds[firstMismatch] << ", isolab "
                << isoIds[firstMismatch] << ")";
    figures << ", unclassified " << unclassified << "; colour mean |d| " << mean << ", within " << kCloseLevels << " levels " << closeShare * 100
            << "%, worst " << worst << " at x " << worstPixel % kWidth << ", y " << worstPixel / kWidth;
    const std::uint8_t *pw = pov.shaded.at(static_cast<int>(worstPixel % kWidth), static_cast<int>(worstPixel / kWidth)),
                       *iw = iso.shaded.at(static_cast<int>(worstPixel % kWidth), static_cast<int>(worstPixel / kWidth));
    figures << " (povray " << int(pw[0]) << " " << int(pw[1]) << " " << int(pw[2]) << ", isolab " << int(iw[0]) << " " << int(iw[1]) << " "
            << int(iw[2]) << ")";
    std::cout << figures.str() << '\n';
    INFO(figures.str());

    CHECK(unclassified == 0);
    CHECK(static_cast<double>(interior) >= kMaskInteriorShare * static_cast<double>(povIds.size()));
    CHECK(idMismatches == 0);
    for (std::size_t id = 1; id < seen.size(); ++id) {
        INFO("object " << id << " (" << scene.objects[id - 1].text << ") covers no interior pixel: the scene does not test it");
        CHECK(seen[id] > 0);
    }
    CHECK(mean <= kMeanTolerance);
    CHECK(closeShare >= kCloseFraction);
}

// A 4:3 camera: POV-Ray's right vector sets its aspect ratio, Isolab's comes from the image size.
const char* kLights = "light_source { <-5, 8, -6> color rgb <1, 1, 1> }\nlight_source { <6, 5, -3> color rgb <0.5, 0.45, 0.3> }\n";

}  // namespace

TEST_CASE("raytracer matches POV-Ray 3.7: spheres on a plane, two lights, shadows, phong", "[raytracer][povray]") {
    compareWithPovray({"shadows",
                       // No look_at: POV-Ray looks along +z from the location.
                       std::string("camera { location <0, 1.6, -7> right x*4/3 angle 60 }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 }\nbackground { color rgb <0.1, 0.1, 0.15> }\n",
                       {{"plane { y, 0 $M }", "pigment { color rgb <0.8, 0.8, 0.8> }"},
                        {"sphere { <-1.2, 1, 0>, 1 $M }", "pigment { color rgb <0.9, 0.2, 0.2> } finish { phong 0.8 phong_size 60 }"},
                        {"sphere { <1.2, 0.7, -0.5>, 0.7 $M }", "pigment { color rgb <0.2, 0.8, 0.3> } finish { phong 0.5 }"}}});
}

TEST_CASE("raytracer matches POV-Ray 3.7: box, closed and open cylinders, cone", "[raytracer][povray]") {
    compareWithPovray({"quadrics",
                       std::string("camera { location <0, 3, -8> look_at <0, 0.6, 0> right x*4/3 angle 50 }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 }\nbackground { color rgb <0.1, 0.1, 0.15> }\n",
                       {{"plane { y, 0 $M }", "pigment { color rgb <0.7, 0.7, 0.6> }"},
                        {"box { <-3.2, 0, -0.6>, <-1.8, 1.2, 0.6> $M }", "pigment { color rgb <0.2, 0.3, 0.9> } finish { phong 0.4 }"},
                        {"cylinder { <-0.7, 0, 0>, <-0.7, 1.5, 0>, 0.6 $M }", "pigment { color rgb <0.9, 0.6, 0.1> } finish { specular 0.6 }"},
                        {"cylinder { <0.8, 0.6, -1>, <0.8, 1.4, 0.6>, 0.5 open $M }", "pigment { color rgb <0.3, 0.8, 0.8> }"},
                        {"cone { <2.4, 0, 0>, 0.8, <2.4, 1.6, 0>, 0.2 $M }", "pigment { color rgb <0.8, 0.3, 0.7> } finish { phong 0.6 phong_size 20 }"}}});
}

TEST_CASE("raytracer matches POV-Ray 3.7: disc with a hole, torus, polygon", "[raytracer][povray]") {
    compareWithPovray({"flat_shapes",
                       std::string("camera { location <0, 4, -7> look_at <0, 0.5, 0> right x*4/3 angle 55 }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 }\nbackground { color rgb <0.1, 0.1, 0.15> }\n",
                       {{"plane { y, -0.01 $M }", "pigment { color rgb <0.6, 0.6, 0.6> }"},
                        {"disc { <-2.2, 0.5, 0>, <0, 1, -1>, 1.1, 0.4 $M }", "pigment { color rgb <0.9, 0.8, 0.2> }"},
                        {"torus { 1, 0.3 rotate <-30, 0, 0> translate <0.4, 0.6, 0.5> $M }", "pigment { color rgb <0.3, 0.5, 0.9> } finish { phong 0.7 }"},
                        {"polygon { 5, <0, 0>, <1.2, 0>, <1.5, 1>, <0.6, 1.6>, <-0.2, 1> rotate <0, -20, 0> translate <2, 0, -0.5> $M }",
                         "pigment { color rgb <0.2, 0.8, 0.3> }"}}});
}

TEST_CASE("raytracer matches POV-Ray 3.7: CSG difference and intersection", "[raytracer][povray]") {
    compareWithPovray({"csg",
                       std::string("camera { location <3, 3.5, -6> look_at <0, 0.5, 0> right x*4/3 angle 55 }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 }\nbackground { color rgb <0.05, 0.05, 0.08> }\n",
                       {{"plane { y, -1 $M }", "pigment { color rgb <0.6, 0.6, 0.5> }"},
                        {"difference { box { <-1, -1, -1>, <1, 1, 1> } sphere { <0, 1, 0>, 0.9 } cylinder { <-2, 0, 0>, <2, 0, 0>, 0.4 } "
                         "translate <-1.3, 0, 0> $M }",
                         "pigment { color rgb <0.85, 0.55, 0.2> } finish { phong 0.6 phong_size 50 }"},
                        {"intersection { sphere { <0, 0, 0>, 1.2 } box { <-0.9, -0.9, -0.9>, <0.9, 0.9, 0.9> } rotate <0, 30, 0> "
                         "translate <1.6, -0.1, 0.5> $M }",
                         "pigment { color rgb <0.3, 0.5, 0.9> } finish { phong 0.5 }"}}});
}

TEST_CASE("raytracer matches POV-Ray 3.7: reflective sphere", "[raytracer][povray]") {
    compareWithPovray({"reflection",
                       std::string("camera { location <0, 2, -7> look_at <0, 1, 0> right x*4/3 angle 55 }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 max_trace_level 5 }\nbackground { color rgb <0.2, 0.3, 0.5> }\n",
                       {{"plane { y, 0 $M }", "pigment { color rgb <0.8, 0.8, 0.8> } finish { reflection 0.2 }"},
                        {"sphere { <0, 1.2, 0>, 1.2 $M }", "pigment { color rgb <0.9, 0.9, 0.95> } finish { reflection 0.6 phong 0.9 phong_size 120 }"},
                        {"box { <-3, 0, -1>, <-2, 1, 0> $M }", "pigment { color rgb <0.9, 0.1, 0.1> }"},
                        {"box { <2, 0, -1>, <3, 1.5, 0> $M }", "pigment { color rgb <0.1, 0.8, 0.2> }"}}});
}

TEST_CASE("raytracer matches POV-Ray 3.7: glass sphere (refraction, ior 1.5) and its shadow", "[raytracer][povray]") {
    compareWithPovray({"glass",
                       std::string("camera { location <0, 1.5, -6> look_at <0, 0.8, 0> right x*4/3 angle 50 }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 max_trace_level 8 }\nbackground { color rgb <0.3, 0.4, 0.6> }\n",
                       {{"plane { y, 0 $M }", "pigment { color rgb <0.9, 0.85, 0.7> }"},
                        {"box { <-3, 0, 3>, <-0.75, 2.5, 3.5> $M }", "pigment { color rgb <0.9, 0.1, 0.1> }"},
                        {"box { <0.75, 0, 3>, <3, 2.5, 3.5> $M }", "pigment { color rgb <0.1, 0.2, 0.9> }"},
                        {"sphere { <0, 1, 0>, 1 $M }",
                         "pigment { color rgbt <1, 1, 1, 0.9> } finish { ambient 0 diffuse 0.1 phong 0.9 phong_size 200 reflection 0.1 } interior { ior 1.5 }"},
                        {"sphere { <1.9, 0.5, -0.8>, 0.5 $M }", "pigment { color rgbf <0.4, 1, 0.4, 0.8> } interior { ior 1.3 }"}}});
}

TEST_CASE("raytracer matches POV-Ray 3.7: anisotropic scale, rotations and translations", "[raytracer][povray]") {
    compareWithPovray({"transforms",
                       // With look_at POV-Ray ignores up's direction (it rolls by sky, y); up's length stays 1 here.
                       std::string("camera { location <1, 3, -7> look_at <0, 0.8, 0> up <0.6, 0.8, 0> right x*4/3 angle 55 }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 }\nbackground { color rgb <0.1, 0.1, 0.15> }\n",
                       {{"plane { y, 0 $M }", "pigment { color rgb <0.7, 0.7, 0.7> }"},
                        {"sphere { 0, 1 scale <1.6, 0.6, 0.9> rotate <0, 0, 25> translate <-1.8, 1.1, 0> $M }",
                         "pigment { color rgb <0.9, 0.3, 0.2> } finish { phong 0.8 }"},
                        {"box { -0.6, 0.6 scale <1, 2, 0.5> rotate <20, 45, 0> translate <0.6, 1.3, 0.3> $M }",
                         "pigment { color rgb <0.3, 0.8, 0.4> } finish { phong 0.4 phong_size 10 }"},
                        {"torus { 0.8, 0.25 scale <1, 2, 1> rotate <70, 0, 30> translate <2.5, 1.1, 0.6> $M }",
                         "pigment { color rgb <0.3, 0.4, 0.9> } finish { specular 0.5 }"}}});
}

TEST_CASE("raytracer matches POV-Ray 3.7: default camera, glass box (total internal reflection), merge, ambient_light", "[raytracer][povray]") {
    // No angle and no right: POV-Ray's default 4:3 frame, a horizontal field of view of 2·atan(2/3).
    compareWithPovray({"defaults_tir",
                       std::string("camera { location <0.5, 2.5, -5> look_at <0, 0.7, 0> }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 ambient_light rgb <0.8, 0.9, 1> max_trace_level 10 }\n"
                           "background { color rgb <0.25, 0.3, 0.4> }\n",
                       {{"plane { y, 0 $M }", "pigment { color rgb <0.9, 0.85, 0.7> } finish { ambient 0.2 diffuse 0.7 }"},
                        {"box { <-0.7, 0, -0.7>, <0.7, 1.4, 0.7> rotate <0, 35, 0> translate <-1.2, 0, 0.3> $M }",
                         "pigment { color rgbt <0.9, 1, 0.9, 0.85> } finish { ambient 0 diffuse 0.15 specular 0.8 roughness 0.01 } interior { ior 1.5 }"},
                        {"merge { sphere { <1.1, 0.6, 0>, 0.6 } sphere { <1.6, 0.9, 0.4>, 0.5 } $M }",
                         "pigment { color rgbf <1, 0.7, 0.3, 0.6> } finish { phong 0.6 phong_size 80 reflection 0.15 } interior { ior 1.33 }"},
                        {"cylinder { <-3, 0, 2.5>, <3, 0, 2.5>, 0.8 $M }", "pigment { color rgb <0.2, 0.4, 0.9> } finish { reflection 0.3 }"}}});
}

TEST_CASE("raytracer matches POV-Ray 3.7: facing mirrors cut off by max_trace_level, a filtering sphere's coloured shadow", "[raytracer][povray]") {
    // Between two mirrors (reflection 0.85: far above adc_bailout) the image of the image ends where
    // max_trace_level 4 stops the recursion: 1 primary ray + 3 bounces, then black.
    compareWithPovray({"mirrors_filter",
                       std::string("camera { location <0.8, 1.6, -5> look_at <-0.6, 1, 0.5> right x*4/3 angle 65 }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 max_trace_level 4 }\nbackground { color rgb <0.3, 0.35, 0.45> }\n",
                       {{"plane { y, 0 $M }", "pigment { color rgb <0.75, 0.75, 0.7> }"},
                        {"box { <-2.6, 0, -3>, <-2.4, 2.5, 3> $M }", "pigment { color rgb 0.1 } finish { ambient 0 diffuse 0.1 reflection 0.85 }"},
                        {"box { <2.4, 0, -3>, <2.6, 2.5, 3> $M }", "pigment { color rgb 0.1 } finish { ambient 0 diffuse 0.1 reflection 0.85 }"},
                        {"sphere { <0.3, 0.8, 1>, 0.8 $M }", "pigment { color rgb <0.9, 0.25, 0.2> } finish { phong 0.6 }"},
                        {"sphere { <-1, 0.5, -0.8>, 0.5 $M }", "pigment { color rgbf <0.2, 0.5, 0.9, 0.7> } interior { ior 1.2 }"}}});
}

TEST_CASE("raytracer matches POV-Ray 3.7: a transparent union shows its inner surfaces, a merge does not", "[raytracer][povray]") {
    // Two pairs of overlapping filtering spheres: the union (left) filters the light again at each
    // operand's surface inside the other, so its overlap is darker; the merge (right) has no inner
    // surfaces. A renderer that draws the union as a merge fails the left pair.
    compareWithPovray({"union_merge",
                       std::string("camera { location <0, 1.5, -6> look_at <0, 0.8, 0> right x*4/3 angle 55 }\n") + kLights +
                           "global_settings { assumed_gamma 1.0 max_trace_level 12 }\nbackground { color rgb <0.3, 0.4, 0.6> }\n",
                       {{"plane { y, 0 $M }", "pigment { color rgb <0.9, 0.85, 0.7> }"},
                        {"union { sphere { <-2.1, 1, 0>, 0.8 } sphere { <-1.1, 1, 0>, 0.8 } $M }",
                         "pigment { color rgbf <1, 0.6, 0.3, 0.7> } finish { ambient 0.1 diffuse 0.3 phong 0.5 phong_size 60 }"},
                        {"merge { sphere { <1.1, 1, 0>, 0.8 } sphere { <2.1, 1, 0>, 0.8 } $M }",
                         "pigment { color rgbf <0.3, 0.6, 1, 0.7> } finish { ambient 0.1 diffuse 0.3 phong 0.5 phong_size 60 }"}}});
}
