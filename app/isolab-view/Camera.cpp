#include "Camera.h"

#include <algorithm>
#include <cmath>

namespace isolab::view {
namespace {

constexpr float kDegToRad = 3.14159265358979f / 180.0f;

using Vec3 = std::array<float, 3>;
float dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 scaled(const Vec3& a, float s) { return {a[0] * s, a[1] * s, a[2] * s}; }
float length(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 combine(const Vec3& x, float a, const Vec3& y, float b, const Vec3& z, float c) {
    return {x[0] * a + y[0] * b + z[0] * c, x[1] * a + y[1] * b + z[1] * c, x[2] * a + y[2] * b + z[2] * c};
}

}  // namespace

Mat4 Mat4::identity() {
    Mat4 r;
    r.m[0] = r.m[5] = r.m[10] = r.m[15] = 1;
    return r;
}

Mat4 Mat4::operator*(const Mat4& rhs) const {
    Mat4 r;
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) {
            float s = 0;
            for (int k = 0; k < 4; ++k) s += m[k * 4 + row] * rhs.m[c * 4 + k];
            r.m[c * 4 + row] = s;
        }
    return r;
}

void OrbitCamera::frame(const std::array<float, 3>& centre, float radius) {
    m_target = centre;
    m_radius = radius > 0 ? radius : 1;
    m_distance = m_radius * kFrameMargin / std::sin(0.5f * m_fovYDeg * kDegToRad);
    m_orthoHalfHeight = m_radius * kFrameMargin;
    setDepthBounds(centre, m_radius);
}

bool OrbitCamera::lookAt(const Vec3& eye, const Vec3& target, const Vec3& up) {
    const Vec3 back = sub(eye, target);
    const float d = length(back), upLength = length(up);
    if (!(d > 0) || !(upLength > 0) || !std::isfinite(d) || !std::isfinite(upLength)) return false;
    const Vec3 z = scaled(up, 1 / upLength), b = scaled(back, 1 / d);
    // Azimuth 0 is the camera's own side: −y of the frame points from the target towards the eye.
    const Vec3 across = sub(b, scaled(z, dot(b, z)));
    const float acrossLength = length(across);
    if (acrossLength < 1e-6f) return false;
    m_axisZ = z;
    m_axisY = scaled(across, -1 / acrossLength);
    m_axisX = cross(m_axisY, m_axisZ);
    m_target = target;
    m_distance = d;
    m_azimuthDeg = 0;
    m_elevationDeg = std::asin(std::clamp(dot(b, z), -1.0f, 1.0f)) / kDegToRad;
    m_radius = std::max(m_radius, 1e-6f * d);
    // Orthographic: the plane through the target shows what the perspective view shows there.
    m_orthoHalfHeight = d * std::tan(0.5f * m_fovYDeg * kDegToRad);
    return true;
}

void OrbitCamera::setDepthBounds(const Vec3& centre, float radius) {
    m_boundsCentre = centre;
    m_boundsRadius = radius > 0 ? radius : 1;
}

Vec3 OrbitCamera::toEye() const {
    const float az = m_azimuthDeg * kDegToRad, el = m_elevationDeg * kDegToRad;
    return combine(m_axisX, std::sin(az) * std::cos(el), m_axisY, -std::cos(az) * std::cos(el), m_axisZ, std::sin(el));
}

Vec3 OrbitCamera::viewUp() const {
    const Mat4 v = viewFromWorld();
    return {v.m[1], v.m[5], v.m[9]};
}

Vec3 OrbitCamera::viewForward() const {
    const Mat4 v = viewFromWorld();
    return {-v.m[2], -v.m[6], -v.m[10]};
}

void OrbitCamera::orbit(float dAzimuthDeg, float dElevationDeg) {
    m_azimuthDeg = std::fmod(m_azimuthDeg + dAzimuthDeg, 360.0f);
    m_elevationDeg = std::clamp(m_elevationDeg + dElevationDeg, -90.0f, 90.0f);
}

void OrbitCamera::pan(float dxFraction, float dyFraction) {
    const Mat4 v = viewFromWorld();
    const Vec3 right{v.m[0], v.m[4], v.m[8]};
    const Vec3 up{v.m[1], v.m[5], v.m[9]};
    const float halfHeight = m_projection == Projection::Orthographic
                                 ? m_orthoHalfHeight
                                 : m_distance * std::tan(0.5f * m_fovYDeg * kDegToRad);
    for (int i = 0; i < 3; ++i) m_target[i] -= (right[i] * dxFraction + up[i] * dyFraction) * halfHeight;
}

void OrbitCamera::zoom(float factor) {
    m_distance = std::max(m_distance * factor, 1e-3f * m_radius);
    m_orthoHalfHeight = std::max(m_orthoHalfHeight * factor, 1e-4f * m_radius);
}

std::array<float, 3> OrbitCamera::eye() const {
    const Vec3 t = toEye();
    return {m_target[0] + m_distance * t[0], m_target[1] + m_distance * t[1], m_target[2] + m_distance * t[2]};
}

Mat4 OrbitCamera::viewFromWorld() const {
    const float az = m_azimuthDeg * kDegToRad, el = m_elevationDeg * kDegToRad;
    // Back (towards the eye), up (the derivative of the eye direction by elevation, never parallel
    // to it, so the poles need no special case) and right make an orthonormal frame.
    const Vec3 back = toEye();
    const Vec3 up = combine(m_axisX, -std::sin(az) * std::sin(el), m_axisY, std::cos(az) * std::sin(el), m_axisZ, std::cos(el));
    const Vec3 right = cross(up, back);
    const Vec3 e = eye();
    Mat4 r = Mat4::identity();
    for (int i = 0; i < 3; ++i) {
        r.m[i * 4 + 0] = right[i];
        r.m[i * 4 + 1] = up[i];
        r.m[i * 4 + 2] = back[i];
    }
    r.m[12] = -dot(right, e);
    r.m[13] = -dot(up, e);
    r.m[14] = -dot(back, e);
    return r;
}

Mat4 OrbitCamera::clipFromView(float aspect) const {
    // Depth of the bounding sphere's centre along the view; the planes enclose the sphere with room.
    const Mat4 v = viewFromWorld();
    const Vec3& c = m_boundsCentre;
    const float depth = -(v.m[2] * c[0] + v.m[6] * c[1] + v.m[10] * c[2] + v.m[14]);
    const float farZ = std::max(depth + 2.0f * m_boundsRadius, 1e-3f * m_boundsRadius);
    const float nearZ = std::max(depth - 2.0f * m_boundsRadius, 1e-3f * farZ);
    Mat4 r;
    if (m_projection == Projection::Perspective) {
        const float f = 1.0f / std::tan(0.5f * m_fovYDeg * kDegToRad);
        r.m[0] = f / aspect;
        r.m[5] = f;
        r.m[10] = (farZ + nearZ) / (nearZ - farZ);
        r.m[11] = -1;
        r.m[14] = 2 * farZ * nearZ / (nearZ - farZ);
    } else {
        const float h = m_orthoHalfHeight, w = h * aspect;
        r.m[0] = 1 / w;
        r.m[5] = 1 / h;
        r.m[10] = -2 / (farZ - nearZ);
        r.m[14] = -(farZ + nearZ) / (farZ - nearZ);
        r.m[15] = 1;
    }
    return r;
}

}  // namespace isolab::view
