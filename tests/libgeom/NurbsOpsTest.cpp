// NurbsCurveOps.h, NurbsSurfaceOps.h: knot insertion, refinement, removal, degree elevation,
// splitting and Bezier decomposition leave curves and surfaces unchanged (rational ones included).
#include <catch2/catch.hpp>

#include <cmath>

#include "SplineTestSupport.h"
#include "isolab/geom/NurbsCurveOps.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsSurfaceOps.h"

using namespace isolab;
using namespace isolab::geom;
using isolab::geom::test::maxOver;
using isolab::geom::test::wavyRationalCubic;
using isolab::geom::test::wavyRationalSurface;

namespace {

/// max |a(u) − b(u)| over 4001 parameters of a's domain.
double curveDeviation(const NurbsCurve& a, const NurbsCurve& b) {
    const auto ea = CurveEvaluator::create(a);
    const auto eb = CurveEvaluator::create(b);
    REQUIRE(ea);
    REQUIRE(eb);
    return maxOver(a.uMin(), a.uMax(), 4000, [&](double u) { return distance(ea->point(u), eb->point(u)); });
}

double surfaceDeviation(const NurbsSurface& a, const NurbsSurface& b) {
    const auto ea = SurfaceEvaluator::create(a);
    const auto eb = SurfaceEvaluator::create(b);
    REQUIRE(ea);
    REQUIRE(eb);
    double m = 0;
    for (int i = 0; i <= 60; ++i)
        for (int j = 0; j <= 60; ++j) {
            const double u = ea->uMin() + (ea->uMax() - ea->uMin()) * i / 60, v = ea->vMin() + (ea->vMax() - ea->vMin()) * j / 60;
            m = std::max(m, distance(ea->point(u, v), eb->point(u, v)));
        }
    return m;
}

NurbsCurve uniformRationalQuartic() {
    NurbsCurve c = bsplineCurve(4, {{0, 0, 0}, {1, 2, 0}, {2, -1, 1}, {3, 3, 0}, {4, 0, 2}, {5, 1, 0}, {6, -2, 1}}, uniformKnots(7, 4));
    c.weights = {1, 2, 0.5, 1, 3, 1, 0.7};
    return c;
}

}  // namespace

TEST_CASE("knot insertion and refinement leave the curve unchanged", "[nurbs][bspline]") {
    for (const NurbsCurve& c : {wavyRationalCubic(), uniformRationalQuartic()}) {
        const double mid = 0.5 * (c.uMin() + c.uMax());
        const auto once = insertKnot(c, mid);
        REQUIRE(once);
        CHECK(once->points.size() == c.points.size() + 1);
        CHECK(curveDeviation(c, *once) < 1e-12);
        const auto thrice = insertKnot(c, mid, 3);
        REQUIRE(thrice);
        CHECK(curveDeviation(c, *thrice) < 1e-12);
        std::vector<double> X;
        for (int k = 1; k < 20; ++k) X.push_back(c.uMin() + (c.uMax() - c.uMin()) * k / 20.0);
        const auto refined = refineKnots(c, X);
        REQUIRE(refined);
        CHECK(refined->points.size() == c.points.size() + X.size());
        CHECK(curveDeviation(c, *refined) < 1e-12);
    }
    const NurbsCurve c = wavyRationalCubic();
    CHECK(insertKnot(c, 1.5, 1));                  // the double knot becomes triple
    CHECK_FALSE(insertKnot(c, 1.5, 2));            // would exceed the degree
    CHECK_FALSE(insertKnot(c, 0.0));               // the domain end
    CHECK_FALSE(insertKnot(c, std::nan("")));
    CHECK_FALSE(refineKnots(c, {2.0, 1.0}));
}

TEST_CASE("knot removal of inserted knots recovers the original control points", "[nurbs][bspline]") {
    const NurbsCurve c = wavyRationalCubic();
    const auto inserted = insertKnot(c, 2.0, 2);
    REQUIRE(inserted);
    const auto removed = removeKnot(*inserted, 2.0, 2, 1e-9);
    REQUIRE(removed);
    CHECK(removed->removed == 2);
    REQUIRE(removed->curve.points.size() == c.points.size());
    for (std::size_t i = 0; i < c.points.size(); ++i) {
        CHECK(distance(removed->curve.points[i], c.points[i]) < 1e-12);
        CHECK(removed->curve.weights[i] == Approx(c.weights[i]).epsilon(1e-12));
    }
    CHECK(removed->curve.knots == c.knots);
    // A genuine knot (C1 at 1.5, the curve bends there) is not removable at a tight tolerance.
    const auto kept = removeKnot(c, 1.5, 1, 1e-9);
    REQUIRE(kept);
    CHECK(kept->removed == 0);
    CHECK_FALSE(removeKnot(c, 1.7, 1, 1e-3));  // not a knot
}

TEST_CASE("degree elevation leaves the curve unchanged and keeps the continuity", "[nurbs][bspline]") {
    for (const NurbsCurve& c : {wavyRationalCubic(), uniformRationalQuartic()}) {
        for (int t : {1, 2}) {
            const auto e = elevateDegree(c, t);
            REQUIRE(e);
            CHECK(e->degree == c.degree + t);
            CHECK(checkNurbsCurve(*e));
            CHECK(curveDeviation(c, *e) < 1e-12);
        }
    }
    // Interior knots: multiplicity + t after elevation (1 -> 2, the double knot -> 3).
    const auto e = elevateDegree(wavyRationalCubic(), 1);
    CHECK(std::count(e->knots.begin(), e->knots.end(), 0.7) == 2);
    CHECK(std::count(e->knots.begin(), e->knots.end(), 1.5) == 3);
    CHECK(e->points.size() == 12);  // 8 + (distinct spans 5) * 1 - ... : n_new = n + t (segments + 1)
}

TEST_CASE("splitting and Bezier decomposition reproduce the curve", "[nurbs][bspline]") {
    for (const NurbsCurve& c : {wavyRationalCubic(), uniformRationalQuartic()}) {
        const double at = c.uMin() + 0.37 * (c.uMax() - c.uMin());
        const auto halves = splitCurve(c, at);
        REQUIRE(halves);
        const auto whole = CurveEvaluator::create(c);
        const auto left = CurveEvaluator::create(halves->first);
        const auto right = CurveEvaluator::create(halves->second);
        CHECK(left->uMax() == at);
        CHECK(right->uMin() == at);
        CHECK(maxOver(c.uMin(), at, 2000, [&](double u) { return distance(left->point(u), whole->point(u)); }) < 1e-12);
        CHECK(maxOver(at, c.uMax(), 2000, [&](double u) { return distance(right->point(u), whole->point(u)); }) < 1e-12);
        const auto segments = decomposeBezier(c);
        REQUIRE(segments);
        for (const auto& s : *segments) {
            CHECK(s.points.size() == static_cast<std::size_t>(c.degree) + 1);
            const auto es = CurveEvaluator::create(s);
            CHECK(maxOver(s.uMin(), s.uMax(), 500, [&](double u) { return distance(es->point(u), whole->point(u)); }) < 1e-12);
        }
        const auto reversed = reverseCurve(c);
        const auto er = CurveEvaluator::create(*reversed);
        CHECK(maxOver(c.uMin(), c.uMax(), 500, [&](double u) { return distance(er->point(c.uMin() + c.uMax() - u), whole->point(u)); }) < 1e-12);
    }
    CHECK(decomposeBezier(wavyRationalCubic())->size() == 4);
    CHECK(decomposeBezier(uniformRationalQuartic())->size() == 3);
}

TEST_CASE("surface knot insertion, refinement, elevation and decomposition leave the surface unchanged", "[nurbs][bspline]") {
    const NurbsSurface s = wavyRationalSurface();
    for (auto d : {SurfaceDirection::U, SurfaceDirection::V}) {
        const auto k = insertSurfaceKnot(s, d, 0.5, 2);
        REQUIRE(k);
        CHECK(surfaceDeviation(s, *k) < 1e-12);
        const auto r = refineSurfaceKnots(s, d, {0.1, 0.2, 0.2, 0.8});
        REQUIRE(r);
        CHECK(surfaceDeviation(s, *r) < 1e-12);
        const auto e = elevateSurfaceDegree(s, d, 1);
        REQUIRE(e);
        CHECK(checkNurbsSurface(*e));
        CHECK(surfaceDeviation(s, *e) < 1e-12);
    }
    CHECK(elevateSurfaceDegree(s, SurfaceDirection::U, 1)->countU == s.countU + 3);  // 3 spans, +1 each, continuity kept
    const auto patches = decomposeBezierPatches(s);
    REQUIRE(patches);
    CHECK(patches->spansU == 3);
    CHECK(patches->spansV == 3);
    const auto whole = SurfaceEvaluator::create(s);
    for (const auto& patch : patches->patches) {
        const auto e = SurfaceEvaluator::create(patch);
        REQUIRE(e);
        for (int i = 0; i <= 8; ++i)
            for (int j = 0; j <= 8; ++j) {
                const double u = e->uMin() + (e->uMax() - e->uMin()) * i / 8, v = e->vMin() + (e->vMax() - e->vMin()) * j / 8;
                CHECK(distance(e->point(u, v), whole->point(u, v)) < 1e-12);
            }
    }
    CHECK_FALSE(insertSurfaceKnot(s, SurfaceDirection::V, 1.0));
    NurbsSurface bad = s;
    bad.weights[3] = 0;
    CHECK_FALSE(decomposeBezierPatches(bad));
}
