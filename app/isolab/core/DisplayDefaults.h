#pragma once
/// @file DisplayDefaults.h
/// @brief Initial window/level and isosurface level for a freshly loaded volume.
///
/// CT (metadata Modality "CT", or data reaching air at about -1000 HU): window 400 / level 40 (soft
/// tissue) and iso level 300 HU (bone). Anything else: window/level spanning the 1st to 99th
/// percentile and the iso level at the midpoint of that range.

#include <cstddef>

#include "isolab/volume/Volume.h"

namespace isolab::app {

struct IntensityStats {
    double min = 0, max = 0;  ///< over finite voxels
    double p1 = 0, p99 = 0;   ///< 1st and 99th percentiles (of a regular sample when the volume is large)
    bool valid = false;       ///< false when no voxel is finite
};

/// Range and percentiles of the finite voxels. At most maxSamples voxels (a regular stride) are
/// sorted for the percentiles; min/max are exact.
IntensityStats intensityStats(const volume::Volume& volume, std::size_t maxSamples = std::size_t(1) << 21);

/// True for Modality CT, or when the data goes down to air (min <= -990).
bool looksLikeCt(const volume::Volume& volume, const IntensityStats& stats);

struct DisplayDefaults {
    double window = 1;
    double level = 0;
    double isoLevel = 0;  ///< volume units
    bool ct = false;
    IntensityStats stats;
};

DisplayDefaults displayDefaults(const volume::Volume& volume);

/// CT defaults (DisplayDefaults.h).
constexpr double kCtWindow = 400;
constexpr double kCtLevel = 40;
constexpr double kCtIsoLevelHu = 300;

}  // namespace isolab::app
