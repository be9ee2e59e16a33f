#include <catch2/catch.hpp>

#include <random>

#include "MeshCompare.h"
#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/Sparse.h"

using namespace isolab;
using geom::Vec3d;

namespace {

/// A ball (radius mm) with a 3-voxel linear ramp and a smaller hollow shell beside it, on a grid
/// much larger than the objects (so most leaves are background), int16 values 0..1000.
volume::Volume phantom(volume::Dims dims, std::array<double, 3> spacing, const geom::Mat3d& direction, double noise = 0) {
    auto v = volume::Volume::allocate(dims, volume::ScalarType::Int16);
    REQUIRE(v);
    v->geometry.spacingMm = spacing;
    v->geometry.direction = direction;
    v->geometry.originMm = {-20, 30, -400};
    const Vec3d centre = v->geometry.patientFromVoxel(double(dims[0]) * 0.4, double(dims[1]) * 0.5, double(dims[2]) * 0.45);
    const Vec3d shell = v->geometry.patientFromVoxel(double(dims[0]) * 0.78, double(dims[1]) * 0.3, double(dims[2]) * 0.6);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(0, noise);
    test::fillFromPatient<int16_t>(*v, [&](const Vec3d& p) {
        const double a = std::clamp(0.5 + (9.0 - geom::norm(p - centre)) / 3.0, 0.0, 1.0);
        const double d = geom::norm(p - shell);
        const double b = std::clamp(0.5 + (1.5 - std::abs(d - 5.0)) / 2.0, 0.0, 1.0);
        return 1000.0 * std::max(a, b) + jitter(rng);
    });
    return std::move(*v);
}

/// The dense engine's surface (MC33 by default, or the reference table).
geom::TriangleMesh dense(const volume::Volume& v, double level, volume::IsoMethod method = volume::IsoMethod::MC33) {
    volume::IsoOptions options;
    options.level = level;
    options.threads = 1;
    options.method = method;
    auto mesh = volume::extractIsosurface(v, options);
    REQUIRE(mesh);
    return std::move(*mesh);
}

geom::Mat3d tiltedDirection() {
    const double t = 0.3;
    return geom::Mat3d::fromColumns({1, 0, 0}, {0, std::cos(0.2), std::sin(0.2)}, geom::normalized(Vec3d{0, std::sin(t), std::cos(t)}));
}

}  // namespace

TEST_CASE("sparseIsosurface: with tolerance 0 it is the dense engine's surface (MC33 and the reference table)", "[libvolume][sparse]") {
    const auto spacing = GENERATE(std::array<double, 3>{1, 1, 1}, std::array<double, 3>{0.6, 0.7, 1.8});
    const bool tilt = GENERATE(false, true);
    const int threads = GENERATE(1, 2);
    const auto method = GENERATE(volume::IsoMethod::MC33, volume::IsoMethod::MarchingCubes);
    CAPTURE(spacing, tilt, threads, method == volume::IsoMethod::MC33);
    const auto v = phantom({61, 53, 47}, spacing, tilt ? tiltedDirection() : geom::Mat3d{});
    const auto reference = dense(v, 500, method);
    REQUIRE(reference.triangleCount() > 1000);
    auto grid = volume::toSparse(v, {.background = 0.0, .tolerance = 0});
    REQUIRE(grid);
    // The grid is sparse: far fewer active voxels than the volume has.
    int64_t nonBackground = 0;
    for (int64_t n = 0; n < v.voxelCount(); ++n) nonBackground += v.dataAs<int16_t>()[n] != 0 ? 1 : 0;
    CHECK(grid->activeVoxelCount() == uint64_t(nonBackground));
    CHECK(grid->activeVoxelCount() < uint64_t(v.voxelCount()) / 4);
    volume::IsoOptions options;
    options.level = 500;
    options.threads = threads;
    options.method = method;
    auto mesh = volume::sparseIsosurface(*grid, options);
    REQUIRE(mesh);
    const auto diff = test::compareMeshes(reference, *mesh);
    INFO(diff.text());
    CHECK(diff.identical());
    CHECK(diff.maxNormalDifference < 1e-5);
    CHECK(mesh->triangleCount() == reference.triangleCount());
    CHECK(geom::surfaceAreaMm2(*mesh) == Approx(geom::surfaceAreaMm2(reference)).epsilon(1e-6));
    CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(geom::enclosedVolumeMm3(reference)).epsilon(1e-6));
    CHECK(geom::analyseTopology(*mesh).watertight());
}

TEST_CASE("sparseIsosurface: the surface reaching the grid border and uniform interiors (tiles) are kept", "[libvolume][sparse]") {
    // A slab-shaped block of 1000 filling the middle (tiles inside) and touching the x borders.
    auto v = volume::Volume::allocate({70, 40, 40}, volume::ScalarType::Float32);
    REQUIRE(v);
    test::fillFromPatient<float>(*v, [](const Vec3d& p) { return (p.y > 3.5 && p.y < 35.5 && p.z > 2.3 && p.z < 37.2) ? 1000.0 : 0.0; });
    auto grid = volume::toSparse(*v, {.background = 0.0});
    REQUIRE(grid);
    volume::IsoOptions options;
    options.level = 250;
    auto mesh = volume::sparseIsosurface(*grid, options);
    REQUIRE(mesh);
    const auto reference = dense(*v, 250);
    const auto diff = test::compareMeshes(reference, *mesh);
    INFO(diff.text());
    CHECK(diff.identical());
    // The background as inside: the level below the background.
    auto inverted = volume::toSparse(*v, {.background = 1000.0});
    REQUIRE(inverted);
    mesh = volume::sparseIsosurface(*inverted, options);
    REQUIRE(mesh);
    CHECK(test::compareMeshes(reference, *mesh).identical());
}

TEST_CASE("toSparse: tolerance drops near-background voxels, the surface keeps its topology and moves little", "[libvolume][sparse]") {
    const auto v = phantom({48, 48, 40}, {1, 1, 1}, {}, 6.0);  // background noise 0..6
    auto exact = volume::toSparse(v, {.background = 0.0, .tolerance = 0});
    auto tolerant = volume::toSparse(v, {.background = 0.0, .tolerance = 6.0});
    REQUIRE(exact);
    REQUIRE(tolerant);
    CHECK(exact->activeVoxelCount() == uint64_t(v.voxelCount()) - uint64_t(std::count(v.dataAs<int16_t>(), v.dataAs<int16_t>() + v.voxelCount(), int16_t(0))));
    CHECK(tolerant->activeVoxelCount() * 5 < exact->activeVoxelCount());
    CHECK(tolerant->leafCount() < exact->leafCount());
    volume::IsoOptions options;
    options.level = 500;
    auto a = volume::sparseIsosurface(*exact, options);
    auto b = volume::sparseIsosurface(*tolerant, options);
    REQUIRE(a);
    REQUIRE(b);
    CHECK(test::compareMeshes(dense(v, 500), *a).identical());
    // Snapping noise to the background changes no inside/outside decision at level 500.
    CHECK(b->triangleCount() == a->triangleCount());
    CHECK(geom::surfaceAreaMm2(*b) == Approx(geom::surfaceAreaMm2(*a)).epsilon(0.01));
    // The cut edges at 500 run between ramp samples (hundreds), which keep their values: the same
    // vertices; the normals move where a gradient reads a snapped sample.
    const auto same = test::compareMeshes(*a, *b, 1e-6);
    CHECK(same.identical());
    CHECK(same.maxNormalDifference > 1e-4);
    // Near the background the snapped samples are edge ends: the vertices move, a fraction of a voxel.
    options.level = 20;
    a = volume::sparseIsosurface(*exact, options);
    b = volume::sparseIsosurface(*tolerant, options);
    REQUIRE(a);
    REQUIRE(b);
    CHECK(b->triangleCount() == a->triangleCount());
    CHECK_FALSE(test::compareMeshes(*a, *b, 1e-6).identical());
    CHECK(test::compareMeshes(*a, *b, 0.5).unmatchedVertices == 0);

    options.level = 4;  // within the tolerance of the background
    auto refused = volume::sparseIsosurface(*tolerant, options);
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("tolerance"));
}

TEST_CASE("toSparse: bad input is refused with a message", "[libvolume][sparse]") {
    auto v = phantom({16, 16, 16}, {1, 1, 1}, {});
    CHECK_THAT(volume::toSparse(v, {.background = std::nullopt, .tolerance = -1}).errorText(), Catch::Contains("tolerance"));
    CHECK_THAT(volume::toSparse(v, {.background = std::nan("")}).errorText(), Catch::Contains("background"));
    CHECK_FALSE(volume::toSparse(volume::Volume{}));
    auto gapped = v;
    for (int64_t k = 0; k < 16; ++k) gapped.geometry.slicePositionsMm.push_back({0, 0, double(k) * (k < 8 ? 1.0 : 1.5)});
    auto r = volume::toSparse(gapped);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.errorText(), Catch::Contains("per-slice"));
    auto grid = volume::toSparse(v, {.background = 0.0});
    REQUIRE(grid);
    volume::IsoOptions options;
    options.level = 5000;
    CHECK_THAT(volume::sparseIsosurface(*grid, options).errorText(), Catch::Contains("outside the data range"));
}

TEST_CASE("levelSetFromMesh: narrow-band signed distance of an isosurface", "[libvolume][sparse]") {
    auto v = volume::Volume::allocate({48, 48, 48}, volume::ScalarType::Float32);
    REQUIRE(v);
    v->geometry.spacingMm = {0.8, 0.8, 0.8};
    const Vec3d c{19, 18, 19.5};
    test::fillFromPatient<float>(*v, [&](const Vec3d& p) { return 12.0 - geom::norm(p - c); });  // sphere of 12 mm, inside positive
    const auto mesh = dense(*v, 0);
    auto sdf = volume::levelSetFromMesh(mesh, 0.4, 4);
    REQUIRE(sdf);
    CHECK(sdf->activeVoxelCount() > 0);
    CHECK(sdf->sampleAtPatient(c + Vec3d{12.8, 0, 0}) == Approx(0.8).margin(0.05));
    CHECK(sdf->sampleAtPatient(c + Vec3d{0, -11.4, 0}) == Approx(-0.6).margin(0.05));
    CHECK(sdf->sampleAtPatient(c + Vec3d{0, 0, 12}) == Approx(0).margin(0.05));
    CHECK(sdf->sampleAtPatient(c + Vec3d{0, 0, 30}) == Approx(sdf->background()));  // outside the band
    CHECK_FALSE(volume::levelSetFromMesh(mesh, 0, 3));
    CHECK_FALSE(volume::levelSetFromMesh(geom::TriangleMesh{}, 0.5, 3));

    // The peer on the same sparse grid: a closed surface of nearly the same area.
    auto grid = volume::toSparse(*v, {.background = -30.0});
    REQUIRE(grid);
    auto peer = volume::openvdbVolumeToMesh(*grid, 0);
    REQUIRE(peer);
    CHECK(geom::analyseTopology(*peer).watertight());
    CHECK(geom::surfaceAreaMm2(*peer) == Approx(geom::surfaceAreaMm2(mesh)).epsilon(0.02));
    CHECK(geom::enclosedVolumeMm3(*peer) == Approx(geom::enclosedVolumeMm3(mesh)).epsilon(0.02));
}

namespace {

/// int16 samples in {-1, 0, 1} (at level 0 a third of them tie) inside a ball, -1 outside it, on a
/// grid three blocks wide: cells of every MC33 case, many ambiguous, on block seams too.
volume::Volume tiedBall(unsigned seed, int zeroPercent) {
    auto v = volume::Volume::allocate({29, 27, 26}, volume::ScalarType::Int16);
    REQUIRE(v);
    v->geometry.spacingMm = {0.8, 0.9, 1.7};
    std::mt19937 rng(seed);
    auto* data = v->dataAs<int16_t>();
    for (int64_t k = 0; k < 26; ++k)
        for (int64_t j = 0; j < 27; ++j)
            for (int64_t i = 0; i < 29; ++i) {
                const double r = std::hypot(double(i) - 14, double(j) - 13, double(k) - 12.5);
                const int roll = static_cast<int>(rng() % 100);
                data[v->index(i, j, k)] = r > 10 ? int16_t(-1) : roll < zeroPercent ? int16_t(0) : int16_t(roll % 2 ? 1 : -1);
            }
    return std::move(*v);
}

}  // namespace

TEST_CASE("sparseIsosurface: ties at the level give the dense MC33 triangles, closed and manifold", "[libvolume][sparse][ties]") {
    const unsigned seed = GENERATE(1u, 2u, 3u);
    const int zeroPercent = GENERATE(34, 60);
    CAPTURE(seed, zeroPercent);
    const auto v = tiedBall(seed, zeroPercent);
    volume::IsoStatistics denseStats, sparseStats;
    volume::IsoOptions options;
    options.level = 0;
    options.threads = 1;
    options.statistics = &denseStats;
    auto reference = volume::extractIsosurface(v, options);
    REQUIRE(reference);
    REQUIRE(denseStats.ambiguousCells > 0);
    auto grid = volume::toSparse(v, {.background = -1.0});
    REQUIRE(grid);
    options.statistics = &sparseStats;
    geom::TriangleMesh first;
    for (int threads : {1, 2}) {
        CAPTURE(threads);
        options.threads = threads;
        auto mesh = volume::sparseIsosurface(*grid, options);
        REQUIRE(mesh);
        const auto diff = test::compareMeshes(*reference, *mesh);
        INFO(diff.text());
        CHECK(diff.identical());
        CHECK(diff.maxNormalDifference < 1e-5);
        const auto topology = geom::analyseTopology(*mesh);
        CHECK(topology.watertight());
        CHECK(topology.manifold());
        CHECK(sparseStats.ambiguousCells == denseStats.ambiguousCells);
        CHECK(sparseStats.interiorTests == denseStats.interiorTests);
        CHECK(sparseStats.tunnels == denseStats.tunnels);
        CHECK(sparseStats.interiorVertices == denseStats.interiorVertices);
        // The same mesh, index for index, for every thread count.
        if (threads == 1) first = *mesh;
        else {
            CHECK(mesh->positions == first.positions);
            CHECK(mesh->triangles == first.triangles);
        }
    }
    // Without normals (a block then reads only the 8 leaves its points lie in): the same mesh.
    options.normals = false;
    options.statistics = nullptr;
    auto bare = volume::sparseIsosurface(*grid, options);
    REQUIRE(bare);
    CHECK_FALSE(bare->hasNormals());
    CHECK(bare->positions == first.positions);
    CHECK(bare->triangles == first.triangles);
}

TEST_CASE("sparseIsosurface: a narrow-band level set gives a closed surface that reports its blocks", "[libvolume][sparse]") {
    auto v = volume::Volume::allocate({40, 40, 40}, volume::ScalarType::Float32);
    REQUIRE(v);
    v->geometry.spacingMm = {1, 1, 1};
    const Vec3d c{19.3, 20.1, 18.7};
    test::fillFromPatient<float>(*v, [&](const Vec3d& p) { return 11.0 - geom::norm(p - c); });
    const auto mesh = dense(*v, 0);
    auto sdf = volume::levelSetFromMesh(mesh, 0.5, 3);
    REQUIRE(sdf);
    volume::IsoOptions options;
    options.level = 0;
    volume::SparseIsoStatistics stats;
    auto surface = volume::sparseIsosurface(*sdf, options, &stats);
    REQUIRE(surface);
    const auto topology = geom::analyseTopology(*surface);
    CHECK(topology.watertight());
    CHECK(topology.manifold());
    CHECK(topology.components == 1);
    // The level set is negative inside: the surface faces inward, its area that of the sphere.
    CHECK(geom::surfaceAreaMm2(*surface) == Approx(4 * M_PI * 11 * 11).epsilon(0.02));
    CHECK(geom::enclosedVolumeMm3(*surface) == Approx(-4.0 / 3.0 * M_PI * 11 * 11 * 11).epsilon(0.02));
    CHECK(stats.blocks >= stats.activeBlocks);
    CHECK(stats.activeBlocks > 0);
    CHECK(stats.activeBlocks * 8 * 8 * 8 < sdf->leafCount() * 8 * 8 * 8 * 2);
    CHECK(stats.workingBytes > 0);
}
