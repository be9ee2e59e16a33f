#pragma once
/// @file PngWriter.h
/// @brief A small PNG encoder (8-bit RGB, zlib-compressed, filter type 0 on every row), written
/// atomically so a failed snapshot never leaves a partial file.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "isolab/geom/Result.h"

namespace isolab::view {

/// An 8-bit RGB image, rows top to bottom.
struct RgbImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> pixels;  ///< width × height × 3 bytes
};

/// Encodes the image as a PNG byte stream (signature, IHDR, one IDAT, IEND).
std::vector<std::uint8_t> encodePng(const RgbImage& image);

/// Writes encodePng(image) to @p path through a temporary file renamed on success.
Status writePng(const RgbImage& image, const std::filesystem::path& path);

}  // namespace isolab::view
