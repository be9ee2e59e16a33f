// The isosurface in pieces (IsoPieces.h) against the one-process engine, extractIsosurface: for
// 1 to 7 pieces, extracted separately, written to piece files, read back and merged, the mesh is
// the same (every vertex bit for bit, the same triangles after a canonical sort), watertight where
// the one-process mesh is, no triangle twice; and pieces that do not belong together are refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <random>

#include "SphereCases.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/synth/Phantom.h"
#include "isolab/volume/IsoPieces.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using Catch::Matchers::Contains;

namespace {

/// A vertex as its exact bits: position, then normal.
using VertexBits = std::array<uint32_t, 6>;

VertexBits bitsOf(const geom::TriangleMesh& m, std::size_t v) {
    VertexBits b{};
    std::memcpy(b.data(), m.positions[v].data(), 12);
    if (m.hasNormals()) std::memcpy(b.data() + 3, m.normals[v].data(), 12);
    return b;
}

/// The mesh in canonical form: its vertices sorted by their bits, each triangle as the sorted
/// vertices' ranks rotated to start at the smallest (orientation kept), the triangles sorted.
struct Canonical {
    std::vector<VertexBits> vertices;
    std::vector<std::array<uint32_t, 3>> triangles;
};

Canonical canonical(const geom::TriangleMesh& m) {
    Canonical c;
    std::vector<uint32_t> order(m.positions.size());
    for (uint32_t v = 0; v < order.size(); ++v) order[v] = v;
    std::vector<VertexBits> bits(m.positions.size());
    for (std::size_t v = 0; v < bits.size(); ++v) bits[v] = bitsOf(m, v);
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return bits[a] < bits[b]; });
    std::vector<uint32_t> rank(order.size());
    for (uint32_t r = 0; r < order.size(); ++r) {
        rank[order[r]] = r;
        c.vertices.push_back(bits[order[r]]);
    }
    for (const auto& t : m.triangles) {
        std::array<uint32_t, 3> r{rank[t[0]], rank[t[1]], rank[t[2]]};
        while (r[0] > r[1] || r[0] > r[2]) r = {r[1], r[2], r[0]};
        c.triangles.push_back(r);
    }
    std::sort(c.triangles.begin(), c.triangles.end());
    return c;
}

/// No triangle twice, in either orientation.
bool noDuplicateTriangles(const geom::TriangleMesh& m) {
    std::vector<std::array<uint32_t, 3>> sorted;
    for (auto t : m.triangles) {
        std::sort(t.begin(), t.end());
        sorted.push_back(t);
    }
    std::sort(sorted.begin(), sorted.end());
    return std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
}

geom::TriangleMesh single(const volume::Volume& v, const volume::IsoOptions& options) {
    auto mesh = volume::extractIsosurface(v, options);
    INFO(mesh.errorText());
    REQUIRE(mesh);
    return std::move(*mesh);
}

/// Each piece through its own file, then merged.
template <class Extract>
geom::TriangleMesh piecewise(int64_t count, const Extract& extract) {
    test::TempDir dir;
    std::vector<std::filesystem::path> files;
    for (int64_t i = 0; i < count; ++i) {
        auto piece = extract(i);
        INFO(piece.errorText());
        REQUIRE(piece);
        CHECK(piece->info.index == i);
        CHECK(piece->keys.size() == piece->mesh.positions.size());
        const auto file = dir / ("piece-" + std::to_string(i) + ".ply");
        REQUIRE(volume::writePieceFile(*piece, file));
        files.push_back(file);
    }
    std::reverse(files.begin(), files.end());  // any order
    auto merged = volume::mergePieceFiles(files);
    INFO(merged.errorText());
    REQUIRE(merged);
    return std::move(*merged);
}

void checkSame(const geom::TriangleMesh& reference, const geom::TriangleMesh& merged) {
    REQUIRE(reference.triangleCount() > 0);
    CHECK(merged.vertexCount() == reference.vertexCount());
    CHECK(merged.triangleCount() == reference.triangleCount());
    CHECK(merged.hasNormals() == reference.hasNormals());
    const Canonical a = canonical(reference), b = canonical(merged);
    // Counted rather than printed: a failure lists thousands of vertices otherwise.
    auto differing = [](const auto& x, const auto& y) {
        std::size_t n = std::max(x.size(), y.size()) - std::min(x.size(), y.size());
        for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) n += x[i] != y[i];
        return n;
    };
    CHECK(differing(a.vertices, b.vertices) == 0);
    CHECK(differing(a.triangles, b.triangles) == 0);
    CHECK(noDuplicateTriangles(merged));
    const auto topology = geom::analyseTopology(merged), referenceTopology = geom::analyseTopology(reference);
    CHECK(topology.watertight() == referenceTopology.watertight());
    CHECK(topology.components == referenceTopology.components);
    CHECK(geom::surfaceAreaMm2(merged) == Approx(geom::surfaceAreaMm2(reference)).epsilon(1e-9));
    CHECK(geom::enclosedVolumeMm3(merged) == Approx(geom::enclosedVolumeMm3(reference)).epsilon(1e-9));
}

/// Uniform noise: nearly every cell cut, many with ambiguous faces and interiors (MC33's hard cases).
volume::Volume noise(volume::Dims dims, unsigned seed) {
    auto v = test::allocatedVolume(dims, volume::ScalarType::Float32, {0.8, 1.1, 1.7}, {-4, 2.5, 30});
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> u(-1, 1);
    auto* data = v.dataAs<float>();
    for (int64_t n = 0; n < v.voxelCount(); ++n) data[n] = u(random);
    return v;
}

}  // namespace

TEST_CASE("pieceExtent: the cube layers are shared out once, in order, and too many pieces fail", "[libvolume][iso][pieces]") {
    const volume::Dims dims{4, 4, 11};  // 10 layers
    for (int64_t n : {1, 2, 3, 4, 7, 10}) {
        int64_t next = 0;
        for (int64_t i = 0; i < n; ++i) {
            auto e = volume::pieceExtent(dims, i, n);
            REQUIRE(e);
            CHECK(e->firstLayer == next);
            CHECK(e->endLayer > e->firstLayer);
            next = e->endLayer;
        }
        CHECK(next == 10);
    }
    auto tooMany = volume::pieceExtent(dims, 0, 11);
    REQUIRE_FALSE(tooMany);
    CHECK_THAT(tooMany.errorText(), Contains("only 10 cube layers"));
    CHECK_FALSE(volume::pieceExtent(dims, 3, 3));
    CHECK_FALSE(volume::pieceExtent(dims, -1, 3));
    CHECK_FALSE(volume::pieceExtent(dims, 0, 0));
}

TEST_CASE("parsePieceSpec: I/N with I from 0, anything else fails naming the text", "[libvolume][iso][pieces]") {
    auto ok = volume::parsePieceSpec("2/7");
    REQUIRE(ok);
    CHECK(ok->first == 2);
    CHECK(ok->second == 7);
    for (const char* bad : {"", "3", "7/7", "8/7", "-1/4", "1/-4", "1/0", "a/4", "1/4x", " 1/4", "1 /4", "1//4", "+1/4", "99999999999999/3"}) {
        CAPTURE(bad);
        auto parsed = volume::parsePieceSpec(bad);
        REQUIRE_FALSE(parsed);
        CHECK_THAT(parsed.errorText(), Contains("piece '"));
    }
}

TEST_CASE("extractPiece: merged pieces of a sphere on anisotropic, tilted and gapped grids are the one-process mesh", "[libvolume][iso][pieces]") {
    const auto grid = GENERATE(from_range(test::kSphereGrids));
    const bool normals = GENERATE(true, false);
    CAPTURE(grid.spacing, grid.tiltDegrees, grid.gaps, normals);
    const auto v = test::sphereOnGrid(grid);
    volume::IsoOptions options;
    options.level = 500;
    options.normals = normals;
    const auto reference = single(v, options);
    CHECK(geom::analyseTopology(reference).watertight());
    for (int64_t n : {1, 2, 3, 4, 7}) {
        CAPTURE(n);
        checkSame(reference, piecewise(n, [&](int64_t i) { return volume::extractPiece(v, options, i, n); }));
    }
}

TEST_CASE("extractPiece: a torus phantom in pieces is the one-process mesh", "[libvolume][iso][pieces]") {
    auto phantom = synth::torus({.dims = {40, 36, 30}, .spacingMm = {1.1, 0.9, 1.6}, .tiltDegrees = 12});
    REQUIRE(phantom);
    volume::IsoOptions options;
    options.level = phantom->suggestedLevel;
    const auto reference = single(phantom->volume, options);
    for (int64_t n : {2, 4, 7, 29}) {
        CAPTURE(n);
        checkSame(reference, piecewise(n, [&](int64_t i) { return volume::extractPiece(phantom->volume, options, i, n); }));
    }
}

TEST_CASE("extractPiece: noise with many ambiguous cells in pieces is the one-process mesh, cell for cell", "[libvolume][iso][pieces]") {
    const auto v = noise({17, 13, 15}, 7);
    volume::IsoOptions options;
    options.level = 0.05;
    volume::IsoStatistics whole;
    options.statistics = &whole;
    const auto reference = single(v, options);
    CHECK(whole.ambiguousCells > 300);
    CHECK(whole.interiorVertices > 10);
    for (int64_t n : {1, 2, 3, 4, 7, 14}) {
        CAPTURE(n);
        volume::IsoStatistics sum;
        const auto merged = piecewise(n, [&](int64_t i) {
            volume::IsoStatistics part;
            volume::IsoOptions o = options;
            o.statistics = &part;
            auto piece = volume::extractPiece(v, o, i, n);
            sum.ambiguousCells += part.ambiguousCells;
            sum.tunnels += part.tunnels;
            sum.interiorVertices += part.interiorVertices;
            return piece;
        });
        checkSame(reference, merged);
        CHECK(sum.ambiguousCells == whole.ambiguousCells);
        CHECK(sum.tunnels == whole.tunnels);
        CHECK(sum.interiorVertices == whole.interiorVertices);
    }
}

TEST_CASE("extractPiece: from a file, out of core when raw, the pieces merge to the in-core mesh", "[libvolume][iso][pieces]") {
    test::TempDir dir;
    const auto grid = GENERATE(test::SphereGrid{{0.6, 0.7, 2.5}, 0, false}, test::SphereGrid{{1, 1, 1}, 0, false});
    const auto v = test::sphereOnGrid(grid);
    // .nii streams (only the piece's slices are read); .nii.gz is read whole.
    const std::string name = GENERATE(std::string("sphere.nii"), std::string("sphere.nii.gz"));
    CAPTURE(name, grid.spacing);
    const auto path = dir / name;
    REQUIRE(volume::writeVolume(v, path));
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    volume::IsoOptions options;
    options.level = 500;
    const auto reference = single(loaded->volume, options);
    CHECK(static_cast<bool>(volume::readRawVolumeLayout(path)) == (name == "sphere.nii"));
    for (int64_t n : {1, 3, 7}) {
        CAPTURE(n);
        checkSame(reference, piecewise(n, [&](int64_t i) { return volume::extractPiece(path, {}, options, i, n); }));
    }
}

TEST_CASE("extractPiece: more pieces than cube layers, the reference method and bad levels fail cleanly", "[libvolume][iso][pieces]") {
    const auto v = noise({5, 5, 4}, 1);  // 3 layers
    volume::IsoOptions options;
    options.level = 0;
    auto tooMany = volume::extractPiece(v, options, 0, 4);
    REQUIRE_FALSE(tooMany);
    CHECK_THAT(tooMany.errorText(), Contains("only 3 cube layers"));
    CHECK_THAT(volume::extractPiece(v, options, 3, 3).errorText(), Contains("does not exist"));
    options.method = volume::IsoMethod::MarchingCubes;
    CHECK_THAT(volume::extractPiece(v, options, 0, 2).errorText(), Contains("MC33"));
    options.method = volume::IsoMethod::MC33;
    options.level = std::nan("");
    CHECK_THAT(volume::extractPiece(v, options, 0, 2).errorText(), Contains("not a finite number"));
}

TEST_CASE("mergePieces: a level outside the data range fails as extractIsosurface does, empty pieces are fine", "[libvolume][iso][pieces]") {
    const auto v = test::sphereOnGrid(test::kSphereGrids[0]);
    volume::IsoOptions options;
    options.level = 5000;
    const auto expected = volume::extractIsosurface(v, options);
    REQUIRE_FALSE(expected);
    std::vector<volume::IsoPiece> pieces;
    for (int64_t i = 0; i < 3; ++i) {
        auto piece = volume::extractPiece(v, options, i, 3);
        REQUIRE(piece);
        CHECK(piece->mesh.triangles.empty());
        pieces.push_back(std::move(*piece));
    }
    auto merged = volume::mergePieces(std::move(pieces));
    REQUIRE_FALSE(merged);
    CHECK(merged.errorText() == expected.errorText());
    // A sphere in the middle: the end pieces of 7 hold no surface and merge all the same.
    options.level = 500;
    checkSame(single(v, options), piecewise(7, [&](int64_t i) { return volume::extractPiece(v, options, i, 7); }));
}

TEST_CASE("mergePieces: missing, repeated and mismatched pieces are refused with a message", "[libvolume][iso][pieces]") {
    const auto v = noise({9, 8, 10}, 3);
    volume::IsoOptions options;
    options.level = 0.1;
    auto pieces = [&](int64_t n, const volume::Volume& from, volume::IsoOptions o) {
        std::vector<volume::IsoPiece> all;
        for (int64_t i = 0; i < n; ++i) {
            auto p = volume::extractPiece(from, o, i, n);
            REQUIRE(p);
            all.push_back(std::move(*p));
        }
        return all;
    };
    {
        auto p = pieces(4, v, options);
        p.erase(p.begin() + 2);
        const auto merged = volume::mergePieces(std::move(p));
        REQUIRE_FALSE(merged);
        CHECK_THAT(merged.errorText(), Contains("1 of the 4 pieces are missing (piece 2)"));
    }
    {
        auto p = pieces(3, v, options);
        p.push_back(p[1]);
        CHECK_THAT(volume::mergePieces(std::move(p)).errorText(), Contains("piece 1/3 is given twice"));
    }
    {
        auto p = pieces(3, v, options);
        auto q = pieces(4, v, options);
        p[2] = std::move(q[2]);
        CHECK_THAT(volume::mergePieces(std::move(p)).errorText(), Contains("a split into 4 pieces"));
    }
    {
        auto p = pieces(3, v, options);
        volume::IsoOptions other = options;
        other.level = 0.2;
        p[1] = std::move(pieces(3, v, other)[1]);
        CHECK_THAT(volume::mergePieces(std::move(p)).errorText(), Contains("different levels"));
    }
    {
        auto p = pieces(3, v, options);
        volume::IsoOptions flat = options;
        flat.normals = false;
        p[0] = std::move(pieces(3, v, flat)[0]);
        CHECK_THAT(volume::mergePieces(std::move(p)).errorText(), Contains("normals"));
    }
    {
        // Same dims and geometry, other voxels: the shared slices do not match.
        auto p = pieces(3, v, options);
        p[1] = std::move(pieces(3, noise({9, 8, 10}, 4), options)[1]);
        CHECK_THAT(volume::mergePieces(std::move(p)).errorText(), Contains("does not meet"));
    }
    {
        auto p = pieces(2, v, options);
        auto moved = noise({9, 8, 10}, 3);
        moved.geometry.originMm = {1, 2, 3};
        p[1] = std::move(pieces(2, moved, options)[1]);
        CHECK_THAT(volume::mergePieces(std::move(p)).errorText(), Contains("different geometry"));
    }
    CHECK_THAT(volume::mergePieces({}).errorText(), Contains("no pieces"));
}

TEST_CASE("readPieceFile: truncated, damaged and foreign files fail naming the file and the reason", "[libvolume][iso][pieces]") {
    test::TempDir dir;
    const auto v = noise({9, 8, 10}, 5);
    volume::IsoOptions options;
    options.level = 0;
    auto piece = volume::extractPiece(v, options, 1, 3);
    REQUIRE(piece);
    REQUIRE(piece->mesh.triangleCount() > 10);
    const auto good = dir / "piece-1.ply";
    REQUIRE(volume::writePieceFile(*piece, good));
    {
        auto back = volume::readPieceFile(good);
        INFO(back.errorText());
        REQUIRE(back);
        CHECK(back->info.index == 1);
        CHECK(back->info.count == 3);
        CHECK(back->info.level == options.level);
        CHECK(back->info.extent == piece->info.extent);
        CHECK(back->keys == piece->keys);
        CHECK(back->mesh.positions == piece->mesh.positions);
        CHECK(back->mesh.normals == piece->mesh.normals);
        CHECK(back->mesh.triangles == piece->mesh.triangles);
        // The header alone: the counts, no mesh.
        auto header = volume::readPieceHeader(good);
        REQUIRE(header);
        CHECK(header->info.vertices == piece->mesh.vertexCount());
        CHECK(header->info.triangles == piece->mesh.triangleCount());
        CHECK(header->info.geometryHash == piece->info.geometryHash);
        CHECK(header->mesh.positions.empty());
        // Any PLY reader opens it as a mesh (the keys are extra properties).
        auto asMesh = geom::readMesh(good);
        REQUIRE(asMesh);
        CHECK(asMesh->triangles == piece->mesh.triangles);
    }
    const std::string bytes = test::readText(good);
    auto fails = [&](const std::string& content, const std::string& reason) {
        const auto bad = dir / "bad.ply";
        test::writeBytes(bad, content);
        auto read = volume::readPieceFile(bad);
        REQUIRE_FALSE(read);
        CHECK_THAT(read.errorText(), Contains(bad.string()));
        CHECK_THAT(read.errorText(), Contains(reason));
    };
    fails(bytes.substr(0, bytes.size() - 7), "truncated");
    {
        test::writeBytes(dir / "cut.ply", bytes.substr(0, bytes.size() - 7));
        CHECK_THAT(volume::readPieceHeader(dir / "cut.ply").errorText(), Contains("truncated"));
    }
    fails(bytes.substr(0, bytes.find("end_header") + 4), "truncated");
    fails(bytes.substr(0, bytes.size() / 2), "truncated");
    fails(bytes + "x", "data after");
    fails(test::randomBytes(3000, 9), "not a piece file");
    fails("", "not a piece file");
    {
        std::string other = bytes;
        const auto at = other.find("count 3");
        other.replace(at, 7, "count 9");  // 9 pieces of 9 layers: piece 1 holds other layers
        fails(other, "damaged piece header");
    }
    {
        std::string other = bytes;
        other.replace(other.find("level 0"), 7, "level x");
        fails(other, "damaged piece header");
    }
    {
        std::string other = bytes;
        other[other.size() - 1] = char(0xff);  // the last index far out of range
        fails(other, "out of range");
    }
    {
        // A plain mesh PLY is not a piece.
        const auto mesh = dir / "mesh.ply";
        REQUIRE(geom::writeMesh(piece->mesh, mesh, geom::MeshFormat::Ply));
        fails(test::readText(mesh), "not a piece file");
    }
    auto missing = volume::mergePieceFiles({dir / "no-such-piece.ply"});
    REQUIRE_FALSE(missing);
    CHECK_THAT(missing.errorText(), Contains("no-such-piece.ply"));
    auto none = volume::mergePieceFiles({dir / "nothing-*.ply"});
    REQUIRE_FALSE(none);
    CHECK_THAT(none.errorText(), Contains("no file matches"));
}

TEST_CASE("mergePieceFiles: a folder or a pattern stands for its piece files", "[libvolume][iso][pieces]") {
    test::TempDir dir;
    const auto v = noise({9, 8, 10}, 6);
    volume::IsoOptions options;
    options.level = 0;
    const auto reference = single(v, options);
    std::filesystem::create_directories(dir / "pieces");
    for (int64_t i = 0; i < 4; ++i) {
        auto p = volume::extractPiece(v, options, i, 4);
        REQUIRE(p);
        REQUIRE(volume::writePieceFile(*p, dir / "pieces" / ("part-" + std::to_string(i) + ".ply")));
    }
    auto fromFolder = volume::mergePieceFiles({dir / "pieces"});
    INFO(fromFolder.errorText());
    REQUIRE(fromFolder);
    checkSame(reference, *fromFolder);
    auto fromPattern = volume::mergePieceFiles({dir / "pieces" / "part-*.ply"});
    REQUIRE(fromPattern);
    checkSame(reference, *fromPattern);
    auto some = volume::mergePieceFiles({dir / "pieces" / "part-[01].ply"});
    REQUIRE_FALSE(some);
    CHECK_THAT(some.errorText(), Contains("pieces are missing (piece 2, 3)"));
}
