#pragma once
// Helpers of the isolab-view tests: running it under its own Xvfb display, decoding its PNG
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
#include <zlib.h>

#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"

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

inline std::uint32_t be32(const std::uint8_t* p) {
    return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

// Decodes the 8-bit RGB, non-interlaced PNGs isolab-view writes (every filter type).
inline Image readPng(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
    REQUIRE(bytes.size() > 8);
    const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    REQUIRE(std::equal(bytes.begin(), bytes.begin() + 8, signature));
    Image image;
    int channels = 3;
    std::vector<std::uint8_t> idat;
    for (std::size_t at = 8; at + 12 <= bytes.size();) {
        const std::uint32_t length = be32(&bytes[at]);
        const std::string type(bytes.begin() + at + 4, bytes.begin() + at + 8);
        const std::uint8_t* data = &bytes[at + 8];
        REQUIRE(crc32(0, &bytes[at + 4], length + 4) == be32(data + length));
        if (type == "IHDR") {
            image.width = int(be32(data));
            image.height = int(be32(data + 4));
            REQUIRE(data[8] == 8);
            REQUIRE((data[9] == 2 || data[9] == 6));  // RGB, or RGBA (the ray tracer's); alpha is dropped
            channels = data[9] == 6 ? 4 : 3;
            REQUIRE(data[12] == 0);
        } else if (type == "IDAT") {
            idat.insert(idat.end(), data, data + length);
        }
        at += 12 + length;
    }
    const std::size_t stride = std::size_t(image.width) * channels;
    std::vector<std::uint8_t> raw((stride + 1) * image.height);
    uLongf rawSize = raw.size();
    REQUIRE(uncompress(raw.data(), &rawSize, idat.data(), idat.size()) == Z_OK);
    REQUIRE(rawSize == raw.size());
    std::vector<std::uint8_t> unfiltered(stride * image.height);
    for (int y = 0; y < image.height; ++y) {
        const std::uint8_t filter = raw[y * (stride + 1)];
        const std::uint8_t* src = &raw[y * (stride + 1) + 1];
        std::uint8_t* row = &unfiltered[y * stride];
        const std::uint8_t* up = y > 0 ? row - stride : nullptr;
        for (std::size_t i = 0; i < stride; ++i) {
            const std::size_t bpp = std::size_t(channels);
            const int a = i >= bpp ? row[i - bpp] : 0, b = up ? up[i] : 0, c = (up && i >= bpp) ? up[i - bpp] : 0;
            int predictor = 0;
            switch (filter) {
                case 0: break;
                case 1: predictor = a; break;
                case 2: predictor = b; break;
                case 3: predictor = (a + b) / 2; break;
                case 4: {
                    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
                    predictor = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
                    break;
                }
                default: FAIL("bad PNG filter type " << int(filter));
            }
            row[i] = std::uint8_t(src[i] + predictor);
        }
    }
    image.rgb.resize(std::size_t(image.width) * image.height * 3);
    for (std::size_t p = 0; p < std::size_t(image.width) * image.height; ++p)
        for (std::size_t k = 0; k < 3; ++k) image.rgb[3 * p + k] = unfiltered[std::size_t(channels) * p + k];
    return image;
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
