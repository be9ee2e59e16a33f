#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "TestMeshes.h"
#include "isolab/geom/EdgeSplit.h"
#include "isolab/geom/ManifoldValidator.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/PolygonTriangulation.h"
#include "isolab/geom/Primitives.h"
#include "isolab/geom/TriangleStrips.h"
#include "isolab/geom/VertexCache.h"

using namespace isolab::geom;

namespace {

using Polygons = std::vector<std::vector<std::uint32_t>>;

/// A cube as six quads, counter-clockwise from outside (vertex i + 2j + 4k at (i, j, k)).
Polygons cubeQuads() { return {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}}; }

/// Triangles up to rotation of their corners (winding kept), as a sorted multiset.
std::multiset<std::array<std::uint32_t, 3>> canonical(std::span<const std::array<std::uint32_t, 3>> tris) {
    std::multiset<std::array<std::uint32_t, 3>> out;
    for (auto t : tris) {
        std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
        out.insert(t);
    }
    return out;
}

/// An n × n grid of quads as 2n² triangles, rows in order (the plain index buffer).
TriangleMesh grid(int n) {
    TriangleMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.positions.push_back({float(i), float(j), 0});
    const auto v = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
            m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
        }
    return m;
}

}  // namespace

TEST_CASE("validateManifold: exercise 2.3.2 definitions on good meshes", "[libgeom][manifold]") {
    const auto cube = validateManifold(8, cubeQuads());
    CHECK(cube.manifold());
    CHECK(cube.closed());
    CHECK(validateManifold(test::octahedron()).closed());
    Polygons open = cubeQuads();
    open.pop_back();
    const auto box = validateManifold(8, open);
    CHECK(box.manifold());  // (d): boundary edges are in one polygon
    CHECK_FALSE(box.closed());
    CHECK(box.boundaryEdges == 4);
}

TEST_CASE("validateManifold: each violated definition is reported with its index", "[libgeom][manifold]") {
    SECTION("(b) a vertex of no polygon") {
        const auto r = validateManifold(9, cubeQuads());
        CHECK(r.violates(ManifoldRule::VertexInPolygon));
        CHECK(r.issues.front().vertex == 8);
    }
    SECTION("(d) an edge of three polygons") {
        Polygons p = cubeQuads();
        p.push_back({0, 4, 8});  // a fin on edge (0, 4)
        const auto r = validateManifold(9, p);
        REQUIRE(r.violates(ManifoldRule::EdgeInOneOrTwoPolygons));
        const auto& issue = *std::find_if(r.issues.begin(), r.issues.end(),
                                          [](const auto& i) { return i.rule == ManifoldRule::EdgeInOneOrTwoPolygons; });
        CHECK(issue.face == 6);
        CHECK_THAT(issue.message, Catch::Contains("edge (0, 4)"));
    }
    SECTION("(e)/(f) polygons with fewer than three vertices or edges") {
        const auto r = validateManifold(8, Polygons{{0, 1, 2}, {3, 4}, {5, 6, 5}});
        CHECK(r.violates(ManifoldRule::PolygonHasThreeVertices));
        CHECK(r.issues[0].face == 1);
        CHECK(r.issues[1].face == 2);
    }
    SECTION("(c) an edge from a vertex to itself") {
        const auto r = validateManifold(4, Polygons{{0, 1, 1, 2}});
        CHECK(r.violates(ManifoldRule::EdgeHasTwoEndPoints));
    }
    SECTION("an out-of-range index is an edge without two end points") {
        // (a) follows from (e) and (f) for valid polygons: each used vertex has two edges in its polygon.
        const auto r = validateManifold(3, Polygons{{0, 1, 7}});
        CHECK(r.violates(ManifoldRule::EdgeHasTwoEndPoints));
        CHECK(r.issues.front().face == 0);
    }
    SECTION("(g) two fans at one vertex: the definitions (a)-(f) alone miss it") {
        // Two tetrahedra sharing only vertex 0 satisfy (a)–(f) but are not a manifold there.
        Polygons p = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
        const auto r = validateManifold(7, p);
        REQUIRE(r.issueCount == 1);
        CHECK(r.issues.front().rule == ManifoldRule::VertexFanIsDisc);
        CHECK(r.issues.front().vertex == 0);
    }
    SECTION("(h) inconsistent orientation") {
        Polygons p = cubeQuads();
        std::reverse(p[2].begin(), p[2].end());
        const auto r = validateManifold(8, p);
        CHECK(r.violates(ManifoldRule::ConsistentOrientation));
        CHECK_FALSE(r.summary().empty());
    }
}

TEST_CASE("splitEdge: exercise 2.3.3, the structure stays valid", "[libgeom][manifold]") {
    Mesh mesh = toOpenMesh(icosphere({.radius = 1, .level = 1}));
    const auto material = ensureMaterialProperty(mesh);
    for (const auto f : mesh.faces()) mesh.property(material, f) = f.idx() % 3;
    REQUIRE(validateManifold(mesh).closed());
    const auto v0 = mesh.n_vertices(), e0 = mesh.n_edges(), f0 = mesh.n_faces();
    const auto e = mesh.edge_handle(7);
    const auto a = mesh.point(mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)));
    const auto b = mesh.point(mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)));
    std::multiset<int> materialsBefore;
    for (int s = 0; s < 2; ++s) materialsBefore.insert(mesh.property(material, mesh.face_handle(mesh.halfedge_handle(e, s))));
    const auto v = splitEdge(mesh, e);
    CHECK(mesh.n_vertices() == v0 + 1);
    CHECK(mesh.n_edges() == e0 + 3);
    CHECK(mesh.n_faces() == f0 + 2);
    CHECK((mesh.point(v) - (a + b) * 0.5).norm() < 1e-12);
    CHECK(mesh.valence(v) == 4);
    const auto report = validateManifold(mesh);
    CHECK(report.closed());
    CAPTURE(report.summary());
    std::multiset<int> materialsAfter;
    for (const auto f : mesh.vf_range(v)) materialsAfter.insert(mesh.property(material, f));
    CHECK(materialsAfter.size() == 4);
    for (const int m : materialsBefore) CHECK(materialsAfter.count(m) >= 1);
    // Splitting many more edges keeps it a closed manifold of genus 0.
    for (int i = 0; i < 50; ++i) splitEdge(mesh, mesh.edge_handle((i * 37) % static_cast<int>(mesh.n_edges())));
    CHECK(validateManifold(mesh).closed());
    CHECK(analyseTopology(fromOpenMesh(mesh)).eulerCharacteristic == 2);
    // A boundary edge: one triangle is split.
    Mesh open = toOpenMesh(disc({.segments = 6}));
    Mesh::EdgeHandle boundary;
    for (const auto ed : open.edges())
        if (open.is_boundary(ed)) boundary = ed;
    const auto fb = open.n_faces(), eb = open.n_edges();
    splitEdge(open, boundary);
    CHECK(open.n_faces() == fb + 1);
    CHECK(open.n_edges() == eb + 2);
    CHECK(validateManifold(open).manifold());
}

TEST_CASE("triangulate: the three methods of Figure 16 on a polygon mesh", "[libgeom][manifold]") {
    PolyMesh poly;
    std::vector<PolyMesh::VertexHandle> vh;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) vh.push_back(poly.add_vertex(PolyMesh::Point(i, j, k)));
    for (const auto& q : cubeQuads()) poly.add_face({vh[q[0]], vh[q[1]], vh[q[2]], vh[q[3]]});
    // An extra hexagon far away (n = 6).
    std::vector<PolyMesh::VertexHandle> hex;
    for (int i = 0; i < 6; ++i)
        hex.push_back(poly.add_vertex(PolyMesh::Point(10 + std::cos(i * kPi / 3), std::sin(i * kPi / 3), 0)));
    poly.add_face(hex);
    const auto method = GENERATE(PolygonSplit::CentreVertex, PolygonSplit::Fan, PolygonSplit::Strip);
    CAPTURE(static_cast<int>(method));
    const Mesh tri = triangulate(poly, method);
    const bool centre = method == PolygonSplit::CentreVertex;
    CHECK(tri.n_faces() == (centre ? 6u * 4 + 6 : 6u * 2 + 4));
    CHECK(tri.n_vertices() == (centre ? 14u + 7 : 14u));
    const TriangleMesh flat = fromOpenMesh(tri, false);
    CHECK(validateManifold(flat).manifold());
    CHECK(validateManifold(flat).boundaryEdges == 6);  // only the hexagon's rim
    // The cube's triangles (vertices 0–7 and, for (a), the six face centres 14–19) enclose it
    // outward; the hexagon keeps its area.
    TriangleMesh cube = flat;
    std::erase_if(cube.triangles, [](const auto& t) {
        return std::any_of(t.begin(), t.end(), [](std::uint32_t v) { return (v >= 8 && v < 14) || v == 20; });
    });
    CHECK(cube.triangleCount() == (centre ? 24u : 12u));
    CHECK(enclosedVolumeMm3(cube) == Approx(1));
    CHECK(surfaceAreaMm2(flat) == Approx(6 + 6 * 0.5 * std::sin(kPi / 3)));
}

TEST_CASE("triangle strips and cache ordering keep the triangle set", "[libgeom][cache]") {
    for (const TriangleMesh& m : {grid(30), torus({.majorSegments = 40, .minorSegments = 17}), icosphere({.level = 3}),
                                  test::octahedron()}) {
        const auto strips = buildTriangleStrips(m.triangles);
        const auto fromStrips = trianglesFromStrips(strips);
        CHECK(canonical(fromStrips) == canonical(m.triangles));
        CHECK(stripIndexCount(strips) < 3 * m.triangleCount());
        const auto ordered = optimiseVertexCache(m.triangles, m.vertexCount());
        CHECK(canonical(ordered) == canonical(m.triangles));
    }
    const TriangleMesh g = grid(100);
    const auto strips = buildTriangleStrips(g.triangles);
    // A regular grid strips well: few strips, about one index per triangle.
    CHECK(static_cast<double>(stripIndexCount(strips)) / static_cast<double>(g.triangleCount()) < 1.1);
}

TEST_CASE("verticesPerTriangle: a 20-entry FIFO on a regular grid", "[libgeom][cache]") {
    // By hand: triangles (0,1,2), (0,2,3) with a 3-entry cache send 4 vertices for 2 triangles.
    const std::vector<std::array<std::uint32_t, 3>> two = {{0, 1, 2}, {0, 2, 3}};
    CHECK(verticesPerTriangle(two, 4, 3) == 2.0);
    // FIFO, not LRU: a hit does not refresh the entry. Cache of 3: 0 1 2 | 0 (hit) 3 (evicts 0) | 0 (miss).
    const std::vector<std::array<std::uint32_t, 3>> fifo = {{0, 1, 2}, {0, 3, 4}, {0, 1, 2}};
    CHECK(verticesPerTriangle(fifo, 5, 3) == Approx(8.0 / 3));
    const TriangleMesh g = grid(200);
    // Unindexed: 3 per triangle. Row order: each row of 2n triangles re-sends its lower row (the
    // cache holds 20 < n vertices), about (2(n+1))/(2n) ≈ 1.
    std::vector<std::array<std::uint32_t, 3>> unindexed;
    for (std::uint32_t t = 0; t < g.triangleCount(); ++t) unindexed.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    CHECK(verticesPerTriangle(unindexed, 3 * g.triangleCount()) == 3.0);
    const double plain = verticesPerTriangle(g.triangles, g.vertexCount());
    CHECK(plain == Approx(1.0).epsilon(0.02));
    const double stripped = verticesPerTriangle(buildTriangleStrips(g.triangles), g.vertexCount());
    const double ordered = verticesPerTriangle(optimiseVertexCache(g.triangles, g.vertexCount()), g.vertexCount());
    CAPTURE(plain, stripped, ordered);
    CHECK(stripped <= 1.05);
    CHECK(ordered <= 0.75);
    CHECK(ordered >= 0.5);  // V/F = 1/2 is the bound for any order
}

TEST_CASE("readMesh/writeMesh: OFF round trip and polygons", "[libgeom][io]") {
    test::TempFolder folder;
    const TriangleMesh m = torus({.majorSegments = 12, .minorSegments = 7});
    const auto path = folder.path() / "torus.off";
    REQUIRE(writeMesh(m, path));
    const auto back = readMesh(path);
    REQUIRE(back);
    CHECK(back->positions == m.positions);
    CHECK(back->triangles == m.triangles);
    test::writeFileBytes(folder.path() / "quad.off", "OFF\n# a comment\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    const auto quad = readMesh(folder.path() / "quad.off");
    REQUIRE(quad);
    CHECK(quad->triangleCount() == 2);
    CHECK(surfaceAreaMm2(*quad) == Approx(1));
    test::writeFileBytes(folder.path() / "bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 9\n");
    const auto bad = readMesh(folder.path() / "bad.off");
    REQUIRE_FALSE(bad);
    CHECK_THAT(bad.errorText(), Catch::Contains("bad.off") && Catch::Contains("line 6") && Catch::Contains("out of range"));
}
