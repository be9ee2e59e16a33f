#pragma once
/// @file Matrix4.h
/// @brief 4×4 homogeneous matrix (row-major, m(r, c)), the storage behind Transform.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cmath>
#include <optional>
#include <utility>

namespace isolab::geom {

struct Matrix4 {
    std::array<double, 16> a{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

    constexpr double& operator()(int r, int c) { return a[static_cast<std::size_t>(r * 4 + c)]; }
    constexpr double operator()(int r, int c) const { return a[static_cast<std::size_t>(r * 4 + c)]; }
    static constexpr Matrix4 identity() { return {}; }
    constexpr bool operator==(const Matrix4&) const = default;

    constexpr Matrix4 operator*(const Matrix4& o) const {
        Matrix4 m;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) {
                double s = 0;
                for (int k = 0; k < 4; ++k) s += (*this)(r, k) * o(k, c);
                m(r, c) = s;
            }
        return m;
    }
    constexpr Matrix4 transposed() const {
        Matrix4 m;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) m(r, c) = (*this)(c, r);
        return m;
    }
    /// Inverse by Gauss–Jordan elimination with partial pivoting; nullopt when singular (a pivot
    /// below 1e-12 of the largest entry).
    std::optional<Matrix4> inverse() const;
};

inline std::optional<Matrix4> Matrix4::inverse() const {
    double scale = 0;
    for (double v : a) scale = std::max(scale, std::abs(v));
    if (!(scale > 0) || !std::isfinite(scale)) return std::nullopt;
    Matrix4 m = *this, inv;
    for (int c = 0; c < 4; ++c) {
        int pivot = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::abs(m(r, c)) > std::abs(m(pivot, c))) pivot = r;
        if (std::abs(m(pivot, c)) <= 1e-12 * scale) return std::nullopt;
        if (pivot != c)
            for (int k = 0; k < 4; ++k) {
                std::swap(m(c, k), m(pivot, k));
                std::swap(inv(c, k), inv(pivot, k));
            }
        const double d = m(c, c);
        for (int k = 0; k < 4; ++k) {
            m(c, k) /= d;
            inv(c, k) /= d;
        }
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            const double f = m(r, c);
            if (f == 0) continue;
            for (int k = 0; k < 4; ++k) {
                m(r, k) -= f * m(c, k);
                inv(r, k) -= f * inv(c, k);
            }
        }
    }
    return inv;
}

}  // namespace isolab::geom
