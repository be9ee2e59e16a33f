// Bezier.h: the Bernstein form against de Casteljau, subdivision, elevation, the hodograph, the
// joins of course notes 5.2 and 5.4 exercise 2 (quartics), and Bezier patches.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "isolab/geom/Bezier.h"

using namespace isolab;
using namespace isolab::geom;

namespace {
const std::vector<Point3> kQuartic{{0, 0, 0}, {1, 2, 0.5}, {2, 2.5, -1}, {3.5, 1, 0}, {4, -1, 1}};
}

TEST_CASE("bezier: Bernstein form, de Casteljau, subdivision and elevation agree", "[bezier]") {
    for (int k = 0; k <= 64; ++k) {
        const double t = k / 64.0;
        CHECK(distance(*bezierPoint(kQuartic, t), *bezierPointBernstein(kQuartic, t)) < 1e-14);
    }
    CHECK(*bezierPoint(kQuartic, 0) == kQuartic.front());
    CHECK(distance(*bezierPoint(kQuartic, 1), kQuartic.back()) < 1e-15);
    const auto halves = subdivideBezier(kQuartic, 0.3);
    REQUIRE(halves);
    CHECK(distance(halves->first.back(), *bezierPoint(kQuartic, 0.3)) < 1e-15);
    for (int k = 0; k <= 32; ++k) {
        const double s = k / 32.0;
        CHECK(distance(*bezierPoint(halves->first, s), *bezierPoint(kQuartic, 0.3 * s)) < 1e-14);
        CHECK(distance(*bezierPoint(halves->second, s), *bezierPoint(kQuartic, 0.3 + 0.7 * s)) < 1e-14);
    }
    const auto up = elevateBezierDegree(kQuartic, 3);
    REQUIRE(up);
    CHECK(up->size() == 8);
    for (int k = 0; k <= 32; ++k) CHECK(distance(*bezierPoint(*up, k / 32.0), *bezierPoint(kQuartic, k / 32.0)) < 1e-14);
}

TEST_CASE("bezier: the hodograph is the derivative", "[bezier]") {
    const double h = 1e-6;
    for (double t : {0.0, 0.2, 0.5, 0.77, 1.0}) {
        const double a = std::max(0.0, t - h), b = std::min(1.0, t + h);
        const Vector3 fd = (*bezierPoint(kQuartic, b) - *bezierPoint(kQuartic, a)) / (b - a);
        CHECK(length(*bezierDerivative(kQuartic, t) - fd) < 1e-4);
    }
    CHECK(length(*bezierDerivative(kQuartic, 0) - (kQuartic[1] - kQuartic[0]) * 4) < 1e-14);
    CHECK(length(*bezierDerivative(kQuartic, 0.4, 5)) == 0);  // above the degree
    CHECK(bezierHodograph(kQuartic)->size() == 4);
}

TEST_CASE("bezier joins: C0, C1 (82), C2 (86) and G1 for two quartics (exercise 5.4.2)", "[bezier]") {
    const std::vector<Point3> q{{5, 0, 0}, {6, 1, 0}, {7, 3, 1}, {8, 2, 0}, {9, 0, 0}};
    CHECK(*bezierJoinContinuity(kQuartic, q) == Continuity::None);
    const auto c0 = joinC0(kQuartic, q);
    CHECK((*c0)[0] == kQuartic[4]);
    CHECK(*bezierJoinContinuity(kQuartic, *c0) == Continuity::C0);
    const auto c1 = joinC1(kQuartic, q);
    CHECK(distance((*c1)[1], Point3(2 * 4 - 3.5, 2 * -1 - 1, 2 * 1 - 0)) < 1e-15);  // Q1 = 2 P4 − P3
    CHECK(*bezierJoinContinuity(kQuartic, *c1) == Continuity::C1);
    const auto c2 = joinC2(kQuartic, q);
    const Point3 q2 = kQuartic[2] + (kQuartic[4] - kQuartic[3]) * 4;  // (86)
    CHECK(distance((*c2)[2], q2) < 1e-14);
    CHECK(*bezierJoinContinuity(kQuartic, *c2) == Continuity::C2);
    const auto g1 = joinG1(kQuartic, q);
    CHECK(*bezierJoinContinuity(kQuartic, *g1) == Continuity::G1);
    CHECK(distance((*g1)[1], (*g1)[0]) == Approx(distance(q[1], q[0])));
    // A cubic after a quartic: C1 scales the step by n / m.
    const std::vector<Point3> cubic{{5, 0, 0}, {6, 1, 0}, {7, 3, 1}, {8, 2, 0}};
    CHECK(*bezierJoinContinuity(kQuartic, *joinC2(kQuartic, cubic)) == Continuity::C2);
    CHECK_FALSE(joinC2(kQuartic, std::vector<Point3>{{0, 0, 0}, {1, 0, 0}}));
    CHECK_FALSE(joinG1(std::vector<Point3>{{0, 0, 0}, {0, 0, 0}}, q));
    CHECK_FALSE(bezierPoint({}, 0.5));
    CHECK_FALSE(bezierPoint(kQuartic, 1.5));
}

TEST_CASE("bezier patch: bicubic partials match differences and a bilinear patch is bilinear", "[bezier]") {
    BezierPatch patch{3, 2, {}};
    for (int i = 0; i <= 3; ++i)
        for (int j = 0; j <= 2; ++j) patch.points.push_back({double(i), double(j), std::sin(i + 2.0 * j)});
    const double h = 1e-6;
    for (double u : {0.1, 0.5, 0.9})
        for (double v : {0.2, 0.6}) {
            const auto s = bezierPatchPoint(patch, u, v);
            REQUIRE(s);
            const Vector3 fu = (bezierPatchPoint(patch, u + h, v)->point - bezierPatchPoint(patch, u - h, v)->point) / (2 * h);
            const Vector3 fv = (bezierPatchPoint(patch, u, v + h)->point - bezierPatchPoint(patch, u, v - h)->point) / (2 * h);
            CHECK(length(s->du - fu) < 1e-7);
            CHECK(length(s->dv - fv) < 1e-7);
            CHECK(std::abs(dot(s->normal, s->du)) < 1e-12);
        }
    const BezierPatch flat{1, 1, {{0, 0, 0}, {0, 2, 0}, {3, 0, 0}, {3, 2, 0}}};
    const auto f = bezierPatchPoint(flat, 0.25, 0.5);
    CHECK(distance(f->point, Point3(0.75, 1, 0)) < 1e-15);
    CHECK(f->normal == Vector3(0, 0, 1));
    CHECK_FALSE(bezierPatchPoint(BezierPatch{2, 2, {{0, 0, 0}}}, 0.5, 0.5));
}
