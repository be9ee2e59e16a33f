#pragma once
/// @file PngWriter.h
/// @brief 8-bit RGB PNG output (zlib-compressed IDAT, filter 0), written atomically.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "Renderer.h"
#include "isolab/geom/Result.h"

namespace isolab::raytracer {

/// Writes @p rgb (width × height × 3 bytes, rows top to bottom) to @p path atomically.
Status writeRgbPng(const std::vector<std::uint8_t>& rgb, int width, int height, const std::filesystem::path& path);

/// The image encoded linear → sRGB and written as PNG.
Status writeImagePng(const Image& image, const std::filesystem::path& path);

}  // namespace isolab::raytracer
