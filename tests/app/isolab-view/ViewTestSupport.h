#pragma once
// Helpers of the isolab-view tests: running it under its own Xvfb display, reading its PNG
// snapshots (and the ray tracer's) and measuring what they cover.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/PngFile.h"

namespace isolab::test::view {

using isolab::test::ProcessRun;
using isolab::test::TempDir;
namespace geom = isolab::geom;

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
    std::array<int, 3> at(int x, int y) const {
        const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

// Decodes the PNGs isolab-view and the ray tracer write (libpng, through libgeom's readPng) as
// 8-bit RGB; an alpha channel would be composited onto black.
inline Image readPng(const std::filesystem::path& path) {
    auto png = geom::readPng(path, 3);
    INFO(png.errorText());
    REQUIRE(png);
    return {png->width, png->height, std::move(png->pixels)};
}

inline bool haveXvfb() { return std::string(ISOLAB_VIEW_XVFB_RUN).size() > 0; }

inline ProcessRun runView(const std::vector<std::string>& args, const TempDir& dir) {
    // A server number of our own so that concurrent suites do not race for :99; the X authority file
    // in the test's folder (xvfb-run's own clean-up can fail and change the exit status).
    std::vector<std::string> all = {"-a", "-n", std::to_string(200 + ::getpid() % 20000), "-f",
                                    (dir / "Xauthority").string(), "-s", "-screen 0 1280x1024x24", ISOLAB_VIEW};
    all.insert(all.end(), args.begin(), args.end());
    return isolab::test::runProcess(ISOLAB_VIEW_XVFB_RUN, all);
}

struct Snapshot {
    Image image;
    nlohmann::json stats;
};

/// isolab-view FILE --snapshot DIR/NAME ARGS...: the image and the printed statistics (the run's
/// output in @p run when given).
inline Snapshot snapshot(const std::filesystem::path& mesh, std::vector<std::string> args, const TempDir& dir,
                  const std::string& name = "out.png", ProcessRun* run = nullptr) {
    const auto png = dir / name;
    args.insert(args.begin(), {mesh.string(), "--snapshot", png.string()});
    const ProcessRun r = runView(args, dir);
    if (run) *run = r;
    INFO("stderr: " << r.err << "\nstdout: " << r.out);
    REQUIRE(r.status == 0);
    Snapshot s;
    s.stats = nlohmann::json::parse(r.out);
    s.image = readPng(png);
    return s;
}

inline bool isBackground(const Image& img, int x, int y) { return img.at(x, y) == img.at(0, 0); }

struct Coverage {
    int minX = 1 << 30, minY = 1 << 30, maxX = -1, maxY = -1;
    std::size_t pixels = 0;
    int width() const { return maxX - minX + 1; }
    int height() const { return maxY - minY + 1; }
};

inline Coverage coverage(const Image& img) {
    Coverage c;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (!isBackground(img, x, y)) {
                ++c.pixels;
                c.minX = std::min(c.minX, x);
                c.maxX = std::max(c.maxX, x);
                c.minY = std::min(c.minY, y);
                c.maxY = std::max(c.maxY, y);
            }
    return c;
}

inline std::filesystem::path writeTestMesh(const geom::TriangleMesh& mesh, const TempDir& dir, const std::string& name) {
    const auto path = dir / name;
    REQUIRE(geom::writeMesh(mesh, path));
    return path;
}

#define REQUIRE_XVFB()                                           \
    if (!haveXvfb()) {                                           \
        WARN("xvfb-run not found: isolab-view snapshot skipped"); \
        return;                                                  \
    }

}  // namespace isolab::test::view
