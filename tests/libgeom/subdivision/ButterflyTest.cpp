// The modified butterfly (Zorin, Schröder, Sweldens 1996): interpolation, the regular stencil's
// cubic precision, the four-point boundary, the extraordinary rules for valences 3, 4 and 5 (the
// rings found from the geometry, not from our connectivity), flatness and the input checks.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "../../../libgeom/src/subdivision/Schemes.h"
#include "SchemeTestMeshes.h"
#include "SubdivisionMeshes.h"

using namespace isolab::geom;
using test::levels;

namespace {

double cubic(double x, double y) { return 0.05 * x * x * x - 0.1 * x * x * y + 0.07 * y * y * y + 0.3 * x * y - y + 2; }

/// The vertex of @p mesh nearest to @p q.
const Point3& nearest(const PolygonMesh& mesh, const Point3& q) {
    return *std::min_element(mesh.points.begin(), mesh.points.end(),
                             [&](const Point3& a, const Point3& b) { return distance(a, q) < distance(b, q); });
}

/// The vertex of @p mesh nearest to @p q in x and y.
const Point3& nearestXy(const PolygonMesh& mesh, const Point3& q) {
    return *std::min_element(mesh.points.begin(), mesh.points.end(), [&](const Point3& a, const Point3& b) {
        return std::hypot(a.x - q.x, a.y - q.y) < std::hypot(b.x - q.x, b.y - q.y);
    });
}

std::set<std::pair<std::uint32_t, std::uint32_t>> edgesOf(const PolygonMesh& m) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        const auto face = m.face(f);
        for (std::size_t i = 0; i < face.size(); ++i) {
            const std::uint32_t a = face[i], b = face[(i + 1) % face.size()];
            edges.insert({std::min(a, b), std::max(a, b)});
        }
    }
    return edges;
}

/// Where butterfly puts the point of edge a-b when both ends are interior and extraordinary: the
/// average of ZSS's two stencils, from rings ordered by angle about each vertex's normal.
Point3 zssEdgePoint(const PolygonMesh& m, std::uint32_t a, std::uint32_t b) {
    const auto edges = edgesOf(m);
    const auto stencil = [&](std::uint32_t v, std::uint32_t to) {
        std::vector<std::uint32_t> ring;
        for (const auto& e : edges) {
            if (e.first == v) ring.push_back(e.second);
            if (e.second == v) ring.push_back(e.first);
        }
        const Vector3 axis = normalized(m.points[v].fromOrigin());  // cages centred on the origin
        const Vector3 u = normalized(cross(axis, m.points[to] - m.points[v]));
        const Vector3 w = cross(axis, u);
        const auto angle = [&](std::uint32_t r) {
            const Vector3 d = m.points[r] - m.points[v];
            return std::atan2(dot(d, w), dot(d, u));
        };
        std::sort(ring.begin(), ring.end(), [&](std::uint32_t x, std::uint32_t y) { return angle(x) < angle(y); });
        std::rotate(ring.begin(), std::find(ring.begin(), ring.end(), to), ring.end());
        const std::size_t k = ring.size();
        Vector3 sum = m.points[v].fromOrigin() * 0.75;
        for (std::size_t j = 0; j < k; ++j) {
            double s;
            if (k == 3) s = j == 0 ? 5.0 / 12 : -1.0 / 12;
            else if (k == 4) s = j == 0 ? 3.0 / 8 : (j == 2 ? -1.0 / 8 : 0);
            else s = (0.25 + std::cos(2 * M_PI * j / k) + 0.5 * std::cos(4 * M_PI * j / k)) / k;
            sum += m.points[ring[j]].fromOrigin() * s;
        }
        return sum;
    };
    return Point3::origin() + (stencil(a, b) + stencil(b, a)) * 0.5;
}

PolygonMesh tetrahedronCage() {
    PolygonMesh m;
    m.points = {{1, 1, 1}, {-1, -1, 1.2}, {-1, 1.1, -1}, {1.3, -1, -1}};
    m.addFace({0, 1, 2});
    m.addFace({0, 3, 1});
    m.addFace({0, 2, 3});
    m.addFace({1, 3, 2});
    return m;
}

}  // namespace

TEST_CASE("butterflyRefine: interpolates the cage at every level", "[subdivision][butterfly]") {
    const auto cage = GENERATE(test::octahedronCage(), test::icosahedronCage(), test::heightTriangleGridCage(3, cubic));
    const auto r = detail::butterflyRefine(cage, levels(3));
    REQUIRE(r);
    CHECK(r->faceCount() == 64 * cage.faceCount());
    for (std::size_t v = 0; v < cage.vertexCount(); ++v) CHECK(r->points[v] == cage.points[v]);
    const auto topo = checkPolygonMesh(*r);
    REQUIRE(topo);
    const auto before = checkPolygonMesh(cage);
    REQUIRE(before);
    CHECK(topo->closed() == before->closed());
    CHECK(r->allTriangles());
}

TEST_CASE("butterflyRefine: the regular stencil and the four-point boundary reproduce cubics", "[subdivision][butterfly]") {
    const int n = 6;
    const auto cage = test::regularTriangleGridCage(n, cubic);
    const auto r = detail::butterflyRefine(cage, levels(1));
    REQUIRE(r);
    const auto lattice = [n](std::uint32_t v) { return std::pair<int, int>(static_cast<int>(v) % (n + 1), static_cast<int>(v) / (n + 1)); };
    std::size_t checked = 0;
    for (const auto& [a, b] : edgesOf(cage)) {
        const auto [ia, ja] = lattice(a);
        const auto [ib, jb] = lattice(b);
        const bool interiorA = ia > 0 && ia < n && ja > 0 && ja < n;
        const bool interiorB = ib > 0 && ib < n && jb > 0 && jb < n;
        const bool bottomRow = ja == 0 && jb == 0 && std::min(ia, ib) >= 1 && std::max(ia, ib) <= n - 1;  // w and y on the line
        if (!(interiorA && interiorB) && !bottomRow) continue;
        const Point3 mid = lerp(cage.points[a], cage.points[b], 0.5);
        const Point3& q = nearestXy(*r, mid);
        CAPTURE(a, b);
        CHECK(std::hypot(q.x - mid.x, q.y - mid.y) < 1e-12);
        // Heights of the lattice point (i, j): cubic(x, y) with x = i + j/2, y = j sqrt(3)/2.
        CHECK(std::abs(q.z - cubic(mid.x - mid.y / std::sqrt(3.0), 2 * mid.y / std::sqrt(3.0))) < 1e-12);
        ++checked;
    }
    CHECK(checked == 60);  // 56 edges between the 25 interior vertices, 4 on the bottom row
}

TEST_CASE("butterflyRefine: extraordinary rules for valence 3, 4 and 5", "[subdivision][butterfly]") {
    PolygonMesh octahedron = test::octahedronCage();
    octahedron.points[0].x = 1.3;
    octahedron.points[4] = {0.1, -0.1, 0.9};
    const auto cage = GENERATE_COPY(tetrahedronCage(), octahedron, test::icosahedronCage());
    const auto r = detail::butterflyRefine(cage, levels(1));
    REQUIRE(r);
    const auto edges = edgesOf(cage);
    REQUIRE(r->vertexCount() == cage.vertexCount() + edges.size());
    for (const auto& [a, b] : edges) {
        CAPTURE(a, b);
        const Point3 expected = zssEdgePoint(cage, a, b);
        CHECK(distance(nearest(*r, expected), expected) < 1e-12);
    }
}

TEST_CASE("butterflyRefine: valence 3 is 7/12 on the edge and -1/12 on the others", "[subdivision][butterfly]") {
    const auto cage = tetrahedronCage();
    const auto r = detail::butterflyRefine(cage, levels(1));
    REQUIRE(r);
    const auto& p = cage.points;
    const Point3 expected = Point3::origin() + (p[0].fromOrigin() + p[1].fromOrigin()) * (7.0 / 12) -
                            (p[2].fromOrigin() + p[3].fromOrigin()) * (1.0 / 12);
    CHECK(distance(nearest(*r, expected), expected) < 1e-14);
}

TEST_CASE("butterflyRefine: a plane stays flat, boundaries and extraordinary vertices included", "[subdivision][butterfly]") {
    const auto plane = [](double x, double y) { return 0.3 * x - 0.2 * y + 1; };
    const auto onLattice = [&](double i, double j) { return plane(i + j / 2, j * 0.8660254037844386); };
    const auto cage = GENERATE_COPY(test::heightTriangleGridCage(4, plane), test::regularTriangleGridCage(4, onLattice));
    const auto r = detail::butterflyRefine(cage, levels(3));
    REQUIRE(r);
    for (const Point3& q : r->points) CHECK(std::abs(q.z - plane(q.x, q.y)) < 1e-12);
    REQUIRE(checkPolygonMesh(*r));
}

TEST_CASE("butterflyRefine: the boundary curve is the four-point curve of the boundary polygon", "[subdivision][butterfly]") {
    const auto cage = test::heightTriangleGridCage(3, cubic);
    const auto r = detail::butterflyRefine(cage, levels(1));
    REQUIRE(r);
    // Bottom edge (1,0)-(2,0), chain (0,0) -> (1,0) -> (2,0) -> (3,0): (-p0 + 9 p1 + 9 p2 - p3) / 16.
    const auto& p = cage.points;
    const Point3 expected = Point3::origin() + (p[1].fromOrigin() * 9 + p[2].fromOrigin() * 9 - p[0].fromOrigin() - p[3].fromOrigin()) / 16;
    CHECK(distance(nearest(*r, expected), expected) < 1e-14);
    // The corner edge (0,0)-(1,0): the chain turns at the corner, w = (0,1).
    const Point3 corner = Point3::origin() + (p[0].fromOrigin() * 9 + p[1].fromOrigin() * 9 - p[4].fromOrigin() - p[2].fromOrigin()) / 16;
    CHECK(distance(nearest(*r, corner), corner) < 1e-14);
}

TEST_CASE("butterflyRefine: non-triangles, the budget and cancelling", "[subdivision][butterfly]") {
    auto mixed = test::pyramidCage();  // the quad moved to face 3
    PolygonMesh m;
    m.points = mixed.points;
    for (std::size_t f : {1, 2, 3, 0, 4}) m.addFace(mixed.face(f));
    const auto r = detail::butterflyRefine(m, levels(1));
    REQUIRE_FALSE(r);
    CHECK(r.errorText() == "butterfly subdivision needs a triangle mesh; face 3 has 4 vertices");
    SubdivisionOptions o = levels(11);
    o.memoryBudgetBytes = 512u << 20;
    const auto big = detail::butterflyRefine(test::octahedronCage(), o);
    REQUIRE_FALSE(big);
    CHECK_THAT(big.errorText(), Catch::Contains("over the budget of 512.0 MiB") && Catch::Contains(std::to_string(8u << 22) + " faces"));
    o.levels = 3;
    o.memoryBudgetBytes = 0;
    int calls = 0;
    o.progress = [&](int, int) { return ++calls < 3; };
    CHECK(detail::butterflyRefine(test::octahedronCage(), o).errorText() == "cancelled");
    CHECK(calls == 3);
}
