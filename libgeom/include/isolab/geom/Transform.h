#pragma once
/// @file Transform.h
/// @brief Affine and projective transforms of points, vectors and normals (course notes 3.1.2,
/// 3.4). Name instances destination-from-source (worldFromObject). A Transform keeps its inverse,
/// so inverse() is free and normals map by the inverse transpose (3.4.2, equation 71).

#include <optional>

#include "isolab/geom/Math.h"
#include "isolab/geom/Matrix4.h"
#include "isolab/geom/Normal3.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Ray.h"
#include "isolab/geom/Vector3.h"

namespace isolab::geom {

class Transform {
public:
    /// The identity.
    Transform() = default;

    /// A general 4×4 matrix (homogeneous, acting on column vectors); nullopt when it is singular.
    static std::optional<Transform> fromMatrix(const Matrix4& m) {
        const auto inv = m.inverse();
        if (!inv) return std::nullopt;
        return Transform(m, *inv);
    }
    /// Translation by @p d (mm).
    static Transform translate(const Vector3& d) {
        Matrix4 m, inv;
        for (int i = 0; i < 3; ++i) {
            m(i, 3) = d[i];
            inv(i, 3) = -d[i];
        }
        return {m, inv};
    }
    /// Scale by (sx, sy, sz) about the origin. Every factor must be non-zero (contract).
    static Transform scale(double sx, double sy, double sz) {
        ISOLAB_CHECK(sx != 0 && sy != 0 && sz != 0);
        Matrix4 m, inv;
        m(0, 0) = sx; m(1, 1) = sy; m(2, 2) = sz;
        inv(0, 0) = 1 / sx; inv(1, 1) = 1 / sy; inv(2, 2) = 1 / sz;
        return {m, inv};
    }
    static Transform scale(double s) { return scale(s, s, s); }
    /// Right-handed rotation by @p angleRadians about @p axis through the origin (Rodrigues); the
    /// axis need not be unit but must not be zero (contract).
    static Transform rotate(double angleRadians, const Vector3& axis) {
        const Vector3 u = normalized(axis);
        ISOLAB_CHECK(lengthSquared(u) > 0);
        const double c = std::cos(angleRadians), s = std::sin(angleRadians), t = 1 - c;
        Matrix4 m;
        m(0, 0) = t * u.x * u.x + c;       m(0, 1) = t * u.x * u.y - s * u.z; m(0, 2) = t * u.x * u.z + s * u.y;
        m(1, 0) = t * u.x * u.y + s * u.z; m(1, 1) = t * u.y * u.y + c;       m(1, 2) = t * u.y * u.z - s * u.x;
        m(2, 0) = t * u.x * u.z - s * u.y; m(2, 1) = t * u.y * u.z + s * u.x; m(2, 2) = t * u.z * u.z + c;
        return {m, m.transposed()};  // rotations are orthogonal
    }
    static Transform rotateX(double a) { return rotate(a, {1, 0, 0}); }
    static Transform rotateY(double a) { return rotate(a, {0, 1, 0}); }
    static Transform rotateZ(double a) { return rotate(a, {0, 0, 1}); }
    /// The frame with origin @p o and axes @p u, @p v, @p w as columns (worldFromLocal); nullopt when
    /// the axes are linearly dependent.
    static std::optional<Transform> fromFrame(const Point3& o, const Vector3& u, const Vector3& v, const Vector3& w) {
        Matrix4 m;
        for (int i = 0; i < 3; ++i) {
            m(i, 0) = u[i];
            m(i, 1) = v[i];
            m(i, 2) = w[i];
            m(i, 3) = o[i];
        }
        return fromMatrix(m);
    }

    const Matrix4& matrix() const { return m_m; }
    const Matrix4& inverseMatrix() const { return m_inv; }
    Transform inverse() const { return {m_inv, m_m}; }
    /// Composition: (a * b)(p) = a(b(p)), so cFromA = cFromB * bFromA.
    Transform operator*(const Transform& o) const { return {m_m * o.m_m, o.m_inv * m_inv}; }
    bool operator==(const Transform& o) const { return m_m == o.m_m; }
    /// True when the bottom row is (0, 0, 0, 1).
    bool isAffine() const { return m_m(3, 0) == 0 && m_m(3, 1) == 0 && m_m(3, 2) == 0 && m_m(3, 3) == 1; }
    /// Whether the linear part reverses orientation (negative determinant): triangle windings must
    /// then be reversed to stay outward.
    bool swapsHandedness() const { return linear().determinant() < 0; }
    /// The upper-left 3×3 block.
    Mat3d linear() const {
        Mat3d l;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) l(r, c) = m_m(r, c);
        return l;
    }

    /// Points are rotated, scaled and translated (with the homogeneous divide when not affine).
    Point3 operator()(const Point3& p) const {
        const double x = m_m(0, 0) * p.x + m_m(0, 1) * p.y + m_m(0, 2) * p.z + m_m(0, 3);
        const double y = m_m(1, 0) * p.x + m_m(1, 1) * p.y + m_m(1, 2) * p.z + m_m(1, 3);
        const double z = m_m(2, 0) * p.x + m_m(2, 1) * p.y + m_m(2, 2) * p.z + m_m(2, 3);
        const double w = m_m(3, 0) * p.x + m_m(3, 1) * p.y + m_m(3, 2) * p.z + m_m(3, 3);
        return w == 1 ? Point3{x, y, z} : Point3{x / w, y / w, z / w};
    }
    /// Displacements rotate and scale but are not translated (3.1.2, equations 17–21).
    Vector3 operator()(const Vector3& v) const {
        return {m_m(0, 0) * v.x + m_m(0, 1) * v.y + m_m(0, 2) * v.z,
                m_m(1, 0) * v.x + m_m(1, 1) * v.y + m_m(1, 2) * v.z,
                m_m(2, 0) * v.x + m_m(2, 1) * v.y + m_m(2, 2) * v.z};
    }
    /// Normals map by the inverse transpose of the linear part (3.4.2: N = R S⁻¹ N̂), so they stay
    /// perpendicular to transformed tangents. The result is not normalised.
    Normal3 operator()(const Normal3& n) const {
        return {m_inv(0, 0) * n.x + m_inv(1, 0) * n.y + m_inv(2, 0) * n.z,
                m_inv(0, 1) * n.x + m_inv(1, 1) * n.y + m_inv(2, 1) * n.z,
                m_inv(0, 2) * n.x + m_inv(1, 2) * n.y + m_inv(2, 2) * n.z};
    }
    /// Origin as a point, direction as a vector (t is preserved for affine transforms).
    Ray operator()(const Ray& r) const { return {(*this)(r.origin), (*this)(r.direction), r.tMax}; }

private:
    Transform(const Matrix4& m, const Matrix4& inv) : m_m(m), m_inv(inv) {}
    Matrix4 m_m, m_inv;
};

}  // namespace isolab::geom
