// Ties in the MC33 engine: samples exactly at the level, face and body saddles exactly (or within
// 1e-6) at it, values from 2^-100 to 2^100. The documented rule is that a sample equal to the level
// is inside, and every decision (corner signs, face tests, interior tests) is the limit of the
// mesh at level − ε as ε → 0+. The truth is therefore the engine itself at level − ε, computed
// in double, with ε so small that no sample and no critical value of the interpolant lies in
// [level − ε, level) (checked by asking again at ε / 16): there every test is strict. Both meshes
// cut the same grid edges, so on the dense path they must be the same triangles, index for index;
// the streamed, pieces and sparse paths must have the same topology (components, per-component Euler
// characteristic, watertightness).
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <set>

#include "MeshComponents.h"
#include "TempDir.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/IsoPieces.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/Sparse.h"
#include "isolab/volume/StreamedIso.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using volume::ScalarType;
using volume::Volume;

namespace {

/// A volume of `type` whose samples are value(i, j, k), the outermost layer `border` (so surfaces close).
Volume makeGrid(volume::Dims dims, ScalarType type, double border, const std::function<double(int64_t, int64_t, int64_t)>& value) {
    auto made = Volume::allocate(dims, type);
    REQUIRE(made);
    Volume v = std::move(*made);
    v.geometry.spacingMm = {0.8, 0.9, 1.7};
    v.visitMutable([&](auto* data) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
        for (int64_t k = 0; k < dims[2]; ++k)
            for (int64_t j = 0; j < dims[1]; ++j)
                for (int64_t i = 0; i < dims[0]; ++i) {
                    const bool edge = i == 0 || j == 0 || k == 0 || i == dims[0] - 1 || j == dims[1] - 1 || k == dims[2] - 1;
                    data[v.index(i, j, k)] = static_cast<T>(edge ? border : value(i, j, k));
                }
    });
    return v;
}

double sample(const Volume& v, int64_t i, int64_t j, int64_t k) {
    double out = 0;
    v.visit([&](const auto* data) { out = static_cast<double>(data[v.index(i, j, k)]); });
    return out;
}

volume::IsoOptions isoOptions(double level, int threads) {
    volume::IsoOptions options;
    options.level = level;
    options.threads = threads;
    options.normals = false;
    return options;
}

geom::TriangleMesh dense(const Volume& v, double level, int threads) {
    auto mesh = volume::extractIsosurface(v, isoOptions(level, threads));
    REQUIRE(mesh);
    return std::move(*mesh);
}

/// The topology a path must reproduce.
struct Topology {
    bool watertight = false, manifold = false;
    std::size_t components = 0, triangles = 0;
    std::vector<long long> euler;
    bool operator==(const Topology&) const = default;
};

Topology topologyOf(const geom::TriangleMesh& mesh) {
    const auto t = geom::analyseTopology(mesh);
    return {t.watertight(), t.manifold(), t.components, mesh.triangleCount(), test::componentEulerCharacteristics(mesh)};
}

/// Cells whose MC33 triangles at `level` differ from those at level − eps, each cell extracted as
/// a volume of its own 2×2×2 samples (the cell's face and interior decisions are its own).
int differingCells(const Volume& v, double level, double eps) {
    auto cell = Volume::allocate({2, 2, 2}, ScalarType::Float64);
    REQUIRE(cell);
    int differing = 0;
    const auto& d = v.dims();
    for (int64_t k = 0; k + 1 < d[2]; ++k)
        for (int64_t j = 0; j + 1 < d[1]; ++j)
            for (int64_t i = 0; i + 1 < d[0]; ++i) {
                int inside = 0;
                for (int c = 0; c < 8; ++c) {
                    const double value = sample(v, i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                    cell->dataAs<double>()[c] = value;
                    inside += value >= level ? 1 : 0;
                }
                if (inside == 0 || inside == 8) continue;
                if (dense(*cell, level, 1).triangles != dense(*cell, level - eps, 1).triangles) ++differing;
            }
    return differing;
}

/// Every path at `level` against the engine at level − eps (see the file comment).
void checkTiesResolvedInside(const Volume& v, double level, double eps) {
    const auto truth = dense(v, level - eps, 1);
    REQUIRE(truth.triangleCount() > 0);
    // The truth must not depend on ε: no critical value lies in [level − ε, level).
    REQUIRE(dense(v, level - eps / 16, 1).triangles == truth.triangles);
    const Topology expected = topologyOf(truth);
    CHECK(expected.watertight);
    CHECK(expected.manifold);

    const int differing = differingCells(v, level, eps);
    INFO("cells whose triangles differ from the one-sided limit: " << differing);
    CHECK(differing == 0);

    for (int threads : {1, 2}) {
        CAPTURE(threads);
        const auto at = dense(v, level, threads);
        CHECK(at.triangles == truth.triangles);
        CHECK(topologyOf(at) == expected);
        // Vertices at tied corners stay off them: no degenerate triangles, no two vertices at one point.
        CHECK(geom::analyseTopology(at).degenerateTriangles == 0);
        std::set<std::array<float, 3>> distinct(at.positions.begin(), at.positions.end());
        CHECK(distinct.size() == at.positions.size());
    }

    // Out of core: slabs of two cube layers, so many ties sit on seams.
    test::TempDir dir;
    const auto path = dir / "ties.nii";
    REQUIRE(volume::writeVolume(v, path));
    for (double at : {level, level - eps}) {
        CAPTURE(at == level);
        auto streamed = volume::streamedIsosurface(path, isoOptions(at, 2), {.slabLayers = 2});
        REQUIRE(streamed);
        CHECK(topologyOf(*streamed) == expected);
    }

    // In pieces (slabs a farm extracts apart), merged.
    for (double at : {level, level - eps}) {
        CAPTURE(at == level);
        std::vector<volume::IsoPiece> pieces;
        for (int64_t piece = 0; piece < 3; ++piece) {
            auto made = volume::extractPiece(v, isoOptions(at, 1), piece, 3);
            REQUIRE(made);
            pieces.push_back(std::move(*made));
        }
        auto merged = volume::mergePieces(std::move(pieces));
        REQUIRE(merged);
        CHECK(topologyOf(*merged) == expected);
    }

    // The reference marching cubes: its own table, the same rule.
    auto referenceTruth = volume::marchingCubes(v, isoOptions(level - eps, 1));
    REQUIRE(referenceTruth);
    auto referenceAt = volume::marchingCubes(v, isoOptions(level, 1));
    REQUIRE(referenceAt);
    CHECK(referenceAt->triangles == referenceTruth->triangles);
    // The sparse (OpenVDB) path runs the engine's MC33 cells: the same topology.
    auto sparse = volume::toSparse(v, {});
    REQUIRE(sparse);
    for (double at : {level, level - eps}) {
        CAPTURE(at == level);
        auto mesh = volume::sparseIsosurface(*sparse, isoOptions(at, 2));
        REQUIRE(mesh);
        CHECK(topologyOf(*mesh) == expected);
    }
}

}  // namespace

TEST_CASE("mc33 ties: random samples in {-1, 0, 1} at level 0 take the one-sided limit", "[libvolume][iso][mc33][ties]") {
    const unsigned seed = GENERATE(1u, 2u, 3u, 4u);
    const int zeroPercent = GENERATE(34, 60);
    CAPTURE(seed, zeroPercent);
    std::mt19937 rng(seed);
    const Volume v = makeGrid({13, 12, 11}, ScalarType::Int16, -1, [&](int64_t, int64_t, int64_t) {
        const int r = static_cast<int>(rng() % 100);
        return r < zeroPercent ? 0.0 : (r % 2 ? 1.0 : -1.0);
    });
    checkTiesResolvedInside(v, 0.0, 1.0 / 1024);
}

TEST_CASE("mc33 ties: CT-like int16 at level 300, many samples exactly at it", "[libvolume][iso][mc33][ties]") {
    const unsigned seed = GENERATE(5u, 6u);
    CAPTURE(seed);
    std::mt19937 rng(seed);
    const Volume v = makeGrid({30, 27, 24}, ScalarType::Int16, -1000, [&](int64_t i, int64_t j, int64_t k) {
        const double tissue = 5 * std::sin(0.7 * double(i)) * std::sin(0.6 * double(j)) * std::sin(0.5 * double(k) + 0.2);
        return 300.0 + std::round(tissue) + double(int(rng() % 3) - 1);
    });
    checkTiesResolvedInside(v, 300.0, 1.0 / (1 << 20));
}

TEST_CASE("mc33 ties: whole faces, edges and blocks exactly at the level", "[libvolume][iso][mc33][ties]") {
    const unsigned seed = GENERATE(7u, 8u, 9u);
    CAPTURE(seed);
    std::mt19937 rng(seed);
    const Volume v = makeGrid({14, 13, 12}, ScalarType::Float32, -2, [&](int64_t i, int64_t j, int64_t k) {
        const bool onPlane = k == 5 || i == 6;                                          // whole faces at the level
        const bool onLine = (j == 3 && k == 8) || (i == 3 && j == 9);                    // edges with both ends at it
        const bool inBlock = i >= 8 && i <= 10 && j >= 7 && j <= 10 && k >= 2 && k <= 4;  // a solid block at it
        if (onPlane || onLine || inBlock) return 7.0;
        return rng() % 2 ? 7.0 + double(1 + rng() % 2) : 7.0 - double(1 + rng() % 2);
    });
    checkTiesResolvedInside(v, 7.0, 1.0 / 1024);
}

TEST_CASE("mc33 ties: face saddles exactly at and within 1e-6 of the level", "[libvolume][iso][mc33][ties]") {
    const unsigned seed = GENERATE(10u, 11u, 12u);
    CAPTURE(seed);
    std::mt19937 rng(seed);
    const volume::Dims dims{12, 11, 10};
    std::vector<double> values(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
    auto at = [&](int64_t i, int64_t j, int64_t k) -> double& { return values[static_cast<std::size_t>(i + dims[0] * (j + dims[1] * k))]; };
    // A checkerboard of signs with magnitudes of two significant bits: every face ambiguous. On z
    // faces one corner is then a power of two and the opposite one b·d/a, exactly or times 1 ± 1e-7,
    // so that the face's saddle lies exactly at the level or just above or below it.
    for (int64_t k = 0; k < dims[2]; ++k)
        for (int64_t j = 0; j < dims[1]; ++j)
            for (int64_t i = 0; i < dims[0]; ++i)
                at(i, j, k) = ((i + j + k) % 2 ? -1.0 : 1.0) * std::ldexp(rng() % 2 ? 1.0 : 1.5, int(rng() % 3) - 1);
    const std::array<double, 3> offsets{0.0, 1e-7, -1e-7};
    for (int64_t k = 1; k + 1 < dims[2]; k += 2)
        for (int64_t j = 1; j + 2 < dims[1]; j += 2)
            for (int64_t i = 1; i + 2 < dims[0]; i += 2) {
                double& a = at(i, j, k);
                a = std::copysign(std::ldexp(1.0, int(rng() % 3) - 1), a);
                const double b = at(i + 1, j, k), d = at(i, j + 1, k);
                at(i + 1, j + 1, k) = b * d / a * (1 + offsets[rng() % 3]);
            }
    const Volume v = makeGrid(dims, ScalarType::Float64, -3, [&](int64_t i, int64_t j, int64_t k) { return at(i, j, k); });
    checkTiesResolvedInside(v, 0.0, 1e-11);
}

TEST_CASE("mc33 ties: values from 2^-100 to 2^100, many exactly at the level", "[libvolume][iso][mc33][ties]") {
    const unsigned seed = GENERATE(13u, 14u, 15u);
    const auto type = GENERATE(ScalarType::Float32, ScalarType::Float64);
    CAPTURE(seed, int(type));
    std::mt19937 rng(seed);
    const std::array<int, 7> exponents{-100, -60, -20, 0, 20, 60, 100};
    const Volume v = makeGrid({12, 11, 10}, type, -1, [&](int64_t, int64_t, int64_t) {
        const int r = static_cast<int>(rng() % 3);
        return r == 0 ? 0.0 : (r == 1 ? 1.0 : -1.0) * std::ldexp(1.0, exponents[rng() % exponents.size()]);
    });
    checkTiesResolvedInside(v, 0.0, std::ldexp(1.0, -400));
}

TEST_CASE("mc33 ties: NaN and infinite voxels among samples at the level still give a closed mesh", "[libvolume][iso][mc33][ties]") {
    const unsigned seed = GENERATE(16u, 17u, 18u);
    CAPTURE(seed);
    std::mt19937 rng(seed);
    const double inf = std::numeric_limits<double>::infinity();
    const std::array<double, 6> choices{-1.0, 0.0, 1.0, std::nan(""), inf, -inf};
    const Volume v = makeGrid({12, 11, 10}, ScalarType::Float32, -1, [&](int64_t, int64_t, int64_t) { return choices[rng() % (rng() % 4 ? 3 : 6)]; });
    const auto one = dense(v, 0.0, 1);
    const auto topology = geom::analyseTopology(one);
    CHECK(topology.watertight());
    CHECK(topology.manifold());
    CHECK(dense(v, 0.0, 2).triangles == one.triangles);
}
