// subdivideAdaptive() against our uniform Catmull-Clark (itself checked against OpenSubdiv Far in
// FarPeerTest.cpp): where every face is irregular it is uniform refinement to levels, where none
// is uniform refinement to regularLevels; around extraordinary vertices, creases and boundaries
// its vertices are those of uniform refinement to levels, far from them those of regularLevels,
// and in between every vertex is one of some uniform level. The result is an oriented manifold
// with the cage's topology (closed cages stay closed), its transition faces fan without slivers,
// and bad input is refused as subdivide() refuses it.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <set>
#include <vector>

#include "SubdivisionCages.h"
#include "SubdivisionCompare.h"
#include "SubdivisionMeshes.h"
#include "isolab/geom/Subdivision.h"

using namespace isolab::geom;

namespace {

constexpr double kTolerance = 1e-12;

SubdivisionOptions levels(int n) {
    SubdivisionOptions o;
    o.levels = n;
    return o;
}

PolygonMesh uniform(const PolygonMesh& cage, SubdivisionOptions options, int n) {
    options.levels = n;
    auto r = subdivide(cage, SubdivisionScheme::CatmullClark, options);
    REQUIRE(r);
    return std::move(*r);
}

/// @p adaptive is @p uniform vertex by vertex and face by face, in the same order (stricter than
/// test::checkSameMesh, which matches by position).
void checkIdenticalMesh(const PolygonMesh& adaptive, const PolygonMesh& uniform) {
    REQUIRE(adaptive.vertexCount() == uniform.vertexCount());
    REQUIRE(adaptive.faceCount() == uniform.faceCount());
    CHECK(test::maxIndexedDistance(adaptive, uniform) <= kTolerance);
    CHECK(test::facesNotMatching(adaptive, uniform) == 0);
}

/// A closed nu x nv quad torus (every vertex valence 4); vertex (i, j) is j * nu + i, i around
/// the main axis.
PolygonMesh torusCage(int nu, int nv) {
    PolygonMesh m;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
            m.points.emplace_back((2 + 0.7 * std::cos(v)) * std::cos(u), (2 + 0.7 * std::cos(v)) * std::sin(u), 0.7 * std::sin(v));
        }
    const auto id = [nu, nv](int i, int j) { return std::uint32_t((j % nv) * nu + i % nu); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) m.addFace({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    return test::jiggled(m);
}

/// The cube refined uniformly three times: 384 quads, the 8 cube corners (vertices 0 to 7) the
/// only extraordinary vertices (valence 3), each face's middle far from them.
PolygonMesh roundedCube() {
    return test::jiggled(uniform(test::cubeCage(), {}, 3), 0.02);
}

/// Points of a mesh, found by position (sorted by x; a query scans the slab x +- tolerance).
class PointLookup {
public:
    explicit PointLookup(const std::vector<Point3>& points) : m_points(&points), m_order(points.size()) {
        std::iota(m_order.begin(), m_order.end(), 0u);
        std::sort(m_order.begin(), m_order.end(), [&](std::uint32_t a, std::uint32_t b) { return points[a].x < points[b].x; });
    }
    bool contains(const Point3& p) const {
        auto it = std::lower_bound(m_order.begin(), m_order.end(), p.x - kTolerance, [&](std::uint32_t i, double x) { return (*m_points)[i].x < x; });
        for (; it != m_order.end() && (*m_points)[*it].x <= p.x + kTolerance; ++it)
            if (distance((*m_points)[*it], p) <= kTolerance) return true;
        return false;
    }

private:
    const std::vector<Point3>* m_points;
    std::vector<std::uint32_t> m_order;
};

/// What every adaptive result must be: an oriented manifold with the cage's Euler characteristic
/// and boundary (closed stays closed), no isolated vertex, fewer faces than uniform refinement to
/// levels and more than to regularLevels, and each vertex a vertex of uniform refinement to some
/// level in regularLevels..levels. Returns the uniform meshes of regularLevels and levels.
struct UniformPair {
    PolygonMesh regular, deep;
};
UniformPair checkAdaptive(const PolygonMesh& cage, const PolygonMesh& adaptive, const SubdivisionOptions& options, int regularLevels) {
    const auto cageTopology = checkPolygonMesh(cage);
    REQUIRE(cageTopology);
    const auto topology = checkPolygonMesh(adaptive);
    REQUIRE(topology);
    CHECK(topology->isolatedVertices == 0);
    const auto euler = [](const PolygonMesh& m, const PolygonMeshTopology& t) { return long(m.vertexCount()) - long(t.edges) + long(m.faceCount()); };
    CHECK(euler(adaptive, *topology) == euler(cage, *cageTopology));
    CHECK(topology->closed() == cageTopology->closed());

    UniformPair u{uniform(cage, options, regularLevels), uniform(cage, options, options.levels)};
    CHECK(adaptive.faceCount() > u.regular.faceCount());
    CHECK(adaptive.faceCount() < u.deep.faceCount());
    CHECK(adaptive.vertexCount() < u.deep.vertexCount());
    std::vector<PolygonMesh> meshes;
    for (int n = regularLevels; n <= options.levels; ++n) meshes.push_back(uniform(cage, options, n));
    std::vector<PointLookup> lookups;
    for (const auto& m : meshes) lookups.emplace_back(m.points);
    std::size_t unmatched = 0;
    for (const auto& p : adaptive.points)
        unmatched += std::none_of(lookups.begin(), lookups.end(), [&](const PointLookup& l) { return l.contains(p); });
    CHECK(unmatched == 0);
    return u;
}

/// The vertices of the faces of @p mesh that share a vertex with a face around vertex @p v: the
/// level-n vertices that refining the level-(n - 1) faces around v makes.
std::set<std::uint32_t> twoRing(const PolygonMesh& mesh, std::uint32_t v) {
    const auto facesTouching = [&](const std::set<std::uint32_t>& vertices) {
        std::set<std::uint32_t> out;
        for (std::size_t f = 0; f < mesh.faceCount(); ++f)
            for (const auto w : mesh.face(f))
                if (vertices.count(w)) {
                    out.insert(mesh.face(f).begin(), mesh.face(f).end());
                    break;
                }
        return out;
    };
    return facesTouching(facesTouching({v}));
}

/// Edge-graph distance of every vertex of @p mesh from the nearest of @p sources.
std::vector<int> edgeDistance(const PolygonMesh& mesh, const std::vector<std::uint32_t>& sources) {
    std::vector<int> d(mesh.vertexCount(), -1);
    std::vector<std::uint32_t> frontier = sources;
    for (const auto s : sources) d[s] = 0;
    for (int step = 1; !frontier.empty(); ++step) {
        std::vector<std::uint32_t> next;
        for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
            const auto face = mesh.face(f);
            for (std::size_t i = 0; i < face.size(); ++i)
                for (const auto& [a, b] : {std::pair{face[i], face[(i + 1) % face.size()]}, std::pair{face[(i + 1) % face.size()], face[i]}})
                    if (d[a] == step - 1 && d[b] < 0) {
                        d[b] = step;
                        next.push_back(b);
                    }
        }
        frontier = std::move(next);
    }
    return d;
}

}  // namespace

TEST_CASE("subdivideAdaptive: where every face is irregular it is uniform refinement", "[subdivision][adaptive]") {
    // Cube and prism corners have valence 3, so every level-1 face (a corner child at a cage
    // vertex) is irregular again; the prism's pentagons test mixed faces.
    const auto cage = GENERATE(test::jiggled(test::cubeCage()), test::jiggled(test::pentagonalPrism()));
    const auto [n, regular] = GENERATE(std::pair{1, 0}, std::pair{2, 0}, std::pair{2, 1});
    CAPTURE(n, regular);
    const auto r = subdivideAdaptive(cage, levels(n), regular);
    REQUIRE(r);
    checkIdenticalMesh(*r, uniform(cage, {}, n));
}

TEST_CASE("subdivideAdaptive: a regular torus is uniform refinement to regularLevels", "[subdivision][adaptive]") {
    const auto cage = torusCage(8, 6);
    const int regular = GENERATE(0, 2);
    CAPTURE(regular);
    auto o = levels(4);
    std::vector<int> reported;
    o.progress = [&](int done, int total) {
        CHECK(total == 4);
        reported.push_back(done);
        return true;
    };
    const auto r = subdivideAdaptive(cage, o, regular);
    REQUIRE(r);
    CHECK(reported == std::vector<int>{1, 2, 3, 4});
    checkIdenticalMesh(*r, uniform(cage, {}, regular));
}

TEST_CASE("subdivideAdaptive: extraordinary vertices get levels, far regular regions regularLevels", "[subdivision][adaptive]") {
    const auto cage = roundedCube();
    const int regular = GENERATE(0, 1);
    CAPTURE(regular);
    const auto o = levels(4);
    const auto r = subdivideAdaptive(cage, o, regular);
    REQUIRE(r);
    const auto u = checkAdaptive(cage, *r, o, regular);
    CHECK(checkPolygonMesh(*r)->closed());
    // The regularLevels mesh's vertices keep their indices (the cage's first).
    std::vector<std::uint32_t> extraordinary;
    for (std::uint32_t v = 0; v < 8; ++v) {
        extraordinary.push_back(v);
        CHECK(distance(r->points[v], u.deep.points[v]) <= kTolerance);
        // Every vertex that the last level makes around it is there, where uniform puts it.
        const PointLookup adaptive(r->points);
        std::size_t missing = 0;
        for (const auto w : twoRing(u.deep, v)) missing += !adaptive.contains(u.deep.points[w]);
        CHECK(missing == 0);
    }
    // The refined region of level regularLevels: the faces with a vertex at most one face from a
    // corner, so its vertices lie at most two level-regularLevels faces (2 / 2^regularLevels cage
    // faces) from the corner in each grid direction; beyond, as many edges as that takes.
    const int farEdges = regular == 0 ? 5 : 3;
    const auto d = edgeDistance(cage, extraordinary);
    std::size_t far = 0, moved = 0;
    for (std::uint32_t v = 0; v < cage.vertexCount(); ++v)
        if (d[v] >= farEdges) {
            ++far;
            moved += distance(r->points[v], u.regular.points[v]) > kTolerance;
        }
    CAPTURE(far);
    CHECK(far > 50);
    CHECK(moved == 0);
}

TEST_CASE("subdivideAdaptive: a crease loop is refined to levels, the far side to regularLevels", "[subdivision][adaptive][crease]") {
    const int nu = 8, nv = 6;
    const auto cage = torusCage(nu, nv);
    const double sharpness = GENERATE(10.0, 2.5);
    CAPTURE(sharpness);
    auto o = levels(3);
    for (int j = 0; j < nv; ++j) o.creases.push_back({std::uint32_t(j * nu), std::uint32_t(((j + 1) % nv) * nu), sharpness});
    const int regular = 1;
    const auto r = subdivideAdaptive(cage, o, regular);
    REQUIRE(r);
    const auto u = checkAdaptive(cage, *r, o, regular);
    CHECK(checkPolygonMesh(*r)->closed());
    for (int j = 0; j < nv; ++j) {
        CAPTURE(j);
        const auto onCrease = std::uint32_t(j * nu);
        CHECK(distance(r->points[onCrease], u.deep.points[onCrease]) <= kTolerance);
        for (int i = 3; i <= 5; ++i) {
            const auto farSide = std::uint32_t(j * nu + i);
            CHECK(distance(r->points[farSide], u.regular.points[farSide]) <= kTolerance);
        }
    }
}

TEST_CASE("subdivideAdaptive: an open grid's boundary is refined to levels, its middle to regularLevels", "[subdivision][adaptive]") {
    auto grid = test::gridCage(8);
    for (std::size_t v = 0; v < grid.points.size(); ++v) grid.points[v].z = 0.3 * std::sin(0.9 * double(v));
    const auto o = levels(3);
    const int regular = 1;
    const auto r = subdivideAdaptive(grid, o, regular);
    REQUIRE(r);
    const auto u = checkAdaptive(grid, *r, o, regular);
    CHECK(checkPolygonMesh(*r)->boundaryEdges == checkPolygonMesh(u.deep)->boundaryEdges);
    for (int j = 0; j <= 8; ++j)
        for (int i = 0; i <= 8; ++i) {
            CAPTURE(i, j);
            const auto v = std::uint32_t(j * 9 + i);
            if (i == 0 || j == 0 || i == 8 || j == 8) CHECK(distance(r->points[v], u.deep.points[v]) <= kTolerance);
            if (std::min({i, j, 8 - i, 8 - j}) >= 3) CHECK(distance(r->points[v], u.regular.points[v]) <= kTolerance);
        }
}

TEST_CASE("subdivideAdaptive: transition faces are n-gons that fan into triangles without slivers", "[subdivision][adaptive]") {
    const auto r = subdivideAdaptive(roundedCube(), levels(4), 1);
    REQUIRE(r);
    std::size_t transitions = 0;
    for (std::size_t f = 0; f < r->faceCount(); ++f) transitions += r->faceSize(f) > 4;
    CHECK(transitions > 0);
    // The shape of each triangle: 2 area / longest edge^2 (0.5 for half a square). A fan from a
    // corner of a split side would make a triangle of three nearly collinear vertices.
    const TriangleMesh triangles = triangulatePolygonMesh(*r);
    double worst = 1;
    const auto at = [&](std::uint32_t v) { return Vector3(triangles.positions[v][0], triangles.positions[v][1], triangles.positions[v][2]); };
    for (const auto& tri : triangles.triangles) {
        const Vector3 a = at(tri[0]), b = at(tri[1]), c = at(tri[2]);
        const double longest = std::max({lengthSquared(b - a), lengthSquared(c - b), lengthSquared(a - c)});
        worst = std::min(worst, length(cross(b - a, c - a)) / longest);
    }
    CHECK(worst > 0.1);
}

TEST_CASE("subdivideAdaptive: bad input is refused as subdivide() refuses it", "[subdivision][adaptive][errors]") {
    const auto cube = test::cubeCage();
    SECTION("regularLevels outside 0..levels") {
        CHECK_THAT(subdivideAdaptive(cube, levels(2), 3).errorText(), Catch::Contains("regular levels 3 outside 0..2"));
        CHECK_THAT(subdivideAdaptive(cube, levels(2), -1).errorText(), Catch::Contains("regular levels -1 outside 0..2"));
        CHECK_THAT(subdivideAdaptive(cube, levels(13), 1).errorText(), Catch::Contains("outside 0..12"));
        const auto same = subdivideAdaptive(cube, levels(2), 2);
        REQUIRE(same);
        CHECK(same->faceCount() == 96);
        const auto zero = subdivideAdaptive(cube, levels(0), 0);
        REQUIRE(zero);
        CHECK(zero->points == cube.points);
    }
    SECTION("non-manifold edge") {
        const auto m = test::threeFacesOnEdge();
        CHECK_THAT(subdivideAdaptive(m, levels(2), 1).errorText(), Catch::Contains("edge 0-1"));
    }
    SECTION("creases and corners") {
        auto o = levels(2);
        o.creases = {{0, 7, 2}};
        CHECK_THAT(subdivideAdaptive(cube, o, 0).errorText(), Catch::Contains("edge 0-7 does not exist"));
        o.creases = {{0, 1, -1}};
        CHECK_THAT(subdivideAdaptive(cube, o, 0).errorText(), Catch::Contains("negative or NaN"));
        o.creases.clear();
        o.corners = {{8, 1}};
        CHECK_THAT(subdivideAdaptive(cube, o, 0).errorText(), Catch::Contains("out of range"));
    }
    SECTION("the memory budget: the uniform part before anything, the adaptive levels one by one") {
        const auto cage = roundedCube();
        auto o = levels(5);
        const auto regularEstimate = estimateSubdivision(cage, SubdivisionScheme::CatmullClark, 1);
        const auto deepEstimate = estimateSubdivision(cage, SubdivisionScheme::CatmullClark, 5);
        REQUIRE(regularEstimate);
        REQUIRE(deepEstimate);
        o.memoryBudgetBytes = regularEstimate->bytes - 1;
        CHECK_THAT(subdivideAdaptive(cage, o, 1).errorText(), Catch::Contains("over the memory budget"));
        o.memoryBudgetBytes = regularEstimate->bytes + 1;
        const auto adaptiveLevels = subdivideAdaptive(cage, o, 1);
        REQUIRE_FALSE(adaptiveLevels);
        CHECK_THAT(adaptiveLevels.errorText(), Catch::Contains("adaptive subdivision to level") && Catch::Contains("over the memory budget"));
        // Too small for uniform refinement, enough for the adaptive one.
        o.memoryBudgetBytes = deepEstimate->bytes / 4;
        CHECK_FALSE(subdivide(cage, SubdivisionScheme::CatmullClark, o));
        const auto fits = subdivideAdaptive(cage, o, 1);
        REQUIRE(fits);
        CHECK(fits->faceCount() < deepEstimate->faces / 4);
    }
    SECTION("cancelled from the progress callback, in the uniform and the adaptive part") {
        const int stopAfter = GENERATE(1, 3);
        auto o = levels(4);
        int calls = 0;
        o.progress = [&](int done, int total) {
            ++calls;
            CHECK(total == 4);
            return done < stopAfter;
        };
        const auto r = subdivideAdaptive(test::jiggled(cube), o, 2);
        REQUIRE_FALSE(r);
        CHECK(r.errorText() == "cancelled");
        CHECK(calls == stopAfter);
    }
}
