#pragma once
/// @file Ray.h
/// @brief The parametric ray P(t) = O + tD of course notes 3.2.

#include <limits>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Vector3.h"

namespace isolab::geom {

/// A ray from @c origin along @c direction (not necessarily unit: t is then in units of |D|).
/// @c tMax bounds the valid segment for intersection searches (infinity by default).
struct Ray {
    Point3 origin;
    Vector3 direction{0, 0, 1};
    double tMax = std::numeric_limits<double>::infinity();

    /// The point O + tD.
    constexpr Point3 at(double t) const { return origin + direction * t; }
};

}  // namespace isolab::geom
