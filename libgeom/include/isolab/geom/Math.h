#pragma once
/// @file Math.h
/// @brief Small fixed-size vector and matrix types used by the cores (double precision, mm).

#include <array>
#include <cmath>

namespace isolab::geom {

struct Vec3d {
    double x = 0, y = 0, z = 0;

    constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr Vec3d operator+(const Vec3d& o) const { return {x + o.x, y + o.y, z + o.z}; }
    constexpr Vec3d operator-(const Vec3d& o) const { return {x - o.x, y - o.y, z - o.z}; }
    constexpr Vec3d operator-() const { return {-x, -y, -z}; }
    constexpr Vec3d operator*(double s) const { return {x * s, y * s, z * s}; }
    constexpr Vec3d operator/(double s) const { return {x / s, y / s, z / s}; }
    constexpr Vec3d& operator+=(const Vec3d& o) { x += o.x; y += o.y; z += o.z; return *this; }
    constexpr Vec3d& operator-=(const Vec3d& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
    constexpr Vec3d& operator*=(double s) { x *= s; y *= s; z *= s; return *this; }
    constexpr bool operator==(const Vec3d&) const = default;
};
constexpr Vec3d operator*(double s, const Vec3d& v) { return v * s; }
constexpr double dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3d& v) { return std::sqrt(dot(v, v)); }
inline Vec3d normalized(const Vec3d& v) {
    const double n = norm(v);
    return n > 0 ? v / n : v;
}

/// 3×3 matrix, row-major storage; m(r, c).
struct Mat3d {
    std::array<double, 9> a{1, 0, 0, 0, 1, 0, 0, 0, 1};

    constexpr double& operator()(int r, int c) { return a[r * 3 + c]; }
    constexpr double operator()(int r, int c) const { return a[r * 3 + c]; }
    constexpr Vec3d column(int c) const { return {a[c], a[3 + c], a[6 + c]}; }
    constexpr void setColumn(int c, const Vec3d& v) { a[c] = v.x; a[3 + c] = v.y; a[6 + c] = v.z; }
    constexpr Vec3d operator*(const Vec3d& v) const {
        return {a[0] * v.x + a[1] * v.y + a[2] * v.z, a[3] * v.x + a[4] * v.y + a[5] * v.z,
                a[6] * v.x + a[7] * v.y + a[8] * v.z};
    }
    constexpr Mat3d operator*(const Mat3d& o) const {
        Mat3d m;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                m(r, c) = (*this)(r, 0) * o(0, c) + (*this)(r, 1) * o(1, c) + (*this)(r, 2) * o(2, c);
        return m;
    }
    constexpr Mat3d transposed() const {
        Mat3d m;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) m(r, c) = (*this)(c, r);
        return m;
    }
    constexpr double determinant() const {
        return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
               a[2] * (a[3] * a[7] - a[4] * a[6]);
    }
    /// Inverse; the caller checks determinant() != 0 first.
    constexpr Mat3d inverse() const {
        const double d = determinant();
        Mat3d m;
        m(0, 0) = (a[4] * a[8] - a[5] * a[7]) / d;
        m(0, 1) = (a[2] * a[7] - a[1] * a[8]) / d;
        m(0, 2) = (a[1] * a[5] - a[2] * a[4]) / d;
        m(1, 0) = (a[5] * a[6] - a[3] * a[8]) / d;
        m(1, 1) = (a[0] * a[8] - a[2] * a[6]) / d;
        m(1, 2) = (a[2] * a[3] - a[0] * a[5]) / d;
        m(2, 0) = (a[3] * a[7] - a[4] * a[6]) / d;
        m(2, 1) = (a[1] * a[6] - a[0] * a[7]) / d;
        m(2, 2) = (a[0] * a[4] - a[1] * a[3]) / d;
        return m;
    }
    static constexpr Mat3d fromColumns(const Vec3d& c0, const Vec3d& c1, const Vec3d& c2) {
        Mat3d m;
        m.setColumn(0, c0);
        m.setColumn(1, c1);
        m.setColumn(2, c2);
        return m;
    }
};

constexpr double kPi = 3.14159265358979323846;
constexpr double degreesFromRadians(double r) { return r * 180.0 / kPi; }
constexpr double radiansFromDegrees(double d) { return d * kPi / 180.0; }

}  // namespace isolab::geom
