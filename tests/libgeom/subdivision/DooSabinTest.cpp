// Doo-Sabin (course notes 7.2, equations 118/119): against CGAL's DooSabin_subdivision, the
// 9:3:3:1 rule of Figure 18, the face counts, and the biquadratic B-spline limit of a regular grid.

#include <catch2/catch.hpp>

#include <cmath>

#include <CGAL/subdivision_method_3.h>

#include "../../../libgeom/src/subdivision/Schemes.h"
#include "SchemeTestMeshes.h"
#include "SubdivisionMeshes.h"

using namespace isolab::geom;
using test::levels;

namespace {

double wave(double x, double y) { return 0.3 * std::sin(0.9 * x) * std::cos(0.7 * y) + 0.05 * x * y; }

/// The uniform biquadratic B-spline of a height grid z_ij at (x, y): sum z_ij N2(x + 1.5 - i) N2(y + 1.5 - j)
/// (x = i is the grid's linear precision: sum_i i N2(u - i) = u - 1.5).
double biquadratic(int n, double x, double y) {
    const auto n2 = [](double t) {
        if (t <= 0 || t >= 3) return 0.0;
        if (t < 1) return t * t / 2;
        if (t < 2) return (-2 * t * t + 6 * t - 3) / 2;
        return (3 - t) * (3 - t) / 2;
    };
    double z = 0;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) z += wave(i, j) * n2(x + 1.5 - i) * n2(y + 1.5 - j);
    return z;
}

}  // namespace

TEST_CASE("dooSabinRefine: quads use 9:3:3:1, the k = 4 case of equations (118) and (119)", "[subdivision][doosabin]") {
    // Equations (118)/(119) at k = 4: 1/4 + 5/16 = 9/16, (3 + 2 cos(pi/2)) / 16 = 3/16, (3 + 2 cos(pi)) / 16 = 1/16.
    CHECK(0.25 + 5.0 / 16 == 9.0 / 16);
    CHECK((3 + 2 * std::cos(M_PI / 2)) / 16 == Approx(3.0 / 16).margin(1e-17));
    CHECK((3 + 2 * std::cos(M_PI)) / 16 == 1.0 / 16);
    PolygonMesh quad;
    quad.points = {{0, 0, 0}, {4, 0, 1}, {5, 3, 0}, {-1, 4, 2}};
    quad.addFace({0, 1, 2, 3});
    const auto r = detail::dooSabinRefine(quad, levels(1));
    REQUIRE(r);
    REQUIRE(r->vertexCount() == 4);
    REQUIRE(r->faceCount() == 1);  // all edges and vertices on the boundary: only the F-face
    for (int i = 0; i < 4; ++i) {
        const auto& p = quad.points;
        const Vector3 expected = (p[i].fromOrigin() * 9 + p[(i + 1) % 4].fromOrigin() * 3 + p[(i + 2) % 4].fromOrigin() +
                                  p[(i + 3) % 4].fromOrigin() * 3) / 16;
        CHECK(distance(r->points[static_cast<std::size_t>(i)], Point3::origin() + expected) < 1e-14);
    }
}

TEST_CASE("dooSabinRefine: n-gons use alpha_0 = 1/4 + 5/(4k), alpha_i = (3 + 2 cos(2 i pi / k)) / (4k)", "[subdivision][doosabin]") {
    const int k = GENERATE(3, 5, 7);
    CAPTURE(k);
    PolygonMesh face;
    std::vector<std::uint32_t> ids;
    for (int i = 0; i < k; ++i) {
        face.points.emplace_back(std::cos(2 * M_PI * i / k) * (1 + 0.2 * i), std::sin(2 * M_PI * i / k), 0.1 * i * i);
        ids.push_back(static_cast<std::uint32_t>(i));
    }
    face.addFace(ids);
    const auto r = detail::dooSabinRefine(face, levels(1));
    REQUIRE(r);
    REQUIRE(r->vertexCount() == static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
        Vector3 sum;
        double weights = 0;
        for (int j = 0; j < k; ++j) {
            const int m = (j - i + k) % k;
            const double a = m == 0 ? 0.25 + 5.0 / (4 * k) : (3 + 2 * std::cos(2 * m * M_PI / k)) / (4.0 * k);
            sum += face.points[static_cast<std::size_t>(j)].fromOrigin() * a;
            weights += a;
        }
        CHECK(weights == Approx(1).margin(1e-15));
        CHECK(distance(r->points[static_cast<std::size_t>(i)], Point3::origin() + sum) < 1e-14);
    }
}

TEST_CASE("dooSabinRefine: matches CGAL's DooSabin_subdivision (same weights, same boundary rule)", "[subdivision][doosabin][cgal]") {
    const int which = GENERATE(0, 1, 2, 3, 4, 5);
    const int steps = GENERATE(1, 2, 3);
    CAPTURE(which, steps);
    const PolygonMesh cage = which == 0   ? test::cubeCage()
                             : which == 1 ? test::pyramidCage()
                             : which == 2 ? test::pentagonalPrismCage()
                             : which == 3 ? test::octahedronCage()
                             : which == 4 ? test::heightGridCage(3, wave)
                                          : test::heightTriangleGridCage(3, wave);
    const auto ours = detail::dooSabinRefine(cage, levels(steps));
    REQUIRE(ours);
    auto peer = test::toCgal(cage);
    CGAL::Subdivision_method_3::DooSabin_subdivision(peer, CGAL::parameters::number_of_iterations(steps));
    const auto theirs = test::fromCgal(peer);
    test::checkSameMesh(*ours, theirs);
}

TEST_CASE("dooSabinRefine: face counts F + E + V and V' = sum of face sizes, the cube stays a closed manifold", "[subdivision][doosabin]") {
    const auto cube = test::cubeCage();
    auto current = cube;
    for (int level = 1; level <= 4; ++level) {
        CAPTURE(level);
        const auto before = checkPolygonMesh(current);
        REQUIRE(before);
        const std::size_t corners = current.faceVertices.size();
        const auto next = detail::dooSabinRefine(current, levels(1));
        REQUIRE(next);
        CHECK(next->vertexCount() == corners);
        CHECK(next->faceCount() == current.faceCount() + before->edges + current.vertexCount());
        const auto after = checkPolygonMesh(*next);
        REQUIRE(after);
        CHECK(after->closed());
        CHECK(static_cast<long>(next->vertexCount()) - static_cast<long>(after->edges) + static_cast<long>(next->faceCount()) == 2);
        current = *next;
    }
    // Level 1 of the cube: 6 shrunk quads, 12 edge quads, 8 corner triangles.
    const auto one = detail::dooSabinRefine(cube, levels(1));
    REQUIRE(one);
    std::size_t triangles = 0, quads = 0;
    for (std::size_t f = 0; f < one->faceCount(); ++f) (one->faceSize(f) == 3 ? triangles : quads) += 1;
    CHECK(triangles == 8);
    CHECK(quads == 18);
    // Several levels at once equal one at a time.
    const auto four = detail::dooSabinRefine(cube, levels(4));
    REQUIRE(four);
    CHECK(four->points == current.points);
    CHECK(four->faceVertices == current.faceVertices);
}

TEST_CASE("dooSabinRefine: open grid counts (no edge faces on boundary edges, no vertex faces at boundary vertices)", "[subdivision][doosabin]") {
    const int n = GENERATE(1, 2, 4);
    CAPTURE(n);
    const auto r = detail::dooSabinRefine(test::gridCage(n), levels(1));
    REQUIRE(r);
    CHECK(r->vertexCount() == static_cast<std::size_t>(4 * n * n));
    CHECK(r->faceCount() == static_cast<std::size_t>(n * n + 2 * n * (n - 1) + (n - 1) * (n - 1)));
    const auto topo = checkPolygonMesh(*r);
    REQUIRE(topo);
    CHECK(topo->boundaryEdges == static_cast<std::size_t>(8 * n - 4));  // the corners at boundary vertices: 4 + 2 (4n - 4)
}

TEST_CASE("dooSabinRefine: a regular grid converges to the uniform biquadratic B-spline", "[subdivision][doosabin]") {
    const int n = 6;
    const auto cage = test::heightGridCage(n, wave);
    double previous = 0;
    for (int level = 3; level <= 6; ++level) {
        const auto r = detail::dooSabinRefine(cage, levels(level));
        REQUIRE(r);
        double worst = 0;
        for (const Point3& p : r->points) {
            if (p.x < 0.5 || p.x > n - 0.5 || p.y < 0.5 || p.y > n - 0.5) continue;  // outside the spline's domain
            worst = std::max(worst, std::abs(p.z - biquadratic(n, p.x, p.y)));
        }
        CAPTURE(level, worst, previous);
        // Control points of a quadratic approach their curve as h^2: a quarter per level.
        if (level > 3) CHECK(worst < 0.3 * previous);
        previous = worst;
    }
    CHECK(previous < 1e-4);
}

TEST_CASE("dooSabinRefine: bad input, the budget, progress and cancelling", "[subdivision][doosabin]") {
    SECTION("a broken mesh is refused with checkPolygonMesh's message") {
        auto m = test::cubeCage();
        std::swap(m.faceVertices[1], m.faceVertices[3]);
        const auto r = detail::dooSabinRefine(m, levels(1));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("oriented inconsistently"));
    }
    SECTION("an interior vertex of valence 2 (a two-triangle pillow)") {
        PolygonMesh pillow;
        pillow.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
        pillow.addFace({0, 1, 2});
        pillow.addFace({0, 2, 1});
        REQUIRE(checkPolygonMesh(pillow));
        const auto r = detail::dooSabinRefine(pillow, levels(1));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("vertex 0") && Catch::Contains("valence 2"));
    }
    SECTION("levels outside 0..12") {
        CHECK_THAT(detail::dooSabinRefine(test::cubeCage(), levels(13)).errorText(), Catch::Contains("outside 0 to 12"));
        const auto zero = detail::dooSabinRefine(test::cubeCage(), levels(0));
        REQUIRE(zero);
        CHECK(zero->points == test::cubeCage().points);
    }
    SECTION("the memory budget is checked with the exact size before refining") {
        SubdivisionOptions o = levels(10);
        o.memoryBudgetBytes = 100u << 20;
        const auto r = detail::dooSabinRefine(test::cubeCage(), o);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("MiB") && Catch::Contains("over the budget of 100.0 MiB"));
        // The message's counts are those a refinement makes.
        o.levels = 3;
        o.memoryBudgetBytes = 1;
        const auto small = detail::dooSabinRefine(test::cubeCage(), o);
        REQUIRE_FALSE(small);
        const auto made = detail::dooSabinRefine(test::cubeCage(), levels(3));
        REQUIRE(made);
        const auto sizeText = [](const PolygonMesh& m) {
            std::string text = std::to_string(m.vertexCount());
            text += " vertices, ";
            text += std::to_string(m.faceCount());
            return text + " faces)";
        };
        CHECK_THAT(small.errorText(), Catch::Contains(sizeText(*made)));
        const auto grid = detail::dooSabinRefine(test::gridCage(3), o);
        const auto gridMade = detail::dooSabinRefine(test::gridCage(3), levels(3));
        REQUIRE(gridMade);
        CHECK_THAT(grid.errorText(), Catch::Contains(sizeText(*gridMade)));
    }
    SECTION("progress after each level; false cancels") {
        SubdivisionOptions o = levels(3);
        std::vector<int> seen;
        o.progress = [&](int done, int total) {
            CHECK(total == 3);
            seen.push_back(done);
            return done < 2;
        };
        const auto r = detail::dooSabinRefine(test::cubeCage(), o);
        REQUIRE_FALSE(r);
        CHECK(r.errorText() == "cancelled");
        CHECK(seen == std::vector<int>{1, 2});
    }
    SECTION("creases are ignored with a warning") {
        SubdivisionOptions o = levels(1);
        o.creases.push_back({0, 1, 10});
        const auto r = detail::dooSabinRefine(test::cubeCage(), o);
        REQUIRE(r);
        REQUIRE(r.diagnostics().size() == 1);
        CHECK_THAT(r.diagnostics()[0].message, Catch::Contains("ignores the 1 creases"));
    }
}
