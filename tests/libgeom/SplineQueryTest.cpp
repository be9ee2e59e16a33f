// SplineQuery.h and SplineFit.h: closest points on the circle and sphere against analytic
// projection, arc length of the circle, curvature, interpolation and approximation.
#include <catch2/catch.hpp>

#include <cmath>

#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/SplineFit.h"
#include "isolab/geom/SplineQuery.h"

using namespace isolab;
using namespace isolab::geom;

TEST_CASE("closest point: circle and sphere against the analytic projection", "[nurbs]") {
    const auto circle = *nurbsCircle({1, 1, 0}, 2);
    const auto sphere = *nurbsSphere({0, 0, 1}, 1.5);
    for (int k = 0; k < 200; ++k) {
        const double a = k * 0.7317, b = k * 0.391, r = 0.3 + 3.0 * std::fmod(k * 0.618, 1.0);
        const Point3 q{1 + r * std::cos(a), 1 + r * std::sin(a), 0.5 * std::sin(b)};
        const auto c = closestPointOnCurve(circle, q);
        REQUIRE(c);
        const Vector3 radial{q.x - 1, q.y - 1, 0};
        const Point3 truth = Point3{1, 1, 0} + normalized(radial) * 2;
        CHECK(distance(c->point, truth) < 1e-9);
        const Point3 s{std::cos(a) * std::cos(b) * r, std::sin(a) * std::cos(b) * r, 1 + std::sin(b) * r};
        const auto p = closestPointOnSurface(sphere, s);
        REQUIRE(p);
        const Point3 st = Point3{0, 0, 1} + normalized(s - Point3{0, 0, 1}) * 1.5;
        CHECK(distance(p->point, st) < 1e-7);  // near the poles u converges only linearly
        CHECK(p->distanceMm == Approx(std::abs(r - 1.5)).margin(1e-9));
    }
    CHECK_FALSE(closestPointOnCurve(circle, {NAN, 0, 0}));
}

TEST_CASE("arc length and curvature of the NURBS circle", "[nurbs]") {
    const auto c9 = *nurbsCircle({0, 0, 0}, 1);
    const auto c7 = *nurbsCircle7({0, 0, 0}, 1);
    CHECK(*arcLength(c9) == Approx(2 * kPi).margin(1e-10));
    CHECK(*arcLength(c7) == Approx(2 * kPi).margin(1e-10));
    CHECK(*arcLength(c9, 0, 1) == Approx(kPi / 2).margin(1e-11));  // a quarter (one knot unit)
    const auto quarter = *nurbsArc({0, 0, 0}, 3, 0, kPi / 2);
    CHECK(*arcLength(quarter) == Approx(1.5 * kPi).margin(1e-10));
    for (double u : {0.1, 0.9, 1.5, 2.2, 3.7}) CHECK(*curveCurvature(c9, u) == Approx(1).epsilon(1e-12));
    CHECK(*curveCurvature(quarter, 0.3) == Approx(1.0 / 3).epsilon(1e-12));
    const auto sphere = *nurbsSphere({0, 0, 0}, 2);
    const auto k = surfaceCurvature(sphere, 0.3, 0.4);
    REQUIRE(k);
    CHECK(k->gaussian == Approx(0.25).epsilon(1e-10));
    CHECK(k->mean == Approx(-0.5).epsilon(1e-10));
    const auto torus = *nurbsTorus({0, 0, 0}, {0, 0, 1}, 3, 1);
    const auto kt = surfaceCurvature(torus, 0.0, 0.0);  // outer equator: K = 1 / (r (R + r))
    CHECK(kt->gaussian == Approx(1.0 / 4).epsilon(1e-10));
    CHECK_FALSE(surfaceCurvature(sphere, 0.3, 0.0));  // the pole
}

TEST_CASE("fit: interpolation passes through the points, approximation converges", "[nurbs]") {
    std::vector<Point3> q;
    for (int k = 0; k <= 60; ++k) {
        const double t = k / 60.0;
        q.push_back({std::cos(3 * t) * (1 + t), std::sin(3 * t) * (1 + t), t * t + 0.2 * std::sin(9 * t)});
    }
    for (auto param : {Parameterisation::Uniform, Parameterisation::ChordLength, Parameterisation::Centripetal}) {
        const auto c = interpolateCurve(q, 3, param);
        REQUIRE(c);
        const auto u = fitParameters(q, param);
        const auto e = CurveEvaluator::create(*c);
        for (std::size_t k = 0; k < q.size(); ++k) CHECK(distance(e->point((*u)[k]), q[k]) < 1e-12);
    }
    double last = 1e300;
    for (int n : {6, 10, 18, 30}) {
        const auto a = approximateCurve(q, 3, n);
        REQUIRE(a);
        CHECK(a->points.front() == q.front());
        CHECK(a->points.back() == q.back());
        double worst = 0;
        for (const auto& p : q) worst = std::max(worst, closestPointOnCurve(*a, p)->distanceMm);
        CAPTURE(n, worst);
        CHECK(worst < last);
        last = worst;
    }
    CHECK(last < 1e-3);
    CHECK_FALSE(interpolateCurve({{0, 0, 0}, {1, 0, 0}}, 3));
    CHECK_FALSE(interpolateCurve({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}}, 2));  // repeated point
    CHECK_FALSE(approximateCurve(q, 3, 3));
}
