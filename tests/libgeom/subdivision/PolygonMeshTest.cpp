#include <catch2/catch.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include <limits>

#include "SubdivisionMeshes.h"
#include "isolab/geom/MeshIO.h"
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
        const auto m = test::threeFacesOnEdge();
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

TEST_CASE("joinCoplanarTriangles: a triangulated cube gets its six quads back, an octahedron stays", "[subdivision][polygonmesh]") {
    const PolygonMesh cube = test::cubeCage();
    const PolygonMesh triangles = polygonMeshFromTriangles(triangulatePolygonMesh(cube));
    REQUIRE(triangles.faceCount() == 12);
    const PolygonMesh joined = joinCoplanarTriangles(triangles);
    REQUIRE(joined.faceCount() == 6);
    CHECK(joined.allQuads());
    REQUIRE(checkPolygonMesh(joined));
    // Each quad has the corners of one of the cube's faces, wound the same way (outward).
    for (std::size_t f = 0; f < joined.faceCount(); ++f) {
        std::vector<std::uint32_t> corners(joined.face(f).begin(), joined.face(f).end());
        bool found = false;
        for (std::size_t g = 0; g < cube.faceCount() && !found; ++g) {
            const auto original = cube.face(g);
            for (std::size_t r = 0; r < 4 && !found; ++r) {
                bool same = true;
                for (std::size_t i = 0; i < 4; ++i) same = same && corners[i] == original[(i + r) % 4];
                found = same;
            }
        }
        CHECK(found);
    }
    const PolygonMesh octa = test::octahedronCage();
    CHECK(joinCoplanarTriangles(octa).faceCount() == 8);
}

TEST_CASE("writePolygonMesh and readPolygonMesh keep quads (OpenMesh's reader agrees)", "[subdivision][polygonmesh][io]") {
    const auto dir = std::filesystem::temp_directory_path() / ("isolab-polymesh-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    PolygonMesh mixed = test::gridCage(2);
    mixed.points.emplace_back(1, 3, 0.5);
    mixed.addFace({6, 7, 9});  // a triangle on the top edge from (0, 2) to (1, 2), wound as its neighbour
    REQUIRE(checkPolygonMesh(mixed));
    for (const char* ext : {".obj", ".off", ".ply"}) {
        CAPTURE(ext);
        const auto path = dir / (std::string("mixed") + ext);
        REQUIRE(writePolygonMesh(mixed, path));
        const auto back = readPolygonMesh(path);
        REQUIRE(back);
        CHECK(back->faceStarts == mixed.faceStarts);
        CHECK(back->faceVertices == mixed.faceVertices);
        REQUIRE(back->points.size() == mixed.points.size());
        for (std::size_t i = 0; i < mixed.points.size(); ++i) CHECK(distance(back->points[i], mixed.points[i]) < 1e-6);
        // The second reader: OpenMesh's own, into its polygon mesh.
        PolyMesh peer;
        REQUIRE(OpenMesh::IO::read_mesh(peer, path.string()));
        CHECK(peer.n_faces() == mixed.faceCount());
        CHECK(peer.n_vertices() == mixed.vertexCount());
        std::size_t quads = 0;
        for (const auto f : peer.faces()) quads += peer.valence(f) == 4 ? 1 : 0;
        CHECK(quads == 4);
    }
    std::filesystem::remove_all(dir);
}
