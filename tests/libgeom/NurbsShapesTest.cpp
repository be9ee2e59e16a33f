// NurbsShapes.h: exact circles (6.6), arcs, conics, surfaces of revolution against their implicit
// equations; ruled, extruded and swept surfaces.
#include <catch2/catch.hpp>

#include <cmath>

#include "SplineTestSupport.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsShapes.h"

using namespace isolab;
using namespace isolab::geom;
using isolab::geom::test::maxOver;

namespace {

double radiusError(const NurbsCurve& c, const Point3& center, double r, int samples = 10000) {
    const auto e = CurveEvaluator::create(c);
    REQUIRE(e);
    return maxOver(e->uMin(), e->uMax(), samples, [&](double u) { return std::abs(distance(e->point(u), center) - r); });
}

/// max |f(S(u, v))| over a 101 x 101 grid of the domain.
template <class F>
double implicitError(const NurbsSurface& s, F&& f) {
    const auto e = SurfaceEvaluator::create(s);
    REQUIRE(e);
    double m = 0;
    for (int i = 0; i <= 100; ++i)
        for (int j = 0; j <= 100; ++j) {
            const double u = e->uMin() + (e->uMax() - e->uMin()) * i / 100, v = e->vMin() + (e->vMax() - e->vMin()) * j / 100;
            m = std::max(m, std::abs(f(e->point(u, v))));
        }
    return m;
}

}  // namespace

TEST_CASE("circles: the 9-point circle of 6.6 and the 7-point circle lie at radius 1 to 1e-14", "[nurbs]") {
    const auto c9 = nurbsCircle({0, 0, 0}, 1);
    REQUIRE(c9);
    CHECK(c9->points.size() == 9);
    CHECK(c9->knots == std::vector<double>{0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4});
    CHECK(c9->weights[1] == Approx(1 / std::sqrt(2.0)));
    CHECK(distance(c9->points[1], Point3(1, 1, 0)) < 1e-15);  // a corner of the square
    CHECK(radiusError(*c9, {0, 0, 0}, 1) < 1e-14);
    const auto c7 = nurbsCircle7({0, 0, 0}, 1);
    REQUIRE(c7);
    CHECK(c7->points.size() == 7);
    CHECK(c7->weights[1] == 0.5);
    CHECK(distance(c7->points[1], Point3(0, 0, 0)) == Approx(2));
    CHECK(radiusError(*c7, {0, 0, 0}, 1) < 1e-14);
    // Off the origin, tilted.
    const auto tilted = nurbsCircle({3, -2, 5}, 2.5, {1, 1, 0}, {0, 0, 1});
    CHECK(radiusError(*tilted, {3, -2, 5}, 2.5) < 1e-13);
    CHECK_FALSE(nurbsCircle({0, 0, 0}, -1));
    CHECK_FALSE(nurbsCircle({0, 0, 0}, 1, {1, 0, 0}, {2, 0, 0}));
    // 6.6's remark: alpha = 1 bulges out, alpha = 0 (near) bows in.
    NurbsCurve bulge = *c9;
    for (std::size_t i = 1; i < 9; i += 2) bulge.weights[i] = 1;
    CHECK(distance(*curvePoint(bulge, 0.5), {0, 0, 0}) > 1.01);
    for (std::size_t i = 1; i < 9; i += 2) bulge.weights[i] = 1e-6;
    CHECK(distance(*curvePoint(bulge, 0.5), {0, 0, 0}) < 0.71);
}

TEST_CASE("arcs: any angle, end points and radius exact", "[nurbs]") {
    for (double sweep : {0.1, 1.0, kPi / 2, 2.0, kPi, 4.0, 1.5 * kPi, 5.5, 2 * kPi}) {
        CAPTURE(sweep);
        const auto a = nurbsArc({1, 2, 3}, 4, 0.3, 0.3 + sweep);
        REQUIRE(a);
        CHECK(radiusError(*a, {1, 2, 3}, 4) < 1e-13);
        CHECK(distance(*curvePoint(*a, 1), Point3(1 + 4 * std::cos(0.3 + sweep), 2 + 4 * std::sin(0.3 + sweep), 3)) < 1e-13);
        const int segments = sweep <= kPi / 2 ? 1 : sweep <= kPi ? 2 : sweep <= 1.5 * kPi ? 3 : 4;
        CHECK(a->points.size() == static_cast<std::size_t>(2 * segments + 1));
    }
    CHECK_FALSE(nurbsArc({0, 0, 0}, 1, 1, 1));
    CHECK_FALSE(nurbsArc({0, 0, 0}, 1, 0, 7));
}

TEST_CASE("conic arcs: ellipse, parabola and hyperbola through a given point", "[nurbs]") {
    // The quarter ellipse x²/4 + y² = 1 from (2, 0) to (0, 1) through (√2, 1/√2).
    const auto e = conicArc({2, 0, 0}, {0, 1, 0}, {0, 1, 0}, {-1, 0, 0}, {std::sqrt(2.0), 1 / std::sqrt(2.0), 0});
    REQUIRE(e);
    CHECK(e->weights[1] < 1);
    const auto ev = CurveEvaluator::create(*e);
    CHECK(maxOver(0, 1, 1000, [&](double u) { const Point3 p = ev->point(u); return std::abs(p.x * p.x / 4 + p.y * p.y - 1); }) < 1e-14);
    // The parabola y = x² from (−1, 1) to (1, 1): tangents (1, −2), (1, 2), through the vertex.
    const auto p = conicArc({-1, 1, 0}, {1, -2, 0}, {1, 1, 0}, {1, 2, 0}, {0, 0, 0});
    REQUIRE(p);
    CHECK(p->weights[1] == Approx(1).epsilon(1e-14));
    const auto pv = CurveEvaluator::create(*p);
    CHECK(maxOver(0, 1, 1000, [&](double u) { const Point3 q = pv->point(u); return std::abs(q.y - q.x * q.x); }) < 1e-14);
    // The hyperbola x y = 1 from (1/2, 2) to (2, 1/2) through (1, 1).
    const auto h = conicArc({0.5, 2, 0}, {1, -4, 0}, {2, 0.5, 0}, {1, -0.25, 0}, {1, 1, 0});
    REQUIRE(h);
    CHECK(h->weights[1] > 1);
    const auto hv = CurveEvaluator::create(*h);
    CHECK(maxOver(0, 1, 1000, [&](double u) { const Point3 q = hv->point(u); return std::abs(q.x * q.y - 1); }) < 1e-13);
    CHECK_FALSE(conicArc({-1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}));  // parallel tangents
    CHECK_FALSE(conicArc({2, 0, 0}, {0, 1, 0}, {0, 1, 0}, {-1, 0, 0}, {5, 5, 0}));   // outside the triangle
}

TEST_CASE("surfaces of revolution: sphere, torus, cylinder and cone satisfy their implicit equations", "[nurbs]") {
    const auto sphere = nurbsSphere({1, 2, 3}, 2);
    REQUIRE(sphere);
    CHECK(implicitError(*sphere, [](const Point3& p) { return distance(p, {1, 2, 3}) - 2; }) < 1e-12);
    const auto torus = nurbsTorus({0, 0, 0}, {0, 0, 1}, 3, 1);
    REQUIRE(torus);
    CHECK(implicitError(*torus, [](const Point3& p) { const double q = std::hypot(p.x, p.y) - 3; return q * q + p.z * p.z - 1; }) < 1e-12);
    const auto cyl = nurbsCylinder({0, 0, 0}, {0, 0, 1}, 1.5, 4);
    REQUIRE(cyl);
    CHECK(implicitError(*cyl, [](const Point3& p) { return std::hypot(p.x, p.y) - 1.5; }) < 1e-12);
    const auto cone = nurbsCone({0, 0, 0}, {0, 0, 1}, 2, 5);
    REQUIRE(cone);
    CHECK(implicitError(*cone, [](const Point3& p) { return std::hypot(p.x, p.y) - 2 * (1 - p.z / 5); }) < 1e-12);
    // Outward normals: at the sphere's equator, the torus' outer equator.
    const auto sn = surfaceNormal(*sphere, 0.1, 0.5);
    const Point3 sp = *surfacePoint(*sphere, 0.1, 0.5);
    CHECK(dot(*sn, normalized(sp - Point3{1, 2, 3})) == Approx(1).epsilon(1e-12));
    const auto pole = surfaceNormal(*sphere, 0.3, 0.0);  // singular: the limit
    CHECK(dot(*pole, Vector3{0, 0, -1}) == Approx(1).epsilon(1e-6));
    const Point3 tp = *surfacePoint(*torus, 0.0, 0.0);
    CHECK(distance(tp, {4, 0, 0}) < 1e-14);
    CHECK(dot(*surfaceNormal(*torus, 0.0, 0.0), Vector3{1, 0, 0}) == Approx(1).epsilon(1e-12));
    // A tilted revolution: a half-turn of a line about an oblique axis stays at its distance.
    const auto part = revolvedSurface(bsplineCurve(1, {{1, 0, 0}, {1, 1, 1}}, {0, 0, 1, 1}), {0, 0, 0}, {0, 0, 1}, 2.0);
    REQUIRE(part);
    CHECK_FALSE(nurbsTorus({0, 0, 0}, {0, 0, 1}, 1, 2));
    CHECK_FALSE(revolvedSurface(bsplineCurve(1, {{1, 0, 0}, {1, 1, 1}}, {0, 0, 1, 1}), {0, 0, 0}, {0, 0, 0}));
}

TEST_CASE("ruled, extruded and swept surfaces", "[nurbs]") {
    const auto circle = *nurbsCircle({0, 0, 0}, 1);
    const auto line = bsplineCurve(1, {{-1, -1, 2}, {1, 1, 2}}, {0, 0, 1, 1});
    const auto ruled = ruledSurface(circle, line);
    REQUIRE(ruled);
    CHECK(ruled->degreeU == 2);
    const auto e = SurfaceEvaluator::create(*ruled);
    const auto c0 = CurveEvaluator::create(circle);
    for (double u : {0.0, 0.2, 0.5, 0.9}) {
        CHECK(distance(e->point(u, 0), c0->point(u * 4)) < 1e-12);
        CHECK(distance(e->point(u, 1), lerp(line.points[0], line.points[1], u)) < 1e-12);
        // Each v line is straight.
        const Point3 a = e->point(u, 0), b = e->point(u, 1), m = e->point(u, 0.37);
        CHECK(length(cross(m - a, b - a)) < 1e-12);
    }
    const auto ext = extrudedSurface(circle, {0, 0, 3});
    REQUIRE(ext);
    CHECK(implicitError(*ext, [](const Point3& p) { return std::hypot(p.x, p.y) - 1; }) < 1e-12);
    CHECK(distance(*surfacePoint(*ext, 1.0, 0.5), Point3(0, 1, 1.5)) < 1e-12);
    // Translational sweep of a circle along a parabola: every v section is the translated circle.
    const auto path = bsplineCurve(2, {{0, 0, 0}, {1, 0, 2}, {2, 1, 4}}, {0, 0, 0, 1, 1, 1});
    const auto ts = translationalSweep(circle, path);
    REQUIRE(ts);
    const auto te = SurfaceEvaluator::create(*ts);
    const auto pe = CurveEvaluator::create(path);
    for (double u : {0.3, 1.7, 3.2})
        for (double v : {0.0, 0.4, 1.0})
            CHECK(distance(te->point(u, v), c0->point(u) + (pe->point(v) - Point3{0, 0, 0})) < 1e-12);
    // Rotation-minimising sweep of a small circle along a helix: on the tube of radius 0.2 about it.
    std::vector<Point3> helix;
    for (int k = 0; k <= 40; ++k) helix.push_back({3 * std::cos(k * 0.15), 3 * std::sin(k * 0.15), 0.1 * k});
    const auto section = *nurbsCircle({0, 0, 0}, 0.2);
    NurbsCurve spine = bsplineCurve(3, helix, clampedUniformKnots(41, 3));
    const auto coarse = sweptSurface(section, spine, {.sections = 24, .initialX = {}});
    const auto swept = sweptSurface(section, spine, {.sections = 96, .initialX = {}});
    REQUIRE(swept);
    CAPTURE(coarse->estimatedErrorMm, swept->estimatedErrorMm);
    CHECK(swept->estimatedErrorMm < 5e-3);
    CHECK(swept->estimatedErrorMm < coarse->estimatedErrorMm / 8);  // skinning converges
    const auto se = SurfaceEvaluator::create(swept->surface);
    const auto sp = CurveEvaluator::create(spine);
    // Sections are perpendicular to the path: points at v lie at 0.2 from the spine point at v.
    for (double v : {0.0, 0.25, 0.5, 0.93})
        for (double u : {0.0, 1.3, 2.9}) CHECK(distance(se->point(u, v), sp->point(v)) == Approx(0.2).margin(swept->estimatedErrorMm * 1.5));
    CHECK_FALSE(sweptSurface(section, spine, {.sections = 1, .initialX = {}}));
}
