// Catmull-Clark and Loop against OpenSubdiv Far (OsdPeer.h) on the same cages, creases, corners
// and boundary rules: same vertex and face counts, same vertex order (cage vertices first, then
// Far's order), the same faces up to rotation, positions to 1e-12.

#include <catch2/catch.hpp>

#include "OsdPeer.h"
#include "SubdivisionCages.h"
#include "SubdivisionCompare.h"
#include "SubdivisionMeshes.h"
#include "isolab/geom/Subdivision.h"

using namespace isolab::geom;

namespace {

void requireSameAsFar(const PolygonMesh& cage, SubdivisionScheme scheme, const SubdivisionOptions& options) {
    CAPTURE(schemeName(scheme), options.levels, options.boundary == BoundaryInterpolation::EdgeAndCorner);
    const auto ours = subdivide(cage, scheme, options);
    REQUIRE(ours);
    const PolygonMesh far = test::osdSubdivide(cage, scheme, options);
    REQUIRE(ours->vertexCount() == far.vertexCount());
    REQUIRE(ours->faceCount() == far.faceCount());
    CHECK(test::maxIndexedDistance(*ours, far) <= 1e-12);
    CHECK(test::facesNotMatching(*ours, far) == 0);
}

SubdivisionOptions withLevels(int levels, BoundaryInterpolation boundary = BoundaryInterpolation::EdgeOnly) {
    SubdivisionOptions o;
    o.levels = levels;
    o.boundary = boundary;
    return o;
}

}  // namespace

TEST_CASE("catmullClark: smooth cages match OpenSubdiv Far", "[subdivision][catmull-clark][far]") {
    const int levels = GENERATE(1, 2, 4);
    const auto boundary = GENERATE(BoundaryInterpolation::EdgeOnly, BoundaryInterpolation::EdgeAndCorner);
    SECTION("cube (valence 3)") { requireSameAsFar(test::jiggled(test::cubeCage()), SubdivisionScheme::CatmullClark, withLevels(levels, boundary)); }
    SECTION("open grid") { requireSameAsFar(test::jiggled(test::gridCage(3)), SubdivisionScheme::CatmullClark, withLevels(levels, boundary)); }
    SECTION("valence 3, 5 and 6 interior vertices") {
        for (int n : {3, 5, 6}) requireSameAsFar(test::quadFan(n), SubdivisionScheme::CatmullClark, withLevels(levels, boundary));
    }
    SECTION("pentagons") { requireSameAsFar(test::jiggled(test::pentagonalPrism()), SubdivisionScheme::CatmullClark, withLevels(levels, boundary)); }
    SECTION("triangles and a quad") { requireSameAsFar(test::jiggled(test::squarePyramid()), SubdivisionScheme::CatmullClark, withLevels(levels, boundary)); }
}

TEST_CASE("catmullClark: sharp and semi-sharp creases and corners match OpenSubdiv Far", "[subdivision][catmull-clark][far]") {
    const int levels = GENERATE(1, 3);
    const double sharpness = GENERATE(10.0, 0.5, 1.0, 1.5, 2.3);
    CAPTURE(sharpness);
    SECTION("cube: a crease loop round the top and a dart") {
        auto o = withLevels(levels);
        o.creases = {{4, 5, sharpness}, {5, 7, sharpness}, {7, 6, sharpness}, {6, 4, sharpness}, {0, 1, sharpness}};
        requireSameAsFar(test::jiggled(test::cubeCage()), SubdivisionScheme::CatmullClark, o);
    }
    SECTION("cube: three creases meeting at a vertex, mixed sharpness, a corner") {
        auto o = withLevels(levels);
        o.creases = {{0, 1, sharpness}, {0, 2, 2.0}, {0, 4, 0.7}};
        o.corners = {{7, sharpness}};
        requireSameAsFar(test::jiggled(test::cubeCage()), SubdivisionScheme::CatmullClark, o);
    }
    SECTION("open grid: interior crease ending on the boundary, semi-sharp corner") {
        const auto boundary = GENERATE(BoundaryInterpolation::EdgeOnly, BoundaryInterpolation::EdgeAndCorner);
        auto o = withLevels(levels, boundary);
        o.creases = {{1, 5, sharpness}, {5, 9, sharpness}, {9, 13, 1.2}};
        o.corners = {{6, sharpness}, {3, 0.4}};
        requireSameAsFar(test::jiggled(test::gridCage(3)), SubdivisionScheme::CatmullClark, o);
    }
    SECTION("pentagonal prism with a creased cap") {
        auto o = withLevels(levels);
        o.creases = {{0, 1, sharpness}, {1, 2, sharpness}, {2, 3, sharpness}, {3, 4, sharpness}, {4, 0, sharpness}};
        requireSameAsFar(test::pentagonalPrism(), SubdivisionScheme::CatmullClark, o);
    }
}

TEST_CASE("loop: cages, boundaries, creases and corners match OpenSubdiv Far", "[subdivision][loop][far]") {
    const int levels = GENERATE(1, 2, 4);
    const auto boundary = GENERATE(BoundaryInterpolation::EdgeOnly, BoundaryInterpolation::EdgeAndCorner);
    SECTION("octahedron (valence 4)") { requireSameAsFar(test::jiggled(test::octahedronCage()), SubdivisionScheme::Loop, withLevels(levels, boundary)); }
    SECTION("icosahedron (valence 5)") { requireSameAsFar(test::jiggled(test::icosahedron()), SubdivisionScheme::Loop, withLevels(levels, boundary)); }
    SECTION("open triangle grid") { requireSameAsFar(test::jiggled(test::triangleGrid(4)), SubdivisionScheme::Loop, withLevels(levels, boundary)); }
    SECTION("creases") {
        const double sharpness = GENERATE(10.0, 0.5, 1.5, 2.3);
        CAPTURE(sharpness);
        auto o = withLevels(levels, boundary);
        o.creases = {{0, 2, sharpness}, {2, 1, sharpness}, {1, 3, sharpness}, {3, 0, sharpness}, {4, 0, 0.8}};
        o.corners = {{5, sharpness}};
        requireSameAsFar(test::jiggled(test::octahedronCage()), SubdivisionScheme::Loop, o);
        auto g = withLevels(levels, boundary);
        g.creases = {{6, 7, sharpness}, {7, 8, sharpness}, {12, 7, 1.0}};
        g.corners = {{18, 2.5}};
        requireSameAsFar(test::jiggled(test::triangleGrid(4)), SubdivisionScheme::Loop, g);
    }
}
