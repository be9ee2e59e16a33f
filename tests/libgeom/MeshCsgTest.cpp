#include <catch2/catch.hpp>

#include <cmath>

#include "isolab/geom/CsgTree.h"
#include "isolab/geom/MeshCsg.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/geom/Primitives.h"
#include "isolab/geom/SelfIntersection.h"

using namespace isolab::geom;

namespace {

TriangleMesh translated(TriangleMesh m, const Vector3& d) {
    transformMesh(m, Transform::translate(d));
    return m;
}

/// A sphere of radius R minus a through-cylinder of radius a about z: the "napkin ring",
/// volume 4π/3 (R² − a²)^{3/2}; signed distance max(|p| − R, a − ρ).
struct NapkinRing {
    double R = 10, a = 4;
    double volume() const { return 4 * kPi / 3 * std::pow(R * R - a * a, 1.5); }
    double area() const {
        const double h = 2 * std::sqrt(R * R - a * a);
        return 2 * kPi * R * h + 2 * kPi * a * h;
    }
    double distance(const std::array<float, 3>& p) const {
        const double r = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
        const double rho = std::hypot(double(p[0]), double(p[1]));
        return std::max(r - R, a - rho);
    }
};

}  // namespace

TEST_CASE("meshCsg: sphere minus cylinder is within the stated voxel error", "[libgeom][csg]") {
    const NapkinRing truth;
    const TriangleMesh sphere = icosphere({.radius = truth.R, .level = 5});
    const TriangleMesh drill =
        translated(cylinder({.radius = truth.a, .height = 30, .segments = 256}), {0, 0, -15});
    const double voxel = GENERATE(0.4, 0.2);
    CAPTURE(voxel);
    const auto result = meshCsg(sphere, drill, CsgOperation::Difference, {.voxelSizeMm = voxel});
    REQUIRE(result);
    const CsgMesh& ring = *result;
    CHECK(ring.errorBoundMm == Approx(std::sqrt(3.0) / 2 * voxel));
    const MeshTopology topo = analyseTopology(ring.mesh);
    CHECK(topo.watertight());
    CHECK(topo.eulerCharacteristic == 0);  // a ring: genus 1
    // Every vertex within the bound of the exact surface (measured against the analytic solid).
    double worst = 0;
    for (const auto& p : ring.mesh.positions) worst = std::max(worst, std::abs(truth.distance(p)));
    CAPTURE(worst);
    CHECK(worst <= ring.errorBoundMm);
    // Volume: within area × bound, and in practice far closer.
    const double v = enclosedVolumeMm3(ring.mesh);
    CHECK(std::abs(v - truth.volume()) <= truth.area() * ring.errorBoundMm);
    CHECK(v == Approx(truth.volume()).epsilon(0.01));
}

TEST_CASE("meshCsg: union and intersection of boxes", "[libgeom][csg]") {
    const TriangleMesh a = box({.halfX = 2, .halfY = 2, .halfZ = 2});
    const TriangleMesh b = translated(box({.halfX = 2, .halfY = 2, .halfZ = 2}), {2, 2, 0});
    const CsgOptions options{.voxelSizeMm = 0.125};
    const auto u = meshCsg(a, b, CsgOperation::Union, options);
    const auto i = meshCsg(a, b, CsgOperation::Intersection, options);
    const auto d = meshCsg(a, b, CsgOperation::Difference, options);
    REQUIRE(u);
    REQUIRE(i);
    REQUIRE(d);
    // 64 + 64 − 16, 16 (2 × 2 × 4), 64 − 16; edges are rounded by up to the bound.
    CHECK(enclosedVolumeMm3(u->mesh) == Approx(112).epsilon(0.02));
    CHECK(enclosedVolumeMm3(i->mesh) == Approx(16).epsilon(0.03));
    CHECK(enclosedVolumeMm3(d->mesh) == Approx(48).epsilon(0.02));
    for (const auto* r : {&*u, &*i, &*d}) CHECK(analyseTopology(r->mesh).watertight());
    const auto apart = meshCsg(a, translated(a, {10, 0, 0}), CsgOperation::Intersection, options);
    REQUIRE(apart);
    CHECK(apart->mesh.triangles.empty());
    CHECK_FALSE(apart.diagnostics().empty());
}

TEST_CASE("meshCsg: open, non-manifold and self-intersecting operands are rejected with a face index", "[libgeom][csg]") {
    const TriangleMesh good = box({.halfX = 1, .halfY = 1, .halfZ = 1});
    SECTION("open") {
        TriangleMesh open = good;
        open.triangles.erase(open.triangles.begin() + 5);
        const auto r = meshCsg(open, good, CsgOperation::Union);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("mesh A face") && Catch::Contains("open"));
    }
    SECTION("inconsistent orientation") {
        TriangleMesh flipped = good;
        std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
        const auto r = meshCsg(good, flipped, CsgOperation::Union);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("mesh B face") && Catch::Contains("orientation"));
    }
    SECTION("non-manifold: a third triangle on an edge") {
        TriangleMesh fin = good;
        fin.positions.push_back({5, 5, 5});
        const auto [p, q, s] = fin.triangles[0];
        fin.triangles.push_back({p, q, static_cast<std::uint32_t>(fin.positions.size() - 1)});
        const auto r = meshCsg(fin, good, CsgOperation::Union);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("face 12") && Catch::Contains("not manifold"));
    }
    SECTION("two solids touching at one vertex") {
        TriangleMesh pair = good;
        TriangleMesh other = translated(good, {2, 2, 2});
        // Weld other's corner (−1, −1, −1) + (2, 2, 2) onto good's corner (1, 1, 1).
        const auto base = static_cast<std::uint32_t>(pair.positions.size());
        std::uint32_t weldFrom = 0, weldTo = 0;
        for (std::uint32_t v = 0; v < other.positions.size(); ++v)
            if (other.positions[v] == std::array<float, 3>{1, 1, 1}) weldFrom = v;
        for (std::uint32_t v = 0; v < good.positions.size(); ++v)
            if (good.positions[v] == std::array<float, 3>{1, 1, 1}) weldTo = v;
        pair.positions.insert(pair.positions.end(), other.positions.begin(), other.positions.end());
        for (auto t : other.triangles) {
            for (auto& v : t) v = v == weldFrom ? weldTo : v + base;
            pair.triangles.push_back(t);
        }
        const auto r = meshCsg(pair, good, CsgOperation::Union);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("vertex " + std::to_string(weldTo)) && Catch::Contains("fan"));
    }
    SECTION("self-intersecting: two overlapping boxes in one mesh") {
        TriangleMesh both = good;
        const TriangleMesh other = translated(good, {1, 0.5, 0.25});
        const auto base = static_cast<std::uint32_t>(both.positions.size());
        both.positions.insert(both.positions.end(), other.positions.begin(), other.positions.end());
        for (auto t : other.triangles) both.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
        const auto hit = findSelfIntersection(both);
        REQUIRE(hit);
        CHECK(hit->first < 12);
        CHECK(hit->second >= 12);
        const auto r = meshCsg(both, good, CsgOperation::Union);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("mesh A face " + std::to_string(hit->first)) && Catch::Contains("intersects itself"));
    }
    SECTION("bad voxel size") {
        CHECK_FALSE(meshCsg(good, good, CsgOperation::Union, {.voxelSizeMm = 0}));
        CHECK_FALSE(meshCsg(good, good, CsgOperation::Union, {.voxelSizeMm = 1e-4}));  // memory guard
    }
}

TEST_CASE("checkSolid: the closed primitives pass, with no false self-intersections", "[libgeom][csg]") {
    CHECK(checkSolid(torus({.majorRadius = 3, .minorRadius = 1}), "torus"));
    CHECK(checkSolid(uvSphere({}), "sphere"));
    CHECK(checkSolid(icosphere({.level = 4}), "icosphere"));
    CHECK(checkSolid(cone({}), "cone"));
    CHECK(checkSolid(box({.subdivisions = 4}), "box"));
    CHECK(checkSolid(superquadric({.northSouthExponent = 0.3, .eastWestExponent = 1.7}), "superquadric"));
}

TEST_CASE("meshFromCsgTree: a tree of transformed primitives, evaluated through level sets", "[libgeom][csg]") {
    const NapkinRing truth;
    const auto tree = CsgNode::combine(CsgOperation::Difference, CsgNode::leaf(CsgSphere{truth.R}),
                                       CsgNode::leaf(CsgCylinder{truth.a, 30}, Transform::translate({0, 0, -15})));
    CHECK(tree->leafCount() == 2);
    CHECK_FALSE(tree->isLeaf());
    const auto ring = meshFromCsgTree(*tree, {.csg = {.voxelSizeMm = 0.3}});
    REQUIRE(ring);
    CHECK(enclosedVolumeMm3(ring->mesh) == Approx(truth.volume()).epsilon(0.01));
    double worst = 0;
    for (const auto& p : ring->mesh.positions) worst = std::max(worst, std::abs(truth.distance(p)));
    CHECK(worst <= ring->errorBoundMm);
    // An anisotropically scaled sphere leaf (an ellipsoid 2 × 3 × 4) keeps its volume.
    const auto ellipsoid = meshFromCsgTree(*CsgNode::leaf(CsgSphere{1}, Transform::scale(2, 3, 4)), {.csg = {.voxelSizeMm = 0.1}});
    REQUIRE(ellipsoid);
    CHECK(enclosedVolumeMm3(ellipsoid->mesh) == Approx(4 * kPi / 3 * 24).epsilon(0.01));
    // Mesh leaves are checked: an open mesh names the leaf.
    TriangleMesh open = box({});
    open.triangles.pop_back();
    const auto bad = meshFromCsgTree(*CsgNode::combine(CsgOperation::Union, CsgNode::leaf(CsgBox{}),
                                                       CsgNode::leaf(CsgMeshShape{std::make_shared<TriangleMesh>(open)})));
    REQUIRE_FALSE(bad);
    CHECK_THAT(bad.errorText(), Catch::Contains("leaf 1 (mesh) face"));
}

TEST_CASE("findSelfIntersection: coplanar overlaps, crossings at a shared vertex and folded neighbours", "[libgeom][csg]") {
    const auto mesh = [](std::vector<std::array<float, 3>> positions, std::vector<std::array<std::uint32_t, 3>> triangles) {
        TriangleMesh m;
        m.positions = std::move(positions);
        m.triangles = std::move(triangles);
        return m;
    };
    SECTION("two coplanar squares overlapping by half, no shared vertex") {
        const TriangleMesh m = mesh({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 1, 0}, {3, 1, 0}, {3, 3, 0}, {1, 3, 0}},
                                    {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}});
        const auto hit = findSelfIntersection(m);
        REQUIRE(hit);
        CHECK(hit->first < 2);
        CHECK(hit->second >= 2);
        // Side by side (touching nowhere) they are fine.
        TriangleMesh apart = m;
        for (std::size_t v = 4; v < 8; ++v) apart.positions[v][0] += 5;
        CHECK_FALSE(findSelfIntersection(apart));
    }
    SECTION("a triangle through another at their common vertex") {
        const TriangleMesh through = mesh({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {1, 1, -1}, {1, 1, 1}}, {{0, 1, 2}, {0, 3, 4}});
        CHECK(findSelfIntersection(through) == std::pair<std::uint32_t, std::uint32_t>{0, 1});
        // The same fin pointing away from the first triangle only touches it at the vertex.
        const TriangleMesh away = mesh({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {-1, -1, -1}, {-1, -1, 1}}, {{0, 1, 2}, {0, 3, 4}});
        CHECK_FALSE(findSelfIntersection(away));
        // Coplanar wedges at a common vertex: overlapping, then disjoint.
        const TriangleMesh wedges = mesh({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 1, 0}, {1, 2, 0}}, {{0, 1, 2}, {0, 3, 4}});
        CHECK(findSelfIntersection(wedges));
        const TriangleMesh fan = mesh({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {-2, 0.5f, 0}, {-2, -0.5f, 0}}, {{0, 1, 2}, {0, 3, 4}});
        CHECK_FALSE(findSelfIntersection(fan));
    }
    SECTION("neighbours across an edge folded onto each other") {
        const TriangleMesh folded = mesh({{0, 0, 0}, {2, 0, 0}, {1, 2, 0}, {1, 1, 0}}, {{0, 1, 2}, {1, 0, 3}});
        CHECK(findSelfIntersection(folded));
        const TriangleMesh flat = mesh({{0, 0, 0}, {2, 0, 0}, {1, 2, 0}, {1, -1, 0}}, {{0, 1, 2}, {1, 0, 3}});
        CHECK_FALSE(findSelfIntersection(flat));
    }
    SECTION("closed primitives and sweeps report nothing") {
        CHECK_FALSE(findSelfIntersection(box({.subdivisions = 3})));
        CHECK_FALSE(findSelfIntersection(cylinder({.segments = 40})));
        CHECK_FALSE(findSelfIntersection(disc({.radius = 1, .segments = 12})));
        CHECK_FALSE(findSelfIntersection(icosphere({.level = 3})));
    }
}
