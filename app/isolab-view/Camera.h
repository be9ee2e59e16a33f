#pragma once
/// @file Camera.h
/// @brief The viewer's orbit camera: a target point, a distance and two angles, with a perspective
/// or orthographic projection. World units are the meshes' (mm); +z is up unless a scene camera
/// (lookAt) names another up direction.
#include <array>

namespace isolab::view {

/// A 4 × 4 matrix, column-major as OpenGL takes it: m[col * 4 + row].
struct Mat4 {
    std::array<float, 16> m{};
    static Mat4 identity();
    Mat4 operator*(const Mat4& rhs) const;
};

enum class Projection { Perspective, Orthographic };

class OrbitCamera {
public:
    /// Frames a bounding sphere: perspective at the distance where the sphere fills 1/margin of the
    /// vertical field of view; orthographic with that half height (radius × margin).
    void frame(const std::array<float, 3>& centre, float radius);
    /// A pinhole camera at @p eye looking at @p target with @p up towards the top of the image (a
    /// scene's camera node): orbiting then turns about @p up through the target. False (nothing
    /// changed) when the eye is on the target or up is parallel to the view direction.
    bool lookAt(const std::array<float, 3>& eye, const std::array<float, 3>& target, const std::array<float, 3>& up);
    /// The sphere that holds everything drawn: the near and far planes enclose it (frame() sets it
    /// to the framed sphere).
    void setDepthBounds(const std::array<float, 3>& centre, float radius);

    /// The eye looks at the target from azimuth (degrees about +z, 0 = from −y, the front) and
    /// elevation (degrees above the xy plane).
    void setAngles(float azimuthDeg, float elevationDeg) { m_azimuthDeg = azimuthDeg; m_elevationDeg = elevationDeg; }
    void orbit(float dAzimuthDeg, float dElevationDeg);
    /// Moves the target in the view plane by a fraction of the visible half height.
    void pan(float dxFraction, float dyFraction);
    /// factor < 1 moves closer (perspective) or narrows the view (orthographic).
    void zoom(float factor);

    void setProjection(Projection p) { m_projection = p; }
    Projection projection() const { return m_projection; }
    void setFovYDeg(float fov) { m_fovYDeg = fov; }
    float fovYDeg() const { return m_fovYDeg; }
    float distance() const { return m_distance; }
    /// Orthographic: world units from the centre to the top edge of the view.
    float orthoHalfHeight() const { return m_orthoHalfHeight; }

    std::array<float, 3> eye() const;
    std::array<float, 3> target() const { return m_target; }
    /// Unit vectors of the view in world coordinates: towards the top of the image, and from the
    /// eye towards the target.
    std::array<float, 3> viewUp() const;
    std::array<float, 3> viewForward() const;
    Mat4 viewFromWorld() const;
    Mat4 clipFromView(float aspect) const;

private:
    /// Azimuth and elevation are measured in this right-handed frame: m_axisZ up, azimuth 0 looking
    /// from −m_axisY (the defaults make +z up and azimuth 0 the front view from −y).
    std::array<float, 3> toEye() const;
    std::array<float, 3> m_axisX{1, 0, 0}, m_axisY{0, 1, 0}, m_axisZ{0, 0, 1};
    std::array<float, 3> m_target{0, 0, 0};
    std::array<float, 3> m_boundsCentre{0, 0, 0};
    float m_boundsRadius = 1;
    float m_radius = 1;
    float m_distance = 4;
    float m_orthoHalfHeight = 1.1f;
    float m_azimuthDeg = 30;
    float m_elevationDeg = 20;
    float m_fovYDeg = 30;
    Projection m_projection = Projection::Perspective;
};

/// The margin frame() leaves round the bounding sphere.
inline constexpr float kFrameMargin = 1.1f;

}  // namespace isolab::view
