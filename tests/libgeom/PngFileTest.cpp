#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "TestMeshes.h"
#include "isolab/geom/PngFile.h"

using isolab::geom::PngImage;
using isolab::geom::readPng;
using isolab::geom::writePng;
using isolab::geom::test::readFileBytes;
using isolab::geom::test::TempFolder;
using isolab::geom::test::writeFileBytes;
namespace fs = std::filesystem;

namespace {

/// A test pattern: every sample different along rows and columns, so a swapped axis or channel shows.
PngImage pattern(int width, int height, int channels) {
    PngImage image{width, height, channels, {}};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < channels; ++c) image.pixels.push_back(static_cast<std::uint8_t>((x * 7 + y * 31 + c * 85) & 0xff));
    return image;
}

std::size_t filesIn(const fs::path& folder) {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(folder), fs::directory_iterator{}));
}

}  // namespace

TEST_CASE("writePng: grey, RGB and RGBA images read back sample for sample", "[libgeom][png]") {
    const int channels = GENERATE(1, 3, 4);
    CAPTURE(channels);
    TempFolder folder;
    const fs::path path = folder / "image.png";
    const PngImage image = pattern(37, 19, channels);
    REQUIRE(writePng(image, path));
    CHECK(filesIn(folder.path()) == 1);  // no temporary file left
    // The header, read without libpng: signature, IHDR size, 8-bit, colour type 0 / 2 / 6.
    const std::string bytes = readFileBytes(path);
    REQUIRE(bytes.size() > 33);
    CHECK(bytes.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
    CHECK(bytes.substr(12, 4) == "IHDR");
    CHECK(static_cast<unsigned char>(bytes[19]) == 37);
    CHECK(static_cast<unsigned char>(bytes[23]) == 19);
    CHECK(bytes[24] == 8);
    CHECK(bytes[25] == (channels == 1 ? 0 : channels == 3 ? 2 : 6));
    auto read = readPng(path);
    REQUIRE(read);
    CHECK(read->width == 37);
    CHECK(read->height == 19);
    CHECK(read->channels == channels);
    CHECK(read->pixels == image.pixels);
    CHECK(read->at(5, 3)[0] == image.pixels[static_cast<std::size_t>((3 * 37 + 5) * channels)]);
}

TEST_CASE("readPng: converts to the channels asked for", "[libgeom][png]") {
    TempFolder folder;
    const fs::path grey = folder / "grey.png", rgba = folder / "rgba.png";
    REQUIRE(writePng(pattern(8, 4, 1), grey));
    PngImage opaque = pattern(8, 4, 4);
    for (std::size_t i = 3; i < opaque.pixels.size(); i += 4) opaque.pixels[i] = 255;
    REQUIRE(writePng(opaque, rgba));

    auto greyAsRgb = readPng(grey, 3);
    REQUIRE(greyAsRgb);
    REQUIRE(greyAsRgb->channels == 3);
    const PngImage g = pattern(8, 4, 1);
    for (std::size_t i = 0; i < g.pixels.size(); ++i)
        for (std::size_t c = 0; c < 3; ++c) CHECK(greyAsRgb->pixels[3 * i + c] == g.pixels[i]);

    auto rgb = readPng(rgba, 3);  // opaque: compositing on black keeps the colours
    REQUIRE(rgb);
    REQUIRE(rgb->channels == 3);
    for (std::size_t i = 0; i < 32; ++i)
        for (std::size_t c = 0; c < 3; ++c) CHECK(rgb->pixels[3 * i + c] == opaque.pixels[4 * i + c]);

    auto asRgba = readPng(grey, 4);
    REQUIRE(asRgba);
    CHECK(asRgba->channels == 4);
    CHECK(asRgba->pixels[3] == 255);
    CHECK_FALSE(readPng(grey, 2));
}

TEST_CASE("writePng: bad images fail with the file named and leave the old file", "[libgeom][png]") {
    TempFolder folder;
    const fs::path path = folder / "keep.png";
    writeFileBytes(path, "original");
    PngImage wrongSize = pattern(4, 4, 3);
    wrongSize.pixels.pop_back();
    PngImage twoChannels = pattern(4, 4, 2);
    for (const PngImage& bad : {wrongSize, twoChannels, PngImage{}}) {
        const auto written = writePng(bad, path);
        REQUIRE_FALSE(written);
        CHECK_THAT(written.errorText(), Catch::Contains("keep.png"));
    }
    CHECK(readFileBytes(path) == "original");
    CHECK(filesIn(folder.path()) == 1);
    const auto noFolder = writePng(pattern(2, 2, 1), folder / "missing" / "x.png");
    REQUIRE_FALSE(noFolder);
    CHECK_THAT(noFolder.errorText(), Catch::Contains("x.png"));
}

TEST_CASE("readPng: missing, foreign and truncated files are refused with the reason", "[libgeom][png]") {
    TempFolder folder;
    CHECK_THAT(readPng(folder / "none.png").errorText(), Catch::Contains("none.png") && Catch::Contains("no such file"));
    writeFileBytes(folder / "text.png", "not a png at all");
    CHECK_THAT(readPng(folder / "text.png").errorText(), Catch::Contains("not a readable PNG"));
    REQUIRE(writePng(pattern(64, 64, 3), folder / "full.png"));
    const std::string bytes = readFileBytes(folder / "full.png");
    writeFileBytes(folder / "cut.png", bytes.substr(0, bytes.size() / 2));
    const auto cut = readPng(folder / "cut.png");
    REQUIRE_FALSE(cut);
    CHECK_THAT(cut.errorText(), Catch::Contains("cut.png"));
}
