#pragma once
/// @file Srgb.h
/// @brief The sRGB transfer function (IEC 61966-2-1): linear RGB components in [0, 1] to the
/// encoded values displays and 8-bit files (PNG, PLY vertex colours) hold, and back.
///
/// Encoding: 12.92 c for c <= 0.0031308, else 1.055 c^(1/2.4) - 0.055. Decoding: e / 12.92 for
/// e <= 0.04045, else ((e + 0.055) / 1.055)^2.4. Inputs outside [0, 1] (and NaN) are clamped first.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace isolab::geom {

/// The sRGB-encoded value of a linear component (both in [0, 1]).
inline double srgbFromLinear(double linear) {
    const double c = std::isnan(linear) ? 0.0 : std::clamp(linear, 0.0, 1.0);
    return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

/// The linear component of an sRGB-encoded value (both in [0, 1]).
inline double linearFromSrgb(double encoded) {
    const double e = std::isnan(encoded) ? 0.0 : std::clamp(encoded, 0.0, 1.0);
    return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

/// A linear component as an 8-bit sRGB code value (rounded to nearest). Every code value is the
/// image of the linear values closest to it, so byteFromLinear(linearFromByte(b)) == b.
inline std::uint8_t srgbByteFromLinear(double linear) {
    return static_cast<std::uint8_t>(std::lround(srgbFromLinear(linear) * 255.0));
}

/// The linear component an 8-bit sRGB code value stands for.
inline float linearFromSrgbByte(std::uint8_t code) { return static_cast<float>(linearFromSrgb(code / 255.0)); }

/// A linear RGB colour as 8-bit sRGB.
inline std::array<std::uint8_t, 3> srgbBytesFromLinear(const std::array<float, 3>& rgb) {
    return {srgbByteFromLinear(rgb[0]), srgbByteFromLinear(rgb[1]), srgbByteFromLinear(rgb[2])};
}

}  // namespace isolab::geom
