#pragma once
/// @file Vector3.h
/// @brief A displacement in 3D (course notes 3.1.2): a length and a direction, not a position.
/// Vectors add, subtract and scale; they rotate and scale under a Transform but are not translated.

#include <cmath>

#include "isolab/geom/Math.h"

namespace isolab::geom {

/// Displacement (mm, or unitless for directions). Distinct from Point3 and Normal3 so that the
/// compiler rejects the operations the course forbids (point + point).
struct Vector3 {
    double x = 0, y = 0, z = 0;

    constexpr Vector3() = default;
    constexpr Vector3(double xx, double yy, double zz) : x(xx), y(yy), z(zz) {}
    /// From the untyped vector of Math.h (explicit: the caller states it is a displacement).
    constexpr explicit Vector3(const Vec3d& v) : x(v.x), y(v.y), z(v.z) {}
    constexpr Vec3d vec() const { return {x, y, z}; }

    constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }

    constexpr Vector3 operator+(const Vector3& o) const { return {x + o.x, y + o.y, z + o.z}; }  // (11), (14)
    constexpr Vector3 operator-(const Vector3& o) const { return {x - o.x, y - o.y, z - o.z}; }  // (12)
    constexpr Vector3 operator-() const { return {-x, -y, -z}; }
    constexpr Vector3 operator*(double s) const { return {x * s, y * s, z * s}; }
    constexpr Vector3 operator/(double s) const { return {x / s, y / s, z / s}; }
    constexpr Vector3& operator+=(const Vector3& o) { x += o.x; y += o.y; z += o.z; return *this; }
    constexpr Vector3& operator-=(const Vector3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
    constexpr Vector3& operator*=(double s) { x *= s; y *= s; z *= s; return *this; }
    constexpr Vector3& operator/=(double s) { x /= s; y /= s; z /= s; return *this; }
    constexpr bool operator==(const Vector3&) const = default;
};

constexpr Vector3 operator*(double s, const Vector3& v) { return v * s; }
constexpr double dot(const Vector3& a, const Vector3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vector3 cross(const Vector3& a, const Vector3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double lengthSquared(const Vector3& v) { return dot(v, v); }
inline double length(const Vector3& v) { return std::sqrt(dot(v, v)); }
/// Unit vector in the direction of @p v; the zero vector stays zero.
inline Vector3 normalized(const Vector3& v) {
    const double n = length(v);
    return n > 0 ? v / n : v;
}
/// A unit vector perpendicular to the unit vector @p v (any one; continuous away from ±z).
inline Vector3 anyPerpendicular(const Vector3& v) {
    const Vector3 helper = std::abs(v.x) < 0.9 ? Vector3{1, 0, 0} : Vector3{0, 1, 0};
    return normalized(cross(cross(v, helper), v));
}

}  // namespace isolab::geom
