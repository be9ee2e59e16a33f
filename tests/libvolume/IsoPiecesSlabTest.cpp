// extractPiece from the slices one process holds (a ParaView rank's ghosted update extent): the
// piece is, bit for bit, the one extracted from the whole volume in memory (same vertices, normals,
// triangles and keys), whatever extra slices the process holds; too few slices are refused.
#include <catch2/catch.hpp>

#include <cstring>

#include "isolab/synth/Phantom.h"
#include "isolab/volume/IsoPieces.h"

using namespace isolab;
using Catch::Matchers::Contains;

namespace {

/// Slices [first, first + count) of @p v as a volume of their own (its geometry left default).
volume::Volume slicesOf(const volume::Volume& v, int64_t first, int64_t count) {
    const auto dims = v.dims();
    auto out = volume::Volume::allocate({dims[0], dims[1], count}, v.scalarType());
    REQUIRE(out);
    const std::size_t sliceBytes = static_cast<std::size_t>(dims[0] * dims[1]) * volume::bytesPerVoxel(v.scalarType());
    std::memcpy(out->data(), static_cast<const std::byte*>(v.data()) + sliceBytes * static_cast<std::size_t>(first), out->sizeBytes());
    return std::move(*out);
}

}  // namespace

TEST_CASE("extractPiece from held slices: the piece of the whole volume, bit for bit", "[libvolume][iso][pieces]") {
    const double tilt = GENERATE(0.0, 12.0);
    const bool gaps = GENERATE(false, true);  // missing slices: per-slice positions, not an affine grid
    CAPTURE(tilt, gaps);
    auto phantom = synth::torus({.dims = {34, 30, 26}, .spacingMm = {1.1, 0.9, 1.6}, .tiltDegrees = tilt,
                                 .missingSlices = gaps ? std::vector<int64_t>{7, 15} : std::vector<int64_t>{}});
    REQUIRE(phantom);
    const auto& v = phantom->volume;
    const auto dims = v.dims();
    volume::IsoOptions options;
    options.level = phantom->suggestedLevel;
    for (int64_t n : {1, 2, 3, 5}) {
        for (int64_t i = 0; i < n; ++i) {
            CAPTURE(n, i);
            auto reference = volume::extractPiece(v, options, i, n);
            REQUIRE(reference);
            const auto extent = volume::pieceExtent(dims, i, n);
            REQUIRE(extent);
            // The ghosted extent exactly, and one slice more each side where there is one.
            for (int64_t extra : {0, 1}) {
                const int64_t first = std::max<int64_t>(extent->firstLayer - 1 - extra, 0);
                const int64_t last = std::min<int64_t>(extent->endLayer + 1 + extra, dims[2] - 1);
                auto piece = volume::extractPiece(slicesOf(v, first, last - first + 1), first, v.geometry, dims, options, i, n);
                REQUIRE(piece);
                CHECK(piece->mesh.positions == reference->mesh.positions);
                CHECK(piece->mesh.normals == reference->mesh.normals);
                CHECK(piece->mesh.triangles == reference->mesh.triangles);
                CHECK(piece->keys == reference->keys);
                CHECK(piece->info.geometryHash == reference->info.geometryHash);
                CHECK(piece->info.range == reference->info.range);
            }
        }
    }
}

TEST_CASE("extractPiece from held slices: a missing ghost slice or a wrong slice size is refused", "[libvolume][iso][pieces]") {
    auto phantom = synth::sphere({.dims = {20, 20, 20}});
    REQUIRE(phantom);
    const auto& v = phantom->volume;
    volume::IsoOptions options;
    options.level = phantom->suggestedLevel;
    // Piece 1 of 2 owns layers 9..19 and needs slices 8..19.
    auto noGhost = volume::extractPiece(slicesOf(v, 9, 11), 9, v.geometry, v.dims(), options, 1, 2);
    REQUIRE_FALSE(noGhost);
    CHECK_THAT(noGhost.errorText(), Contains("needs slices 8..19") && Contains("holds slices 9..19"));
    auto wrongSize = volume::extractPiece(slicesOf(v, 8, 12), 8, v.geometry, {20, 19, 20}, options, 1, 2);
    REQUIRE_FALSE(wrongSize);
    CHECK_THAT(wrongSize.errorText(), Contains("have 20x20 samples, the volume 20x19"));
}
