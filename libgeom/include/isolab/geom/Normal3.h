#pragma once
/// @file Normal3.h
/// @brief A surface normal (course notes 3.4.2): a direction perpendicular to a surface. Under a
/// Transform M it maps by the inverse transpose of M's linear part, not by M, so it is a type of its
/// own; it never adds to a point.

#include <cmath>

#include "isolab/geom/Vector3.h"

namespace isolab::geom {

/// Surface normal (unitless). Normals may be summed and scaled (averaging a vertex's face normals)
/// and dotted with vectors; convert explicitly with toVector() to use one as a displacement.
struct Normal3 {
    double x = 0, y = 0, z = 0;

    constexpr Normal3() = default;
    constexpr Normal3(double xx, double yy, double zz) : x(xx), y(yy), z(zz) {}
    constexpr explicit Normal3(const Vector3& v) : x(v.x), y(v.y), z(v.z) {}
    constexpr Vector3 toVector() const { return {x, y, z}; }

    constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr Normal3 operator+(const Normal3& o) const { return {x + o.x, y + o.y, z + o.z}; }
    constexpr Normal3 operator-() const { return {-x, -y, -z}; }
    constexpr Normal3 operator*(double s) const { return {x * s, y * s, z * s}; }
    constexpr Normal3& operator+=(const Normal3& o) { x += o.x; y += o.y; z += o.z; return *this; }
    constexpr bool operator==(const Normal3&) const = default;
};

constexpr Normal3 operator*(double s, const Normal3& n) { return n * s; }
constexpr double dot(const Normal3& n, const Vector3& v) { return n.x * v.x + n.y * v.y + n.z * v.z; }
constexpr double dot(const Vector3& v, const Normal3& n) { return dot(n, v); }
constexpr double dot(const Normal3& a, const Normal3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double length(const Normal3& n) { return std::sqrt(dot(n, n)); }
inline Normal3 normalized(const Normal3& n) {
    const double l = length(n);
    return l > 0 ? n * (1.0 / l) : n;
}
/// The normal of the plane spanned by @p a and @p b (right-handed: a × b), not normalised.
constexpr Normal3 normalFromCross(const Vector3& a, const Vector3& b) { return Normal3(cross(a, b)); }
/// @p n flipped, if needed, to lie in the half-space of @p v.
constexpr Normal3 faceForward(const Normal3& n, const Vector3& v) { return dot(n, v) < 0 ? -n : n; }

}  // namespace isolab::geom
