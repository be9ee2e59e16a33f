#pragma once
/// @file Primitives.h
/// @brief The analytic primitives of course notes 3.3 and 3.6, each in its object coordinates (mm),
/// each in its own .cpp. Every one returns all its crossings along a ray (Shape.h), so any of the
/// solids can be a CSG operand; place them with Transformed.

#include <optional>
#include <type_traits>
#include <vector>

#include "Shape.h"

namespace isolab::raytracer {

/// Appends a crossing when tMin < t < tMax.
template <class Out>
inline void addCrossing(Out& out, double t, double tMin, double tMax, const Normal3& n, bool entering) {
    if (t > tMin && t < tMax) out.push_back({t, n, entering, nullptr});
}

/// A crossing sink that keeps only the first crossing pushed: the nearest-hit fast path of the
/// primitives, which push their crossings in t order (no list, no heap).
struct FirstCrossing {
    std::optional<Crossing> first;
    void push_back(const Crossing& c) {
        if (!first) first = c;
    }
};

/// A crossing sink that only notes that one was pushed (any hit): the crossing it is given is
/// dropped, so where crossings() is inlined the compiler drops the normal's arithmetic too.
struct AnyCrossing {
    bool hit = false;
    void push_back(const Crossing&) { hit = true; }
};

/// Whether a sink wants only the nearest crossing (the primitives may stop after it).
template <class Out>
inline constexpr bool kFirstOnly = std::is_same_v<Out, FirstCrossing> || std::is_same_v<Out, AnyCrossing>;

/// Declares a primitive's intersectAll, intersectFirst and occluded over one templated crossings()
/// body.
#define ISOLAB_RT_PRIMITIVE_INTERSECTS                                                            \
    void intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const override { \
        crossings(ray, tMin, out);                                                              \
    }                                                                                           \
    std::optional<Crossing> intersectFirst(const Ray& ray, double tMin) const override {        \
        FirstCrossing first;                                                                    \
        crossings(ray, tMin, first);                                                            \
        return first.first;                                                                     \
    }                                                                                           \
    bool occluded(const Ray& ray, double tMin) const override {                                 \
        AnyCrossing any;                                                                        \
        crossings(ray, tMin, any);                                                              \
        return any.hit;                                                                         \
    }

/// The half-space N·P <= d (3.3.5; POV-Ray's plane): its boundary plane has the unit normal N, which
/// points out of the solid.
class Plane final : public Shape {
public:
    Plane(const Vector3& normal, double distance);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override { return Aabb::infinite(); }
    bool contains(const Point3& p) const override { return dot(m_normal, p.fromOrigin()) <= m_distance; }

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    Normal3 m_normal;
    double m_distance;
};

/// A planar polygon (3.3.6): the plane of its vertices, then the odd/even (crossing-number) test in
/// the 2D projection that drops the coordinate of the normal's largest component. A surface, not a
/// solid. Needs at least 3 vertices spanning a plane.
class Polygon final : public Shape {
public:
    explicit Polygon(std::vector<Point3> vertices);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override { return m_bounds; }
    bool isSolid() const override { return false; }
    bool contains(const Point3&) const override { return false; }
    const Normal3& normal() const { return m_normal; }

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    std::vector<Point3> m_vertices;
    Normal3 m_normal;
    double m_distance = 0;
    int m_u = 0, m_v = 1;  ///< the two kept coordinates
    Aabb m_bounds;
};

/// A disc (annulus when holeRadius > 0) in the plane z = 0 about the origin, normal +z. A surface.
class Disc final : public Shape {
public:
    explicit Disc(double radius, double holeRadius = 0);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override;
    bool isSolid() const override { return false; }
    bool contains(const Point3&) const override { return false; }

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    double m_radius, m_holeRadius;
};

/// The sphere |P|² = r² about the origin (3.3.1).
class Sphere final : public Shape {
public:
    explicit Sphere(double radius);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override;
    bool contains(const Point3& p) const override { return lengthSquared(p.fromOrigin()) <= m_radius * m_radius; }

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    double m_radius;
};

/// The cylinder x² + y² = r² about +z (3.3.2): Infinite (no ends), Open (the tube for 0 <= z <= h)
/// or Closed (a solid: the tube's interval intersected with the slab 0 <= z <= h, the cap trick).
class Cylinder final : public Shape {
public:
    enum class Kind { Infinite, Open, Closed };
    Cylinder(double radius, double height, Kind kind);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override;
    bool isSolid() const override { return m_kind != Kind::Open; }
    bool contains(const Point3& p) const override;

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    double m_radius, m_height;
    Kind m_kind;
};

/// The (truncated) cone about +z (3.3.3): radius r0 at z = 0, r1 at z = h, the lateral surface
/// x² + y² = (r0 + (r1 − r0) z / h)². Closed adds the explicit cap discs (a solid); open is a surface.
class Cone final : public Shape {
public:
    Cone(double bottomRadius, double topRadius, double height, bool closed);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override;
    bool isSolid() const override { return m_closed; }
    bool contains(const Point3& p) const override;

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    double m_r0, m_r1, m_height, m_slope;
    bool m_closed;
};

/// The torus (√(x² + y²) − R)² + z² = r² about +z (3.3.4), by the quartic in t with roots isolated
/// between the roots of its derivatives and polished (PolynomialRoots.h).
class Torus final : public Shape {
public:
    Torus(double majorRadius, double minorRadius);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override;
    bool contains(const Point3& p) const override;
    Normal3 normalAt(const Point3& p) const;

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    double m_major, m_minor;
};

/// The axis-aligned box [min, max] (3.3.8), by slabs.
class Box final : public Shape {
public:
    Box(const Point3& min, const Point3& max);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override { return {m_min, m_max}; }
    bool contains(const Point3& p) const override;

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    Point3 m_min, m_max;
};

/// The quadric (3.6) A x² + B y² + C z² + D xy + E xz + F yz + G x + H y + I z + J = 0; the solid is
/// where the left-hand side is <= 0. Unbounded in general.
class Quadric final : public Shape {
public:
    explicit Quadric(const std::array<double, 10>& coefficients);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override { return Aabb::infinite(); }
    bool contains(const Point3& p) const override { return value(p) <= 0; }
    double value(const Point3& p) const;
    Normal3 gradient(const Point3& p) const;

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    std::array<double, 10> m_c;
};

/// Barr's superquadric (superellipsoid, 3.6): ((|x/a|^(2/e) + |y/b|^(2/e))^(e/n) + |z/c|^(2/n))^(n/2) = 1
/// with e the east-west and n the north-south exponent. For e, n <= 2 the left side is a norm, so
/// along a ray it is convex: its minimum is bracketed by golden-section search and each root by
/// bisection on a monotone branch. Larger exponents (pinched shapes) are sampled densely.
class Superquadric final : public Shape {
public:
    Superquadric(const Vector3& radii, double northSouthExponent, double eastWestExponent);
    ISOLAB_RT_PRIMITIVE_INTERSECTS
    Aabb bounds() const override;
    bool contains(const Point3& p) const override { return radial(p) <= 1; }
    /// The degree-1 homogeneous inside-outside function (1 on the surface).
    double radial(const Point3& p) const;
    Normal3 normalAt(const Point3& p) const;

private:
    template <class Out>
    void crossings(const Ray& ray, double tMin, Out& out) const;
    Vector3 m_radii;
    double m_n, m_e;
};

}  // namespace isolab::raytracer
