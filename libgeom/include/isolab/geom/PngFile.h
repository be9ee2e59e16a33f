#pragma once
/// @file PngFile.h
/// @brief PNG files through libpng: 8-bit grey, RGB or RGBA images written atomically (a
/// temporary file renamed on success, as AtomicFile does) and read back.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "isolab/geom/Result.h"

namespace isolab::geom {

/// An 8-bit image, rows top to bottom, samples interleaved and sRGB-encoded.
struct PngImage {
    int width = 0, height = 0;
    int channels = 3;                  ///< 1 grey, 3 RGB, 4 RGBA (straight, not premultiplied, alpha)
    std::vector<std::uint8_t> pixels;  ///< width × height × channels bytes

    /// The first sample of pixel (x, y).
    const std::uint8_t* at(int x, int y) const {
        return pixels.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * static_cast<std::size_t>(channels);
    }
};

/// Writes @p image as an 8-bit PNG (colour type grey, RGB or RGBA by its channels, an sRGB chunk)
/// to @p path atomically: a failure leaves any existing file untouched.
/// Fails, with a message naming the file, on an empty image, a channel count other than 1, 3 or 4,
/// pixels of the wrong size, or an encoding or write error.
Status writePng(const PngImage& image, const std::filesystem::path& path);

/// Reads any PNG (every colour type, bit depth, filter and interlace) as 8-bit sRGB samples with
/// @p channels channels: 0 keeps the file's (1 grey, 3 RGB, 4 when it has alpha or transparency);
/// 1, 3 or 4 convert (grey to RGB by copying, RGB to grey by luminance, alpha removed by
/// compositing onto black, added as opaque). 16-bit samples are reduced to 8 bits.
/// Fails, with a message naming the file, when the file is missing, not a PNG or damaged.
Result<PngImage> readPng(const std::filesystem::path& path, int channels = 0);

}  // namespace isolab::geom
