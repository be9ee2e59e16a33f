#pragma once
/// @file Shapes.h
/// @brief Analytic solids with signed distances, volumes, areas and centroids: the ground truth
/// that the phantoms are sampled from. Lengths in millimetres, positions in LPS patient space.

#include <cstdint>

#include "isolab/geom/Math.h"

namespace isolab::synth {

using geom::Mat3d;
using geom::Vec3d;

enum class ShapeKind {
    Sphere,            ///< centre, radius radiiMm.x
    Ellipsoid,         ///< centre, semi-axes radiiMm along the local axes
    Torus,             ///< centre, major/minor radius; the ring lies in the local xy plane
    CappedTorus,       ///< a torus arc of half-angle capHalfAngleRad around local +y, closed by half-balls
    EllipticCylinder,  ///< semi-axes radiiMm.x, radiiMm.y in the local xy plane, half-length radiiMm.z, flat caps
};

const char* shapeKindName(ShapeKind kind);  ///< "sphere", "ellipsoid", "torus", "capped_torus", "elliptic_cylinder"

/// One analytic solid. Build it with the factory functions; they check nothing (the phantom
/// functions validate user input first).
struct Shape {
    ShapeKind kind = ShapeKind::Sphere;
    Vec3d centreMm;             ///< LPS mm
    Mat3d rotation;             ///< columns: the shape's local x, y, z axes in LPS (orthonormal, det +1)
    Vec3d radiiMm{1, 1, 1};     ///< see ShapeKind
    double majorRadiusMm = 0;   ///< torus, capped torus: radius of the centre circle
    double minorRadiusMm = 0;   ///< torus, capped torus: radius of the tube
    double capHalfAngleRad = 0; ///< capped torus: half the arc angle, (0, 0.9π]

    static Shape sphere(const Vec3d& centreMm, double radiusMm);
    static Shape ellipsoid(const Vec3d& centreMm, const Vec3d& radiiMm, const Mat3d& rotation = {});
    static Shape torus(const Vec3d& centreMm, double majorRadiusMm, double minorRadiusMm, const Mat3d& rotation = {});
    static Shape cappedTorus(const Vec3d& centreMm, double majorRadiusMm, double minorRadiusMm, double capHalfAngleRad,
                             const Mat3d& rotation = {});
    static Shape ellipticCylinder(const Vec3d& centreMm, double semiAxisXMm, double semiAxisYMm, double halfLengthMm,
                                  const Mat3d& rotation = {});

    /// Signed distance in mm, negative inside. Exact for sphere, torus and capped torus; for the
    /// ellipsoid and the elliptic cylinder a first-order approximation whose zero set is exactly
    /// the surface and whose gradient there is the unit normal.
    double signedDistanceMm(const Vec3d& pointMm) const;

    double volumeMm3() const;
    double areaMm2() const;  ///< ellipsoid: adaptive numerical integration (relative error < 1e-10)
    Vec3d centroidMm() const;
    /// Axis-aligned LPS box containing the solid (conservative for rotated tori and cylinders).
    void boundsMm(Vec3d& lowMm, Vec3d& highMm) const;
};

/// Surface area of an ellipsoid with semi-axes a, b, c (mm² for mm), by adaptive Gauss–Legendre
/// integration of |∂X/∂u × ∂X/∂φ| over the parametrisation u = cos θ ∈ [−1, 1], φ ∈ [0, 2π).
/// Relative error below 1e-10 for axis ratios up to 100.
double ellipsoidAreaMm2(double a, double b, double c);

/// Legendre's closed form of the ellipsoid area with incomplete elliptic integrals (std::ellint_1/2),
/// used to cross-check ellipsoidAreaMm2. Any order of a, b, c.
double ellipsoidAreaLegendreMm2(double a, double b, double c);

/// Exact perimeter of an ellipse with semi-axes a, b: 4·max(a,b)·E(e) (complete elliptic integral).
double ellipsePerimeterMm(double a, double b);

/// Torus volume 2π²Rr² (mm³) and area 4π²Rr (mm²).
double torusVolumeMm3(double majorRadiusMm, double minorRadiusMm);
double torusAreaMm2(double majorRadiusMm, double minorRadiusMm);

/// The smooth edge used by every phantom: the fraction of "inside" at signed distance d for a ramp
/// half-width w, clamp(0.5 − d/(2w), 0, 1). It is 0.5 exactly on the surface.
inline double edgeCoverage(double signedDistanceMm, double halfWidthMm) {
    const double c = 0.5 - signedDistanceMm / (2.0 * halfWidthMm);
    return c < 0 ? 0 : (c > 1 ? 1 : c);
}

/// A rotation by angleRad about the LPS z axis (columns are the rotated x, y, z axes).
Mat3d rotationAboutZ(double angleRad);

}  // namespace isolab::synth
