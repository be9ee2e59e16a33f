// Ray/primitive intersections against analytic truth (course notes 3.3, 3.4, 3.6): hits, misses,
// tangent rays, rays from inside, axis-parallel rays and anisotropically scaled instances.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "MeshShape.h"
#include "isolab/geom/Primitives.h"
#include "Primitives.h"

using namespace isolab::raytracer;
using isolab::geom::Transform;

namespace {

std::vector<Crossing> hits(const Shape& s, const Point3& o, const Vector3& d, double tMin = 0) {
    std::vector<Crossing> out;
    s.intersectAll(Ray{o, d}, tMin, out);
    return out;
}

void checkNormal(const Normal3& got, const Vector3& expected) {
    const Vector3 e = normalized(expected);
    CHECK(got.x == Approx(e.x).margin(1e-9));
    CHECK(got.y == Approx(e.y).margin(1e-9));
    CHECK(got.z == Approx(e.z).margin(1e-9));
}

/// Exactly two hits: in at @p tIn with normal @p nIn, out at @p tOut with normal @p nOut.
void checkEntryExit(const std::vector<Crossing>& h, double tIn, double tOut, const Vector3& nIn, const Vector3& nOut) {
    REQUIRE(h.size() == 2);
    CHECK(h[0].t == Approx(tIn));
    CHECK(h[1].t == Approx(tOut));
    checkNormal(h[0].normal, nIn);
    checkNormal(h[1].normal, nOut);
}

}  // namespace

TEST_CASE("sphere: hit, miss, tangent and inside rays", "[raytracer][primitive]") {
    const Sphere s(1);
    auto h = hits(s, {0, 0, -5}, {0, 0, 1});
    REQUIRE(h.size() == 2);
    CHECK(h[0].t == Approx(4));
    CHECK(h[1].t == Approx(6));
    CHECK(h[0].entering);
    CHECK_FALSE(h[1].entering);
    checkNormal(h[0].normal, {0, 0, -1});
    CHECK(hits(s, {0, 1.0001, -5}, {0, 0, 1}).empty());
    const auto tangent = hits(s, {0, 1, -5}, {0, 0, 1});
    REQUIRE(tangent.size() == 1);
    CHECK(tangent[0].t == Approx(5));
    const auto inside = hits(s, {0, 0, 0}, {0, 0, 2});
    REQUIRE(inside.size() == 1);
    CHECK(inside[0].t == Approx(0.5));  // t in units of |D|
    CHECK_FALSE(inside[0].entering);
}

TEST_CASE("transformed sphere: anisotropic scale keeps the analytic ellipsoid normal", "[raytracer][primitive][transform]") {
    const Vector3 abc{2, 1, 0.5};
    const Transform worldFromObject = Transform::translate({1, 2, 3}) * Transform::rotateZ(0.3) * Transform::scale(abc.x, abc.y, abc.z);
    const Transformed e(std::make_shared<Sphere>(1), worldFromObject);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    int hitCount = 0;
    for (int i = 0; i < 200; ++i) {
        const Point3 o{1 + 6 * u(rng), 2 + 6 * u(rng), 3 + 6 * u(rng)};
        const Point3 target{1 + 0.8 * u(rng), 2 + 0.8 * u(rng), 3 + 0.3 * u(rng)};
        const auto h = hits(e, o, target - o);
        for (const auto& c : h) {
            const Point3 w = Ray{o, target - o}.at(c.t);
            const Point3 local = worldFromObject.inverse()(w);
            CHECK(lengthSquared(local.fromOrigin()) == Approx(1).epsilon(1e-9));
            // Analytic normal of the ellipsoid in its rotated frame: (x/a², y/b², z/c²), rotated back.
            const Point3 q = (Transform::rotateZ(0.3).inverse())(w - Vector3{1, 2, 3});
            const Vector3 nq{q.x / (abc.x * abc.x), q.y / (abc.y * abc.y), q.z / (abc.z * abc.z)};
            checkNormal(c.normal, Transform::rotateZ(0.3)(nq));
            ++hitCount;
        }
    }
    CHECK(hitCount > 100);
}

TEST_CASE("box: slabs, axis-parallel rays, rays in a face plane and from inside", "[raytracer][primitive]") {
    const Box b({-1, -2, -3}, {1, 2, 3});
    auto h = hits(b, {0, 0, -10}, {0, 0, 1});
    checkEntryExit(h, 7, 13, {0, 0, -1}, {0, 0, 1});
    CHECK(hits(b, {1.5, 0, -10}, {0, 0, 1}).empty());
    h = hits(b, {0, 0, 0}, {1, 1, 0});
    REQUIRE(h.size() == 1);
    CHECK(h[0].t == Approx(1));
    checkNormal(h[0].normal, {1, 0, 0});
    CHECK(b.contains({0.5, 0.5, 0.5}));
}

TEST_CASE("cylinder: closed caps by the slab trick, the axis-parallel ray, open and infinite", "[raytracer][primitive]") {
    const Cylinder closed(1, 2, Cylinder::Kind::Closed), open(1, 2, Cylinder::Kind::Open), infinite(1, 0, Cylinder::Kind::Infinite);
    auto h = hits(closed, {0.5, 0, -1}, {0, 0, 1});  // parallel to the axis: both caps
    checkEntryExit(h, 1, 3, {0, 0, -1}, {0, 0, 1});
    CHECK(hits(open, {0.5, 0, -1}, {0, 0, 1}).empty());
    CHECK(hits(closed, {1.5, 0, -1}, {0, 0, 1}).empty());
    h = hits(closed, {-5, 0, 1}, {1, 0, 0});
    REQUIRE(h.size() == 2);
    CHECK(h[0].t == Approx(4));
    checkNormal(h[0].normal, {-1, 0, 0});
    h = hits(closed, {-5, 0, -1}, {5, 0, 3});  // enters through the side, leaves through the top cap
    REQUIRE(h.size() == 2);
    checkNormal(h[1].normal, {0, 0, 1});
    h = hits(open, {0, 0, 1}, {1, 0, 0});  // from inside the tube
    REQUIRE(h.size() == 1);
    CHECK_FALSE(h[0].entering);
    h = hits(infinite, {-5, 0, 100}, {1, 0, 0});
    REQUIRE(h.size() == 2);
    CHECK(h[1].t == Approx(6));
}

TEST_CASE("cone: lateral normal is the implicit gradient, caps are explicit discs", "[raytracer][primitive]") {
    const Cone closed(1, 0.5, 2, true), open(1, 0.5, 2, false);
    auto h = hits(closed, {0, 0, -1}, {0, 0, 1});
    REQUIRE(h.size() == 2);
    CHECK(h[0].t == Approx(1));
    CHECK(h[1].t == Approx(3));
    CHECK(hits(open, {0, 0, -1}, {0, 0, 1}).empty());
    h = hits(open, {-5, 0, 1}, {1, 0, 0});  // radius 0.75 at z = 1
    REQUIRE(h.size() == 2);
    CHECK(h[0].t == Approx(5 - 0.75));
    const double k = -0.25;  // dr/dz
    checkNormal(h[0].normal, {-0.75, 0, -k * 0.75});
    // A truncated apex cone (r1 = 0) from below, off axis: leaves through the lateral surface.
    const Cone apex(1, 0, 1, true);
    h = hits(apex, {0.25, 0, -1}, {0, 0, 1});
    REQUIRE(h.size() == 2);
    CHECK(h[1].t == Approx(1.75));
}

TEST_CASE("torus: four roots on the equator, normals, grazing rays agree with a brute-force march", "[raytracer][primitive][torus]") {
    const Torus t(2, 0.5);
    auto h = hits(t, {-5, 0, 0}, {1, 0, 0});
    REQUIRE(h.size() == 4);
    CHECK(h[0].t == Approx(2.5));
    CHECK(h[1].t == Approx(3.5));
    CHECK(h[2].t == Approx(6.5));
    CHECK(h[3].t == Approx(7.5));
    checkNormal(h[1].normal, {1, 0, 0});
    h = hits(t, {2, 0, -3}, {0, 0, 1});  // along the tube's axis direction through the core circle
    REQUIRE(h.size() == 2);
    CHECK(h[0].t == Approx(2.5));
    // Grazing rays over the top of the tube (z close to r): the solver and a fine march must agree.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    int compared = 0;
    for (int i = 0; i < 400; ++i) {
        const double z = 0.5 * (0.98 + 0.04 * u(rng));
        const double angle = 6.283185307 * u(rng);
        const Vector3 d{std::cos(angle), std::sin(angle), 0.02 * (u(rng) - 0.5)};
        const Point3 o = Point3{0.5 * u(rng), 0.5 * u(rng), z} - d * 5;
        const auto roots = hits(t, o, d);
        const int steps = 200000;
        const double step = 10.0 / steps;
        double marchHit = -1;
        for (int s = 1; s <= steps; ++s)
            if (t.contains(o + d * (s * step))) { marchHit = s * step; break; }
        if (!roots.empty() && roots.size() >= 2 && roots[1].t - roots[0].t < 2 * step) continue;  // thinner than the march
        CAPTURE(i, z);
        REQUIRE((marchHit >= 0) == !roots.empty());
        if (marchHit >= 0) CHECK(roots[0].t == Approx(marchHit).margin(2 * step));
        ++compared;
    }
    CHECK(compared > 300);
}

TEST_CASE("plane, disc and polygon: crossings, parallel rays and the odd/even test", "[raytracer][primitive]") {
    const Plane p({0, 1, 0}, 1);
    auto h = hits(p, {0, 5, 0}, {0, -1, 0});
    REQUIRE(h.size() == 1);
    CHECK(h[0].t == Approx(4));
    CHECK(h[0].entering);
    CHECK(hits(p, {0, 5, 0}, {1, 0, 0}).empty());
    CHECK(p.contains({0, 0, 0}));
    const Disc d(1, 0.5);
    CHECK(hits(d, {0.75, 0, -1}, {0, 0, 1}).size() == 1);
    CHECK(hits(d, {0.25, 0, -1}, {0, 0, 1}).empty());  // in the hole
    CHECK(hits(d, {1.25, 0, -1}, {0, 0, 1}).empty());
    // An L-shaped (non-convex) polygon in the plane x = 2: the notch is outside.
    const Polygon l({{2, 0, 0}, {2, 2, 0}, {2, 2, 1}, {2, 1, 1}, {2, 1, 2}, {2, 0, 2}});
    CHECK(hits(l, {0, 0.5, 0.5}, {1, 0, 0}).size() == 1);
    CHECK(hits(l, {0, 0.5, 1.5}, {1, 0, 0}).size() == 1);
    CHECK(hits(l, {0, 1.5, 1.5}, {1, 0, 0}).empty());
}

TEST_CASE("quadric and superquadric: the unit sphere three ways agrees", "[raytracer][primitive]") {
    const Sphere s(1);
    const Quadric q({1, 1, 1, 0, 0, 0, 0, 0, 0, -1});
    const Superquadric sq({1, 1, 1}, 1, 1);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 100; ++i) {
        const Point3 o{3 * u(rng), 3 * u(rng), -4};
        const Vector3 d{0.3 * u(rng), 0.3 * u(rng), 1};
        const auto a = hits(s, o, d), b = hits(q, o, d), c = hits(sq, o, d);
        REQUIRE(a.size() == b.size());
        if (a.size() == 2) {
            REQUIRE(c.size() == 2);
            for (int k = 0; k < 2; ++k) {
                CHECK(b[k].t == Approx(a[k].t).epsilon(1e-9));
                CHECK(c[k].t == Approx(a[k].t).epsilon(1e-9));
                CHECK(dot(c[k].normal, a[k].normal) == Approx(1).epsilon(1e-6));
            }
        }
    }
    // A boxy superquadric reaches its radii along the axes.
    const Superquadric boxy({2, 1, 1}, 0.2, 0.2);
    const auto h = hits(boxy, {-5, 0.1, 0.1}, {1, 0, 0});
    REQUIRE(h.size() == 2);
    CHECK(h[0].t == Approx(3).epsilon(1e-3));
    CHECK(h[0].normal.x == Approx(-1).margin(1e-6));  // off-axis terms are |0.1|^9: tiny, not zero
}

TEST_CASE("triangle mesh: a cube mesh under the BVH matches the analytic box", "[raytracer][primitive][mesh]") {
    isolab::geom::TriangleMesh cube;
    for (int i = 0; i < 8; ++i) cube.positions.push_back({(i & 1) ? 1.f : -1.f, (i & 2) ? 1.f : -1.f, (i & 4) ? 1.f : -1.f});
    cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                      {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    const MeshShape mesh(cube);
    const Box box({-1, -1, -1}, {1, 1, 1});
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 200; ++i) {
        const Point3 o{4 * u(rng), 4 * u(rng), 4 * u(rng)};
        const Vector3 d = Point3{0.9 * u(rng), 0.9 * u(rng), 0.9 * u(rng)} - o;
        const auto a = hits(mesh, o, d), b = hits(box, o, d);
        REQUIRE(a.size() == b.size());
        for (std::size_t k = 0; k < a.size(); ++k) {
            CHECK(a[k].t == Approx(b[k].t).epsilon(1e-5));
            CHECK(a[k].entering == b[k].entering);
            CHECK(dot(a[k].normal, b[k].normal) == Approx(1).epsilon(1e-6));
        }
        const auto first = mesh.intersectFirst(Ray{o, d}, 0);
        CHECK(first.has_value() == !a.empty());
    }
    CHECK(mesh.contains({0.2, 0.3, 0.1}));
    CHECK_FALSE(mesh.contains({1.2, 0.3, 0.1}));
}

TEST_CASE("mesh: a tessellated box shades with its faces' exact normals up to the edges (corner normals)", "[raytracer][primitive]") {
    isolab::geom::TriangleMesh cube = isolab::geom::box({.halfX = 1, .halfY = 1, .halfZ = 1, .subdivisions = 2});
    REQUIRE(cube.hasCornerNormals());
    const Box box({-1, -1, -1}, {1, 1, 1});
    const auto worstAlignment = [&](const isolab::geom::TriangleMesh& m) {
        const MeshShape mesh(m);
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> u(-1, 1);
        double worst = 1;
        for (int i = 0; i < 300; ++i) {
            const Point3 o{4 * u(rng), 4 * u(rng), 4 * u(rng)};
            const Vector3 d = Point3{0.95 * u(rng), 0.95 * u(rng), 0.95 * u(rng)} - o;
            const auto a = mesh.intersectFirst(Ray{o, d}, 0);
            const auto b = box.intersectFirst(Ray{o, d}, 0);
            REQUIRE(a.has_value() == b.has_value());
            if (a) worst = std::min(worst, dot(a->normal, b->normal));
        }
        return worst;
    };
    CHECK(worstAlignment(cube) == Approx(1).epsilon(1e-6));
    // With the averaged vertex normals alone the shading bends towards the edges.
    cube.cornerNormals.clear();
    CHECK(worstAlignment(cube) < 0.99);
}
