#pragma once
/// @file Shape.h
/// @brief The ray tracer's surface interface (course notes 3.2, 3.4, 8.2.1): a shape intersects a ray
/// given in its own (object) coordinates and returns every crossing along it, sorted by t, each
/// marked entering or leaving, so CSG can combine interval lists. Transformed places a shape in a
/// parent space by transforming the ray (3.4.1) and the normals by the inverse transpose (3.4.2).

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "isolab/geom/Normal3.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Ray.h"
#include "isolab/geom/Transform.h"
#include "isolab/geom/Vector3.h"

namespace isolab::raytracer {

using geom::Normal3;
using geom::Point3;
using geom::Ray;
using geom::Transform;
using geom::Vector3;

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Material;

/// One point where a ray crosses a surface: parameter t (units of |D|), the outward unit normal
/// (in the space of the ray that was intersected), whether the ray enters the solid there, and the
/// material of the innermost shape that has one (nullptr if none).
struct Crossing {
    double t = 0;
    Normal3 normal;
    bool entering = true;
    const Material* material = nullptr;
};

/// An axis-aligned box; empty when min > max. Infinite extents mark unbounded shapes (planes,
/// infinite cylinders, quadrics), kept out of the BVH.
struct Aabb {
    Point3 min{kInfinity, kInfinity, kInfinity};
    Point3 max{-kInfinity, -kInfinity, -kInfinity};

    bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
    bool finite() const;
    void extend(const Point3& p);
    void extend(const Aabb& b);
    Point3 centre() const { return lerp(min, max, 0.5); }
    double surfaceArea() const;
    static Aabb infinite() { return {{-kInfinity, -kInfinity, -kInfinity}, {kInfinity, kInfinity, kInfinity}}; }
    /// The box around the 8 transformed corners (infinite stays infinite).
    Aabb transformed(const Transform& t) const;
    /// Slab test: the parameter interval [t0, t1] of @p ray inside the box, clipped to [tMin, tMax].
    bool clip(const Point3& origin, const Vector3& inverseDirection, double tMin, double tMax, double& t0, double& t1) const;
};

/// A per-thread crossing list reused across rays (no heap allocation once warm); nested users
/// (CSG operands inside CSG) each get their own list.
class ScratchCrossings {
public:
    ScratchCrossings();
    ~ScratchCrossings();
    ScratchCrossings(const ScratchCrossings&) = delete;
    ScratchCrossings& operator=(const ScratchCrossings&) = delete;
    std::vector<Crossing>& operator*() { return *m_list; }
    std::vector<Crossing>* operator->() { return m_list; }

private:
    std::vector<Crossing>* m_list;
};

/// A surface in its own coordinates.
class Shape {
public:
    virtual ~Shape() = default;
    /// Appends every crossing with tMin < t < ray.tMax, sorted by t.
    virtual void intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const = 0;
    /// The nearest crossing with tMin < t < ray.tMax (default: the first of intersectAll).
    virtual std::optional<Crossing> intersectFirst(const Ray& ray, double tMin) const;
    /// Any hit (shadow rays): whether some crossing lies in (tMin, ray.tMax), without its normal
    /// (default: intersectFirst).
    virtual bool occluded(const Ray& ray, double tMin) const { return intersectFirst(ray, tMin).has_value(); }
    /// Appends the materials this shape gives its crossings (its parts' too); a leaf gives none.
    virtual void collectMaterials(std::vector<const Material*>&) const {}
    /// The bounds in object coordinates.
    virtual Aabb bounds() const = 0;
    /// Whether the shape encloses a volume (it can then be a CSG operand).
    virtual bool isSolid() const { return true; }
    /// Whether @p p lies inside the solid (false for surfaces). Used for CSG rays that cross
    /// nothing: their in/out state is that of their origin.
    virtual bool contains(const Point3& p) const = 0;
};

using ShapePtr = std::shared_ptr<const Shape>;

/// A shape placed by parentFromObject; crossings come back with parent-space normals (inverse
/// transpose, normalised) and the same t (the transform is affine). @p material (optional) is given to
/// crossings that have none yet, so the material nearest the leaf wins in CSG.
class Transformed final : public Shape {
public:
    Transformed(ShapePtr shape, const Transform& parentFromObject, const Material* material = nullptr);
    void intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const override;
    std::optional<Crossing> intersectFirst(const Ray& ray, double tMin) const override;
    bool occluded(const Ray& ray, double tMin) const override { return m_shape->occluded(toObject(ray), tMin); }
    void collectMaterials(std::vector<const Material*>& out) const override;
    Aabb bounds() const override { return m_bounds; }
    bool isSolid() const override { return m_shape->isSolid(); }
    bool contains(const Point3& p) const override { return m_shape->contains(m_objectFromParent(p)); }

private:
    Crossing toParent(Crossing c) const;
    Ray toObject(const Ray& ray) const;
    ShapePtr m_shape;
    bool m_translation = false;  ///< objectFromParent only translates (by m_offset)
    bool m_affine = false;       ///< objectFromParent's bottom row is (0, 0, 0, 1): no divide
    Vector3 m_offset;
    Transform m_parentFromObject, m_objectFromParent;
    const Material* m_material;
    Aabb m_bounds;
};

/// Appends the crossings of a quadratic a t² + b t + c = 0 (roots sorted, numerically stable form);
/// returns the number of real roots (0, 1 for a = 0 linear, or 2).
int solveQuadratic(double a, double b, double c, double& t0, double& t1);

}  // namespace isolab::raytracer
