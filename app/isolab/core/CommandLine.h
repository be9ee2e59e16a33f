#pragma once
/// @file CommandLine.h
/// @brief The `isolab` command line: parsed before any display or QApplication exists, so
/// --help and --version work on a headless machine.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"

namespace isolab::app {

/// Exit statuses of the application (the same meaning as isolab-cli's, DESIGN.md).
enum ExitCode : int {
    ExitSuccess = 0,
    ExitNoDisplay = 1,    ///< no display, or OpenGL older than 3.2
    ExitUsage = 2,
    ExitInvalidInput = 3,
};

struct CommandLine {
    std::optional<std::string> path;        ///< volume file or DICOM folder
    std::optional<std::string> screenshot;  ///< --screenshot OUT.png
    std::optional<std::string> render;      ///< --render OUT.png (ray traced, no window shown)
    std::optional<double> level;            ///< --level L (volume units, HU for CT)
    std::optional<std::string> session;     ///< --session FILE (instead of PATH)
    std::optional<uint64_t> maxMemoryBytes; ///< --max-memory SIZE (volume::parseMemorySize, as isolab-cli's)
    bool version = false;
    bool help = false;
};

/// Parses the arguments after the program name. Unknown options, a missing or non-numeric value
/// and a second PATH are usage errors (message in the diagnostics).
Result<CommandLine> parseCommandLine(const std::vector<std::string>& args);

/// Multi-line --help text.
std::string usageText();
/// "isolab 0.1.0".
std::string versionText();

/// Size and antialiasing (samples per axis) of --render images.
constexpr int kRenderImageWidth = 800;
constexpr int kRenderImageHeight = 600;
constexpr int kRenderSamplesPerAxis = 2;

/// Window size used at start-up (and so the size of --screenshot images), pixels.
constexpr int kInitialWindowWidth = 1280;
constexpr int kInitialWindowHeight = 900;

}  // namespace isolab::app
