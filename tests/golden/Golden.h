#pragma once
/// @file Golden.h
/// @brief Golden files (tests/data): the manifest that says how each file is made, its
/// regeneration with the built programs, and the comparison of a fresh file with the golden one
/// under tolerances per kind (tests/data/README.md explains each).
///
/// Used by test_golden (tests/golden/GoldenTest.cpp) and by isolab-golden (scripts/golden), so the
/// test and the update command regenerate and compare the same way.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"

namespace isolab::golden {

/// How far a fresh file may be from its golden file and still match. Defaults in Golden.cpp's
/// header comment; a manifest entry may override them ("tolerances": {...}).
struct Tolerances {
    double vertexMm = 1e-3;         ///< mesh: each vertex within this of its golden vertex (mm)
    int pixelLevels = 1;            ///< image: a pixel differs when a channel is off by more (8-bit levels)
    double outlierShare = 0.0025;   ///< image: at most this share of the pixels may differ ...
    int outlierMaxLevels = 64;      ///< ... and each of them by at most this many levels
    double jsonRelative = 1e-9;     ///< JSON: relative difference of non-integer numbers
    int voxelUnits = 1;             ///< volume: a voxel differs when off by more (stored units)
    double voxelShare = 0.001;      ///< volume: at most this share of voxels may differ by 1 unit
};

/// One golden file and how it is made.
struct Entry {
    std::string file;   ///< name in tests/data
    std::string kind;   ///< "mesh", "image", "json", "session" (JSON made by the app's session writer), "volume"
    std::string about;  ///< one line for the README and the report
    /// Commands run in order: argv vectors whose first word is "isolab-synth", "isolab-cli", or a
    /// built-in ("copy SRC DST"; "session VOLUME DATAPATH OUT RADIUS_MM"). Placeholders: {out} the
    /// fresh file, {new} the folder of fresh files (outputs of earlier entries), {work} a scratch
    /// folder of this entry, {data} tests/data (inputs such as scenes/).
    std::vector<std::vector<std::string>> steps;
    Tolerances tolerances;
};

/// Reads tests/data/golden.json (format "isolab-golden", version 1).
Result<std::vector<Entry>> readManifest(const std::filesystem::path& path);

/// The programs the steps name (paths of the build's isolab-synth and isolab-cli) and the plugin
/// folder isolab-cli is run with (ISOLAB_PLUGIN_PATH).
struct Programs {
    std::string synth, cli, pluginDir;
};

struct Folders {
    std::filesystem::path data;  ///< tests/data
    std::filesystem::path out;   ///< where fresh files go ({new})
    std::filesystem::path work;  ///< scratch; a subfolder per entry is made under it
};

/// Runs the entry's steps; the fresh file is out/entry.file. Fails naming the step and its stderr.
Status regenerate(const Entry& entry, const Folders& folders, const Programs& programs);

/// Whether session entries can be made in this build (the app's session writer is linked).
bool canWriteSessions();

struct Comparison {
    bool match = false;
    std::string summary;  ///< the measured differences, one line
};

/// Compares @p fresh with @p golden by the entry's kind and tolerances.
Comparison compare(const Entry& entry, const std::filesystem::path& golden, const std::filesystem::path& fresh);

Comparison compareMeshes(const std::filesystem::path& golden, const std::filesystem::path& fresh, const Tolerances& tolerances);
Comparison compareImages(const std::filesystem::path& golden, const std::filesystem::path& fresh, const Tolerances& tolerances);
Comparison compareJson(const std::filesystem::path& golden, const std::filesystem::path& fresh, const Tolerances& tolerances);
Comparison compareVolumes(const std::filesystem::path& golden, const std::filesystem::path& fresh, const Tolerances& tolerances);

/// Files in the data folder that the manifest does not list (README.md, golden.json and the
/// inputs under scenes/ excepted), relative names.
std::vector<std::string> unlistedFiles(const std::filesystem::path& data, const std::vector<Entry>& entries);

}  // namespace isolab::golden
