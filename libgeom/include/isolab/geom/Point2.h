#pragma once
/// @file Point2.h
/// @brief A point in a plane: cross-sections of sweeps (u, v) and profiles of revolution (r, z), mm.

namespace isolab::geom {

struct Point2 {
    double x = 0, y = 0;
    constexpr bool operator==(const Point2&) const = default;
};

}  // namespace isolab::geom
