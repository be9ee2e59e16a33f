#pragma once
// PNG files in tests and test tools (no Catch): libgeom's libpng reader and writer (PngFile.h),
// with every image as 8-bit RGBA so comparisons need not care how a writer stored it.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "isolab/geom/PngFile.h"

namespace isolab::test {

/// Decoded pixels, RGBA 8-bit, rows top to bottom (alpha 255 where the file has none).
struct PngImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    const std::uint8_t* at(int x, int y) const { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
};

/// Reads any PNG as RGBA; false with @p error (naming the file) when it cannot.
inline bool readPngImage(const std::filesystem::path& path, PngImage& image, std::string& error) {
    auto read = geom::readPng(path, 4);
    if (!read) {
        error = read.errorText();
        return false;
    }
    image.width = read->width;
    image.height = read->height;
    image.rgba = std::move(read->pixels);
    return true;
}

/// Writes an RGBA image (atomically, through libgeom).
inline bool writePngImage(const std::filesystem::path& path, const PngImage& image, std::string& error) {
    geom::PngImage out;
    out.width = image.width;
    out.height = image.height;
    out.channels = 4;
    out.pixels = image.rgba;
    auto ok = geom::writePng(out, path);
    if (!ok) error = ok.errorText();
    return ok.ok();
}

}  // namespace isolab::test
