#pragma once
/// @file Version.h
/// @brief The plugin API version. A plugin records the version it was built against in its entry
/// point (Plugin.h); the host loads it only when the major versions are equal and the plugin's minor
/// version is not newer than the host's (minor versions only add to the API).

#include <cstdint>
#include <string>

namespace isolab::plugin {

inline constexpr std::uint32_t kApiVersionMajor = 1;
inline constexpr std::uint32_t kApiVersionMinor = 4;  // 1.1: scene renderers (SceneRenderer.h); 1.2: Context::setReportJson, parameterError; 1.3: spline curves and surfaces (SceneQuery.h curveFromNode, surfaceFromNode; the core "surface" type); 1.4: video exporters (VideoExporter.h)
/// The major version, the number that must match ("API version 1").
inline constexpr std::uint32_t kApiVersion = kApiVersionMajor;

/// "major.minor", e.g. "1.0".
inline std::string apiVersionText(std::uint32_t major, std::uint32_t minor) {
    return std::to_string(major) + "." + std::to_string(minor);
}

}  // namespace isolab::plugin
