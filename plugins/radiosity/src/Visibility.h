#pragma once
/// @file Visibility.h
/// @brief Ray casting against the model's elements through the ray tracer's BVH (Bvh.h, binned
/// SAH): mutual visibility of two points, and the first element a ray hits. Thread-safe for
/// queries once built.

#include <cstdint>
#include <optional>
#include <vector>

#include "Bvh.h"
#include "RadiosityModel.h"
#include "isolab/geom/Ray.h"

namespace isolab::radiosity {

class Visibility {
public:
    /// Over the elements of @p model (their triangles, both sides opaque).
    explicit Visibility(const Model& model);
    /// Over any triangles (tests); hit indices are positions in @p triangles.
    explicit Visibility(const std::vector<Triangle>& triangles);

    struct Hit {
        std::uint32_t element = 0;  ///< the element (or triangle) index
        double t = 0;               ///< along the ray, in units of |direction|
        double u = 0, v = 0;        ///< barycentric on Model::triangle(element): a + u (b - a) + v (c - a)
    };
    /// The nearest triangle the ray crosses with tMin < t < ray.tMax.
    std::optional<Hit> intersect(const geom::Ray& ray, double tMin = 0) const;
    /// True when no triangle lies strictly between @p from and @p to: the segment is shortened at
    /// both ends by a relative epsilon (1e-6 of its length plus 1e-7 of the scene's size), so the
    /// triangles the end points lie on do not block.
    bool visible(const Point3& from, const Point3& to) const;
    std::size_t size() const { return m_triangles.size(); }
    /// The diagonal of the box around every triangle.
    double sceneSize() const { return m_sceneSize; }

private:
    struct Tri {
        Point3 a;
        Vector3 e1, e2;
        std::uint32_t index;
    };
    void build(const std::vector<Triangle>& triangles);
    template <bool kAnyHit>
    bool cast(const geom::Ray& ray, double tMin, double& tMax, Hit* hit) const;

    raytracer::Bvh m_bvh;
    std::vector<Tri> m_triangles;  ///< in the BVH's leaf order
    double m_sceneSize = 0;
};

}  // namespace isolab::radiosity
