#pragma once
// Internal: why an isosurface cannot be extracted (no volume, a level that is not a number, too few
// samples, a degenerate slice) or must be empty (every voxel NaN, or the level outside the data
// range), shared by the reference and the MC33 engines so both say it the same way.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "isolab/volume/Volume.h"

namespace isolab::volume::detail {

/// Why @p volume cannot be contoured at @p level at all, or nullopt.
inline std::optional<std::string> invalidIsoInputReason(const Volume& volume, double level) {
    if (volume.empty()) return std::string("no volume to extract from");
    if (!std::isfinite(level)) return std::string("level is not a finite number");
    const auto& dims = volume.dims();
    if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
        return std::string("the volume needs at least 2 samples along each axis for an isosurface");
    return std::nullopt;
}

/// The first slice whose voxel geometry is degenerate (a singular Jacobian), named, or nullopt.
inline std::optional<std::string> degenerateSliceReason(const Volume& volume) {
    const auto& dims = volume.dims();
    for (int64_t k = 0; k < dims[2]; ++k)
        if (std::abs(volume.geometry.jacobian(k, dims[2]).determinant()) < 1e-12)
            return "the voxel geometry is degenerate at slice " + std::to_string(k);
    return std::nullopt;
}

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
