// subdivide() on analytic truths (the course notes' weights, flat grids, crease curves, corners),
// its exact counts, and the bad input it refuses.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "SubdivisionCages.h"
#include "SubdivisionMeshes.h"
#include "isolab/geom/Subdivision.h"

using namespace isolab::geom;

namespace {

SubdivisionOptions levels(int n) {
    SubdivisionOptions o;
    o.levels = n;
    return o;
}

}  // namespace

TEST_CASE("catmullClark: the notes' weights 1/64, 6/64, 36/64 on a regular grid", "[subdivision][catmull-clark]") {
    auto grid = test::gridCage(4);
    grid.points[12].z = 1;  // the middle vertex of the 5 x 5 vertices
    const auto r = subdivide(grid, SubdivisionScheme::CatmullClark, levels(1));
    REQUIRE(r);
    CHECK(r->points[12].z == Approx(36.0 / 64).margin(1e-15));
    // Edge point of the edge 12-13: (v0 + v1 + two face points) / 4 = (1 + 0 + 1/4 + 1/4) / 4.
    const auto edgePoint = [&](double x, double y) {
        for (const auto& p : r->points)
            if (std::abs(p.x - x) < 1e-12 && std::abs(p.y - y) < 1e-12) return p.z;
        return -1.0;
    };
    CHECK(edgePoint(2.5, 2) == Approx(6.0 / 16).margin(1e-15));
    // The vertex points next to it: an edge neighbour gets 6/64, a diagonal one 1/64.
    CHECK(r->points[13].z == Approx(6.0 / 64).margin(1e-15));
    CHECK(r->points[18].z == Approx(1.0 / 64).margin(1e-15));
}

TEST_CASE("catmullClark: the notes' valence-n weights at a cube corner, by hand", "[subdivision][catmull-clark]") {
    // n = 3: 1 - 7/4n = 5/12 on the vertex, 3/2n^2 = 1/6 on its three edge neighbours, 1/4n^2 =
    // 1/36 on the three diagonal ones: x = 5/12 + (1 + 1 - 1)/6 + (1 - 1 - 1)/36 = 5/9.
    const auto r = subdivide(test::cubeCage(), SubdivisionScheme::CatmullClark, levels(1));
    REQUIRE(r);
    CHECK(r->points[7].x == Approx(5.0 / 9).margin(1e-15));
    CHECK(r->points[7].y == Approx(5.0 / 9).margin(1e-15));
    CHECK(r->points[0].z == Approx(-5.0 / 9).margin(1e-15));
}

TEST_CASE("subdivide: flat grids stay flat", "[subdivision]") {
    for (const auto& [cage, scheme] : {std::pair{test::gridCage(4), SubdivisionScheme::CatmullClark},
                                       std::pair{test::triangleGrid(4), SubdivisionScheme::Loop}}) {
        const auto r = subdivide(cage, scheme, levels(3));
        REQUIRE(r);
        double worst = 0;
        for (const auto& p : r->points) worst = std::max(worst, std::abs(p.z));
        CHECK(worst == 0.0);
    }
}

TEST_CASE("subdivide: counts follow V + E + F (Catmull-Clark) and V + E, 4F (Loop), as estimated", "[subdivision]") {
    const auto cube = test::cubeCage();
    const auto r1 = subdivide(cube, SubdivisionScheme::CatmullClark, levels(1));
    REQUIRE(r1);
    CHECK(r1->vertexCount() == 8 + 12 + 6);
    CHECK(r1->faceCount() == 24);
    const auto prism = test::pentagonalPrism();  // V 10, E 15, F 7, corners 30
    const auto p1 = subdivide(prism, SubdivisionScheme::CatmullClark, levels(1));
    REQUIRE(p1);
    CHECK(p1->vertexCount() == 10 + 15 + 7);
    CHECK(p1->faceCount() == 30);
    CHECK(p1->allQuads());
    const auto octa = subdivide(test::octahedronCage(), SubdivisionScheme::Loop, levels(1));
    REQUIRE(octa);
    CHECK(octa->vertexCount() == 6 + 12);
    CHECK(octa->faceCount() == 32);
    for (int n = 0; n <= 4; ++n) {
        for (const auto& [cage, scheme] : {std::pair{prism, SubdivisionScheme::CatmullClark}, std::pair{test::triangleGrid(3), SubdivisionScheme::Loop}}) {
            const auto est = estimateSubdivision(cage, scheme, n);
            const auto r = subdivide(cage, scheme, levels(n));
            REQUIRE(est);
            REQUIRE(r);
            CHECK(est->vertices == r->vertexCount());
            CHECK(est->faces == r->faceCount());
            CHECK(est->bytes > r->vertexCount() * sizeof(Point3));
        }
    }
}

TEST_CASE("catmullClark: a sharp crease loop is the cubic B-spline of its vertices", "[subdivision][catmull-clark][crease]") {
    auto o = levels(5);
    o.creases = {{4, 5}, {5, 7}, {7, 6}, {6, 4}};  // the top face's rim, infinitely sharp
    const auto cube = test::cubeCage();
    const auto r = subdivide(cube, SubdivisionScheme::CatmullClark, o);
    REQUIRE(r);
    // The rim's vertices refine by the curve rules alone (1/8, 6/8, 1/8 and 1/2, 1/2), so they
    // stay in the plane z = 1 and the corner goes towards (p6 + 4 p4 + p5) / 6.
    CHECK(r->points[4].z == 1.0);
    const auto limit = limitSurface(cube, SubdivisionScheme::CatmullClark, o);
    REQUIRE(limit);
    const Point3 expected((cube.points[6].x + 4 * cube.points[4].x + cube.points[5].x) / 6, (cube.points[6].y + 4 * cube.points[4].y + cube.points[5].y) / 6, 1);
    CHECK(distance(limit->positions[4], expected) <= 1e-15);
    CHECK(distance(r->points[4], expected) <= 1e-3);
    // All twelve edges sharp: every vertex is a corner and the edges stay straight.
    o.creases = {{0, 2}, {2, 3}, {3, 1}, {1, 0}, {4, 5}, {5, 7}, {7, 6}, {6, 4}, {1, 5}, {4, 0}, {2, 6}, {7, 3}};
    const auto box = subdivide(cube, SubdivisionScheme::CatmullClark, o);
    REQUIRE(box);
    int onEdges = 0;
    for (const auto& p : box->points) {
        const int atFaces = (std::abs(std::abs(p.x) - 1) < 1e-12) + (std::abs(std::abs(p.y) - 1) < 1e-12) + (std::abs(std::abs(p.z) - 1) < 1e-12);
        onEdges += atFaces >= 2;
    }
    CHECK(onEdges == 8 + 12 * 31);  // the corners and the 2^5 - 1 new vertices of each edge
}

TEST_CASE("subdivide: infinitely sharp corners stay where they are", "[subdivision][crease]") {
    auto o = levels(4);
    o.corners = {{0, 10}, {5, 10}};
    for (const auto& [cage, scheme] : {std::pair{test::jiggled(test::cubeCage()), SubdivisionScheme::CatmullClark},
                                       std::pair{test::jiggled(test::octahedronCage()), SubdivisionScheme::Loop}}) {
        const auto r = subdivide(cage, scheme, o);
        REQUIRE(r);
        CHECK(r->points[0] == cage.points[0]);
        CHECK(r->points[5] == cage.points[5]);
        CHECK_FALSE(r->points[1] == cage.points[1]);
    }
}

TEST_CASE("subdivide: bad input is refused with a message", "[subdivision][errors]") {
    const auto cube = test::cubeCage();
    SECTION("non-manifold edge") {
        const auto m = test::threeFacesOnEdge();
        const auto r = subdivide(m, SubdivisionScheme::CatmullClark, levels(1));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("edge 0-1"));
    }
    SECTION("inconsistent orientation") {
        auto m = cube;
        std::swap(m.faceVertices[1], m.faceVertices[3]);
        const auto r = subdivide(m, SubdivisionScheme::CatmullClark, levels(1));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("oriented inconsistently"));
    }
    SECTION("Loop on quads") {
        const auto r = subdivide(cube, SubdivisionScheme::Loop, levels(1));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("needs a triangle mesh") && Catch::Contains("face 0"));
        CHECK_FALSE(estimateSubdivision(cube, SubdivisionScheme::Loop, 1));
        CHECK_FALSE(limitSurface(cube, SubdivisionScheme::Loop, {}));
    }
    SECTION("two triangles back to back (a closed pair, found by fuzz_meshes)") {
        PolygonMesh pair;
        pair.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
        pair.faceVertices = {0, 1, 2, 0, 2, 1};
        pair.faceStarts = {0, 3, 6};
        REQUIRE(checkPolygonMesh(pair));  // a closed 2-manifold, if a flat one
        for (const auto scheme : {SubdivisionScheme::Loop, SubdivisionScheme::Butterfly, SubdivisionScheme::Sqrt3}) {
            const auto r = subdivide(pair, scheme, levels(1));
            CAPTURE(schemeName(scheme));
            REQUIRE_FALSE(r);
            CHECK_THAT(r.errorText(), Catch::Contains("faces 0 and 1") && Catch::Contains("same three vertices"));
        }
        // Catmull-Clark gives each face its own face point: a valid mesh. Doo-Sabin refuses the
        // valence-2 vertices (their vertex faces would have two sides).
        const auto cc = subdivide(pair, SubdivisionScheme::CatmullClark, levels(1));
        REQUIRE(cc);
        CHECK(checkPolygonMesh(*cc));
        CHECK_THAT(subdivide(pair, SubdivisionScheme::DooSabin, levels(1)).errorText(), Catch::Contains("valence 2"));
    }
    SECTION("a crease on an edge that does not exist") {
        auto o = levels(1);
        o.creases = {{0, 7, 2}};
        const auto r = subdivide(cube, SubdivisionScheme::CatmullClark, o);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("edge 0-7 does not exist"));
        o.creases = {{0, 99, 2}};
        CHECK_FALSE(subdivide(cube, SubdivisionScheme::CatmullClark, o));
    }
    SECTION("negative or NaN sharpness, a corner out of range") {
        auto o = levels(1);
        o.creases = {{0, 1, -1}};
        CHECK_THAT(subdivide(cube, SubdivisionScheme::CatmullClark, o).errorText(), Catch::Contains("negative or NaN"));
        o.creases = {{0, 1, std::numeric_limits<double>::quiet_NaN()}};
        CHECK_THAT(subdivide(cube, SubdivisionScheme::CatmullClark, o).errorText(), Catch::Contains("negative or NaN"));
        o.creases.clear();
        o.corners = {{3, -0.5}};
        CHECK_THAT(subdivide(cube, SubdivisionScheme::CatmullClark, o).errorText(), Catch::Contains("corner 0"));
        o.corners = {{8, 1}};
        CHECK_THAT(subdivide(cube, SubdivisionScheme::CatmullClark, o).errorText(), Catch::Contains("out of range"));
    }
    SECTION("levels outside 0..12") {
        CHECK_THAT(subdivide(cube, SubdivisionScheme::CatmullClark, levels(13)).errorText(), Catch::Contains("outside 0..12"));
        CHECK_THAT(subdivide(cube, SubdivisionScheme::CatmullClark, levels(-1)).errorText(), Catch::Contains("outside 0..12"));
        const auto zero = subdivide(cube, SubdivisionScheme::CatmullClark, levels(0));
        REQUIRE(zero);
        CHECK(zero->points == cube.points);
    }
    SECTION("over the memory budget, refused with the estimate") {
        auto o = levels(10);
        o.memoryBudgetBytes = 64u << 20;
        const auto est = estimateSubdivision(cube, SubdivisionScheme::CatmullClark, 10);
        REQUIRE(est);
        CHECK(est->faces == 6u << 20);
        const auto r = subdivide(cube, SubdivisionScheme::CatmullClark, o);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("MiB") && Catch::Contains("over the memory budget of 64.0 MiB") && Catch::Contains("6291456 faces"));
    }
    SECTION("cancelled from the progress callback") {
        auto o = levels(3);
        int calls = 0;
        o.progress = [&](int done, int total) {
            ++calls;
            CHECK(total == 3);
            return done < 2;
        };
        const auto r = subdivide(cube, SubdivisionScheme::CatmullClark, o);
        REQUIRE_FALSE(r);
        CHECK(r.errorText() == "cancelled");
        CHECK(calls == 2);
    }
}

TEST_CASE("schemeFromName: the five names round trip, others are listed", "[subdivision]") {
    for (const auto s : {SubdivisionScheme::CatmullClark, SubdivisionScheme::Loop, SubdivisionScheme::DooSabin, SubdivisionScheme::Butterfly, SubdivisionScheme::Sqrt3}) {
        const auto back = schemeFromName(schemeName(s));
        REQUIRE(back);
        CHECK(*back == s);
    }
    const auto bad = schemeFromName("catmull");
    REQUIRE_FALSE(bad);
    CHECK_THAT(bad.errorText(), Catch::Contains("catmull-clark, loop, doo-sabin, butterfly, sqrt3"));
}
