// Implicit field functions against their analytic definitions (course notes 8.3.1).
#include <catch2/catch.hpp>

#include <cmath>

#include "isolab/geom/ImplicitField.h"

using namespace isolab;
using geom::ImplicitField;
using geom::ImplicitKernel;
using geom::ImplicitNode;
using geom::ImplicitOp;
using geom::ImplicitSource;
using geom::Vec3d;

namespace {

ImplicitSource point(Vec3d centre, double radius, ImplicitKernel kernel, double strength = 1) {
    ImplicitSource s;
    s.shape = geom::SourceShape::Point;
    s.centreMm = centre;
    s.radiusMm = radius;
    s.kernel = kernel;
    s.strength = strength;
    return s;
}

}  // namespace

TEST_CASE("kernelProfile: the published kernels at known points", "[libgeom][implicit]") {
    // Wyvill: C(0) = 1, C(1/2) = 1/2 (the kernel's design property), C(1) = 0, C'(1) = 0.
    CHECK(geom::kernelProfile(ImplicitKernel::Wyvill, 0) == Approx(1));
    CHECK(geom::kernelProfile(ImplicitKernel::Wyvill, 0.5) == Approx(0.5));
    CHECK(geom::kernelProfile(ImplicitKernel::Wyvill, 1) == Approx(0).margin(1e-12));
    CHECK(geom::kernelProfile(ImplicitKernel::Wyvill, 1.5) == 0);
    const double slopeAt1 = (geom::kernelProfile(ImplicitKernel::Wyvill, 1.0) - geom::kernelProfile(ImplicitKernel::Wyvill, 1.0 - 1e-4)) / 1e-4;
    CHECK(slopeAt1 == Approx(0).margin(1e-3));
    // Nishimura's metaball: 1 - 3q² up to 1/3, (3/2)(1 - q)² to 1; continuous at 1/3 (value 2/3).
    CHECK(geom::kernelProfile(ImplicitKernel::Metaball, 0) == Approx(1));
    CHECK(geom::kernelProfile(ImplicitKernel::Metaball, 1.0 / 3.0) == Approx(2.0 / 3.0));
    CHECK(geom::kernelProfile(ImplicitKernel::Metaball, 1.0 / 3.0 + 1e-9) == Approx(2.0 / 3.0));
    CHECK(geom::kernelProfile(ImplicitKernel::Metaball, 0.5) == Approx(1.5 * 0.25));
    CHECK(geom::kernelProfile(ImplicitKernel::Metaball, 1.2) == 0);
    // Blinn: exp(-a q²).
    CHECK(geom::kernelProfile(ImplicitKernel::Blinn, 1.0) == Approx(std::exp(-1.0)));
    CHECK(geom::kernelProfile(ImplicitKernel::Blinn, 2.0, 0.5) == Approx(std::exp(-2.0)));
}

TEST_CASE("ImplicitSource: point, segment and ellipsoid distances feed the kernel", "[libgeom][implicit]") {
    const ImplicitSource p = point({1, 2, 3}, 10, ImplicitKernel::Wyvill, 2);
    CHECK(p.value({6, 2, 3}) == Approx(2 * 0.5));  // r = 5 = R/2
    ImplicitSource seg;
    seg.shape = geom::SourceShape::Segment;
    seg.startMm = {0, 0, 0};
    seg.endMm = {10, 0, 0};
    seg.radiusMm = 4;
    seg.kernel = ImplicitKernel::Distance;
    CHECK(seg.value({5, 3, 0}) == Approx(1));     // 3 mm from the middle
    CHECK(seg.value({-3, 0, 4}) == Approx(-1));   // 5 mm from the start cap
    ImplicitSource ell;
    ell.shape = geom::SourceShape::Ellipsoid;
    ell.centreMm = {0, 0, 0};
    ell.axesMm = {10, 5, 2};
    ell.kernel = ImplicitKernel::Metaball;
    CHECK(ell.value({5, 0, 0}) == Approx(1.5 * 0.25));   // q = 1/2 along L
    CHECK(ell.value({0, 2.5, 0}) == Approx(1.5 * 0.25));  // and along P
    ell.kernel = ImplicitKernel::Distance;
    CHECK(ell.value({10, 0, 0}) == Approx(0).margin(1e-12));  // on the surface
    CHECK(ell.value({0, 0, 3}) == Approx(-1).epsilon(0.05));   // 1 mm beyond the short axis
}

TEST_CASE("ImplicitField: union, intersection and difference are exact set operations at the level", "[libgeom][implicit]") {
    const double level = 0.5;
    const auto a = ImplicitNode::leaf(point({0, 0, 0}, 10, ImplicitKernel::Wyvill));
    const auto b = ImplicitNode::leaf(point({6, 0, 0}, 10, ImplicitKernel::Blinn));
    const ImplicitField fa(a, level), fb(b, level);
    const ImplicitField unite(ImplicitNode::combine(ImplicitOp::Union, {a, b}), level);
    const ImplicitField meet(ImplicitNode::combine(ImplicitOp::Intersection, {a, b}), level);
    const ImplicitField minus(ImplicitNode::combine(ImplicitOp::Difference, {a, b}), level);
    const ImplicitField blend(ImplicitNode::combine(ImplicitOp::Sum, {a, b}), level);
    for (double x = -12; x <= 18; x += 0.37)
        for (double y = -9; y <= 9; y += 1.3) {
            const Vec3d p{x, y, 0.4};
            const bool inA = fa.value(p) >= level, inB = fb.value(p) >= level;
            CAPTURE(x, y);
            CHECK((unite.value(p) >= level) == (inA || inB));
            CHECK((meet.value(p) >= level) == (inA && inB));
            CHECK((minus.value(p) >= level) == (inA && !inB));
            CHECK(blend.value(p) >= unite.value(p));  // non-negative kernels: blending grows the union
        }
}

TEST_CASE("smoothMax: between max and max + k/4, equal to max beyond the blend", "[libgeom][implicit]") {
    CHECK(geom::smoothMax(1.0, 0.2, 0.5) == 1.0);
    CHECK(geom::smoothMax(0.3, 0.3, 0.4) == Approx(0.3 + 0.1));
    for (double d = -0.6; d <= 0.6; d += 0.05) {
        const double s = geom::smoothMax(0.5 + d, 0.5, 0.4);
        CHECK(s >= std::max(0.5 + d, 0.5) - 1e-15);
        CHECK(s <= std::max(0.5 + d, 0.5) + 0.1 + 1e-15);
    }
}

TEST_CASE("ImplicitField::bounds: from kernel supports and radii", "[libgeom][implicit]") {
    SECTION("Wyvill: the support radius") {
        const ImplicitField f(ImplicitNode::leaf(point({1, 2, 3}, 10, ImplicitKernel::Wyvill)), 0.5);
        auto b = f.bounds();
        REQUIRE(b);
        CHECK(b->min.x == Approx(-9));
        CHECK(b->max.z == Approx(13));
    }
    SECTION("Blinn: where the kernel falls below the level") {
        const ImplicitField f(ImplicitNode::leaf(point({0, 0, 0}, 4, ImplicitKernel::Blinn, 2)), 0.5);
        auto b = f.bounds();
        REQUIRE(b);
        CHECK(b->max.x == Approx(4 * std::sqrt(std::log(4.0))));
    }
    SECTION("sum of n sources: each must fall below level/n") {
        const auto s = ImplicitNode::leaf(point({0, 0, 0}, 4, ImplicitKernel::Blinn));
        const ImplicitField f(ImplicitNode::combine(ImplicitOp::Sum, {s, s}), 0.5);
        auto b = f.bounds();
        REQUIRE(b);
        CHECK(b->max.x == Approx(4 * std::sqrt(std::log(4.0))));
    }
    SECTION("intersection: the overlap of the boxes") {
        const auto a = ImplicitNode::leaf(point({0, 0, 0}, 10, ImplicitKernel::Wyvill));
        const auto c = ImplicitNode::leaf(point({8, 0, 0}, 10, ImplicitKernel::Wyvill));
        auto b = ImplicitField(ImplicitNode::combine(ImplicitOp::Intersection, {a, c}), 0.5).bounds();
        REQUIRE(b);
        CHECK(b->min.x == Approx(-2));
        CHECK(b->max.x == Approx(10));
    }
    SECTION("failures: unbounded, empty, invalid") {
        auto unbounded = ImplicitField(ImplicitNode::leaf(point({0, 0, 0}, 10, ImplicitKernel::Wyvill)), 0.0).bounds();
        REQUIRE_FALSE(unbounded);
        CHECK_THAT(unbounded.errorText(), Catch::Contains("level <= 0"));
        auto empty = ImplicitField(ImplicitNode::leaf(point({0, 0, 0}, 10, ImplicitKernel::Wyvill)), 1.5).bounds();
        REQUIRE_FALSE(empty);
        CHECK_THAT(empty.errorText(), Catch::Contains("empty"));
        auto wideBlend = ImplicitField(ImplicitNode::combine(ImplicitOp::SmoothUnion,
                                                             {ImplicitNode::leaf(point({0, 0, 0}, 10, ImplicitKernel::Wyvill)),
                                                              ImplicitNode::leaf(point({5, 0, 0}, 10, ImplicitKernel::Wyvill))},
                                                             2.5),
                                       0.5)
                             .bounds();
        REQUIRE_FALSE(wideBlend);
        CHECK_THAT(wideBlend.errorText(), Catch::Contains("blend"));
        auto negative = ImplicitField(ImplicitNode::leaf(point({0, 0, 0}, -1, ImplicitKernel::Wyvill)), 0.5).bounds();
        REQUIRE_FALSE(negative);
        CHECK_THAT(negative.errorText(), Catch::Contains("radius: must be positive"));
    }
}

TEST_CASE("implicitKernelFromName: the documented names", "[libgeom][implicit]") {
    for (auto k : {ImplicitKernel::Blinn, ImplicitKernel::Wyvill, ImplicitKernel::Metaball, ImplicitKernel::Distance})
        CHECK(geom::implicitKernelFromName(geom::implicitKernelName(k)) == k);
    CHECK_FALSE(geom::implicitKernelFromName("gaussian"));
}
