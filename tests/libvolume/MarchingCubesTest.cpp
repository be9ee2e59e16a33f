#include <catch2/catch.hpp>

#include <numeric>
#include <random>

#include "SphereCases.h"
#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/MarchingCubes.h"

using namespace isolab;
using geom::Vec3d;

namespace {

volume::Volume makeVolume(volume::Dims dims, std::array<double, 3> spacing, volume::ScalarType type = volume::ScalarType::Float32) {
    auto v = volume::Volume::allocate(dims, type);
    REQUIRE(v);
    v->geometry.spacingMm = spacing;
    return std::move(*v);
}

geom::TriangleMesh extract(const volume::Volume& v, double level, int threads = 1) {
    volume::IsoOptions options;
    options.level = level;
    options.threads = threads;
    auto mesh = volume::marchingCubes(v, options);
    REQUIRE(mesh);
    return std::move(*mesh);
}

/// Connected components of the inside corners of one cube under edge and face-diagonal adjacency
/// (the connectivity the JoinInside face rule gives).
int insideComponents18(int mask) {
    std::array<int, 8> parent{};
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
    for (int a = 0; a < 8; ++a)
        for (int b = a + 1; b < 8; ++b) {
            const int differing = __builtin_popcount(static_cast<unsigned>(a ^ b));
            if (differing <= 2 && ((mask >> a) & 1) && ((mask >> b) & 1)) parent[find(a)] = find(b);
        }
    int count = 0;
    for (int c = 0; c < 8; ++c) count += ((mask >> c) & 1) && find(c) == c ? 1 : 0;
    return count;
}

}  // namespace

TEST_CASE("marchingCubes: each of the 256 cube cases gives closed spheres, one per inside component", "[libvolume][iso]") {
    for (int mask = 1; mask < 255; ++mask) {
        CAPTURE(mask);
        auto v = makeVolume({4, 4, 4}, {1, 1, 1});
        std::fill_n(v.dataAs<float>(), 64, 0.0f);
        for (int c = 0; c < 8; ++c)
            if ((mask >> c) & 1) v.dataAs<float>()[v.index(1 + (c & 1), 1 + ((c >> 1) & 1), 1 + ((c >> 2) & 1))] = 1.0f;
        const auto mesh = extract(v, 0.5);
        const auto topo = geom::analyseTopology(mesh);
        CHECK(topo.watertight());
        CHECK(topo.manifold());
        CHECK(topo.degenerateTriangles == 0);
        const int components = insideComponents18(mask);
        CHECK(topo.components == static_cast<std::size_t>(components));
        CHECK(topo.eulerCharacteristic == 2 * components);
        CHECK(geom::enclosedVolumeMm3(mesh) > 0);
    }
}

TEST_CASE("marchingCubes: random grids are watertight, manifold and outward", "[libvolume][iso]") {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> value(-1.0f, 1.0f);
    for (int trial = 0; trial < 2000; ++trial) {
        CAPTURE(trial);
        auto v = makeVolume({7, 6, 5}, {1, 1, 1});
        for (int64_t k = 0; k < 5; ++k)
            for (int64_t j = 0; j < 6; ++j)
                for (int64_t i = 0; i < 7; ++i) {
                    const bool border = i == 0 || j == 0 || k == 0 || i == 6 || j == 5 || k == 4;
                    v.dataAs<float>()[v.index(i, j, k)] = border ? -1.0f : value(rng);
                }
        volume::IsoOptions options;
        options.level = 0.0;
        options.threads = 1 + trial % 3;
        auto mesh = volume::marchingCubes(v, options);
        if (!mesh) continue;  // every interior sample below the level: nothing to test
        const auto topo = geom::analyseTopology(*mesh);
        REQUIRE(topo.watertight());
        REQUIRE(topo.manifold());
        REQUIRE(topo.eulerCharacteristic % 2 == 0);
        REQUIRE(geom::enclosedVolumeMm3(*mesh) > 0);
    }
}

TEST_CASE("marchingCubes: anisotropic, tilted and gapped spheres keep volume, centroid and surface", "[libvolume][iso]") {
    const test::SphereGrid grid = GENERATE(from_range(test::kSphereGrids));
    CAPTURE(grid.spacing[0], grid.spacing[1], grid.spacing[2], grid.tiltDegrees, grid.gaps);
    const volume::Volume v = test::sphereOnGrid(grid);
    test::checkSphereSurface(extract(v, 500, 2));
}

TEST_CASE("marchingCubes: samples equal to the level give no degenerate triangles", "[libvolume][iso]") {
    auto v = makeVolume({12, 12, 12}, {0.5, 0.5, 2.0}, volume::ScalarType::Int16);
    std::mt19937 rng(7);
    for (int64_t k = 0; k < 12; ++k)
        for (int64_t j = 0; j < 12; ++j)
            for (int64_t i = 0; i < 12; ++i) {
                const bool border = i == 0 || j == 0 || k == 0 || i == 11 || j == 11 || k == 11;
                v.dataAs<int16_t>()[v.index(i, j, k)] = border ? int16_t(0) : static_cast<int16_t>(50 * (rng() % 3));
            }
    const auto mesh = extract(v, 50);
    const auto topo = geom::analyseTopology(mesh);
    CHECK(topo.degenerateTriangles == 0);
    CHECK(topo.watertight());
    CHECK(topo.manifold());
    for (const auto& tri : mesh.triangles) {
        const auto& a = mesh.positions[tri[0]];
        const auto& b = mesh.positions[tri[1]];
        const auto& c = mesh.positions[tri[2]];
        const Vec3d ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, ac{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        REQUIRE(geom::norm(geom::cross(ab, ac)) > 0);
    }
}

TEST_CASE("marchingCubes: the surface does not depend on the thread count", "[libvolume][iso]") {
    auto v = makeVolume({40, 36, 30}, {0.8, 0.8, 1.5});
    test::fillFromPatient<float>(v, [](const Vec3d& p) {
        return std::sin(p.x * 0.3) * std::cos(p.y * 0.25) + std::sin(p.z * 0.2);
    });
    const auto reference = extract(v, 0.1, 1);
    const double area = geom::surfaceAreaMm2(reference);
    for (int threads : {2, 3, 7}) {
        CAPTURE(threads);
        const auto mesh = extract(v, 0.1, threads);
        CHECK(mesh.triangleCount() == reference.triangleCount());
        CHECK(mesh.vertexCount() == reference.vertexCount());
        CHECK(geom::surfaceAreaMm2(mesh) == Approx(area).epsilon(1e-9));
        const auto topo = geom::analyseTopology(mesh);
        CHECK(topo.boundaryEdges == geom::analyseTopology(reference).boundaryEdges);
        CHECK(topo.manifold());
    }
}

TEST_CASE("marchingCubes: bad requests fail with a message", "[libvolume][iso]") {
    auto v = makeVolume({5, 5, 5}, {1, 1, 1});
    std::fill_n(v.dataAs<float>(), 125, 3.0f);
    v.dataAs<float>()[v.index(2, 2, 2)] = 10.0f;
    volume::IsoOptions options;
    options.level = 11;
    auto outside = volume::marchingCubes(v, options);
    REQUIRE_FALSE(outside);
    CHECK_THAT(outside.errorText(), Catch::Contains("outside the data range"));

    std::fill_n(v.dataAs<float>(), 125, std::nanf(""));
    options.level = 1;
    auto nan = volume::marchingCubes(v, options);
    REQUIRE_FALSE(nan);
    CHECK_THAT(nan.errorText(), Catch::Contains("NaN"));

    auto sphere = makeVolume({30, 30, 30}, {1, 1, 1});
    test::fillFromPatient<float>(sphere, [](const Vec3d& p) { return test::smoothSphere(p, {15, 15, 15}, 8, 1.5); });
    options.level = 500;
    options.progress = [](double) { return false; };
    auto cancelled = volume::marchingCubes(sphere, options);
    REQUIRE_FALSE(cancelled);
    CHECK_THAT(cancelled.errorText(), Catch::Contains("cancelled"));
}
