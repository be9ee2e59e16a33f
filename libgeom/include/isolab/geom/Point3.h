#pragma once
/// @file Point3.h
/// @brief A position in 3D (course notes 3.1.2): point − point is a Vector3, point ± vector is a
/// point, and points combine only affinely (weights summing to one). point + point, scalar × point
/// and point + normal do not compile.

#include <cmath>
#include <initializer_list>
#include <optional>
#include <span>
#include <utility>

#include "isolab/geom/Math.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Vector3.h"

namespace isolab::geom {

/// Absolute position relative to the origin O = (0, 0, 0), mm (patient LPS in the app).
struct Point3 {
    double x = 0, y = 0, z = 0;

    constexpr Point3() = default;
    constexpr Point3(double xx, double yy, double zz) : x(xx), y(yy), z(zz) {}
    constexpr explicit Point3(const Vec3d& v) : x(v.x), y(v.y), z(v.z) {}
    constexpr Vec3d vec() const { return {x, y, z}; }
    /// The displacement from the origin O to this point.
    constexpr Vector3 fromOrigin() const { return {x, y, z}; }
    static constexpr Point3 origin() { return {}; }

    constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }

    constexpr Vector3 operator-(const Point3& o) const { return {x - o.x, y - o.y, z - o.z}; }  // (13)
    constexpr Point3 operator+(const Vector3& d) const { return {x + d.x, y + d.y, z + d.z}; }  // (15)
    constexpr Point3 operator-(const Vector3& d) const { return {x - d.x, y - d.y, z - d.z}; }
    constexpr Point3& operator+=(const Vector3& d) { x += d.x; y += d.y; z += d.z; return *this; }
    constexpr Point3& operator-=(const Vector3& d) { x -= d.x; y -= d.y; z -= d.z; return *this; }
    constexpr bool operator==(const Point3&) const = default;
};

constexpr Point3 operator+(const Vector3& d, const Point3& p) { return p + d; }
inline double distance(const Point3& a, const Point3& b) { return length(a - b); }

/// (1 − t) a + t b: always affine.
constexpr Point3 lerp(const Point3& a, const Point3& b, double t) { return a + (b - a) * t; }

/// One term αᵢPᵢ of an affine combination.
struct WeightedPoint {
    Point3 point;
    double weight = 0;
};

/// Tolerance on |Σαᵢ − 1| accepted by affineCombination.
inline constexpr double kAffineWeightTolerance = 1e-9;

/// The weighted average Σ αᵢPᵢ of equation (16), computed as P₀ + Σ αᵢ(Pᵢ − P₀) so that it is
/// independent of the origin. nullopt when the weights do not sum to one (within
/// kAffineWeightTolerance) or there are no points: such a sum "makes no sense" (3.1.2).
inline std::optional<Point3> tryAffineCombination(std::span<const WeightedPoint> terms) {
    if (terms.empty()) return std::nullopt;
    double sum = 0;
    for (const auto& t : terms) sum += t.weight;
    if (!(std::abs(sum - 1.0) <= kAffineWeightTolerance)) return std::nullopt;
    Vector3 offset;
    for (const auto& t : terms) offset += (t.point - terms[0].point) * t.weight;
    return terms[0].point + offset;
}
inline std::optional<Point3> tryAffineCombination(std::initializer_list<WeightedPoint> terms) {
    return tryAffineCombination(std::span<const WeightedPoint>(terms.begin(), terms.size()));
}

/// tryAffineCombination for weights the caller guarantees (a contract: checked, aborts otherwise).
/// Use tryAffineCombination for weights that come from input.
inline Point3 affineCombination(std::initializer_list<WeightedPoint> terms) {
    const auto p = tryAffineCombination(terms);
    ISOLAB_CHECK(p.has_value());
    return *p;
}

/// The point with barycentric coordinates (u, v, 1 − u − v) in triangle (a, b, c).
constexpr Point3 barycentric(const Point3& a, const Point3& b, const Point3& c, double u, double v) {
    return c + (a - c) * u + (b - c) * v;
}

}  // namespace isolab::geom
