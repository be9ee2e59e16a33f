// data-synth: phantoms sample the analytic shapes at the true voxel positions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "SynthTestUtil.h"
#include "isolab/synth/Phantom.h"

using namespace isolab;
using namespace isolab::synth;
using synthtest::expectedValue;

namespace {

double at(const volume::Volume& v, int64_t i, int64_t j, int64_t k) { return v.value(i, j, k); }

}  // namespace

TEST_CASE("sphere: voxel values are the analytic edge function at patientFromVoxel", "[synth][sphere]") {
    PhantomOptions o;
    o.radiusMm = 20;
    o.dims = {64, 60, 24};
    o.spacingMm = {0.6, 0.7, 2.5};
    o.centreMm = {5, -7, 11};
    o.shapeCentreMm = Vec3d{6.3, -6.1, 12.4};
    o.type = volume::ScalarType::Float32;
    auto p = sphere(o);
    REQUIRE(p);
    const auto& vol = p->volume;
    CHECK(vol.dims() == volume::Dims{64, 60, 24});
    CHECK(p->truth.edgeHalfWidthMm == Approx(1.5 * 2.5));
    const int64_t probes[][3] = {{0, 0, 0}, {63, 59, 23}, {0, 59, 0}, {63, 0, 23}, {32, 30, 12}, {31, 29, 11},
                                 {10, 40, 5}, {50, 12, 18}, {33, 30, 3}, {33, 30, 20}, {5, 30, 12}, {60, 30, 12}};
    for (const auto& q : probes) {
        CAPTURE(q[0], q[1], q[2]);
        const Vec3d pos = vol.geometry.patientFromVoxel(static_cast<double>(q[0]), static_cast<double>(q[1]), static_cast<double>(q[2]));
        CHECK(at(vol, q[0], q[1], q[2]) == Approx(expectedValue(p->truth, pos)).margin(1e-3));
    }
    // Every voxel, against an independent evaluation.
    int64_t bad = 0;
    const Shape s = Shape::sphere({6.3, -6.1, 12.4}, 20);
    for (int64_t k = 0; k < 24; ++k)
        for (int64_t j = 0; j < 60; ++j)
            for (int64_t i = 0; i < 64; ++i) {
                const double d = s.signedDistanceMm(vol.geometry.patientFromVoxel(double(i), double(j), double(k)));
                const double expected = 1000 * std::clamp(0.5 - d / (2 * 3.75), 0.0, 1.0);
                if (std::abs(at(vol, i, j, k) - expected) > 1e-3) ++bad;
            }
    CHECK(bad == 0);
}

TEST_CASE("sphere: anisotropic grid is centred where asked", "[synth][sphere]") {
    PhantomOptions o;
    o.radiusMm = 15;
    o.dims = {101, 91, 41};
    o.spacingMm = {0.6, 0.7, 2.5};
    o.centreMm = {12.5, -30, 47};
    auto p = sphere(o);
    REQUIRE(p);
    const auto& g = p->volume.geometry;
    const Vec3d mid = g.patientFromVoxel(50, 45, 20);
    CHECK(mid.x == Approx(12.5));
    CHECK(mid.y == Approx(-30));
    CHECK(mid.z == Approx(47));
    CHECK(g.spacingMm[0] == 0.6);
    CHECK(g.spacingMm[1] == 0.7);
    CHECK(g.spacingMm[2] == 2.5);
    // Intensity-weighted centroid of the voxels.
    Vec3d moment;
    double mass = 0;
    for (int64_t k = 0; k < 41; ++k)
        for (int64_t j = 0; j < 91; ++j)
            for (int64_t i = 0; i < 101; ++i) {
                const double v = p->volume.value(i, j, k);
                moment += g.patientFromVoxel(double(i), double(j), double(k)) * v;
                mass += v;
            }
    const Vec3d c = moment / mass;
    CHECK(c.x == Approx(12.5).margin(0.02));
    CHECK(c.y == Approx(-30).margin(0.02));
    CHECK(c.z == Approx(47).margin(0.02));
    CHECK(p->truth.centroidLpsMm.x == 12.5);
    CHECK(p->truth.volumeMm3 == Approx(4.0 / 3.0 * geom::kPi * 15 * 15 * 15));
    CHECK(p->truth.areaMm2 == Approx(4.0 * geom::kPi * 15 * 15));
    CHECK(p->suggestedLevel == 500);
}

TEST_CASE("sphere: the level crossing between neighbouring voxels is at the analytic radius", "[synth][sphere]") {
    const auto type = GENERATE(volume::ScalarType::Int16, volume::ScalarType::Float32);
    const double radius = GENERATE(14.3, 17.77);
    CAPTURE(volume::scalarTypeName(type), radius);
    PhantomOptions o;
    o.radiusMm = radius;
    o.dims = {81, 71, 33};
    o.spacingMm = {0.6, 0.7, 2.5};
    o.type = type;
    auto p = sphere(o);
    REQUIRE(p);
    const auto& vol = p->volume;
    const double level = p->suggestedLevel;
    // Along z through the centre column (voxel (40, 35, k) lies on the sphere's axis).
    int crossings = 0;
    for (int64_t k = 0; k + 1 < 33; ++k) {
        const double a = vol.value(40, 35, k), b = vol.value(40, 35, k + 1);
        if ((a - level) * (b - level) >= 0) continue;
        const double t = (level - a) / (b - a);
        const Vec3d pa = vol.geometry.patientFromVoxel(40, 35, double(k)), pb = vol.geometry.patientFromVoxel(40, 35, double(k + 1));
        const Vec3d x = pa + (pb - pa) * t;
        CHECK(std::abs(norm(x) - radius) < 0.05);
        ++crossings;
    }
    CHECK(crossings == 2);
    // And along x, on the finer axis.
    crossings = 0;
    for (int64_t i = 0; i + 1 < 81; ++i) {
        const double a = vol.value(i, 35, 16), b = vol.value(i + 1, 35, 16);
        if ((a - level) * (b - level) >= 0) continue;
        const double t = (level - a) / (b - a);
        const double x = vol.geometry.patientFromVoxel(double(i) + t, 35, 16).x;
        CHECK(std::abs(std::abs(x) - radius) < 0.05);
        ++crossings;
    }
    CHECK(crossings == 2);
}

TEST_CASE("ellipsoid and torus: values and truth", "[synth][ellipsoid][torus]") {
    PhantomOptions o;
    o.dims = {90, 80, 40};
    o.spacingMm = {0.8, 0.9, 1.7};
    o.radiiMm = std::array<double, 3>{30, 22, 14};
    o.type = volume::ScalarType::Float32;
    auto e = ellipsoid(o);
    REQUIRE(e);
    CHECK(e->truth.volumeMm3 == Approx(4.0 / 3.0 * geom::kPi * 30 * 22 * 14));
    CHECK(e->truth.areaMm2 == Approx(ellipsoidAreaLegendreMm2(30, 22, 14)).epsilon(1e-9));
    for (const auto& q : std::vector<std::array<int64_t, 3>>{{0, 0, 0}, {45, 40, 20}, {10, 40, 20}, {80, 40, 20}, {45, 65, 20}, {45, 40, 30}}) {
        const Vec3d pos = e->volume.geometry.patientFromVoxel(double(q[0]), double(q[1]), double(q[2]));
        CHECK(e->volume.value(q[0], q[1], q[2]) == Approx(expectedValue(e->truth, pos)).margin(1e-3));
    }

    o.majorRadiusMm = 25;
    o.minorRadiusMm = 8;
    auto t = torus(o);
    REQUIRE(t);
    CHECK(t->truth.volumeMm3 == Approx(2 * geom::kPi * geom::kPi * 25 * 8 * 8));
    CHECK(t->truth.areaMm2 == Approx(4 * geom::kPi * geom::kPi * 25 * 8));
    CHECK(t->truth.structures.front().volumeMm3 == Approx(torusVolumeMm3(25, 8)));
    // The ring's centre is empty, the tube's centre full.
    const auto& g = t->volume.geometry;
    const Vec3d centreVoxel = g.voxelFromPatient({0, 0, 0});
    CHECK(t->volume.value(std::lround(centreVoxel.x), std::lround(centreVoxel.y), std::lround(centreVoxel.z)) == 0);
    // The sampled volume (coverage × voxel volume) is 2π²Rr² plus the smooth edge's curvature bias
    // (w²/6)·∮2H dA, and ∮2H dA = A/r on a torus.
    double sum = 0;
    for (int64_t n = 0; n < t->volume.voxelCount(); ++n) sum += static_cast<const float*>(t->volume.data())[n];
    const double sampled = sum / 1000.0 * 0.8 * 0.9 * 1.7;
    const double w = t->truth.edgeHalfWidthMm;
    CHECK(sampled == Approx(t->truth.volumeMm3 + w * w / 6 * t->truth.areaMm2 / 8).epsilon(0.002));
}

TEST_CASE("phantoms: bad options are rejected with a message", "[synth][options]") {
    PhantomOptions o;
    o.dims = {32, 32, 32};
    SECTION("zero dims") {
        o.dims = {0, 32, 32};
        auto p = sphere(o);
        REQUIRE_FALSE(p);
        CHECK_THAT(p.errorText(), Catch::Contains("dims"));
    }
    SECTION("negative dims") {
        o.dims = {32, -1, 32};
        CHECK_FALSE(torus(o));
    }
    SECTION("negative spacing") {
        o.spacingMm = {1, -1, 1};
        auto p = ellipsoid(o);
        REQUIRE_FALSE(p);
        CHECK_THAT(p.errorText(), Catch::Contains("spacing"));
    }
    SECTION("zero spacing") {
        o.spacingMm = {1, 1, 0};
        CHECK_FALSE(sheppLogan3d(o));
    }
    SECTION("radius zero or negative") {
        o.radiusMm = GENERATE(0.0, -3.0);
        auto p = sphere(o);
        REQUIRE_FALSE(p);
        CHECK_THAT(p.errorText(), Catch::Contains("radius"));
    }
    SECTION("ellipsoid radius zero") {
        o.radiiMm = std::array<double, 3>{10, 0, 5};
        CHECK_FALSE(ellipsoid(o));
    }
    SECTION("torus minor not below major") {
        o.majorRadiusMm = 5;
        o.minorRadiusMm = 5;
        CHECK_FALSE(torus(o));
        o.minorRadiusMm = -1;
        CHECK_FALSE(torus(o));
    }
    SECTION("tilt too large") {
        o.tiltDegrees = 75;
        CHECK_FALSE(sphere(o));
    }
    SECTION("missing slice out of range") {
        o.missingSlices = {32};
        CHECK_FALSE(sphere(o));
    }
    SECTION("every slice missing") {
        o.dims = {8, 8, 2};
        o.missingSlices = {0, 1};
        CHECK_FALSE(sphere(o));
    }
    SECTION("negative noise") {
        o.noiseSigma = -1;
        CHECK_FALSE(sphere(o));
    }
    SECTION("HU do not fit uint8") {
        o.type = volume::ScalarType::UInt8;
        auto q = ctTorso([&] { auto d = defaultOptions("ct-torso"); d.dims = {64, 64, 40}; d.spacingMm = {6, 6, 8}; d.type = volume::ScalarType::UInt8; return d; }());
        REQUIRE_FALSE(q);
        CHECK_THAT(q.errorText(), Catch::Contains("uint8"));
    }
    SECTION("over the memory budget") {
        o.dims = {1024, 1024, 1024};
        o.budget.bytes = 64ull << 20;
        CHECK_FALSE(sphere(o));
    }
    SECTION("ct-torso needs some length along z") {
        PhantomOptions t = defaultOptions("ct-torso");
        t.dims = {64, 64, 3};
        t.spacingMm = {6, 6, 1};
        auto p = ctTorso(t);
        REQUIRE_FALSE(p);
        CHECK_THAT(p.errorText(), Catch::Contains("z extent"));
    }
    SECTION("unknown kind") {
        auto p = makePhantom("cube", o);
        REQUIRE_FALSE(p);
        CHECK_THAT(p.errorText(), Catch::Contains("cube"));
    }
}

TEST_CASE("sphere: designated initialisers read as documented", "[synth][sphere]") {
    auto p = sphere({.radiusMm = 6, .dims = {24, 24, 12}, .spacingMm = {0.6, 0.7, 2.5}});
    REQUIRE(p);
    CHECK(p->truth.volumeMm3 == Approx(4.0 / 3.0 * geom::kPi * 216));
}

TEST_CASE("phantoms: uint8 primitives default to an inside value that fits", "[synth][options]") {
    PhantomOptions o;
    o.dims = {40, 40, 40};
    o.type = volume::ScalarType::UInt8;
    auto p = sphere(o);
    REQUIRE(p);
    CHECK(p->suggestedLevel == 100);
    CHECK(p->volume.value(20, 20, 20) == 200);
}

TEST_CASE("makePhantom: every kind builds with its defaults on a small grid", "[synth]") {
    for (const auto& kind : phantomKinds()) {
        CAPTURE(kind);
        PhantomOptions o = defaultOptions(kind);
        o.dims = {48, 48, 40};
        o.spacingMm = kind == "ct-torso" ? std::array<double, 3>{8.5, 8.5, 9} : std::array<double, 3>{1, 1, 1};
        auto p = makePhantom(kind, o);
        REQUIRE(p);
        CHECK(p->truth.kind == kind);
        CHECK(p->truth.volumeMm3 > 0);
        CHECK(p->truth.areaMm2 > 0);
        CHECK(p->volume.dims() == volume::Dims{48, 48, 40});
    }
}
