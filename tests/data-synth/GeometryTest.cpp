// data-synth: tilted and gapped grids keep their exact geometry; noise is deterministic.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "SynthTestUtil.h"
#include "isolab/synth/Phantom.h"

using namespace isolab;
using namespace isolab::synth;
using synthtest::expectedValue;

TEST_CASE("tilt: voxels lie on tilted slice planes sz apart along the normal", "[synth][geometry][tilt]") {
    const double tilt = GENERATE(-17.0, 12.5, 25.0);
    CAPTURE(tilt);
    PhantomOptions o;
    o.dims = {40, 50, 30};
    o.spacingMm = {0.8, 0.9, 2.0};
    o.tiltDegrees = tilt;
    o.radiusMm = 12;
    o.type = volume::ScalarType::Float32;
    auto p = sphere(o);
    REQUIRE(p);
    const auto& g = p->volume.geometry;
    const double t = geom::radiansFromDegrees(tilt);
    const Vec3d n{0, std::sin(t), std::cos(t)};
    CHECK(g.isAffine());
    CHECK(g.tiltDegrees() == Approx(std::abs(tilt)).margin(1e-9));
    CHECK(norm(g.sliceNormal() - n) < 1e-12);
    CHECK(g.spacingMm[2] == Approx(2.0 / std::cos(t)));
    const Vec3d o0 = g.patientFromVoxel(0, 0, 0);
    for (int64_t k = 0; k < 30; k += 7)
        for (int64_t j = 0; j < 50; j += 9)
            for (int64_t i = 0; i < 40; i += 13) {
                const Vec3d x = g.patientFromVoxel(double(i), double(j), double(k));
                CHECK(dot(x - o0, n) == Approx(2.0 * double(k)).margin(1e-9));  // on plane k, sz apart
                // the slice step runs along the table (z): same x, y from slice to slice
                const Vec3d next = g.patientFromVoxel(double(i), double(j), double(k + 1));
                CHECK(std::abs(next.x - x.x) < 1e-9);
                CHECK(std::abs(next.y - x.y) < 1e-9);
                CHECK(p->volume.value(i, j, k) == Approx(expectedValue(p->truth, x)).margin(1e-3));
            }
    CHECK(p->volume.report.tiltDegrees == Approx(tilt));
    CHECK_FALSE(p->volume.report.uniform);
    // The grid is still centred on the centre.
    const Vec3d mid = g.patientFromVoxel(19.5, 24.5, 14.5);
    CHECK(norm(mid) < 1e-9);
}

TEST_CASE("missing slices: absent from the stack, the others keep their true positions", "[synth][geometry][gaps]") {
    PhantomOptions o;
    o.dims = {32, 32, 20};
    o.spacingMm = {1, 1, 1.5};
    o.missingSlices = {12, 5, 6, 6};
    o.radiusMm = 9;
    o.type = volume::ScalarType::Float32;
    auto p = sphere(o);
    REQUIRE(p);
    const auto& g = p->volume.geometry;
    REQUIRE(p->volume.dims() == volume::Dims{32, 32, 17});
    REQUIRE_FALSE(g.isAffine());
    REQUIRE(g.slicePositionsMm.size() == 17);
    std::vector<int64_t> kept;
    for (int64_t k = 0; k < 20; ++k)
        if (k != 5 && k != 6 && k != 12) kept.push_back(k);
    const double z0 = -0.5 * 19 * 1.5;
    for (std::size_t m = 0; m < kept.size(); ++m) {
        CAPTURE(m);
        const Vec3d pos = g.patientFromVoxel(0, 0, double(m));
        CHECK(pos.z == Approx(z0 + 1.5 * double(kept[m])));
        CHECK(pos.x == Approx(-15.5));
        CHECK(g.slicePositionsMm[m].z == Approx(pos.z));
        const Vec3d inner = g.patientFromVoxel(16, 13, double(m));
        CHECK(p->volume.value(16, 13, int64_t(m)) == Approx(expectedValue(p->truth, inner)).margin(1e-3));
    }
    CHECK(p->truth.geometry.missingSlices == std::vector<int64_t>{5, 6, 12});
    CHECK(p->truth.edgeHalfWidthMm == Approx(1.5 * 3 * 1.5));  // the longest step spans the 2-slice gap
    const auto& r = p->volume.report;
    REQUIRE(r.gaps.size() == 2);
    CHECK(r.gaps[0].afterSlice == 4);
    CHECK(r.gaps[0].spacingMm == Approx(4.5));
    CHECK(r.gaps[0].missingSlices == 2);
    CHECK(r.gaps[1].afterSlice == 9);
    CHECK(r.gaps[1].missingSlices == 1);
    CHECK(r.nominalSliceSpacingMm == Approx(1.5));
    CHECK_FALSE(r.uniform);
}

TEST_CASE("missing slices at the ends keep an affine grid", "[synth][geometry][gaps]") {
    PhantomOptions o;
    o.dims = {16, 16, 10};
    o.missingSlices = {0, 9};
    auto p = sphere(o);
    REQUIRE(p);
    CHECK(p->volume.dims()[2] == 8);
    CHECK(p->volume.geometry.isAffine());
    CHECK(p->volume.geometry.originMm.z == Approx(-3.5));
}

TEST_CASE("noise: deterministic for a seed, with the requested sigma", "[synth][noise]") {
    PhantomOptions o;
    o.dims = {96, 96, 40};
    o.radiusMm = 5;
    o.noiseSigma = 50;
    o.seed = 7;
    o.type = volume::ScalarType::Float32;
    o.threads = 1;
    auto a = sphere(o);
    o.threads = 3;
    auto b = sphere(o);
    o.seed = 8;
    auto c = sphere(o);
    REQUIRE(a);
    REQUIRE(b);
    REQUIRE(c);
    CHECK(std::memcmp(a->volume.data(), b->volume.data(), a->volume.sizeBytes()) == 0);
    CHECK(std::memcmp(a->volume.data(), c->volume.data(), a->volume.sizeBytes()) != 0);
    // Far from the sphere every voxel is 0 + noise.
    double sum = 0, sum2 = 0;
    int64_t count = 0;
    for (int64_t k = 0; k < 40; ++k)
        for (int64_t j = 0; j < 96; ++j)
            for (int64_t i = 0; i < 96; ++i) {
                const Vec3d x = a->volume.geometry.patientFromVoxel(double(i), double(j), double(k));
                if (norm(x) < 15) continue;
                const double v = a->volume.value(i, j, k);
                sum += v;
                sum2 += v * v;
                ++count;
            }
    const double mean = sum / double(count);
    const double sigma = std::sqrt(sum2 / double(count) - mean * mean);
    CHECK(std::abs(mean) < 0.5);
    CHECK(sigma == Approx(50).epsilon(0.02));
    CHECK(a->truth.noiseSigma == 50);

    // Removing slices does not change the noise of the others (seeded per slice of the full grid).
    o.seed = 7;
    o.missingSlices = {3};
    o.dims = {96, 96, 40};
    auto d = sphere(o);
    REQUIRE(d);
    const float* full = a->volume.dataAs<float>();
    const float* gapped = d->volume.dataAs<float>();
    // Slice 0 is far from the sphere in both: noise only, identical.
    CHECK(std::memcmp(full, gapped, sizeof(float) * 96 * 96) == 0);
    // Slice 4 of the full grid is stored slice 3.
    CHECK(std::memcmp(full + 4 * 96 * 96, gapped + 3 * 96 * 96, sizeof(float) * 96 * 10) == 0);
}

TEST_CASE("noise: integer volumes round and clamp", "[synth][noise]") {
    PhantomOptions o;
    o.dims = {32, 32, 16};
    o.noiseSigma = 30;
    o.type = volume::ScalarType::UInt8;
    auto p = sphere(o);
    REQUIRE(p);
    const auto range = p->volume.range();
    CHECK(range[0] == 0);
    CHECK(range[1] == 255);
}
