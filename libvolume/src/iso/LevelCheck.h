#pragma once
// Internal: why an isosurface at `level` must be empty (every voxel NaN, or the level outside the
// data range), shared by the reference and the MC33 engines so both say it the same way.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "isolab/volume/Volume.h"

namespace isolab::volume::detail {

inline std::optional<std::string> emptySurfaceReason(const Volume& volume, double level) {
    const auto range = volume.range();
    if (std::isnan(range[0])) return std::string("every voxel is NaN: there is no surface to extract");
    if (level < range[0] || level > range[1]) {
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, "level %g is outside the data range [%g, %g]: the surface would be empty", level,
                      range[0], range[1]);
        return std::string(buffer);
    }
    return std::nullopt;
}

}  // namespace isolab::volume::detail
