// Nurbs.h: the one check of a spline's degree, knots, points and weights names the field at fault.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "isolab/geom/Nurbs.h"

using namespace isolab;
using namespace isolab::geom;

namespace {

NurbsCurve cubic() {
    return bsplineCurve(3, {{0, 0, 0}, {1, 2, 0}, {3, 2, 0}, {4, 0, 0}, {5, 1, 0}}, clampedUniformKnots(5, 3));
}

std::string problem(const NurbsCurve& c) {
    auto ok = checkNurbsCurve(c, "curve 'C' (node 2)");
    return ok ? std::string() : ok.errorText();
}

}  // namespace

TEST_CASE("Knot vector constructors follow the course's definitions", "[geom][nurbs]") {
    CHECK(clampedUniformKnots(5, 3) == std::vector<double>{0, 0, 0, 0, 0.5, 1, 1, 1, 1});
    CHECK(clampedUniformKnots(4, 3) == std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1});
    CHECK(uniformKnots(4, 2) == std::vector<double>{0, 1, 2, 3, 4, 5, 6});
    CHECK(piecewiseBezierKnots(2, 3) == std::vector<double>{0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2});
    const NurbsCurve c = cubic();
    CHECK(c.uMin() == 0);
    CHECK(c.uMax() == 1);
    CHECK_FALSE(c.rational());
    CHECK(checkNurbsCurve(c));
}

TEST_CASE("Malformed curves are refused naming the field", "[geom][nurbs]") {
    NurbsCurve c = cubic();
    c.knots[5] = 0.2;
    CHECK(problem(c) == "curve 'C' (node 2): knots[5]: decreases (0.200000 after 0.500000)");
    c = cubic();
    c.knots.pop_back();
    CHECK_THAT(problem(c), Catch::Contains("knots: needs 9 knots"));
    c = cubic();
    c.knots = {0, 0, 0, 0, 0, 1, 1, 1, 1};
    CHECK_THAT(problem(c), Catch::Contains("knots[4]: knot 0.000000 repeats more than degree + 1 = 4 times"));
    c = cubic();
    c.weights[2] = 0;
    CHECK_THAT(problem(c), Catch::StartsWith("curve 'C' (node 2): weights[2]: must be a finite number above 0"));
    c.weights[2] = -1;
    CHECK_THAT(problem(c), Catch::Contains("weights[2]"));
    c = cubic();
    c.weights.pop_back();
    CHECK_THAT(problem(c), Catch::Contains("weights: needs one weight per control point (5), not 4"));
    c = cubic();
    c.points[1].y = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(problem(c), Catch::Contains("points[1]: is not a finite point"));
    c = cubic();
    c.degree = 0;
    CHECK_THAT(problem(c), Catch::Contains("degree: must be at least 1"));
    c = bsplineCurve(3, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {0, 0, 0, 0, 1, 1, 1});
    CHECK_THAT(problem(c), Catch::Contains("points: a degree-3 spline needs at least 4 control points (it has 3)"));
    c = bsplineCurve(1, {{0, 0, 0}, {1, 0, 0}}, {0, 1, 1, 2});
    CHECK_THAT(problem(c), Catch::Contains("the domain"));
    c = cubic();
    c.knots[0] = std::numeric_limits<double>::infinity();
    CHECK_THAT(problem(c), Catch::Contains("knots[0]: is not a finite number"));
}

TEST_CASE("Malformed surfaces are refused naming the direction", "[geom][nurbs]") {
    NurbsSurface s;
    s.degreeU = 1;
    s.degreeV = 2;
    s.countU = 2;
    s.countV = 3;
    s.knotsU = clampedUniformKnots(2, 1);
    s.knotsV = clampedUniformKnots(3, 2);
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 3; ++j) s.points.push_back({double(i), double(j), 0});
    s.weights.assign(6, 1.0);
    CHECK(checkNurbsSurface(s));
    CHECK(s.point(1, 2).y == 2);
    NurbsSurface bad = s;
    bad.knotsV[1] = -1;
    CHECK_THAT(checkNurbsSurface(bad).errorText(), Catch::Contains("knots_v[1]: decreases"));
    bad = s;
    bad.points.pop_back();
    CHECK_THAT(checkNurbsSurface(bad).errorText(), Catch::Contains("needs count_u x count_v = 2 x 3 control points, not 5"));
    bad = s;
    bad.degreeU = 2;
    CHECK_THAT(checkNurbsSurface(bad).errorText(), Catch::Contains("needs at least 3 control points along u"));
    bad = s;
    bad.weights[4] = std::nan("");
    CHECK_THAT(checkNurbsSurface(bad).errorText(), Catch::Contains("weights[4]"));
}
