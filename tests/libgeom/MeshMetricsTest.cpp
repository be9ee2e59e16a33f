#include <catch2/catch.hpp>

#include <cmath>

#include "TestMeshes.h"
#include "isolab/geom/MeshMetrics.h"

using namespace isolab::geom;
using namespace isolab::geom::test;

TEST_CASE("analyseTopology: octahedron is closed, watertight, Euler 2", "[libgeom][metrics]") {
    const TriangleMesh mesh = octahedron(2.0, {100, -200, 50});
    const MeshTopology t = analyseTopology(mesh);
    CHECK(t.edges == 12);
    CHECK(t.boundaryEdges == 0);
    CHECK(t.nonManifoldEdges == 0);
    CHECK(t.misorientedEdges == 0);
    CHECK(t.degenerateTriangles == 0);
    CHECK(t.nonManifoldVertices == 0);
    CHECK(t.components == 1);
    CHECK(t.isolatedVertices == 0);
    CHECK(t.eulerCharacteristic == 2);
    CHECK(t.watertight());
    CHECK(t.manifold());
}

TEST_CASE("surfaceAreaMm2, enclosedVolumeMm3, enclosedCentroidMm: octahedron off the origin is exact", "[libgeom][metrics]") {
    const double r = 2.0;
    const Vec3d offset{100, -200, 50};
    const TriangleMesh mesh = octahedron(r, offset);
    CHECK(surfaceAreaMm2(mesh) == Approx(4 * std::sqrt(3.0) * r * r).epsilon(1e-12));
    CHECK(enclosedVolumeMm3(mesh) == Approx(4.0 / 3.0 * r * r * r).epsilon(1e-12));
    const Vec3d c = enclosedCentroidMm(mesh);
    CHECK(c.x == Approx(offset.x).margin(1e-9));
    CHECK(c.y == Approx(offset.y).margin(1e-9));
    CHECK(c.z == Approx(offset.z).margin(1e-9));
}

TEST_CASE("analyseTopology and metrics: box is watertight with exact area, volume, centroid, bounds", "[libgeom][metrics]") {
    const TriangleMesh mesh = box({10, 20, 30}, {12, 23, 34});
    const MeshTopology t = analyseTopology(mesh);
    CHECK(t.edges == 18);
    CHECK(t.watertight());
    CHECK(t.manifold());
    CHECK(t.components == 1);
    CHECK(t.eulerCharacteristic == 2);
    CHECK(surfaceAreaMm2(mesh) == Approx(2 * (2 * 3 + 2 * 4 + 3 * 4)).epsilon(1e-12));
    CHECK(enclosedVolumeMm3(mesh) == Approx(24).epsilon(1e-12));
    const Vec3d c = enclosedCentroidMm(mesh);
    CHECK(c.x == Approx(11).epsilon(1e-12));
    CHECK(c.y == Approx(21.5).epsilon(1e-12));
    CHECK(c.z == Approx(32).epsilon(1e-12));
    const Bounds b = bounds(mesh);
    REQUIRE_FALSE(b.empty);
    CHECK(b.min == Vec3d{10, 20, 30});
    CHECK(b.max == Vec3d{12, 23, 34});
}

TEST_CASE("enclosedVolumeMm3: inward winding gives a negative volume", "[libgeom][metrics]") {
    TriangleMesh mesh = box({0, 0, 0}, {1, 2, 3});
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    CHECK(enclosedVolumeMm3(mesh) == Approx(-6).epsilon(1e-12));
    CHECK(analyseTopology(mesh).watertight());  // consistently (if inward) oriented
}

TEST_CASE("analyseTopology: tetrahedron with one face flipped has three misoriented edges", "[libgeom][metrics]") {
    TriangleMesh mesh = tetrahedron();
    REQUIRE(analyseTopology(mesh).watertight());
    CHECK(enclosedVolumeMm3(mesh) == Approx(1.0 / 6.0));
    std::swap(mesh.triangles[3][1], mesh.triangles[3][2]);
    const MeshTopology t = analyseTopology(mesh);
    CHECK(t.misorientedEdges == 3);
    CHECK(t.boundaryEdges == 0);
    CHECK(t.nonManifoldEdges == 0);
    CHECK_FALSE(t.watertight());
    CHECK(t.manifold());
    CHECK(t.eulerCharacteristic == 2);
}

TEST_CASE("analyseTopology: box without its top has four boundary edges and is a disc", "[libgeom][metrics]") {
    TriangleMesh mesh = box({0, 0, 0}, {1, 1, 1});
    mesh.triangles.resize(10);  // drop the two +z triangles
    const MeshTopology t = analyseTopology(mesh);
    CHECK(t.boundaryEdges == 4);
    CHECK(t.edges == 17);
    CHECK(t.nonManifoldEdges == 0);
    CHECK(t.misorientedEdges == 0);
    CHECK(t.nonManifoldVertices == 0);
    CHECK(t.eulerCharacteristic == 1);
    CHECK_FALSE(t.watertight());
    CHECK(t.manifold());
}

TEST_CASE("analyseTopology: three triangles on one edge make a non-manifold edge", "[libgeom][metrics]") {
    const TriangleMesh mesh = threeTrianglesOnOneEdge();
    const MeshTopology t = analyseTopology(mesh);
    CHECK(t.edges == 7);
    CHECK(t.nonManifoldEdges == 1);
    CHECK(t.boundaryEdges == 6);
    CHECK(t.misorientedEdges == 0);  // counted only for edges with exactly two uses
    CHECK(t.nonManifoldVertices == 0);  // the fans around 0 and 1 are connected through the edge
    CHECK_FALSE(t.manifold());
    CHECK_FALSE(t.watertight());
}

TEST_CASE("analyseTopology: two cones touching at their apex make one non-manifold vertex", "[libgeom][metrics]") {
    TriangleMesh mesh;
    const auto apex = addVertex(mesh, {0, 0, 0});
    appendCone(mesh, apex, {0, 0, 1}, 1.0, 12, false);
    appendCone(mesh, apex, {0, 0, -1}, 1.0, 12, true);
    const MeshTopology t = analyseTopology(mesh);
    CHECK(t.nonManifoldVertices == 1);
    CHECK(t.nonManifoldEdges == 0);
    CHECK(t.boundaryEdges == 0);
    CHECK(t.misorientedEdges == 0);
    CHECK(t.components == 1);
    CHECK(t.watertight());  // every edge is fine; the defect is at the vertex
    CHECK_FALSE(t.manifold());
    // Two spheres glued at a point: V - E + F = 2 + 2 - 1.
    CHECK(t.eulerCharacteristic == 3);
    const double coneVolume = kPi * 1.0 * 1.0 * 1.0 / 3.0;
    const double polygonFactor = 12 * std::sin(2 * kPi / 12) / (2 * kPi);  // inscribed 12-gon base
    CHECK(enclosedVolumeMm3(mesh) == Approx(2 * coneVolume * polygonFactor).epsilon(1e-6));  // float vertices
}

TEST_CASE("analyseTopology: two disjoint boxes are two components", "[libgeom][metrics]") {
    TriangleMesh mesh;
    appendBox(mesh, {0, 0, 0}, {1, 1, 1});
    appendBox(mesh, {5, 0, 0}, {7, 1, 1});
    addVertex(mesh, {100, 100, 100});  // isolated
    const MeshTopology t = analyseTopology(mesh);
    CHECK(t.components == 2);
    CHECK(t.isolatedVertices == 1);
    CHECK(t.eulerCharacteristic == 4);
    CHECK(t.watertight());
    CHECK(enclosedVolumeMm3(mesh) == Approx(3).epsilon(1e-12));
    const Vec3d c = enclosedCentroidMm(mesh);
    CHECK(c.x == Approx((0.5 * 1 + 6 * 2) / 3).epsilon(1e-12));
    CHECK(bounds(mesh).max == Vec3d{100, 100, 100});
}

TEST_CASE("analyseTopology: repeated-index and zero-area triangles are degenerate", "[libgeom][metrics]") {
    TriangleMesh mesh;
    addVertex(mesh, {0, 0, 0});
    addVertex(mesh, {1, 0, 0});
    addVertex(mesh, {2, 0, 0});  // collinear with the first two
    addVertex(mesh, {0, 1, 0});
    mesh.triangles = {{0, 1, 3}, {0, 1, 2}, {3, 3, 1}};
    const MeshTopology t = analyseTopology(mesh);
    CHECK(t.degenerateTriangles == 2);
    CHECK_FALSE(t.watertight());
    CHECK(surfaceAreaMm2(mesh) == Approx(0.5));

    TriangleMesh outOfRange;
    addVertex(outOfRange, {0, 0, 0});
    outOfRange.triangles = {{0, 1, 2}};
    CHECK(analyseTopology(outOfRange).degenerateTriangles == 1);  // counted, never read out of bounds
    CHECK(surfaceAreaMm2(outOfRange) == 0);
}

TEST_CASE("surfaceAreaMm2 and enclosedVolumeMm3: UV sphere converges to 4πr² and 4/3πr³", "[libgeom][metrics]") {
    const double r = 25.0;
    const Vec3d centre{-120, 80, 300};
    const double area = 4 * kPi * r * r, volume = 4.0 / 3.0 * kPi * r * r * r;
    double previousAreaError = 1, previousVolumeError = 1;
    for (int n : {8, 16, 32, 64, 128}) {
        CAPTURE(n);
        const TriangleMesh mesh = uvSphere(r, n, 2 * n, centre);
        const MeshTopology t = analyseTopology(mesh);
        CHECK(t.watertight());
        CHECK(t.manifold());
        CHECK(t.eulerCharacteristic == 2);
        const double areaError = std::abs(surfaceAreaMm2(mesh) - area) / area;
        const double volumeError = std::abs(enclosedVolumeMm3(mesh) - volume) / volume;
        CHECK(surfaceAreaMm2(mesh) < area);  // inscribed polyhedron
        CHECK(areaError < previousAreaError / 3);  // second order: about /4 per halving
        CHECK(volumeError < previousVolumeError / 3);
        previousAreaError = areaError;
        previousVolumeError = volumeError;
        const Vec3d c = enclosedCentroidMm(mesh);
        CHECK(norm(c - centre) < 1e-3);
    }
    CHECK(previousAreaError < 2e-4);
    CHECK(previousVolumeError < 3e-4);
}

TEST_CASE("bounds: empty mesh has empty bounds", "[libgeom][metrics]") {
    const TriangleMesh mesh;
    CHECK(bounds(mesh).empty);
    CHECK(analyseTopology(mesh).edges == 0);
    CHECK(enclosedVolumeMm3(mesh) == 0);
}

TEST_CASE("analyseTopology: a two-million-triangle sphere is analysed quickly", "[libgeom][metrics][.slow]") {
    const TriangleMesh mesh = uvSphere(50, 1000, 1000);
    INFO("triangles: " << mesh.triangles.size());
    const MeshTopology t = analyseTopology(mesh);
    CHECK(t.watertight());
    CHECK(t.manifold());
    CHECK(t.eulerCharacteristic == 2);
    CHECK(enclosedVolumeMm3(mesh) == Approx(4.0 / 3.0 * kPi * 50 * 50 * 50).epsilon(1e-4));
}
