// CSG by ray classification (course notes 8.2.1, Figures 33–34): interval lists of two overlapping
// spheres against the analytic intervals, cut-face normals, rays from inside, empty results.
#include <catch2/catch.hpp>

#include "Csg.h"
#include "Primitives.h"

using namespace isolab::raytracer;
using isolab::geom::Transform;

namespace {

// Unit spheres at x = -0.5 (A) and x = +0.5 (B); the ray runs along +x from x = -5, so t = x + 5.
ShapePtr sphereAt(double x, double r = 1) { return std::make_shared<Transformed>(std::make_shared<Sphere>(r), Transform::translate({x, 0, 0})); }

std::vector<Crossing> run(CsgOp op, const Point3& o = {-5, 0, 0}, ShapePtr a = sphereAt(-0.5), ShapePtr b = sphereAt(0.5)) {
    const CsgShape csg(op, std::move(a), std::move(b));
    std::vector<Crossing> out;
    csg.intersectAll(Ray{o, {1, 0, 0}}, 0, out);
    return out;
}

void checkInterval(const std::vector<Crossing>& c, double t0, double t1) {
    REQUIRE(c.size() == 2);
    CHECK(c[0].t == Approx(t0));
    CHECK(c[1].t == Approx(t1));
    CHECK(c[0].entering);
    CHECK_FALSE(c[1].entering);
    // Outward normals: against the ray on entry, along it on exit.
    CHECK(c[0].normal.x == Approx(-1));
    CHECK(c[1].normal.x == Approx(1));
}

}  // namespace

TEST_CASE("csg: union, intersection and both differences of two spheres give the analytic intervals", "[raytracer][csg]") {
    checkInterval(run(CsgOp::Union), 3.5, 6.5);
    checkInterval(run(CsgOp::Intersection), 4.5, 5.5);
    checkInterval(run(CsgOp::Difference), 3.5, 4.5);         // A − B: the exit is B's entry, flipped
    checkInterval(run(CsgOp::ReverseDifference), 5.5, 6.5);  // B − A: the entry is A's exit, flipped
}

TEST_CASE("csg: rays starting inside use the inside flag", "[raytracer][csg]") {
    auto u = run(CsgOp::Union, {0, 0, 0});
    REQUIRE(u.size() == 1);
    CHECK(u[0].t == Approx(1.5));
    CHECK_FALSE(u[0].entering);
    auto d = run(CsgOp::Difference, {-1, 0, 0});  // inside A, outside B: leaves at B's surface
    REQUIRE(d.size() == 1);
    CHECK(d[0].t == Approx(0.5));
    CHECK(d[0].normal.x == Approx(1));
    auto i = run(CsgOp::Intersection, {0, 0, 0});
    REQUIRE(i.size() == 1);
    CHECK(i[0].t == Approx(0.5));
}

TEST_CASE("csg: nested and disjoint operands, and subtrees as leaves", "[raytracer][csg]") {
    CHECK(run(CsgOp::Difference, {-5, 0, 0}, sphereAt(0, 0.5), sphereAt(0, 1)).empty());  // small − big
    CHECK(run(CsgOp::Intersection, {-5, 0, 0}, sphereAt(-3, 0.5), sphereAt(3, 0.5)).empty());
    auto hollow = run(CsgOp::Difference, {-5, 0, 0}, sphereAt(0, 1), sphereAt(0, 0.5));  // a shell: two intervals
    REQUIRE(hollow.size() == 4);
    CHECK(hollow[1].t == Approx(4.5));
    CHECK(hollow[1].normal.x == Approx(1));  // the inner cavity wall faces the cavity
    CHECK(hollow[2].normal.x == Approx(-1));
    // (A ∪ B) − C with C a box cutting the middle out: a subtree is a leaf like any other.
    const auto lens = std::make_shared<CsgShape>(CsgOp::Union, sphereAt(-0.5), sphereAt(0.5));
    const auto slab = std::make_shared<Box>(Point3{-0.25, -2, -2}, Point3{0.25, 2, 2});
    auto cut = run(CsgOp::Difference, {-5, 0, 0}, lens, slab);
    REQUIRE(cut.size() == 4);
    CHECK(cut[1].t == Approx(4.75));
    CHECK(cut[2].t == Approx(5.25));
    CHECK(cut[1].normal.x == Approx(1));
    CHECK(cut[2].normal.x == Approx(-1));
}

TEST_CASE("csg: the cut face of a sphere minus a box has the box's flipped normal", "[raytracer][csg]") {
    // A unit sphere with the half-space z > 0 removed by a box: rays from above hit the flat cut at z = 0.
    const CsgShape hemi(CsgOp::Difference, std::make_shared<Sphere>(1), std::make_shared<Box>(Point3{-2, -2, 0}, Point3{2, 2, 2}));
    std::vector<Crossing> out;
    hemi.intersectAll(Ray{{0.3, 0.2, 5}, {0, 0, -1}}, 0, out);
    REQUIRE(out.size() == 2);
    CHECK(out[0].t == Approx(5));
    CHECK(out[0].entering);
    CHECK(out[0].normal.z == Approx(1));  // the box's bottom face (−z) flipped to face out of the result
    CHECK(hemi.contains({0, 0, -0.5}));
    CHECK_FALSE(hemi.contains({0, 0, 0.5}));
}

TEST_CASE("csg: POV-Ray's union keeps every operand's surface, the merge only the boundary", "[raytracer][csg]") {
    // Along the ray (t = x + 5): A from 3.5 to 5.5, B from 4.5 to 6.5; their union's boundary is 3.5
    // and 6.5 (the merge), the union itself also crosses B's entry at 4.5 and A's exit at 5.5, inside
    // the other sphere, as POV-Ray draws them through a transparent operand.
    checkInterval(run(CsgOp::Union), 3.5, 6.5);
    const SurfaceUnion u({sphereAt(-0.5), sphereAt(0.5)});
    std::vector<Crossing> all;
    u.intersectAll(Ray{{-5, 0, 0}, {1, 0, 0}}, 0, all);
    REQUIRE(all.size() == 4);
    const double t[4] = {3.5, 4.5, 5.5, 6.5};
    const bool entering[4] = {true, true, false, false};
    for (int i = 0; i < 4; ++i) {
        CAPTURE(i);
        CHECK(all[i].t == Approx(t[i]));
        CHECK(all[i].entering == entering[i]);
    }
    // The first crossing beyond each surface is the next one, so a transparent ray sees all four.
    for (int i = 0; i < 4; ++i) {
        const auto first = u.intersectFirst(Ray{{-5, 0, 0}, {1, 0, 0}}, i == 0 ? 0.0 : t[i - 1] + 1e-9);
        REQUIRE(first);
        CHECK(first->t == Approx(t[i]));
    }
    CHECK(u.contains({0, 0, 0}));
    CHECK(u.contains({-1.2, 0, 0}));
    CHECK_FALSE(u.contains({0, 1.2, 0}));
}
