// Post-processing of marching-cubes spheres (geom/MeshPostProcess.h): smoothing keeps the volume,
// decimation keeps the surface closed and manifold, the largest component is the big sphere.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/MeshPostProcess.h"
#include "isolab/volume/MarchingCubes.h"

using namespace isolab;
using geom::Vec3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Marching cubes of smooth-edged spheres (level 500 on the analytic surfaces).
geom::TriangleMesh mcSpheres(const std::vector<std::pair<Vec3d, double>>& spheres, std::array<double, 3> spacing) {
    Vec3d lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
    for (const auto& [c, r] : spheres)
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], c[a] - r - 4);
            hi[a] = std::max(hi[a], c[a] + r + 4);
        }
    volume::Dims dims{};
    for (int a = 0; a < 3; ++a) dims[static_cast<std::size_t>(a)] = static_cast<int64_t>(std::ceil((hi[a] - lo[a]) / spacing[static_cast<std::size_t>(a)])) + 1;
    auto v = volume::Volume::allocate(dims, volume::ScalarType::Float32);
    REQUIRE(v);
    v->geometry.spacingMm = spacing;
    v->geometry.originMm = lo;
    test::fillFromPatient<float>(*v, [&](const Vec3d& p) {
        double value = 0;
        for (const auto& [c, r] : spheres) value = std::max(value, test::smoothSphere(p, c, r, 1.5));
        return value;
    });
    volume::IsoOptions iso;
    iso.level = 500;
    auto mesh = volume::marchingCubes(*v, iso);
    REQUIRE(mesh);
    const auto t = geom::analyseTopology(*mesh);
    CAPTURE(t.boundaryEdges, t.nonManifoldEdges, t.misorientedEdges, t.degenerateTriangles, t.components);
    REQUIRE(t.watertight());
    return std::move(*mesh);
}

}  // namespace

TEST_CASE("smoothTaubin: removes noise and keeps the volume within 0.5 %", "[libgeom][postprocess]") {
    const auto spacing = GENERATE(std::array<double, 3>{0.5, 0.5, 0.5}, std::array<double, 3>{0.4, 0.5, 0.9});
    CAPTURE(spacing);
    const auto mesh = mcSpheres({{{0, 0, 0}, 12}}, spacing);
    const double before = geom::enclosedVolumeMm3(mesh);
    auto smoothed = geom::smoothTaubin(mesh, {.iterations = 20});
    REQUIRE(smoothed);
    const auto t = geom::analyseTopology(*smoothed);
    CHECK(t.watertight());
    CHECK(t.manifold());
    CHECK(t.components == 1);
    CHECK(geom::enclosedVolumeMm3(*smoothed) == Approx(before).epsilon(0.005));
    // Radial noise of ±0.2 mm is removed, and the volume of the clean sphere comes back.
    auto rmsRadiusError = [](const geom::TriangleMesh& m) {
        double sum = 0;
        for (const auto& p : m.positions) {
            const double e = geom::norm(Vec3d{p[0], p[1], p[2]}) - 12;
            sum += e * e;
        }
        return std::sqrt(sum / double(m.positions.size()));
    };
    geom::TriangleMesh noisy = mesh;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> noise(-0.2, 0.2);
    for (auto& p : noisy.positions) {
        const Vec3d q{p[0], p[1], p[2]};
        const Vec3d moved = q + geom::normalized(q) * noise(rng);
        p = {float(moved.x), float(moved.y), float(moved.z)};
    }
    auto denoised = geom::smoothTaubin(noisy, {.iterations = 20});
    REQUIRE(denoised);
    CAPTURE(rmsRadiusError(mesh), rmsRadiusError(noisy), rmsRadiusError(*denoised));
    CHECK(rmsRadiusError(*denoised) < 0.4 * rmsRadiusError(noisy));
    CHECK(geom::enclosedVolumeMm3(*denoised) == Approx(4.0 / 3.0 * kPi * 1728).epsilon(0.005));
    CHECK_FALSE(geom::smoothTaubin(mesh, {.iterations = 1, .lambda = 1.5}));
    CHECK_FALSE(geom::smoothTaubin(mesh, {.iterations = 1, .lambda = 0.5, .passBand = 2.5}));
}

TEST_CASE("decimateQuadric: 10 % of the triangles, still watertight, manifold and within 1 % in volume", "[libgeom][postprocess]") {
    const auto mesh = mcSpheres({{{0, 0, 0}, 12}}, {0.5, 0.5, 0.5});
    const double before = geom::enclosedVolumeMm3(mesh);
    auto decimated = geom::decimateQuadric(mesh, {.targetFraction = 0.1});
    INFO(decimated.errorText());
    REQUIRE(decimated);
    const auto t = geom::analyseTopology(*decimated);
    CHECK(t.watertight());
    CHECK(t.manifold());
    CHECK(t.components == 1);
    CHECK(t.eulerCharacteristic == 2);
    CHECK(decimated->triangleCount() == Approx(0.1 * double(mesh.triangleCount())).epsilon(0.02));
    CHECK(geom::enclosedVolumeMm3(*decimated) == Approx(before).epsilon(0.01));
    CHECK(decimated->hasNormals());
    CHECK_FALSE(geom::decimateQuadric(mesh, {.targetFraction = 0}));
}

TEST_CASE("decimateQuadric: a non-manifold mesh is refused, not mangled", "[libgeom][postprocess]") {
    geom::TriangleMesh fin;  // three triangles on one edge
    fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    auto r = geom::decimateQuadric(fin, {.targetFraction = 0.5});
    REQUIRE_FALSE(r);
    CHECK_THAT(r.errorText(), Catch::Contains("not manifold"));
}

TEST_CASE("largestComponent: picks the big sphere of two", "[libgeom][postprocess]") {
    const auto mesh = mcSpheres({{{-6, 0, 0}, 9}, {{12, 0, 0}, 4}}, {0.5, 0.5, 0.5});
    REQUIRE(geom::analyseTopology(mesh).components == 2);
    const auto big = geom::largestComponent(mesh);
    const auto t = geom::analyseTopology(big);
    CHECK(t.watertight());
    CHECK(t.components == 1);
    CHECK(t.isolatedVertices == 0);
    CHECK(geom::enclosedVolumeMm3(big) == Approx(4.0 / 3.0 * kPi * 729).epsilon(0.01));
    CHECK(geom::enclosedCentroidMm(big).x == Approx(-6).margin(0.05));
    CHECK(big.hasNormals());
    CHECK(geom::largestComponent(geom::TriangleMesh{}).triangles.empty());
}
