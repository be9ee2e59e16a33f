// The MC33 engine's two walks give one mesh: passes 2 and 4 walk tiles of rows over pass 1's
// inside flags (a bit a voxel) when the memory budget has room for them, and slices, classifying
// the rows again, when it has not. Both must write the same vertices and triangles, bit for bit,
// on a grid full of ties (samples exactly at the level) and ambiguous faces, for 1 and 2 threads.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>

#include "isolab/volume/MarchingCubes.h"

using namespace isolab;

namespace {

/// A 256x256x32 int16 grid of -1/0/1 samples in a block at its centre (level 0: ties everywhere),
/// -1 elsewhere. Its inside flags (256 x 256 x 32 bits, 256 KiB) outgrow a budget that its mesh fits.
volume::Volume tiesBlock() {
    const volume::Dims dims{256, 256, 32};
    auto made = volume::Volume::allocate(dims, volume::ScalarType::Int16);
    REQUIRE(made);
    volume::Volume v = std::move(*made);
    v.geometry.spacingMm = {0.7, 0.8, 1.5};
    std::mt19937 random(17);
    std::uniform_int_distribution<int> pick(-1, 1);
    auto* data = v.dataAs<int16_t>();
    for (int64_t k = 0; k < dims[2]; ++k)
        for (int64_t j = 0; j < dims[1]; ++j)
            for (int64_t i = 0; i < dims[0]; ++i) {
                const bool block = i >= 120 && i < 132 && j >= 100 && j < 111 && k >= 10 && k < 20;
                data[v.index(i, j, k)] = static_cast<int16_t>(block ? pick(random) : -1);
            }
    return v;
}

}  // namespace

TEST_CASE("mc33: a budget without room for the inside flags gives the same mesh", "[libvolume][iso][mc33]") {
    const volume::Volume v = tiesBlock();
    const int threads = GENERATE(1, 2);
    CAPTURE(threads);
    volume::IsoOptions options;
    options.level = 0;
    options.threads = threads;
    auto tiled = volume::extractIsosurface(v, options);
    REQUIRE(tiled);
    REQUIRE(tiled->triangleCount() > 1000);

    // A budget between the mesh (24 bytes a vertex with normals, 12 a triangle) and the flags.
    const uint64_t flagBytes = uint64_t(256) * 32 * (256 / 64) * 8;
    const uint64_t meshBytes = tiled->vertexCount() * 24 + tiled->triangleCount() * 12;
    options.budget.bytes = (meshBytes + flagBytes) / 2;
    REQUIRE(meshBytes < options.budget.bytes);
    REQUIRE(options.budget.bytes < flagBytes);
    auto sliced = volume::extractIsosurface(v, options);
    REQUIRE(sliced);

    CHECK(sliced->positions == tiled->positions);
    CHECK(sliced->normals == tiled->normals);
    CHECK(sliced->triangles == tiled->triangles);

    // A budget under the mesh still fails with the budget's message, not a partial mesh.
    options.budget.bytes = meshBytes / 2;
    auto refused = volume::extractIsosurface(v, options);
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("isosurface"));
}
