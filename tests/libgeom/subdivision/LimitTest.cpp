// limitSurface(): against OpenSubdiv Far's PrimvarRefiner::Limit, against deep refinement, and
// against the bicubic B-spline a regular Catmull-Clark grid is.

#include <catch2/catch.hpp>

#include <cmath>

#include "OsdPeer.h"
#include "SubdivisionCages.h"
#include "SubdivisionMeshes.h"
#include "isolab/geom/Subdivision.h"

using namespace isolab::geom;

namespace {

/// Far's limit of the cage vertices after the refinement our limitSurface() does first.
void requireLimitAsFar(const PolygonMesh& cage, SubdivisionScheme scheme, SubdivisionOptions options, bool compareNormals) {
    CAPTURE(schemeName(scheme));
    const auto ours = limitSurface(cage, scheme, options);
    REQUIRE(ours);
    int levels = 1;
    for (const auto& c : options.creases) levels = std::max(levels, c.sharpness < 10 ? int(std::ceil(c.sharpness)) : 0);
    for (const auto& c : options.corners) levels = std::max(levels, c.sharpness < 10 ? int(std::ceil(c.sharpness)) : 0);
    options.levels = levels;
    std::vector<test::OsdPoint> tan1, tan2;
    const PolygonMesh far = test::osdSubdivide(cage, scheme, options, true, &tan1, &tan2);
    double worstPosition = 0, worstNormal = 0;
    for (std::size_t v = 0; v < cage.vertexCount(); ++v) {
        worstPosition = std::max(worstPosition, distance(ours->positions[v], far.points[v]));
        const Vector3 n = cross(Vector3{tan1[v].x, tan1[v].y, tan1[v].z}, Vector3{tan2[v].x, tan2[v].y, tan2[v].z});
        if (compareNormals) worstNormal = std::max(worstNormal, length(ours->normals[v] - n / length(n)));
    }
    CHECK(worstPosition <= 1e-9);
    CHECK(worstNormal <= 1e-9);
}

}  // namespace

TEST_CASE("limitSurface: positions and normals match OpenSubdiv Far's limit", "[subdivision][limit][far]") {
    const auto boundary = GENERATE(BoundaryInterpolation::EdgeOnly, BoundaryInterpolation::EdgeAndCorner);
    SubdivisionOptions o;
    o.boundary = boundary;
    requireLimitAsFar(test::jiggled(test::cubeCage()), SubdivisionScheme::CatmullClark, o, true);
    requireLimitAsFar(test::jiggled(test::gridCage(4)), SubdivisionScheme::CatmullClark, o, true);
    requireLimitAsFar(test::quadFan(5), SubdivisionScheme::CatmullClark, o, true);
    requireLimitAsFar(test::jiggled(test::pentagonalPrism()), SubdivisionScheme::CatmullClark, o, true);
    requireLimitAsFar(test::jiggled(test::squarePyramid()), SubdivisionScheme::CatmullClark, o, true);
    requireLimitAsFar(test::jiggled(test::octahedronCage()), SubdivisionScheme::Loop, o, true);
    requireLimitAsFar(test::jiggled(test::icosahedron()), SubdivisionScheme::Loop, o, true);
    requireLimitAsFar(test::jiggled(test::triangleGrid(4)), SubdivisionScheme::Loop, o, true);
    SECTION("with sharp and semi-sharp creases and corners (positions)") {
        const double s = GENERATE(10.0, 0.5, 1.5, 2.3);
        CAPTURE(s);
        o.creases = {{4, 5, s}, {5, 7, s}, {7, 6, s}, {6, 4, s}, {0, 1, 1.7}};
        o.corners = {{2, s}};
        requireLimitAsFar(test::jiggled(test::cubeCage()), SubdivisionScheme::CatmullClark, o, false);
        o.creases = {{0, 2, s}, {2, 1, s}, {1, 3, s}, {3, 0, s}};
        o.corners = {{5, s}};
        requireLimitAsFar(test::jiggled(test::octahedronCage()), SubdivisionScheme::Loop, o, false);
    }
}

TEST_CASE("limitSurface: the limit is where deep refinement goes (level 8)", "[subdivision][limit]") {
    const auto check = [](const PolygonMesh& cage, SubdivisionScheme scheme, SubdivisionOptions o) {
        CAPTURE(schemeName(scheme));
        const auto limit = limitSurface(cage, scheme, o);
        REQUIRE(limit);
        o.levels = 8;
        const auto deep = subdivide(cage, scheme, o);
        REQUIRE(deep);
        double worst = 0;
        for (std::size_t v = 0; v < cage.vertexCount(); ++v) worst = std::max(worst, distance(limit->positions[v], deep->points[v]));
        CHECK(worst <= 1e-4);
    };
    SubdivisionOptions o;
    check(test::jiggled(test::cubeCage()), SubdivisionScheme::CatmullClark, o);
    check(test::quadFan(6), SubdivisionScheme::CatmullClark, o);
    check(test::jiggled(test::icosahedron()), SubdivisionScheme::Loop, o);
    // Creases closed into loops (no darts, whose limit the smooth mask only approximates).
    o.creases = {{4, 5, 10}, {5, 7, 10}, {7, 6, 10}, {6, 4, 10}, {0, 2, 2.3}, {2, 3, 2.3}, {3, 1, 2.3}, {1, 0, 2.3}};
    o.corners = {{7, 10}};
    check(test::jiggled(test::cubeCage()), SubdivisionScheme::CatmullClark, o);
}

TEST_CASE("limitSurface: a regular quad grid's limit is the uniform bicubic B-spline", "[subdivision][limit]") {
    // Interior vertices of valence 4 far enough from the boundary: the tensor-product uniform
    // cubic B-spline at a knot has weights (1, 4, 1) / 6 per direction and derivative weights
    // (-1, 0, 1) / 2.
    auto grid = test::gridCage(6);
    for (auto& p : grid.points) p.z = 0.3 * std::sin(1.7 * p.x) * std::cos(0.9 * p.y) + 0.05 * p.x * p.y;
    const auto limit = limitSurface(grid, SubdivisionScheme::CatmullClark, {});
    REQUIRE(limit);
    const auto at = [&](int i, int j) { return grid.points[std::size_t(j * 7 + i)]; };
    const double b[3] = {1.0 / 6, 4.0 / 6, 1.0 / 6}, d[3] = {-0.5, 0, 0.5};
    for (int j = 2; j <= 4; ++j)
        for (int i = 2; i <= 4; ++i) {
            Vector3 s{}, su{}, sv{};
            for (int l = 0; l < 3; ++l)
                for (int k = 0; k < 3; ++k) {
                    const Vector3 p = at(i + k - 1, j + l - 1).fromOrigin();
                    s += p * (b[k] * b[l]);
                    su += p * (d[k] * b[l]);
                    sv += p * (b[k] * d[l]);
                }
            const Vector3 n = cross(su, sv);
            CHECK(distance(limit->positions[std::size_t(j * 7 + i)], Point3(s.x, s.y, s.z)) <= 1e-12);
            CHECK(length(limit->normals[std::size_t(j * 7 + i)] - n / length(n)) <= 1e-12);
        }
}
