// The triangle BVH's traversal (float boxes rounded outwards, two-child slab tests, leaf-order
// triangles, pruning of deferred subtrees, any-hit shadow queries) against brute force over every
// triangle: the same nearest hit and the same occlusion verdict for rays from all directions,
// from inside (as shadow rays start) and axis-parallel (infinite inverse directions).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "MeshShape.h"

using namespace isolab::raytracer;
using isolab::geom::TriangleMesh;

namespace {

/// A lumpy closed UV sphere (radius varying with the angles) and a few loose triangles inside it.
TriangleMesh lumpySphere() {
    TriangleMesh m;
    constexpr int rings = 24, segments = 48;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const double theta = std::numbers::pi * i / rings, phi = 2 * std::numbers::pi * j / segments;
            const double r = 1 + 0.15 * std::sin(3 * phi) * std::sin(2 * theta);
            m.positions.push_back({static_cast<float>(r * std::sin(theta) * std::cos(phi)), static_cast<float>(r * std::sin(theta) * std::sin(phi)),
                                   static_cast<float>(r * std::cos(theta))});
        }
    auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * segments + (j % segments)); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    for (int k = 0; k < 12; ++k) {
        const double a = 0.5 * k;
        m.positions.push_back({static_cast<float>(0.3 * std::cos(a)), static_cast<float>(0.3 * std::sin(a)), static_cast<float>(-0.5 + 0.08 * k)});
    }
    for (std::uint32_t k = 0; k + 2 < 12; k += 3) m.triangles.push_back({base + k, base + k + 1, base + k + 2});
    return m;
}

/// Möller–Trumbore, written out here independently of MeshShape.
bool bruteHit(const TriangleMesh& m, const Ray& ray, double tMin, double tMax, double& best) {
    bool any = false;
    best = tMax;
    for (const auto& t : m.triangles) {
        auto p = [&](int k) {
            const auto& v = m.positions[t[static_cast<std::size_t>(k)]];
            return Point3{v[0], v[1], v[2]};
        };
        const Point3 a = p(0);
        const Vector3 e1 = p(1) - a, e2 = p(2) - a;
        const Vector3 pv = cross(ray.direction, e2);
        const double det = dot(e1, pv);
        if (det == 0) continue;
        const double inv = 1 / det;
        const Vector3 s = ray.origin - a;
        const double u = dot(s, pv) * inv;
        if (u < 0 || u > 1) continue;
        const Vector3 q = cross(s, e1);
        const double v = dot(ray.direction, q) * inv;
        if (v < 0 || u + v > 1) continue;
        const double tt = dot(e2, q) * inv;
        if (tt > tMin && tt < best) {
            best = tt;
            any = true;
        }
    }
    return any;
}

}  // namespace

TEST_CASE("triangle BVH: nearest hits and occlusion match brute force over every triangle", "[raytracer][bvh]") {
    const TriangleMesh mesh = lumpySphere();
    const MeshShape shape(mesh);
    REQUIRE(shape.triangleCount() == mesh.triangles.size());
    int hits = 0, rays = 0;
    // Rays from points on a sphere of radius 3 towards jittered targets near the centre, plus
    // axis-parallel rays, plus rays from inside (the shadow-ray case).
    std::vector<Ray> probes;
    for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 40; ++j) {
            const double theta = std::numbers::pi * (i + 0.5) / 40, phi = 2 * std::numbers::pi * (j + 0.25) / 40;
            const Point3 o{3 * std::sin(theta) * std::cos(phi), 3 * std::sin(theta) * std::sin(phi), 3 * std::cos(theta)};
            const Point3 target{0.4 * std::sin(7.0 * i), 0.4 * std::cos(5.0 * j), 0.4 * std::sin(3.0 * (i + j))};
            probes.push_back({o, normalized(target - o)});
            probes.push_back({Point3{0.1 * std::sin(1.0 * i), 0.1 * std::cos(1.0 * j), 0.05}, normalized(o - Point3{})});
        }
    for (int k = 0; k < 3; ++k)
        for (int s = -1; s <= 1; s += 2)
            for (double off : {0.013, 0.37, -0.61}) {  // off the poles, where the UV sphere's slivers are
                Vector3 d{0, 0, 0};
                d[k] = s;
                Point3 o{off, -off * 0.5, off * 0.25};
                o[k] = -3.0 * s;
                probes.push_back({o, d});
            }
    for (const Ray& r : probes) {
        CAPTURE(r.origin.x, r.origin.y, r.origin.z, r.direction.x, r.direction.y, r.direction.z);
        ++rays;
        double t = 0;
        const bool expected = bruteHit(mesh, r, 1e-9, kInfinity, t);
        const auto got = shape.intersectFirst(r, 1e-9);
        REQUIRE(got.has_value() == expected);
        if (expected) {
            ++hits;
            CHECK(got->t == t);
        }
        // Occlusion within a segment that ends before / after the nearest hit.
        for (double end : {0.5, 1.0, 2.0, 6.0}) {
            Ray segment = r;
            segment.tMax = end;
            double unused = 0;
            CHECK(shape.occluded(segment, 1e-9) == bruteHit(mesh, segment, 1e-9, end, unused));
        }
    }
    CHECK(hits > rays / 2);
}
