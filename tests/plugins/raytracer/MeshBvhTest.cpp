// MeshBvh, 4- and 8-wide (8 where the CPU runs AVX2): nearest, any and all hits on a convex
// polyhedron against its plane clipping (an independent oracle: the ray's interval inside every
// face's half-space), and watertightness: rays through the shared edges and vertices of closed
// meshes, also axis-parallel ones, never slip through.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "MeshBvh.h"
#include "isolab/geom/Primitives.h"

using namespace isolab::raytracer;
using isolab::geom::TriangleMesh;

namespace {

Point3 vertex(const TriangleMesh& m, std::uint32_t i) {
    const auto& p = m.positions[i];
    return {p[0], p[1], p[2]};
}

/// The parameter interval of @p ray inside the convex mesh @p m (outward faces), clipped by each
/// face's plane; false when empty.
bool clipConvex(const TriangleMesh& m, const Ray& ray, double& tIn, double& tOut) {
    tIn = -kInfinity;
    tOut = kInfinity;
    for (const auto& t : m.triangles) {
        const Point3 a = vertex(m, t[0]);
        const Vector3 n = cross(vertex(m, t[1]) - a, vertex(m, t[2]) - a);
        const double denom = dot(n, ray.direction), dist = dot(n, a - ray.origin);
        if (denom == 0) {
            if (dist < 0) return false;
            continue;
        }
        const double s = dist / denom;
        if (denom < 0) tIn = std::max(tIn, s);
        else tOut = std::min(tOut, s);
    }
    return tIn < tOut;
}

std::vector<int> widths() {
    std::vector<int> w{4};
    if (MeshBvh::wide8Available()) w.push_back(8);
    return w;
}

}  // namespace

TEST_CASE("mesh BVH: nearest, any and all hits on a convex polyhedron equal its plane clipping", "[raytracer][bvh]") {
    const TriangleMesh mesh = isolab::geom::icosphere({.radius = 1, .level = 4});
    for (const int width : widths()) {
        CAPTURE(width);
        const MeshBvh bvh(mesh, width);
        REQUIRE(bvh.width() == width);
        REQUIRE(bvh.triangleCount() == mesh.triangles.size());
        int hits = 0, misses = 0;
        for (int i = 0; i < 30; ++i)
            for (int j = 0; j < 30; ++j) {
                const double theta = std::numbers::pi * (i + 0.37) / 30, phi = 2 * std::numbers::pi * (j + 0.21) / 30;
                const Point3 o{3 * std::sin(theta) * std::cos(phi), 3 * std::sin(theta) * std::sin(phi), 3 * std::cos(theta)};
                // Targets out to 1.4: some rays pass the sphere by.
                const Point3 target{0.7 * std::sin(7.0 * i + j), 0.7 * std::cos(5.0 * j), 0.7 * std::sin(3.0 * (i + 2 * j))};
                for (const double scale : {1.0, 2.0}) {
                    const Ray ray{o, (Point3{} + (target - Point3{}) * scale) - o};
                    CAPTURE(o.x, o.y, o.z, ray.direction.x, ray.direction.y, ray.direction.z);
                    double tIn = 0, tOut = 0;
                    const bool expected = clipConvex(mesh, ray, tIn, tOut);
                    if (expected && tOut - tIn < 1e-6) continue;  // grazing: no reliable verdict
                    MeshBvh::Hit hit;
                    REQUIRE(bvh.closest(ray, 1e-9, hit) == expected);
                    if (!expected) {
                        ++misses;
                        CHECK_FALSE(bvh.any(ray, 1e-9));
                        continue;
                    }
                    ++hits;
                    CHECK(hit.t == Approx(tIn).epsilon(1e-12));
                    Ray before = ray, after = ray;
                    before.tMax = tIn * (1 - 1e-9);
                    after.tMax = tIn * (1 + 1e-9);
                    CHECK_FALSE(bvh.any(before, 1e-9));
                    CHECK(bvh.any(after, 1e-9));
                    std::vector<MeshBvh::Hit> all;
                    bvh.all(ray, 1e-9, all);
                    REQUIRE(all.size() == 2);
                    CHECK(std::min(all[0].t, all[1].t) == Approx(tIn).epsilon(1e-12));
                    CHECK(std::max(all[0].t, all[1].t) == Approx(tOut).epsilon(1e-12));
                    // From inside, the exit.
                    const Point3 inside = ray.at(0.5 * (tIn + tOut));
                    REQUIRE(bvh.closest(Ray{inside, ray.direction}, 1e-9, hit));
                    CHECK(hit.t == Approx(0.5 * (tOut - tIn)).epsilon(1e-9));
                }
            }
        CHECK(hits > 400);
        CHECK(misses > 100);
    }
}

TEST_CASE("mesh BVH: rays through shared edges and vertices of closed meshes never miss", "[raytracer][bvh][watertight]") {
    const TriangleMesh meshes[] = {isolab::geom::icosphere({.radius = 1, .level = 3}), isolab::geom::box({.halfX = 0.5, .halfY = 0.7, .halfZ = 0.3, .subdivisions = 5})};
    for (const TriangleMesh& mesh : meshes)
        for (const int width : widths()) {
            CAPTURE(width, mesh.triangles.size());
            const MeshBvh bvh(mesh, width);
            int rays = 0;
            for (const auto& t : mesh.triangles)
                for (int k = 0; k < 3; ++k) {
                    const Point3 a = vertex(mesh, t[static_cast<std::size_t>(k)]), b = vertex(mesh, t[static_cast<std::size_t>((k + 1) % 3)]);
                    // A vertex, the edge's midpoint and a point a quarter along it: from far outside
                    // along the line through the centre (the first crossing is the point itself),
                    // and from the centre outwards.
                    for (const double s : {0.0, 0.5, 0.25}) {
                        const Point3 p = a + (b - a) * s;
                        const Vector3 radial = p - Point3{};
                        const Point3 far = Point3{} + radial * 3.0;
                        MeshBvh::Hit hit;
                        CAPTURE(p.x, p.y, p.z);
                        REQUIRE(bvh.closest(Ray{far, p - far}, 1e-9, hit));
                        CHECK(hit.t == Approx(1).epsilon(1e-6));
                        REQUIRE(bvh.closest(Ray{Point3{}, radial}, 1e-9, hit));
                        CHECK(hit.t == Approx(1).epsilon(1e-6));
                        CHECK(bvh.any(Ray{far, p - far}, 1e-9));
                        rays += 2;
                    }
                }
            // Axis-parallel rays through the vertices (infinite inverse directions, rays in the
            // planes of faces' edges).
            for (std::uint32_t v = 0; v < mesh.positions.size(); ++v) {
                const Point3 p = vertex(mesh, v);
                for (int axis = 0; axis < 3; ++axis) {
                    if (std::abs(p[axis]) < 1e-3) continue;  // on the equator of this axis: the ray grazes
                    Vector3 d{0, 0, 0};
                    d[axis] = p[axis] > 0 ? -1 : 1;
                    Point3 o = p;
                    o[axis] = p[axis] > 0 ? 5 : -5;
                    MeshBvh::Hit hit;
                    CAPTURE(p.x, p.y, p.z, axis);
                    // A vertex where the surface is tangent to the ray may be missed; the box's
                    // vertices on faces across the ray, and the sphere's off its silhouette, not.
                    const Vector3 radial = normalized(p - Point3{});
                    if (std::abs(radial[axis]) < 0.5 && mesh.triangles.size() != meshes[1].triangles.size()) continue;
                    REQUIRE(bvh.closest(Ray{o, d}, 1e-9, hit));
                    ++rays;
                }
            }
            CHECK(rays > 1000);
        }
}
