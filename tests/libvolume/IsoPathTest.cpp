// The pipeline's dense/sparse choice (IsoPipeline.h): both paths give the same triangles, whatever
// the choice; the report says which ran and why; the active-brick estimate against a count.
#include <catch2/catch.hpp>

#include "MeshCompare.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/IsoPipeline.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using geom::Vec3d;
using volume::IsoPath;

namespace {

/// Two balls with a 3-voxel ramp, one hollow, on a grid much larger than they are.
volume::Volume balls(volume::ScalarType type) {
    auto v = volume::Volume::allocate({70, 61, 53}, type);
    REQUIRE(v);
    v->geometry.spacingMm = {0.7, 0.8, 1.6};
    v->geometry.originMm = {-12, 40, 3};
    const Vec3d a = v->geometry.patientFromVoxel(20, 30, 25), b = v->geometry.patientFromVoxel(50, 25, 30);
    auto value = [&](const Vec3d& p) {
        const double solid = std::clamp(0.5 + (8.0 - geom::norm(p - a)) / 3.0, 0.0, 1.0);
        const double shell = std::clamp(0.5 + (1.6 - std::abs(geom::norm(p - b) - 6.0)) / 2.0, 0.0, 1.0);
        return 1000.0 * std::max(solid, shell) - 200;
    };
    if (type == volume::ScalarType::Float64) test::fillFromPatient<double>(*v, value);
    else test::fillFromPatient<int16_t>(*v, value);
    return std::move(*v);
}

volume::IsoPipelineResult run(const volume::Volume& v, double level, IsoPath path, volume::IsoMethod method = volume::IsoMethod::MC33) {
    volume::IsoPipelineOptions options;
    options.iso.level = level;
    options.iso.method = method;
    options.iso.threads = 2;
    options.path = path;
    auto out = volume::isosurfacePipeline(v, options);
    REQUIRE(out);
    return std::move(*out);
}

}  // namespace

TEST_CASE("isosurfacePipeline: dense, sparse and auto paths give the same triangles", "[libvolume][sparse][pipeline]") {
    const auto method = GENERATE(volume::IsoMethod::MC33, volume::IsoMethod::MarchingCubes);
    const double level = GENERATE(300.0, -200.0);  // -200 is the minimum: the background is then the maximum
    CAPTURE(method == volume::IsoMethod::MC33, level);
    const auto v = balls(volume::ScalarType::Int16);
    const auto dense = run(v, level, IsoPath::Dense, method);
    const auto sparse = run(v, level, IsoPath::Sparse, method);
    const auto automatic = run(v, level, IsoPath::Auto, method);
    if (level > -200) {
        REQUIRE(dense.mesh.triangleCount() > 1000);
        CHECK(geom::analyseTopology(sparse.mesh).watertight());
    }
    const auto diff = test::compareMeshes(dense.mesh, sparse.mesh);
    INFO(diff.text());
    CHECK(diff.identical());
    CHECK(diff.maxNormalDifference < 1e-5);
    CHECK(automatic.mesh.positions == dense.mesh.positions);
    CHECK(automatic.mesh.triangles == dense.mesh.triangles);

    CHECK(dense.path.taken == IsoPath::Dense);
    CHECK(dense.path.forced);
    CHECK(sparse.path.taken == IsoPath::Sparse);
    CHECK(sparse.path.forced);
    CHECK(sparse.path.gridBytes > 0);
    CHECK(automatic.path.taken == IsoPath::Dense);
    CHECK_FALSE(automatic.path.forced);
    CHECK_THAT(dense.path.line, Catch::StartsWith("isosurface path: dense (asked for"));
    CHECK_THAT(sparse.path.line, Catch::StartsWith("isosurface path: sparse (asked for; OpenVDB grid of"));
    CHECK_THAT(automatic.path.line, Catch::StartsWith("isosurface path: dense (auto: about"));
    CHECK(automatic.path.sampledBricks > 0);
    if (level > -200) {
        CHECK(automatic.path.activeBrickFraction > 0);
        CHECK(automatic.path.activeBrickFraction < 0.5);
    } else {
        CHECK(automatic.path.activeBrickFraction == 0);  // every sample is at or above the level
        CHECK(sparse.mesh.triangleCount() == 0);
    }
}

TEST_CASE("isosurfacePipeline: the sparse path holds float64 samples as float32 and says so", "[libvolume][sparse][pipeline]") {
    const auto v = balls(volume::ScalarType::Float64);
    const auto dense = run(v, 300, IsoPath::Dense);
    const auto sparse = run(v, 300, IsoPath::Sparse);
    CHECK_THAT(sparse.path.line, Catch::Contains("float32"));
    // float32 samples move vertices by about 1e-7 of a voxel, and may flip a near-tied face or
    // interior decision (so Auto never takes the sparse path for float64): nearly the same surface.
    const auto diff = test::compareMeshes(dense.mesh, sparse.mesh, 1e-4);
    INFO(diff.text());
    CHECK(diff.differentTriangles < dense.mesh.triangleCount() / 20);
    CHECK(diff.unmatchedVertices < dense.mesh.vertexCount() / 100);
    CHECK(geom::surfaceAreaMm2(sparse.mesh) == Approx(geom::surfaceAreaMm2(dense.mesh)).epsilon(1e-3));
}

TEST_CASE("isosurfacePipeline: a file over the budget is streamed, and the sparse path is refused there", "[libvolume][sparse][pipeline]") {
    test::TempDir dir;
    const auto path = dir / "balls.nii";
    const auto v = balls(volume::ScalarType::Int16);
    REQUIRE(volume::writeVolume(v, path));
    volume::ReadOptions read;
    read.budget = volume::MemoryBudget(560 * 1024);  // the volume is 452 KiB, with the engine over 560
    volume::IsoPipelineOptions options;
    options.iso.level = 300;
    auto streamed = volume::isosurfacePipeline(path, read, options);
    INFO(streamed.errorText());
    REQUIRE(streamed);
    CHECK(streamed->streamed);
    CHECK_THAT(streamed->path.line, Catch::Contains("streamed"));
    options.path = IsoPath::Sparse;
    auto refused = volume::isosurfacePipeline(path, read, options);
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("sparse path needs the volume in memory"));
    // In memory, from the file: the same triangles as the volume in memory.
    auto whole = volume::isosurfacePipeline(path, {}, options);
    REQUIRE(whole);
    CHECK(whole->path.taken == IsoPath::Sparse);
    CHECK(test::compareMeshes(run(v, 300, IsoPath::Dense).mesh, whole->mesh).identical());
}

TEST_CASE("estimateActiveBrickFraction: a plane between two sample columns straddles one brick column in four", "[libvolume][sparse][pipeline]") {
    auto v = volume::Volume::allocate({33, 33, 33}, volume::ScalarType::Float32);
    REQUIRE(v);
    test::fillFromPatient<float>(*v, [](const Vec3d& p) { return p.x < 12.5 ? 0.0 : 1.0; });
    uint64_t sampled = 0;
    // 4 × 4 × 4 bricks; only bricks x = 8..16 hold samples on both sides of 0.5.
    CHECK(volume::estimateActiveBrickFraction(*v, 0.5, &sampled) == Approx(0.25));
    CHECK(sampled == 64);
    CHECK(volume::estimateActiveBrickFraction(*v, 2.0, &sampled) == 0);
    // A subset: at most 8 bricks read, the stride-2 lattice.
    CHECK(volume::estimateActiveBrickFraction(*v, 0.5, &sampled, 8) == Approx(0.5));
    CHECK(sampled == 8);
}
