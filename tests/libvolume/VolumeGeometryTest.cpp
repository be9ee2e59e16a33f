#include <catch2/catch.hpp>

#include "isolab/volume/GeometryReport.h"
#include "isolab/volume/MemoryBudget.h"
#include "isolab/volume/SliceImage.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeGeometry.h"

using namespace isolab;
using geom::Vec3d;

TEST_CASE("VolumeGeometry: affine voxel to patient and back", "[libvolume][geometry]") {
    volume::VolumeGeometry g;
    g.spacingMm = {0.6, 0.7, 2.5};
    g.originMm = {-10, 20, 30};
    // Rotated 90 degrees about z: i runs along +P, j along -L.
    g.direction = geom::Mat3d::fromColumns({0, 1, 0}, {-1, 0, 0}, {0, 0, 1});
    const Vec3d p = g.patientFromVoxel(10, 4, 3);
    CHECK(p.x == Approx(-10 - 4 * 0.7));
    CHECK(p.y == Approx(20 + 10 * 0.6));
    CHECK(p.z == Approx(30 + 3 * 2.5));
    const Vec3d back = g.voxelFromPatient(p);
    CHECK(back.x == Approx(10));
    CHECK(back.y == Approx(4));
    CHECK(back.z == Approx(3));
    CHECK(g.tiltDegrees() == Approx(0).margin(1e-9));
}

TEST_CASE("VolumeGeometry: per-slice positions are interpolated exactly", "[libvolume][geometry]") {
    volume::VolumeGeometry g;
    g.spacingMm = {1, 1, 2};
    g.slicePositionsMm = {{0, 0, 0}, {0, 0, 2}, {0, 0, 8}};  // a gap of two slices after slice 1
    CHECK(g.patientFromVoxel(0, 0, 1).z == Approx(2));
    CHECK(g.patientFromVoxel(0, 0, 1.5).z == Approx(5));
    CHECK(g.patientFromVoxel(3, 2, 2).x == Approx(3));
    CHECK(g.patientFromVoxel(3, 2, 2).z == Approx(8));
    const auto j = g.jacobian(1, 3);
    CHECK(j.column(2).z == Approx(4));  // central difference of slice positions
}

TEST_CASE("analyseSlicePositions: spacing, gaps and tilt come from the positions", "[libvolume][geometry]") {
    const Vec3d normal{0, 0, 1};
    SECTION("uniform") {
        std::vector<Vec3d> p;
        for (int k = 0; k < 10; ++k) p.push_back({0, 0, 2.5 * k});
        const auto r = volume::analyseSlicePositions(p, normal);
        CHECK(r.uniform);
        CHECK(r.nominalSliceSpacingMm == Approx(2.5));
        CHECK(r.gaps.empty());
        CHECK(r.warnings.empty());
        REQUIRE(r.spacingHistogram.size() == 1);
        CHECK(r.spacingHistogram[0].count == 9);
    }
    SECTION("two missing slices") {
        std::vector<Vec3d> p;
        for (int k = 0; k < 12; ++k)
            if (k != 4 && k != 5) p.push_back({0, 0, 1.25 * k});
        const auto r = volume::analyseSlicePositions(p, normal);
        CHECK_FALSE(r.uniform);
        REQUIRE(r.gaps.size() == 1);
        CHECK(r.gaps[0].afterSlice == 3);
        CHECK(r.gaps[0].spacingMm == Approx(3.75));
        CHECK(r.gaps[0].missingSlices == 2);
        CHECK(r.spacingHistogram.size() == 2);
        REQUIRE_FALSE(r.warnings.empty());
    }
    SECTION("gantry tilt of 15 degrees") {
        const double t = geom::radiansFromDegrees(15);
        const Vec3d tiltedNormal{0, std::sin(t), std::cos(t)};
        std::vector<Vec3d> p;
        for (int k = 0; k < 8; ++k) p.push_back({0, 0, 3.0 * k});  // the table moves along z
        const auto r = volume::analyseSlicePositions(p, tiltedNormal);
        CHECK_FALSE(r.uniform);
        CHECK(r.tiltDegrees == Approx(15).margin(1e-9));
        CHECK(r.nominalSliceSpacingMm == Approx(3.0 * std::cos(t)));
        CHECK(r.gaps.empty());
    }
}

TEST_CASE("parseMemorySize: units and bad sizes", "[libvolume][budget]") {
    CHECK(*volume::parseMemorySize("2G") == 2ull << 30);
    CHECK(*volume::parseMemorySize("512M") == 512ull << 20);
    CHECK(*volume::parseMemorySize("1.5GiB") == 3ull << 29);
    CHECK(*volume::parseMemorySize("4096") == 4096);
    CHECK_FALSE(volume::parseMemorySize("lots"));
    CHECK_FALSE(volume::parseMemorySize("2X"));
    CHECK_FALSE(volume::parseMemorySize("-5G"));
    CHECK_FALSE(volume::parseMemorySize(""));
}

TEST_CASE("Volume::allocate: dims and budget are checked before allocating", "[libvolume][budget]") {
    CHECK_FALSE(volume::Volume::allocate({0, 10, 10}, volume::ScalarType::Int16));
    CHECK_FALSE(volume::Volume::allocate({-4, 10, 10}, volume::ScalarType::Int16));
    volume::MemoryBudget budget{1 << 20};
    auto big = volume::Volume::allocate({1024, 1024, 1024}, volume::ScalarType::Int16, budget);
    REQUIRE_FALSE(big);
    CHECK_THAT(big.errorText(), Catch::Contains("2.00 GiB") && Catch::Contains("budget"));
    auto huge = volume::Volume::allocate({int64_t(1) << 40, int64_t(1) << 40, 1 << 20}, volume::ScalarType::Float64);
    REQUIRE_FALSE(huge);
    auto ok = volume::Volume::allocate({64, 64, 16}, volume::ScalarType::Int16, budget);
    REQUIRE(ok);
    CHECK(ok->sizeBytes() == 64 * 64 * 16 * 2);
}

TEST_CASE("reslice: anisotropic voxels are shown in true proportions", "[libvolume][slice]") {
    auto v = volume::Volume::allocate({50, 40, 12}, volume::ScalarType::Float32);
    REQUIRE(v);
    v->geometry.spacingMm = {0.6, 0.7, 2.5};
    for (int64_t k = 0; k < 12; ++k)
        for (int64_t j = 0; j < 40; ++j)
            for (int64_t i = 0; i < 50; ++i) v->dataAs<float>()[v->index(i, j, k)] = static_cast<float>(k);
    auto coronal = volume::reslice(*v, volume::SliceAxis::Coronal, 10.0, 0.5);
    REQUIRE(coronal);
    // 29.4 mm wide (L), 27.5 mm high (S) at 0.5 mm pixels.
    CHECK(coronal->width == 59);
    CHECK(coronal->height == 56);
    // Screen down is inferior: the top row is the last slice, the bottom row the first.
    CHECK(coronal->at(10, 0) == Approx(11.0f));
    CHECK(coronal->at(10, coronal->height - 1) == Approx(0.0f).margin(0.05));
    // Halfway between slices 4 and 5 (z = 11.25 mm) the value is interpolated linearly.
    const int y = static_cast<int>(std::lround((27.5 - 11.25) / 0.5));
    CHECK(coronal->at(10, y) == Approx(4.5f).margin(0.11));
}
