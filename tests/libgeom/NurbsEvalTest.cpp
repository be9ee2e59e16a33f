// NurbsEval.h: points and derivatives of NURBS curves and surfaces against finite differences,
// the course's statements about knots and weights (6.1.3, 6.1.4, 6.5) and bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "SplineTestSupport.h"
#include "isolab/geom/Bezier.h"
#include "isolab/geom/BSplineBasis.h"
#include "isolab/geom/NurbsEval.h"

using namespace isolab;
using namespace isolab::geom;
using isolab::geom::test::wavyRationalCubic;
using isolab::geom::test::wavyRationalSurface;

TEST_CASE("curve derivatives: rational first, second and third derivatives match central differences", "[nurbs]") {
    const auto e = CurveEvaluator::create(wavyRationalCubic());
    REQUIRE(e);
    const double h = 1e-5;
    for (double u : {0.05, 0.4, 1.1, 1.49, 1.51, 2.0, 3.3, 3.95}) {
        CAPTURE(u);
        std::array<Vector3, 4> d;
        e->derivatives(u, 3, d);
        CHECK(length(Point3(d[0].vec()) - e->point(u)) < 1e-14);
        const Vector3 fd1 = (e->point(u + h) - e->point(u - h)) / (2 * h);
        std::array<Vector3, 4> dp, dm;
        e->derivatives(u + h, 3, dp);
        e->derivatives(u - h, 3, dm);
        const Vector3 fd2 = (dp[1] - dm[1]) / (2 * h);
        const Vector3 fd3 = (dp[2] - dm[2]) / (2 * h);
        CHECK(length(d[1] - fd1) < 1e-7 * (1 + length(d[1])));
        CHECK(length(d[2] - fd2) < 1e-6 * (1 + length(d[2])));
        CHECK(length(d[3] - fd3) < 1e-5 * (1 + length(d[3])));
        const CurvePoint c = e->derivatives(u);
        CHECK(length(c.first - d[1]) < 1e-12 * (1 + length(d[1])));
        CHECK(length(c.second - d[2]) < 1e-12 * (1 + length(d[2])));
    }
}

TEST_CASE("surface derivatives: rational partials, mixed and second partials match central differences", "[nurbs]") {
    const auto e = SurfaceEvaluator::create(wavyRationalSurface());
    REQUIRE(e);
    const double h = 1e-5;
    for (double u : {0.1, 0.31, 0.6, 0.9})
        for (double v : {0.05, 0.45, 0.7, 0.99}) {
            CAPTURE(u, v);
            std::vector<Vector3> d(9), up(9), um(9), vp(9), vm(9);
            e->derivatives(u, v, 2, d);
            e->derivatives(u + h, v, 2, up);
            e->derivatives(u - h, v, 2, um);
            e->derivatives(u, v + h, 2, vp);
            e->derivatives(u, v - h, 2, vm);
            const SurfacePoint s = e->pointAndPartials(u, v);
            CHECK(length(s.point - e->point(u, v)) < 1e-14);
            CHECK(length(s.point.fromOrigin() - d[0]) < 1e-13);
            CHECK(length(s.du - d[3]) < 1e-12 * (1 + length(d[3])));
            CHECK(length(s.dv - d[1]) < 1e-12 * (1 + length(d[1])));
            CHECK(length(d[3] - (e->point(u + h, v) - e->point(u - h, v)) / (2 * h)) < 1e-7 * (1 + length(d[3])));
            CHECK(length(d[1] - (e->point(u, v + h) - e->point(u, v - h)) / (2 * h)) < 1e-7 * (1 + length(d[1])));
            CHECK(length(d[6] - (up[3] - um[3]) / (2 * h)) < 1e-6 * (1 + length(d[6])));  // Suu
            CHECK(length(d[4] - (up[1] - um[1]) / (2 * h)) < 1e-6 * (1 + length(d[4])));  // Suv
            CHECK(length(d[4] - (vp[3] - vm[3]) / (2 * h)) < 1e-6 * (1 + length(d[4])));  // Svu
            CHECK(length(d[2] - (vp[1] - vm[1]) / (2 * h)) < 1e-6 * (1 + length(d[2])));  // Svv
            const Vector3 n = e->normal(u, v);
            CHECK(length(n) == Approx(1).epsilon(1e-12));
            CHECK(std::abs(dot(n, s.du)) < 1e-12 * length(s.du));
        }
}

TEST_CASE("surface batch: evaluation on 1 and 2 threads equals the one-point path", "[nurbs]") {
    const auto e = SurfaceEvaluator::create(wavyRationalSurface());
    REQUIRE(e);
    std::vector<SurfaceParameter> uv;
    for (int k = 0; k < 20000; ++k) uv.push_back({std::fmod(k * 0.618034, 1.0), std::fmod(k * 0.414214, 1.0)});
    std::vector<SurfacePoint> one(uv.size()), two(uv.size());
    e->evaluate(uv, one, 1);
    e->evaluate(uv, two, 2);
    for (std::size_t k = 0; k < uv.size(); k += 97) {
        const SurfacePoint s = e->pointAndPartials(uv[k][0], uv[k][1]);
        CHECK(one[k].point == s.point);
        CHECK(two[k].point == s.point);
        CHECK(two[k].du == s.du);
    }
}

TEST_CASE("knot vectors: open uniform interpolates its end points, uniform does not (6.1.3, 6.1.4)", "[nurbs][bspline]") {
    const std::vector<Point3> P{{0, 0, 0}, {1, 3, 0}, {3, 4, 0}, {5, 1, 0}, {7, 2, 0}, {8, 0, 0}};
    const auto open = CurveEvaluator::create(bsplineCurve(3, P, clampedUniformKnots(6, 3)));
    const auto uniform = CurveEvaluator::create(bsplineCurve(3, P, uniformKnots(6, 3)));
    REQUIRE(open);
    REQUIRE(uniform);
    CHECK(open->point(open->uMin()) == P.front());
    CHECK(distance(open->point(open->uMax()), P.back()) < 1e-15);
    // The uniform cubic starts at (P0 + 4 P1 + P2) / 6, not at P0.
    const Point3 start = affineCombination({{P[0], 1.0 / 6}, {P[1], 4.0 / 6}, {P[2], 1.0 / 6}});
    CHECK(distance(uniform->point(uniform->uMin()), start) < 1e-14);
    CHECK(distance(uniform->point(uniform->uMin()), P.front()) > 1);
    // 6.4 exercise 5(d): order 3 on [0, 0, 0, 1, 1, 1] is the quadratic Bezier curve.
    const std::vector<Point3> Q{{0, 0, 0}, {1, 2, 1}, {3, 0, -1}};
    const auto b = CurveEvaluator::create(bsplineCurve(2, Q, {0, 0, 0, 1, 1, 1}));
    REQUIRE(b);
    for (int k = 0; k <= 50; ++k) CHECK(distance(b->point(k / 50.0), *bezierPoint(Q, k / 50.0)) < 1e-15);
}

TEST_CASE("weights: raising w_i pulls the curve toward P_i, w_i to 0 removes it, only the spans u_i to u_(i+p+1) change (6.5)", "[nurbs]") {
    NurbsCurve c = bsplineCurve(3, {{0, 0, 0}, {1, 2, 0}, {2, 3, 0}, {4, 3, 0}, {5, 1, 0}, {6, 0, 0}, {7, 2, 0}}, clampedUniformKnots(7, 3));
    const int i = 3;
    const double greville = (c.knots[4] + c.knots[5] + c.knots[6]) / 3;
    double last = 1e300;
    for (double w : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0}) {
        c.weights[i] = w;
        const double d = distance(*curvePoint(c, greville), c.points[i]);
        CHECK(d < last);
        last = d;
    }
    const NurbsCurve base = [&] { NurbsCurve b = c; b.weights[i] = 1; return b; }();
    NurbsCurve heavy = base;
    heavy.weights[i] = 5;
    const auto e0 = CurveEvaluator::create(base);
    const auto e1 = CurveEvaluator::create(heavy);
    for (int k = 0; k <= 400; ++k) {
        const double u = k / 400.0;
        const bool inside = u >= c.knots[i] && u < c.knots[i + 4];
        if (!inside) CHECK(e0->point(u) == e1->point(u));
        else if (u > c.knots[i] + 1e-9) CHECK(distance(e0->point(u), e1->point(u)) > 1e-9);
    }
    // w_i -> 0: the curve is the rational combination of the other points.
    NurbsCurve none = base;
    none.weights[i] = 1e-12;
    for (int k = 1; k < 100; ++k) {
        const double u = k / 100.0;
        const auto b = evaluateBasis(base.knots, 3, u);
        Vector3 num;
        double den = 0;
        for (int j = b->span - 3; j <= b->span; ++j) {
            if (j == i) continue;
            num += base.points[j].fromOrigin() * b->at(0, j);
            den += b->at(0, j);
        }
        CHECK(distance(*curvePoint(none, u), Point3((num / den).vec())) < 1e-9);
    }
}

TEST_CASE("evaluation: malformed curves and surfaces and non-finite parameters are refused", "[nurbs]") {
    NurbsCurve c = wavyRationalCubic();
    c.weights[1] = -2;
    CHECK_THAT(curvePoint(c, 0.5).errorText(), Catch::Contains("weights[1]"));
    CHECK_FALSE(curvePoint(wavyRationalCubic(), std::nan("")));
    NurbsSurface s = wavyRationalSurface();
    s.countV = 4;
    CHECK_THAT(surfacePoint(s, 0.5, 0.5).errorText(), Catch::Contains("points"));
    s = wavyRationalSurface();
    s.knotsV[3] = 0.9;
    CHECK_THAT(surfacePartials(s, 0.5, 0.5).errorText(), Catch::Contains("knots_v[4]"));
    CHECK_FALSE(surfaceNormal(wavyRationalSurface(), 0.5, INFINITY));
    CHECK(curvePoint(wavyRationalCubic(), 99.0));  // clamped to the domain
}

TEST_CASE("surface fast path: degrees 1 to 3 give the general algorithm's point and partials", "[nurbs]") {
    // Rational, non-uniform, with a double interior knot and uniform (unclamped) ends: the fixed-
    // degree path (pointAndPartials for p = q <= 3) against A3.6 + A4.4 (derivatives).
    for (int p = 1; p <= 4; ++p) {
        CAPTURE(p);
        NurbsSurface s;
        s.degreeU = s.degreeV = p;
        s.countU = p + 5;
        s.countV = p + 4;
        for (int k = 0; k < s.countU + p + 1; ++k) s.knotsU.push_back(k < p + 1 ? 0.0 : k == p + 2 ? 0.3 * (k - p) : 0.37 * (k - p));
        s.knotsU[static_cast<std::size_t>(p + 3)] = s.knotsU[static_cast<std::size_t>(p + 2)];  // a double knot
        std::sort(s.knotsU.begin(), s.knotsU.end());
        for (int k = 0; k < s.countV + p + 1; ++k) s.knotsV.push_back(double(k) * 0.5 + 0.1 * std::sin(double(k)));
        for (int i = 0; i < s.countU; ++i)
            for (int j = 0; j < s.countV; ++j) {
                s.points.push_back({double(i) + 0.2 * std::cos(j), double(j), 0.5 * std::sin(1.3 * i + 0.7 * j)});
                s.weights.push_back(1.0 + 0.4 * std::sin(2.0 * i + 3.0 * j));
            }
        auto e = SurfaceEvaluator::create(s);
        INFO(e.errorText());
        REQUIRE(e);
        double worst = 0;
        for (int a = 0; a <= 40; ++a)
            for (int b = 0; b <= 40; ++b) {
                const double u = e->uMin() + (e->uMax() - e->uMin()) * a / 40, v = e->vMin() + (e->vMax() - e->vMin()) * b / 40;
                const SurfacePoint fast = e->pointAndPartials(u, v);
                std::array<Vector3, 4> d{};
                e->derivatives(u, v, 1, d);
                worst = std::max({worst, length(fast.point.fromOrigin() - d[0]), length(fast.du - d[2]), length(fast.dv - d[1])});
            }
        CHECK(worst < 1e-12);
    }
}
