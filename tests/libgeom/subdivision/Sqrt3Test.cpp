// sqrt(3) subdivision (Kobbelt 2000): against CGAL's Sqrt3_subdivision (closed meshes and its
// every-second-step boundary trisection), the vertex rule, the triadic split of two steps on a
// flat regular lattice, and the input checks.

#include <catch2/catch.hpp>

#include <cmath>

#include <CGAL/subdivision_method_3.h>

#include "../../../libgeom/src/subdivision/Schemes.h"
#include "SchemeTestMeshes.h"
#include "SubdivisionMeshes.h"

using namespace isolab::geom;
using test::levels;

namespace {

double bump(double x, double y) { return 0.4 * std::sin(0.8 * x + 0.3) * std::cos(0.6 * y) + 0.03 * x * x; }

}  // namespace

TEST_CASE("sqrt3Refine: matches CGAL's Sqrt3_subdivision, boundaries included", "[subdivision][sqrt3][cgal]") {
    const int which = GENERATE(0, 1, 2, 3, 4);
    const int steps = GENERATE(1, 2, 3, 4);
    CAPTURE(which, steps);
    const PolygonMesh cage = which == 0   ? test::octahedronCage()
                             : which == 1 ? test::icosahedronCage()
                             : which == 2 ? test::heightTriangleGridCage(3, bump)
                             : which == 3 ? test::regularTriangleGridCage(3, bump)
                                          : [] {  // a lone triangle: three boundary edges on one face
                                                PolygonMesh m;
                                                m.points = {{0, 0, 0}, {2, 0, 0.3}, {0.5, 1.7, -0.2}};
                                                m.addFace({0, 1, 2});
                                                return m;
                                            }();
    const auto ours = detail::sqrt3Refine(cage, levels(steps));
    REQUIRE(ours);
    auto peer = test::toCgal(cage);
    CGAL::Subdivision_method_3::Sqrt3_subdivision(peer, CGAL::parameters::number_of_iterations(steps));
    const auto theirs = test::fromCgal(peer);
    test::checkSameMesh(*ours, theirs);
    const auto topo = checkPolygonMesh(*ours);
    REQUIRE(topo);
    CHECK(ours->allTriangles());
}

TEST_CASE("sqrt3Refine: one step triples the faces, centroids and the vertex rule alpha_n = (4 - 2 cos(2 pi / n)) / 9", "[subdivision][sqrt3]") {
    const auto cage = test::icosahedronCage();
    const auto r = detail::sqrt3Refine(cage, levels(1));
    REQUIRE(r);
    CHECK(r->faceCount() == 3 * cage.faceCount());
    CHECK(r->vertexCount() == cage.vertexCount() + cage.faceCount());
    const double alpha = (4 - 2 * std::cos(2 * M_PI / 5)) / 9;
    // Vertex 0 of the icosahedron has five neighbours: 1, 5, 7, 10, 11.
    Vector3 ring;
    for (int v : {1, 5, 7, 10, 11}) ring += cage.points[static_cast<std::size_t>(v)].fromOrigin();
    const Point3 expected = Point3::origin() + cage.points[0].fromOrigin() * (1 - alpha) + ring * (alpha / 5);
    CHECK(distance(r->points[0], expected) < 1e-14);
    for (std::size_t f = 0; f < cage.faceCount(); ++f) {
        const auto face = cage.face(f);
        const Vector3 centroid = (cage.points[face[0]].fromOrigin() + cage.points[face[1]].fromOrigin() + cage.points[face[2]].fromOrigin()) / 3;
        CHECK(distance(r->points[cage.vertexCount() + f], Point3::origin() + centroid) < 1e-14);
    }
    // Every old edge was flipped: no two old vertices are joined any more.
    for (std::size_t f = 0; f < r->faceCount(); ++f) {
        int old = 0;
        for (std::uint32_t v : r->face(f)) old += v < cage.vertexCount();
        CHECK(old == 1);
    }
}

TEST_CASE("sqrt3Refine: two steps on a flat regular lattice are the triadic split", "[subdivision][sqrt3]") {
    const int n = 6;
    const auto cage = test::regularTriangleGridCage(n, [](double, double) { return 0.0; });
    const auto r = detail::sqrt3Refine(cage, levels(2));
    REQUIRE(r);
    CHECK(r->faceCount() == 9 * cage.faceCount());
    const auto topo = checkPolygonMesh(*r);
    REQUIRE(topo);
    const auto before = checkPolygonMesh(cage);
    REQUIRE(before);
    CHECK(topo->boundaryEdges == 3 * before->boundaryEdges);  // the boundary edges are trisected
    // Lattice coordinates (i, j) of the cage: x = i + j / 2, y = j sqrt(3) / 2. Inside, where the
    // boundary rules do not reach, the new vertices are the triadic lattice: i, j in thirds.
    std::size_t inside = 0;
    for (const Point3& p : r->points) {
        CHECK(std::abs(p.z) < 1e-15);
        const double j = p.y / 0.8660254037844386;
        const double i = p.x - j / 2;
        if (i < 1.5 || j < 1.5 || i + j > 2 * n - 1.5 || i > n - 1.5 || j > n - 1.5) continue;
        ++inside;
        CHECK(std::abs(3 * i - std::round(3 * i)) < 1e-12);
        CHECK(std::abs(3 * j - std::round(3 * j)) < 1e-12);
    }
    CHECK(inside > 50);
}

TEST_CASE("sqrt3Refine: a flat mesh stays flat, a closed one closed", "[subdivision][sqrt3]") {
    const auto flat = detail::sqrt3Refine(test::heightTriangleGridCage(4, [](double, double) { return 2.5; }), levels(3));
    REQUIRE(flat);
    for (const Point3& p : flat->points) CHECK(std::abs(p.z - 2.5) < 1e-14);
    const auto closed = detail::sqrt3Refine(test::octahedronCage(), levels(4));
    REQUIRE(closed);
    const auto topo = checkPolygonMesh(*closed);
    REQUIRE(topo);
    CHECK(topo->closed());
    CHECK(closed->faceCount() == 8 * 81);
    CHECK(closed->vertexCount() - topo->edges + closed->faceCount() == 2);
}

TEST_CASE("sqrt3Refine: non-triangles, the budget and cancelling", "[subdivision][sqrt3]") {
    const auto quads = detail::sqrt3Refine(test::cubeCage(), levels(1));
    REQUIRE_FALSE(quads);
    CHECK(quads.errorText() == "sqrt3 subdivision needs a triangle mesh; face 0 has 4 vertices");
    SubdivisionOptions o = levels(12);
    o.memoryBudgetBytes = 256u << 20;
    const auto big = detail::sqrt3Refine(test::icosahedronCage(), o);
    REQUIRE_FALSE(big);
    CHECK_THAT(big.errorText(), Catch::Contains("over the budget of 256.0 MiB") && Catch::Contains(std::to_string(20 * 531441) + " faces"));
    o.levels = 2;
    o.progress = [](int done, int) { return done < 1; };
    CHECK(detail::sqrt3Refine(test::icosahedronCage(), o).errorText() == "cancelled");
}
