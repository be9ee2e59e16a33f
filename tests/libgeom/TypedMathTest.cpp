#include <catch2/catch.hpp>

#include <cmath>
#include <type_traits>

#include "isolab/geom/Normal3.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Ray.h"
#include "isolab/geom/Transform.h"
#include "isolab/geom/Vector3.h"

using namespace isolab::geom;

namespace {

// Compile-time checks of course notes 3.1.2: only the permitted operations are well-formed.
template <class A, class B>
concept Addable = requires(A a, B b) { a + b; };
template <class A, class B>
concept Subtractable = requires(A a, B b) { a - b; };
template <class A>
concept Scalable = requires(A a) { a * 2.0; };
template <class A>
concept Negatable = requires(A a) { -a; };

static_assert(!Addable<Point3, Point3>, "point + point makes no sense");
static_assert(Addable<Point3, Vector3> && Addable<Vector3, Point3>, "point + displacement is a point");
static_assert(std::is_same_v<decltype(Point3{} + Vector3{}), Point3>);
static_assert(std::is_same_v<decltype(Point3{} - Point3{}), Vector3>, "point − point is a displacement");
static_assert(std::is_same_v<decltype(Point3{} - Vector3{}), Point3>);
static_assert(std::is_same_v<decltype(Vector3{} + Vector3{}), Vector3>);
static_assert(!Scalable<Point3>, "scaling a point depends on the origin");
static_assert(!Negatable<Point3>);
static_assert(!Addable<Point3, Normal3>, "a normal is not a displacement to add to a point");
static_assert(!Addable<Vector3, Normal3>);
static_assert(!Subtractable<Vector3, Point3>);
static_assert(!std::is_convertible_v<Vector3, Point3> && !std::is_convertible_v<Point3, Vector3>);
static_assert(!std::is_convertible_v<Vector3, Normal3> && !std::is_convertible_v<Normal3, Vector3>);
static_assert(!std::is_convertible_v<Vec3d, Point3>, "untyped vectors must be converted explicitly");
static_assert(std::is_same_v<decltype(Transform{}(Point3{})), Point3>);
static_assert(std::is_same_v<decltype(Transform{}(Vector3{})), Vector3>);
static_assert(std::is_same_v<decltype(Transform{}(Normal3{})), Normal3>);
static_assert(Ray{{1, 2, 3}, {0, 0, 2}}.at(1.5) == Point3{1, 2, 6});

}  // namespace

TEST_CASE("course exercise 2.3.1: both normals of the triangle (1,1,0), (2,0,1), (-1,-2,-1)", "[libgeom][math]") {
    // By hand: AB = B − A = (1, −1, 1), AC = C − A = (−2, −3, −1).
    // AB × AC = ((−1)(−1) − (1)(−3), (1)(−2) − (1)(−1), (1)(−3) − (−1)(−2)) = (4, −1, −5),
    // the right-handed normal; the left-handed one is AC × AB = (−4, 1, 5). |n| = √42.
    const Point3 a{1, 1, 0}, b{2, 0, 1}, c{-1, -2, -1};
    const Normal3 right = normalFromCross(b - a, c - a);
    const Normal3 left = normalFromCross(c - a, b - a);
    CHECK(right == Normal3{4, -1, -5});
    CHECK(left == Normal3{-4, 1, 5});
    CHECK(length(right) == Approx(std::sqrt(42.0)));
    CHECK(dot(right, b - a) == 0);
    CHECK(dot(right, c - a) == 0);
    const Normal3 unit = normalized(right);
    CHECK(unit.x == Approx(4 / std::sqrt(42.0)));
    CHECK(unit.z == Approx(-5 / std::sqrt(42.0)));
}

TEST_CASE("affineCombination: weights summing to one give an origin-independent point", "[libgeom][math]") {
    const Point3 p{1, 2, 3}, q{5, -2, 7}, r{0, 0, 9};
    const Point3 m = affineCombination({{p, 0.25}, {q, 0.25}, {r, 0.5}});
    CHECK(m.x == Approx(0.25 * 1 + 0.25 * 5));
    CHECK(m.y == Approx(0.0));
    CHECK(m.z == Approx(0.25 * 3 + 0.25 * 7 + 0.5 * 9));
    // Moving the origin moves the combination with it: it is a point, not an arithmetic accident.
    const Vector3 shift{100, -50, 3};
    const Point3 shifted = affineCombination({{p + shift, 0.25}, {q + shift, 0.25}, {r + shift, 0.5}});
    CHECK(distance(shifted, m + shift) < 1e-12);
    CHECK_FALSE(tryAffineCombination({{p, 0.5}, {q, 0.6}}).has_value());
    CHECK_FALSE(tryAffineCombination({{p, 1.0}, {q, 1.0}}).has_value());  // "point + point"
    CHECK(tryAffineCombination({{p, 2.0}, {q, -1.0}}).has_value());     // extrapolation is affine too
    CHECK(lerp(p, q, 0.5) == Point3{3, 0, 5});
    CHECK(distance(barycentric(p, q, r, 1, 0), p) < 1e-15);
    CHECK(distance(barycentric(p, q, r, 0, 0), r) < 1e-15);
}

TEST_CASE("Transform: points translate, vectors do not, inverse and composition undo", "[libgeom][math]") {
    const Transform t = Transform::translate({10, 20, 30});
    CHECK(t(Point3{1, 2, 3}) == Point3{11, 22, 33});
    CHECK(t(Vector3{1, 2, 3}) == Vector3{1, 2, 3});
    CHECK(t(Normal3{0, 0, 1}) == Normal3{0, 0, 1});

    const Transform r = Transform::rotate(kPi / 2, {0, 0, 1});
    const Point3 rp = r(Point3{1, 0, 0});
    CHECK(rp.x == Approx(0).margin(1e-15));
    CHECK(rp.y == Approx(1));

    const Transform worldFromObject = t * r * Transform::scale(2, 3, 4);
    const Point3 p{0.3, -0.7, 1.1};
    const Point3 back = worldFromObject.inverse()(worldFromObject(p));
    CHECK(distance(back, p) < 1e-12);
    // (a * b)(p) = a(b(p)).
    CHECK(distance(worldFromObject(p), t(r(Transform::scale(2, 3, 4)(p)))) < 1e-12);
    // The difference of two transformed points is the transformed difference (3.1.2, eq. 17–21).
    const Point3 q{2, 5, -1};
    const Vector3 d1 = worldFromObject(q) - worldFromObject(p);
    const Vector3 d2 = worldFromObject(q - p);
    CHECK(length(d1 - d2) < 1e-12);

    Matrix4 singular;
    singular(2, 2) = 0;
    CHECK_FALSE(Transform::fromMatrix(singular).has_value());
    Matrix4 general;
    general(0, 1) = 0.5;  // shear
    general(2, 3) = 4;
    const auto g = Transform::fromMatrix(general);
    REQUIRE(g);
    CHECK(distance(g->inverse()((*g)(p)), p) < 1e-12);
    CHECK(Transform::scale(-1, 1, 1).swapsHandedness());
    CHECK_FALSE(r.swapsHandedness());
}

TEST_CASE("Transform: normals stay perpendicular to the surface under anisotropic scale (3.4.2)", "[libgeom][math]") {
    // The unit sphere scaled to an ellipsoid (l, m, n) = (1, 2, 5), then rotated and translated.
    const double l = 1, m = 2, n = 5;
    const Transform worldFromSphere = Transform::translate({3, -1, 2}) * Transform::rotate(0.7, {1, 1, 0}) *
                                      Transform::scale(l, m, n);
    for (double theta = 0.1; theta < 6.2; theta += 0.7)
        for (double phi = -1.4; phi < 1.5; phi += 0.5) {
            CAPTURE(theta, phi);
            // Point and its two derivative vectors (equations 64, 65) on the unit sphere.
            const Point3 p{std::cos(phi) * std::cos(theta), std::cos(phi) * std::sin(theta), std::sin(phi)};
            const Vector3 dPhi{-std::sin(phi) * std::cos(theta), -std::sin(phi) * std::sin(theta), std::cos(phi)};
            const Vector3 dTheta{-std::cos(phi) * std::sin(theta), std::cos(phi) * std::cos(theta), 0};
            const Normal3 normal = Normal3(p.fromOrigin());
            const Normal3 nw = normalized(worldFromSphere(normal));
            CHECK(std::abs(dot(nw, normalized(worldFromSphere(dPhi)))) < 1e-12);
            CHECK(std::abs(dot(nw, normalized(worldFromSphere(dTheta)))) < 1e-12);
            // Transforming the normal like a vector would be wrong: it leans off the surface.
            const Vector3 wrong = normalized(worldFromSphere(normal.toVector()));
            if (std::abs(std::sin(phi)) > 0.2 && std::abs(std::cos(phi)) > 0.2)
                CHECK(std::abs(dot(wrong, normalized(worldFromSphere(dPhi)))) > 1e-3);
            // Equation 67 before the rotation: N = (cos φ cos θ / l, cos φ sin θ / m, sin φ / n).
            const Normal3 local = normalized(Transform::scale(l, m, n)(normal));
            const Normal3 expected = normalized(Normal3{p.x / l, p.y / m, p.z / n});
            CHECK(dot(local, expected) == Approx(1).epsilon(1e-12));
        }
}

TEST_CASE("Ray: at(t) and transformation keep the parameter", "[libgeom][math]") {
    const Ray ray{{1, 0, 0}, {0, 2, 0}};
    CHECK(ray.at(0) == Point3{1, 0, 0});
    CHECK(ray.at(2) == Point3{1, 4, 0});
    const Transform t = Transform::translate({0, 0, 5}) * Transform::scale(3);
    const Ray moved = t(ray);
    CHECK(distance(moved.at(2), t(ray.at(2))) < 1e-12);
}
