#pragma once
/// @file Quaternion.h
/// @brief Unit quaternions for joint rotations (course notes: human figure animation; Shoemake,
/// "Animating rotation with quaternion curves", SIGGRAPH 1985). q = w + xi + yj + zk; a unit q
/// rotates a vector v by q v q*. Angles are radians here; BVH degrees are converted by the reader.

#include <algorithm>
#include <cmath>

#include "isolab/geom/Math.h"
#include "isolab/geom/Matrix4.h"
#include "isolab/geom/Transform.h"
#include "isolab/geom/Vector3.h"

namespace isolab::animation {

struct Quaternion {
    double w = 1, x = 0, y = 0, z = 0;

    static constexpr Quaternion identity() { return {}; }

    /// Right-handed rotation by @p angleRadians about @p axis (need not be unit). A zero or
    /// non-finite axis gives the identity.
    static Quaternion fromAxisAngle(const geom::Vector3& axis, double angleRadians) {
        const double n = geom::length(axis);
        if (!(n > 0) || !std::isfinite(n)) return {};
        const double s = std::sin(angleRadians / 2) / n;
        return {std::cos(angleRadians / 2), axis.x * s, axis.y * s, axis.z * s};
    }

    /// The rotation vector @p r (axis × angle, radians): the exponential map.
    static Quaternion fromRotationVector(const geom::Vector3& r) { return fromAxisAngle(r, geom::length(r)); }

    /// The rotation of an orthonormal, right-handed 3×3 matrix @p m (acting on column vectors);
    /// Shepperd's method (largest diagonal term first), so it is stable for every rotation.
    /// The result is normalised; w >= 0.
    static Quaternion fromRotationMatrix(const geom::Mat3d& m) {
        Quaternion q;
        const double trace = m(0, 0) + m(1, 1) + m(2, 2);
        if (trace > 0) {
            const double s = 2 * std::sqrt(1 + trace);
            q = {s / 4, (m(2, 1) - m(1, 2)) / s, (m(0, 2) - m(2, 0)) / s, (m(1, 0) - m(0, 1)) / s};
        } else if (m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2)) {
            const double s = 2 * std::sqrt(std::max(0.0, 1 + m(0, 0) - m(1, 1) - m(2, 2)));
            q = {(m(2, 1) - m(1, 2)) / s, s / 4, (m(0, 1) + m(1, 0)) / s, (m(0, 2) + m(2, 0)) / s};
        } else if (m(1, 1) >= m(2, 2)) {
            const double s = 2 * std::sqrt(std::max(0.0, 1 + m(1, 1) - m(0, 0) - m(2, 2)));
            q = {(m(0, 2) - m(2, 0)) / s, (m(0, 1) + m(1, 0)) / s, s / 4, (m(1, 2) + m(2, 1)) / s};
        } else {
            const double s = 2 * std::sqrt(std::max(0.0, 1 + m(2, 2) - m(0, 0) - m(1, 1)));
            q = {(m(1, 0) - m(0, 1)) / s, (m(0, 2) + m(2, 0)) / s, (m(1, 2) + m(2, 1)) / s, s / 4};
        }
        if (q.w < 0) q = {-q.w, -q.x, -q.y, -q.z};
        return q.normalized();
    }

    /// The 3×3 rotation matrix of this (assumed unit) quaternion, acting on column vectors.
    geom::Mat3d toRotationMatrix() const {
        geom::Mat3d m;
        m(0, 0) = 1 - 2 * (y * y + z * z); m(0, 1) = 2 * (x * y - w * z);     m(0, 2) = 2 * (x * z + w * y);
        m(1, 0) = 2 * (x * y + w * z);     m(1, 1) = 1 - 2 * (x * x + z * z); m(1, 2) = 2 * (y * z - w * x);
        m(2, 0) = 2 * (x * z - w * y);     m(2, 1) = 2 * (y * z + w * x);     m(2, 2) = 1 - 2 * (x * x + y * y);
        return m;
    }
    /// The rotation as a Transform (no translation).
    geom::Transform toTransform() const {
        const geom::Mat3d r = toRotationMatrix();
        geom::Matrix4 m;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
        return *geom::Transform::fromMatrix(m);  // orthonormal: never singular
    }

    /// Hamilton product: (a * b) rotates by b first, then by a.
    constexpr Quaternion operator*(const Quaternion& o) const {
        return {w * o.w - x * o.x - y * o.y - z * o.z, w * o.x + x * o.w + y * o.z - z * o.y,
                w * o.y - x * o.z + y * o.w + z * o.x, w * o.z + x * o.y - y * o.x + z * o.w};
    }
    constexpr Quaternion conjugate() const { return {w, -x, -y, -z}; }
    constexpr double normSquared() const { return w * w + x * x + y * y + z * z; }
    double norm() const { return std::sqrt(normSquared()); }
    /// This divided by its norm; a zero or non-finite quaternion becomes the identity.
    Quaternion normalized() const {
        const double n = norm();
        if (!(n > 0) || !std::isfinite(n)) return {};
        return {w / n, x / n, y / n, z / n};
    }
    bool isFinite() const { return std::isfinite(w) && std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }

    /// v rotated by this unit quaternion (q v q*).
    geom::Vector3 rotate(const geom::Vector3& v) const {
        // t = 2 (u × v); v' = v + w t + u × t, with u the vector part.
        const geom::Vector3 u{x, y, z};
        const geom::Vector3 t = 2.0 * geom::cross(u, v);
        return v + w * t + geom::cross(u, t);
    }
    /// Rotation angle in [0, π] (radians).
    double angle() const { return 2 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w)); }
};

constexpr double dot(const Quaternion& a, const Quaternion& b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }

/// Angle (radians, [0, π]) of the rotation taking @p a to @p b; q and −q are the same rotation.
inline double angleBetween(const Quaternion& a, const Quaternion& b) { return (a.conjugate() * b).angle(); }

/// Spherical linear interpolation along the shorter arc from @p a (t = 0) to @p b (t = 1), both
/// unit; falls back to normalised lerp when they are nearly equal. The result is unit.
inline Quaternion slerp(const Quaternion& a, Quaternion b, double t) {
    double c = dot(a, b);
    if (c < 0) {  // q and −q are the same rotation: take the short way
        b = {-b.w, -b.x, -b.y, -b.z};
        c = -c;
    }
    double wa = 1 - t, wb = t;
    if (c < 0.9995) {
        const double theta = std::acos(std::clamp(c, -1.0, 1.0));
        const double s = std::sin(theta);
        wa = std::sin((1 - t) * theta) / s;
        wb = std::sin(t * theta) / s;
    }
    return Quaternion{wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z}.normalized();
}

/// The shortest rotation taking direction @p from to direction @p to (neither need be unit). When
/// either is zero, the identity; when they are opposite, a half turn about a perpendicular axis.
inline Quaternion rotationBetween(const geom::Vector3& from, const geom::Vector3& to) {
    const geom::Vector3 a = geom::normalized(from), b = geom::normalized(to);
    if (geom::lengthSquared(a) == 0 || geom::lengthSquared(b) == 0) return {};
    const double c = geom::dot(a, b);
    if (c < -1 + 1e-12) return Quaternion::fromAxisAngle(geom::anyPerpendicular(a), geom::kPi);
    const geom::Vector3 axis = geom::cross(a, b);
    // q = (1 + c, a × b) normalised is the half-angle rotation (no trigonometry).
    return Quaternion{1 + c, axis.x, axis.y, axis.z}.normalized();
}

}  // namespace isolab::animation
