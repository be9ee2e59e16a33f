// BSplineBasis.h: Cox-de Boor basis functions against The NURBS Book's example 2.3 and the course
// notes' exercises (6.4).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "isolab/geom/BSplineBasis.h"
#include "isolab/geom/NurbsEval.h"

using namespace isolab;
using namespace isolab::geom;

TEST_CASE("basis: The NURBS Book example 2.3 values and derivatives at u = 5/2", "[nurbs][bspline]") {
    const std::vector<double> U{0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5};
    const auto b = evaluateBasis(U, 2, 2.5, 3);
    REQUIRE(b);
    CHECK(b->span == 4);
    CHECK(b->at(0, 2) == Approx(1.0 / 8).margin(1e-15));
    CHECK(b->at(0, 3) == Approx(6.0 / 8).margin(1e-15));
    CHECK(b->at(0, 4) == Approx(1.0 / 8).margin(1e-15));
    CHECK(b->at(1, 2) == Approx(-0.5).margin(1e-14));
    CHECK(b->at(1, 3) == Approx(0.0).margin(1e-14));
    CHECK(b->at(1, 4) == Approx(0.5).margin(1e-14));
    CHECK(b->at(2, 2) == Approx(1.0).margin(1e-13));
    CHECK(b->at(2, 3) == Approx(-2.0).margin(1e-13));
    CHECK(b->at(2, 4) == Approx(1.0).margin(1e-13));
    for (int i = 2; i <= 4; ++i) CHECK(b->at(3, i) == 0);  // above the degree
    CHECK(basisFunction(3, 2, U, 2.5) == Approx(0.75).margin(1e-15));
    CHECK(basisFunction(0, 2, U, 2.5) == 0);
}

TEST_CASE("basis: partition of unity and non-negativity over uniform, open uniform and non-uniform knots", "[nurbs][bspline]") {
    const std::vector<std::pair<int, std::vector<double>>> cases{
        {3, uniformKnots(7, 3)},
        {2, clampedUniformKnots(6, 2)},
        {3, {0, 0, 0, 0, 0.2, 0.2, 0.5, 0.9, 0.9, 0.9, 1, 1, 1, 1}},
        {4, {-1, -1, 0.5, 0.5, 0.5, 2, 3, 3.5, 4, 7, 7, 9}},
        {1, {0, 0, 1, 1, 2, 3, 3}},
    };
    for (const auto& [p, U] : cases) {
        CAPTURE(p, U);
        const int n = static_cast<int>(U.size()) - p - 2;
        const double a = U[static_cast<std::size_t>(p)], z = U[static_cast<std::size_t>(n + 1)];
        for (int k = 0; k <= 997; ++k) {
            const double u = a + (z - a) * k / 997.0;
            const auto b = evaluateBasis(U, p, u, 2);
            REQUIRE(b);
            double sum = 0, dsum = 0, ddsum = 0;
            for (int j = 0; j <= p; ++j) {
                CHECK(b->values[static_cast<std::size_t>(j)] >= -1e-15);
                sum += b->values[static_cast<std::size_t>(j)];
                dsum += b->values[static_cast<std::size_t>(p + 1 + j)];
                ddsum += b->values[static_cast<std::size_t>(2 * (p + 1) + j)];
            }
            CHECK(sum == Approx(1).margin(1e-14));
            CHECK(dsum == Approx(0).margin(1e-9));
            CHECK(ddsum == Approx(0).margin(1e-7));
            double all = 0;  // A2.4 one function at a time agrees
            for (int i = 0; i <= n; ++i) all += basisFunction(i, p, U, u);
            CHECK(all == Approx(1).margin(1e-14));
        }
    }
}

TEST_CASE("basis: course 6.4 exercise 4, N_{1,3} on [1, 2, 4, 7, 8, 10, 12]", "[nurbs][bspline]") {
    const std::vector<double> U{1, 2, 4, 7, 8, 10, 12};
    const auto truth = [](double t) {
        if (t < 1 || t >= 7) return 0.0;
        if (t < 2) return (t - 1) * (t - 1) / 3;
        if (t < 4) return (t - 1) * (4 - t) / 6 + (7 - t) * (t - 2) / 10;
        return (7 - t) * (7 - t) / 15;
    };
    for (int k = 0; k <= 1100; ++k) {
        const double t = 0.5 + 11.0 * k / 1100;
        CHECK(basisFunction(0, 2, U, t) == Approx(truth(t)).margin(1e-14));  // course N_{1,3} is N_{0,2} here
    }
    // Order 3 needs knots - order = 7 - 3 = 4 control points.
    NurbsCurve c = bsplineCurve(2, {{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {3, 1, 0}}, U);
    CHECK(checkNurbsCurve(c));
    c.points.pop_back();
    c.weights.pop_back();
    CHECK_FALSE(checkNurbsCurve(c));
}

TEST_CASE("basis: course 6.4 exercise 6, N_{3,3} on [0, 0, 0, 1, 3, 3, 4, 5, 5, 5]", "[nurbs][bspline]") {
    const std::vector<double> U{0, 0, 0, 1, 3, 3, 4, 5, 5, 5};
    const auto truth = [](double t) {
        if (t < 0 || t >= 3) return 0.0;
        if (t < 1) return t * t / 3;
        return (3 - t) * (5 * t - 3) / 12;
    };
    for (int k = 0; k <= 500; ++k) {
        const double t = 5.0 * k / 500;
        CHECK(basisFunction(2, 2, U, t) == Approx(truth(t)).margin(1e-14));
    }
}

TEST_CASE("basis: course 6.4 exercise 5, min(n + 1, 2k - 1) distinct open uniform basis functions", "[nurbs][bspline]") {
    for (int k = 2; k <= 5; ++k) {
        const int p = k - 1;
        for (int count = k; count <= 12; ++count) {
            const auto U = clampedUniformKnots(count, p);
            // Shapes compared after translating each support to start at 0 (knots are uniform).
            std::vector<std::vector<double>> shapes;
            for (int i = 0; i < count; ++i) {
                std::vector<double> s;
                const double a = U[static_cast<std::size_t>(i)], w = U[static_cast<std::size_t>(i + p + 1)] - a;
                s.push_back(w);
                for (int t = 1; t < 40; ++t) s.push_back(basisFunction(i, p, U, a + w * t / 40.0));
                const bool seen = std::any_of(shapes.begin(), shapes.end(), [&](const std::vector<double>& o) {
                    for (std::size_t j = 0; j < s.size(); ++j)
                        if (std::abs(o[j] - s[j]) > 1e-12) return false;
                    return true;
                });
                if (!seen) shapes.push_back(s);
            }
            CAPTURE(k, count);
            CHECK(int(shapes.size()) == std::min(count, 2 * k - 1));
        }
    }
}

TEST_CASE("basis: malformed knot vectors and parameters are refused", "[nurbs][bspline]") {
    CHECK_FALSE(evaluateBasis({0, 0, 1, 0.5, 1, 1}, 1, 0.5));
    CHECK_FALSE(evaluateBasis({0, 0, 1, 1}, 0, 0.5));
    CHECK_FALSE(evaluateBasis({0, 1}, 2, 0.5));
    CHECK_FALSE(evaluateBasis({0, 0, 1, 1}, 1, std::nan("")));
    CHECK_FALSE(evaluateBasis({0, 0, 1, 1}, 1, 0.5, -1));
    CHECK(evaluateBasis({0, 0, 1, 1}, 1, 7.0));  // outside the domain: clamped
}
