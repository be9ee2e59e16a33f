// The OCCT peer evaluation (OcctPeer.h) that the evaluator's tests and bench/splines compare
// against: checked here on analytic truth (the NURBS circle's radius, the quarter cylinder's) and
// its derivatives against central differences of its own values.
#include <catch2/catch.hpp>

#include "ExchangeSupport.h"

using namespace isolab;
using namespace isolab::test;

TEST_CASE("occtCurvePoints: the NURBS circle's points lie on the circle, D1 is tangent and matches differences", "[splines][occt]") {
    const NurbsCurve circle = nurbsCircle();
    const auto u = samples(0, 1, 400);
    const auto points = splines::occtCurvePoints(circle, u);
    REQUIRE(points.size() == u.size());
    for (const Point3& p : points) CHECK(std::hypot(p.x - 5, p.y + 3) == Approx(10).margin(1e-12));
    CHECK(geom::distance(points.front(), {15, -3, 2}) < 1e-12);

    std::vector<Point3> p;
    std::vector<geom::Vector3> du;
    const auto inner = samples(0.01, 0.99, 97);
    splines::occtCurveD1(circle, inner, p, du);
    const double h = 1e-6;
    for (std::size_t k = 0; k < inner.size(); ++k) {
        const auto ends = splines::occtCurvePoints(circle, {inner[k] - h, inner[k] + h});
        const geom::Vector3 difference = (ends[1] - ends[0]) / (2 * h);
        CHECK(geom::length(du[k] - difference) < 1e-5 * geom::length(du[k]));
        CHECK(std::abs(geom::dot(du[k], p[k] - Point3{5, -3, 2})) < 1e-9 * geom::length(du[k]));
    }
}

TEST_CASE("occtSurfaceD1: the quarter cylinder's points are at radius 20, derivatives match differences", "[splines][occt]") {
    const NurbsSurface cylinder = quarterCylinder();
    std::vector<double> u, v;
    for (double a : samples(0.02, 0.98, 24))
        for (double b : samples(0.02, 0.98, 12)) {
            u.push_back(a);
            v.push_back(b);
        }
    std::vector<Point3> p;
    std::vector<geom::Vector3> du, dv;
    splines::occtSurfaceD1(cylinder, u, v, p, du, dv);
    REQUIRE(p.size() == u.size());
    REQUIRE(du.size() == u.size());
    REQUIRE(dv.size() == u.size());
    const auto points = splines::occtSurfacePoints(cylinder, u, v);
    const double h = 1e-6;
    for (std::size_t k = 0; k < u.size(); ++k) {
        CHECK(std::hypot(p[k].x, p[k].y) == Approx(20).margin(1e-12));
        CHECK(p[k].z == Approx(30 * v[k]).margin(1e-12));
        CHECK(geom::distance(points[k], p[k]) < 1e-12);  // D0 and D1 round differently
        const auto us = splines::occtSurfacePoints(cylinder, {u[k] - h, u[k] + h}, {v[k], v[k]});
        const auto vs = splines::occtSurfacePoints(cylinder, {u[k], u[k]}, {v[k] - h, v[k] + h});
        CHECK(geom::length(du[k] - (us[1] - us[0]) / (2 * h)) < 1e-5 * geom::length(du[k]));
        CHECK(geom::length(dv[k] - (vs[1] - vs[0]) / (2 * h)) < 1e-5 * geom::length(dv[k]));
    }
}
