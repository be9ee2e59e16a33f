// Curve subdivision (course notes 7.1 and the "constructive" exercises of 7.2.1 ex. 1). The truth
// is the uniform B-spline evaluated independently with geom's Cox-de Boor basisFunction (the
// refinement relation of the cardinal B-spline says which B-spline each scheme's levels describe).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "isolab/geom/BSplineBasis.h"
#include "isolab/geom/SubdivisionCurve.h"

using namespace isolab::geom;

namespace {

/// The cardinal B-spline of degree d, support [0, d + 1], from integer knots 0..2d+1.
double cardinal(int degree, double t) {
    if (t <= 0 || t >= degree + 1) return 0;
    std::vector<double> knots;
    for (int i = 0; i <= 2 * degree + 1; ++i) knots.push_back(i);
    return basisFunction(0, degree, knots, t);
}

/// C(y) = sum_i P_i N_d(y - i), periodic (closed) or over the given points only (open).
Point3 uniformBSpline(const std::vector<Point3>& p, int degree, bool closed, double y) {
    const long long n = static_cast<long long>(p.size());
    Vector3 sum;
    const auto base = static_cast<long long>(std::floor(y));
    for (long long i = base - degree; i <= base; ++i) {
        const double b = cardinal(degree, y - static_cast<double>(i));
        if (b == 0) continue;
        if (!closed && (i < 0 || i >= n)) continue;
        sum += p[static_cast<std::size_t>(((i % n) + n) % n)].fromOrigin() * b;
    }
    return Point3::origin() + sum;
}

/// Level L's array element i is the control point of N_d(2^L x - i - s_L): s_{L+1} = 2 s_L + j0 + c
/// with c = ceil((d + 1) / 2) (the centred Pascal mask against the refinement relation) and j0 the
/// first index a step keeps (0 closed; -1 - first for the window rule on open polylines).
double shift(int degree, int levels, int j0) {
    double s = 0;
    for (int l = 0; l < levels; ++l) s = 2 * s + j0 + (degree + 2) / 2;
    return s;
}

std::vector<Point3> closedPolygon() { return {{0, 0, 0}, {2, 0, 0.5}, {3, 1.5, 0}, {1.5, 2.5, -0.5}, {-0.5, 2, 0}, {-1, 1, 0.3}}; }
std::vector<Point3> openPolygon() { return {{0, 0, 0}, {1, 2, 0}, {2.5, 2, 1}, {3, 0, 0.5}, {4.5, -0.5, 0}}; }

double distanceToPolyline(const std::vector<Point3>& poly, bool closed, const Point3& q) {
    double best = 1e300;
    const std::size_t edges = closed ? poly.size() : poly.size() - 1;
    for (std::size_t i = 0; i < edges; ++i) {
        const Point3& a = poly[i];
        const Point3& b = poly[(i + 1) % poly.size()];
        const double t = std::clamp(dot(q - a, b - a) / lengthSquared(b - a), 0.0, 1.0);
        best = std::min(best, distance(q, lerp(a, b, t)));
    }
    return best;
}

CurveSubdivisionOptions maskOptions(int degree, bool closed, int levels) {
    CurveSubdivisionOptions o;
    o.scheme = CurveScheme::Mask;
    o.mask = pascalMask(degree);
    o.closed = closed;
    o.levels = levels;
    return o;
}

}  // namespace

TEST_CASE("pascalMask: the notes' masks (116), (117) and the exercise rows", "[subdivision][curve]") {
    const auto chaikin = pascalMask(2);
    CHECK(chaikin.first == -1);
    CHECK(chaikin.alpha == std::vector<double>{0.25, 0.75, 0.75, 0.25});
    CHECK(pascalMask(3).alpha == std::vector<double>{1.0 / 8, 4.0 / 8, 6.0 / 8, 4.0 / 8, 1.0 / 8});
    CHECK(pascalMask(1).alpha == std::vector<double>{0.5, 1, 0.5});
    CHECK(pascalMask(4).alpha == std::vector<double>{1.0 / 16, 5.0 / 16, 10.0 / 16, 10.0 / 16, 5.0 / 16, 1.0 / 16});
    for (int d = 1; d <= 16; ++d) CHECK(checkCurveMask(pascalMask(d)));
}

TEST_CASE("subdivideCurve: Chaikin is equations (111) and (112)", "[subdivision][curve]") {
    const auto p = closedPolygon();
    CurveSubdivisionOptions o;
    o.scheme = CurveScheme::Chaikin;
    o.closed = true;
    const auto r = subdivideCurve(p, o);
    REQUIRE(r);
    REQUIRE(r->size() == 2 * p.size());
    for (std::size_t j = 0; j < p.size(); ++j) {
        const Point3& a = p[j];
        const Point3& b = p[(j + 1) % p.size()];
        CHECK(distance((*r)[2 * j], a + (b - a) * 0.25) < 1e-14);
        CHECK(distance((*r)[2 * j + 1], a + (b - a) * 0.75) < 1e-14);
    }
}

TEST_CASE("subdivideCurve: cubic rule is equations (113) and (114)", "[subdivision][curve]") {
    const auto p = closedPolygon();
    const std::size_t n = p.size();
    CurveSubdivisionOptions o;
    o.closed = true;
    const auto r = subdivideCurve(p, o);
    REQUIRE(r);
    for (std::size_t j = 0; j < n; ++j) {
        const Vector3 even = (p[(j + n - 1) % n].fromOrigin() + p[j].fromOrigin() * 6 + p[(j + 1) % n].fromOrigin()) / 8;
        CHECK(distance((*r)[2 * j], Point3::origin() + even) < 1e-14);
        CHECK(distance((*r)[2 * j + 1], lerp(p[j], p[(j + 1) % n], 0.5)) < 1e-14);
    }
}

TEST_CASE("subdivideCurve: Pascal rows refine the uniform B-spline of their degree exactly", "[subdivision][curve]") {
    const int degree = GENERATE(1, 2, 3, 4, 5);
    CAPTURE(degree);
    const auto p = closedPolygon();
    const int levels = 3;
    const auto r = subdivideCurve(p, maskOptions(degree, true, levels));
    REQUIRE(r);
    REQUIRE(r->size() == p.size() << levels);
    const double s = shift(degree, levels, 0);
    for (double x = 0; x < static_cast<double>(p.size()); x += 0.173) {
        const Point3 truth = uniformBSpline(p, degree, true, x);
        const Point3 refined = uniformBSpline(*r, degree, true, x * (1 << levels) - s);
        CHECK(distance(truth, refined) < 1e-12);
    }
}

TEST_CASE("subdivideCurve: level 10 lies on the limit B-spline (Chaikin quadratic, cubic, quartic)", "[subdivision][curve]") {
    const int degree = GENERATE(2, 3, 4);
    CAPTURE(degree);
    CurveSubdivisionOptions o = maskOptions(degree, true, 10);
    if (degree == 2) o.scheme = CurveScheme::Chaikin;
    if (degree == 3) o.scheme = CurveScheme::CubicBSpline;
    const auto p = closedPolygon();
    const auto r = subdivideCurve(p, o);
    REQUIRE(r);
    const double s = shift(degree, 10, 0);
    double worst = 0;
    for (std::size_t i = 0; i < r->size(); ++i) {
        const double y = (static_cast<double>(i) + s + (degree + 1) / 2.0) / 1024.0;
        worst = std::max(worst, distance((*r)[i], uniformBSpline(p, degree, true, std::fmod(y, static_cast<double>(p.size())))));
    }
    CHECK(worst < 1e-6);
    CHECK(worst > 0);  // control points converge to the curve, they are not on it
}

TEST_CASE("subdivideCurve: open Chaikin keeps the endpoints, limit is the quadratic B-spline of the doubled-end polygon", "[subdivision][curve]") {
    const auto p = openPolygon();
    CurveSubdivisionOptions o;
    o.scheme = CurveScheme::Chaikin;
    o.levels = 10;
    const auto r = subdivideCurve(p, o);
    REQUIRE(r);
    CHECK(r->size() == p.size() << 10);
    CHECK(r->front() == p.front());
    CHECK(r->back() == p.back());
    std::vector<Point3> doubled{p.front()};
    doubled.insert(doubled.end(), p.begin(), p.end());
    doubled.push_back(p.back());
    const double s = shift(2, 10, 0);
    double worst = 0;
    for (std::size_t i = 0; i < r->size(); ++i) {
        const double y = (static_cast<double>(i) + 1 + s + 1.5) / 1024.0;  // r[i] is the doubled sequence's i + 1
        worst = std::max(worst, distance((*r)[i], uniformBSpline(doubled, 2, false, y)));
    }
    CHECK(worst < 1e-6);
}

TEST_CASE("subdivideCurve: open cubic interpolates its endpoints, limit is the cubic B-spline with phantom ends", "[subdivision][curve]") {
    const auto p = openPolygon();
    const std::size_t n = p.size();
    CurveSubdivisionOptions o;
    o.levels = 10;
    const auto r = subdivideCurve(p, o);
    REQUIRE(r);
    CHECK(r->size() == ((n - 1) << 10) + 1);
    CHECK(r->front() == p.front());
    CHECK(r->back() == p.back());
    std::vector<Point3> extended{p[0] + (p[0] - p[1])};
    extended.insert(extended.end(), p.begin(), p.end());
    extended.push_back(p[n - 1] + (p[n - 1] - p[n - 2]));
    const double s = shift(3, 10, 1);
    double worst = 0;
    for (std::size_t i = 0; i < r->size(); ++i) {
        const double y = (static_cast<double>(i) + 1 + s + 2) / 1024.0;
        worst = std::max(worst, distance((*r)[i], uniformBSpline(extended, 3, false, y)));
    }
    CHECK(worst < 1e-6);
}

TEST_CASE("subdivideCurve: the (1, 2, 1) mask leaves the shape alone (points stay on the polygon)", "[subdivision][curve]") {
    const bool closed = GENERATE(false, true);
    const auto p = closed ? closedPolygon() : openPolygon();
    const auto r = subdivideCurve(p, maskOptions(1, closed, 5));
    REQUIRE(r);
    CHECK(r->size() == (closed ? p.size() << 5 : ((p.size() - 1) << 5) + 1));
    for (const Point3& q : *r) CHECK(distanceToPolyline(p, closed, q) < 1e-13);
    for (std::size_t i = 0; i < p.size(); ++i) CHECK(distance((*r)[i << 5], p[i]) < 1e-13);  // old points kept
}

TEST_CASE("subdivideCurve: an open polyline under a user mask shrinks by the mask length", "[subdivision][curve]") {
    const auto p = openPolygon();
    const auto r = subdivideCurve(p, maskOptions(4, false, 1));
    REQUIRE(r);
    CHECK(r->size() == 2 * p.size() + 2 - 6);
    const auto count = curveSubdivisionPointCount(p.size(), maskOptions(4, false, 1));
    REQUIRE(count);
    CHECK(*count == r->size());
    const std::vector<Point3> three(p.begin(), p.begin() + 3);  // 3 -> 2 -> 0 points
    const auto tooShort = subdivideCurve(three, maskOptions(4, false, 2));
    REQUIRE_FALSE(tooShort);
    CHECK_THAT(tooShort.errorText(), Catch::Contains("too short"));
}

TEST_CASE("subdivideCurve: the four-point scheme interpolates, reproduces cubics and converges", "[subdivision][curve]") {
    SECTION("old points are kept at every level") {
        const auto p = closedPolygon();
        CurveSubdivisionOptions o;
        o.scheme = CurveScheme::FourPoint;
        o.closed = true;
        o.levels = 5;
        const auto r = subdivideCurve(p, o);
        REQUIRE(r);
        for (std::size_t i = 0; i < p.size(); ++i) CHECK(distance((*r)[i << 5], p[i]) < 1e-13);
    }
    SECTION("samples of a cubic: interior new points are the cubic at the half-integers (w = 1/16)") {
        const auto f = [](double t) { return Point3(t, 0.1 * t * t * t - t * t + 2, 0.5 * t * t); };
        std::vector<Point3> p;
        for (int t = 0; t < 8; ++t) p.push_back(f(t));
        CurveSubdivisionOptions o;
        o.scheme = CurveScheme::FourPoint;
        const auto r = subdivideCurve(p, o);
        REQUIRE(r);
        REQUIRE(r->size() == 15);
        for (int j = 1; j + 2 < 8; ++j) CHECK(distance((*r)[static_cast<std::size_t>(2 * j + 1)], f(j + 0.5)) < 1e-12);
    }
    SECTION("a line stays a line, ends included (phantom points by extrapolation)") {
        const std::vector<Point3> p{{0, 0, 0}, {1, 1, 1}, {3, 3, 3}, {3.5, 3.5, 3.5}};
        CurveSubdivisionOptions o;
        o.scheme = CurveScheme::FourPoint;
        o.levels = 4;
        const auto r = subdivideCurve(p, o);
        REQUIRE(r);
        for (const Point3& q : *r) CHECK(length(cross(q - p[0], Vector3(1, 1, 1))) < 1e-12);
    }
    SECTION("odd points approach the midpoints geometrically") {
        auto p = closedPolygon();
        CurveSubdivisionOptions o;
        o.scheme = CurveScheme::FourPoint;
        o.closed = true;
        double previous = 1e300;
        for (int level = 0; level < 9; ++level) {
            const auto r = subdivideCurve(p, o);
            REQUIRE(r);
            double deviation = 0;
            for (std::size_t j = 0; j < p.size(); ++j)
                deviation = std::max(deviation, distance((*r)[2 * j + 1], lerp(p[j], p[(j + 1) % p.size()], 0.5)));
            if (level >= 2) CHECK(deviation < 0.5 * previous);
            previous = deviation;
            p = *r;
        }
        CHECK(previous < 1e-4);
    }
}

TEST_CASE("curveLimit: the cubic limit points equal the converged level and the B-spline at the knots", "[subdivision][curve]") {
    const bool closed = GENERATE(false, true);
    CAPTURE(closed);
    const auto p = closed ? closedPolygon() : openPolygon();
    CurveSubdivisionOptions o;
    o.closed = closed;
    const auto limit = curveLimit(p, o);
    REQUIRE(limit);
    REQUIRE(limit->positions.size() == p.size());
    o.levels = 10;
    const auto fine = subdivideCurve(p, o);
    REQUIRE(fine);
    std::vector<Point3> extended = p;
    if (!closed) {
        extended.insert(extended.begin(), p[0] + (p[0] - p[1]));
        extended.push_back(p.back() + (p.back() - p[p.size() - 2]));
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
        CAPTURE(i);
        const std::size_t at = i << 10;
        CHECK(distance(limit->positions[i], (*fine)[at]) < 1e-6);
        // P_i is the centre of N_3(y - i): the curve at y = i + 2 (open: one more for the phantom).
        CHECK(distance(limit->positions[i], uniformBSpline(extended, 3, closed, static_cast<double>(i) + 2 + (closed ? 0 : 1))) < 1e-12);
        const std::size_t before = at == 0 ? (closed ? fine->size() - 1 : 0) : at - 1;
        const std::size_t after = at + 1 == fine->size() ? at : (at + 1) % fine->size();
        CHECK(dot(limit->tangents[i], normalized((*fine)[after] - (*fine)[before])) > 1 - 1e-5);
    }
}

TEST_CASE("curveLimit: Chaikin's limit passes through the edge midpoints", "[subdivision][curve]") {
    const bool closed = GENERATE(false, true);
    CAPTURE(closed);
    const auto p = closed ? closedPolygon() : openPolygon();
    CurveSubdivisionOptions o;
    o.scheme = CurveScheme::Chaikin;
    o.closed = closed;
    const auto limit = curveLimit(p, o);
    REQUIRE(limit);
    REQUIRE(limit->positions.size() == (closed ? p.size() : p.size() + 1));
    o.levels = 10;
    const auto fine = subdivideCurve(p, o);
    REQUIRE(fine);
    std::vector<Point3> doubled = p;
    if (!closed) {
        doubled.insert(doubled.begin(), p.front());
        doubled.push_back(p.back());
    }
    for (std::size_t i = 0; i < limit->positions.size(); ++i) {
        CAPTURE(i);
        // Knot of N_2(y - k) at y = k + 2: the midpoint of P_k P_{k+1} of the (doubled) polygon.
        CHECK(distance(limit->positions[i], uniformBSpline(doubled, 2, closed, static_cast<double>(i) + 2)) < 1e-12);
        CHECK(distanceToPolyline(*fine, closed, limit->positions[i]) < 1e-12);
    }
    // The tangent at an interior knot is along the edge it bisects.
    CHECK(dot(limit->tangents[1], normalized(closed ? p[2] - p[1] : p[1] - p[0])) > 1 - 1e-12);
}

TEST_CASE("subdivideCurve: bad masks and options are rejected with the reason", "[subdivision][curve]") {
    const auto p = closedPolygon();
    SECTION("odd sub-mask not affine") {
        CurveSubdivisionOptions o = maskOptions(2, true, 1);
        o.mask.alpha = {0.5, 0.75, 0.75, 0.25};  // alpha_-1 + alpha_1 = 1.25
        const auto r = subdivideCurve(p, o);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("odd sub-mask") && Catch::Contains("1.25") && Catch::Contains("affine"));
    }
    SECTION("even sub-mask not affine (first index moved)") {
        CurveSubdivisionOptions o = maskOptions(3, true, 1);
        o.mask.alpha = {0.25, 0.5, 0.25};
        o.mask.first = 0;  // even: 0.25 + 0.25, odd: 0.5
        const auto r = subdivideCurve(p, o);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("even sub-mask") && Catch::Contains("0.5"));
    }
    SECTION("empty and non-finite masks") {
        CurveSubdivisionOptions o = maskOptions(2, true, 1);
        o.mask.alpha.clear();
        CHECK_THAT(subdivideCurve(p, o).errorText(), Catch::Contains("empty"));
        o.mask.alpha = {0.5, NAN, 0.5};
        CHECK_THAT(subdivideCurve(p, o).errorText(), Catch::Contains("not finite"));
    }
    SECTION("four-point tension outside the C1 range") {
        CurveSubdivisionOptions o;
        o.scheme = CurveScheme::FourPoint;
        o.tension = 0.2;
        CHECK_THAT(subdivideCurve(p, o).errorText(), Catch::Contains("tension") && Catch::Contains("C1"));
    }
    SECTION("too few points, negative levels, non-finite points") {
        CurveSubdivisionOptions o;
        o.closed = true;
        CHECK_THAT(subdivideCurve({{0, 0, 0}, {1, 0, 0}}, o).errorText(), Catch::Contains("at least 3"));
        o.levels = -1;
        CHECK_THAT(subdivideCurve(p, o).errorText(), Catch::Contains("negative"));
        o.levels = 1;
        auto bad = p;
        bad[2].y = INFINITY;
        CHECK_THAT(subdivideCurve(bad, o).errorText(), Catch::Contains("point 2"));
    }
    SECTION("limits on the size are checked before refining") {
        CurveSubdivisionOptions o;
        o.closed = true;
        o.levels = 40;  // 6 * 2^40 points: must be refused, not attempted
        o.maxPoints = 1000000;
        const auto r = subdivideCurve(p, o);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("over the limit of 1000000"));
        o.maxPoints = 0;
        o.levels = 20;
        o.memoryBudgetBytes = 64u << 20;
        const auto budget = subdivideCurve(p, o);  // 6 * 2^20 + 6 * 2^19 points of 24 bytes = 216 MiB
        REQUIRE_FALSE(budget);
        CHECK_THAT(budget.errorText(), Catch::Contains("216.0 MiB") && Catch::Contains("64.0 MiB"));
        o.levels = 3;
        CHECK(subdivideCurve(p, o));
    }
    SECTION("no closed-form limit for the four-point scheme") {
        CurveSubdivisionOptions o;
        o.scheme = CurveScheme::FourPoint;
        CHECK_FALSE(curveLimit(p, o));
    }
}
