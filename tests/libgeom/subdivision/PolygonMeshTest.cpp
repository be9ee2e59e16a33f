#include <catch2/catch.hpp>

#include <limits>

#include "SubdivisionMeshes.h"
#include "isolab/geom/PolygonMesh.h"

using namespace isolab::geom;

TEST_CASE("checkPolygonMesh: cages of known topology (Euler characteristic)", "[subdivision][polygonmesh]") {
    const auto cube = checkPolygonMesh(test::cubeCage());
    REQUIRE(cube);
    CHECK(cube->edges == 12);
    CHECK(cube->closed());
    const auto octa = checkPolygonMesh(test::octahedronCage());
    REQUIRE(octa);
    CHECK(octa->edges == 12);
    const auto grid = checkPolygonMesh(test::gridCage(3));
    REQUIRE(grid);
    CHECK(grid->edges == 24);  // V - E + F = 16 - 24 + 9 = 1, a disc
    CHECK(grid->boundaryEdges == 12);
}

TEST_CASE("checkPolygonMesh: each defect is named", "[subdivision][polygonmesh]") {
    SECTION("index out of range") {
        auto m = test::cubeCage();
        m.faceVertices[5] = 8;
        const auto r = checkPolygonMesh(m);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.diagnostics()[0].text(), Catch::Contains("face 1") && Catch::Contains("out of range"));
    }
    SECTION("flipped face") {
        auto m = test::cubeCage();
        std::swap(m.faceVertices[1], m.faceVertices[3]);
        const auto r = checkPolygonMesh(m);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.diagnostics()[0].text(), Catch::Contains("oriented inconsistently"));
    }
    SECTION("three faces on one edge") {
        auto m = test::gridCage(1);
        m.points.emplace_back(0.5, 0.5, 1);
        m.points.emplace_back(0.5, -0.5, 1);
        m.addFace({1, 0, 4});
        m.addFace({0, 1, 5});
        const auto r = checkPolygonMesh(m);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.diagnostics()[0].text(), Catch::Contains("edge 0-1"));
    }
    SECTION("two fans at one vertex (bow tie)") {
        PolygonMesh m;
        m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
        m.addFace({0, 1, 2});
        m.addFace({0, 3, 4});
        const auto r = checkPolygonMesh(m);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.diagnostics()[0].text(), Catch::Contains("vertex 0") && Catch::Contains("2 separate fans"));
    }
    SECTION("degenerate face and NaN") {
        PolygonMesh m;
        m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
        m.addFace({0, 1});
        CHECK_THAT(checkPolygonMesh(m).diagnostics()[0].text(), Catch::Contains("at least 3"));
        PolygonMesh n;
        n.points = {{0, 0, 0}, {1, std::numeric_limits<double>::quiet_NaN(), 0}, {1, 1, 0}};
        n.addFace({0, 1, 2});
        CHECK_THAT(checkPolygonMesh(n).diagnostics()[0].text(), Catch::Contains("vertex 1"));
    }
}

TEST_CASE("PolygonMesh: round trip through OpenMesh's PolyMesh and triangulation", "[subdivision][polygonmesh]") {
    const auto cube = test::cubeCage();
    const auto poly = toPolyMesh(cube);
    REQUIRE(poly);
    CHECK(poly->n_faces() == 6);
    CHECK(poly->n_edges() == 12);
    const PolygonMesh back = fromPolyMesh(*poly);
    CHECK(back.points == cube.points);
    CHECK(back.faceVertices == cube.faceVertices);
    const TriangleMesh tris = triangulatePolygonMesh(cube);
    CHECK(tris.triangleCount() == 12);
    // Vertex normals of the cube's corners point along the diagonals.
    for (std::size_t v = 0; v < 8; ++v) {
        const auto& n = tris.normals[v];
        CHECK(n[0] * cube.points[v].x > 0);
        CHECK(n[1] * cube.points[v].y > 0);
        CHECK(n[2] * cube.points[v].z > 0);
    }
    const PolygonMesh again = polygonMeshFromTriangles(tris);
    CHECK(checkPolygonMesh(again));
    CHECK(again.allTriangles());
}
