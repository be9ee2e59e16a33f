#pragma once
/// @file HomogeneousPoint.h
/// @brief A point of 4D homogeneous space (course notes 6.5, equation 98): a control point P with
/// weight h is stored as (x h, y h, z h, h), so that a NURBS is a plain B-spline in 4D (equation
/// 99) and every B-spline algorithm (evaluation, knot insertion, subdivision) applies to it
/// unchanged. Unlike Point3 these are 4-vectors: they add and scale freely; projected() is the
/// division of equation 96 and is meaningful only for w > 0.

#include "isolab/geom/Point3.h"

namespace isolab::geom {

struct HomogeneousPoint {
    double x = 0, y = 0, z = 0, w = 0;

    /// (x w, y w, z w, w) for the point @p p with weight @p weight (equation 98).
    static constexpr HomogeneousPoint weighted(const Point3& p, double weight) {
        return {p.x * weight, p.y * weight, p.z * weight, weight};
    }
    /// (x / w, y / w, z / w): equation 96.
    constexpr Point3 projected() const { return {x / w, y / w, z / w}; }
    /// The spatial part (x, y, z) as a vector, without division.
    constexpr Vector3 spatial() const { return {x, y, z}; }

    constexpr HomogeneousPoint operator+(const HomogeneousPoint& o) const { return {x + o.x, y + o.y, z + o.z, w + o.w}; }
    constexpr HomogeneousPoint operator-(const HomogeneousPoint& o) const { return {x - o.x, y - o.y, z - o.z, w - o.w}; }
    constexpr HomogeneousPoint operator*(double s) const { return {x * s, y * s, z * s, w * s}; }
    constexpr HomogeneousPoint& operator+=(const HomogeneousPoint& o) { x += o.x; y += o.y; z += o.z; w += o.w; return *this; }
    constexpr HomogeneousPoint& operator-=(const HomogeneousPoint& o) { x -= o.x; y -= o.y; z -= o.z; w -= o.w; return *this; }
    constexpr bool operator==(const HomogeneousPoint&) const = default;
};

constexpr HomogeneousPoint operator*(double s, const HomogeneousPoint& p) { return p * s; }
/// Euclidean length in 4D (the knot-removal test of The NURBS Book, A5.8).
inline double length4(const HomogeneousPoint& p) { return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z + p.w * p.w); }

}  // namespace isolab::geom
