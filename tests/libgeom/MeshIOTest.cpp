#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include "TestMeshes.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/Primitives.h"

using namespace isolab::geom;
using namespace isolab::geom::test;
namespace fs = std::filesystem;

namespace {

std::size_t folderEntries(const fs::path& folder) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++n;
    return n;
}

/// A mesh with awkward floats (not short decimals) so text formats must print them exactly.
TriangleMesh awkwardSphere() {
    TriangleMesh mesh = uvSphere(17.3, 9, 14, {-123.456, 78.9, 1e-3});
    mesh.positions[3][0] = 1.0f / 3.0f;
    mesh.positions[4][1] = -0.0f;
    mesh.positions[5][2] = 3.4028235e38f;
    mesh.positions[6][0] = 1e-40f;  // subnormal
    return mesh;
}

}  // namespace

TEST_CASE("meshFormatFromPath: extensions, case-insensitive", "[libgeom][io]") {
    CHECK(*meshFormatFromPath("a/b.ply") == MeshFormat::Ply);
    CHECK(*meshFormatFromPath("b.STL") == MeshFormat::Stl);
    CHECK(*meshFormatFromPath("c.Obj") == MeshFormat::Obj);
    const auto unknown = meshFormatFromPath("mesh.vtk");
    REQUIRE_FALSE(unknown);
    CHECK_THAT(unknown.errorText(), Catch::Contains("mesh.vtk") && Catch::Contains(".vtk"));
}

TEST_CASE("writeMesh/readMesh: PLY and OBJ round trips keep positions, normals and triangles exactly", "[libgeom][io]") {
    const std::string extension = GENERATE(".ply", ".obj", ".PLY");
    const bool withNormals = GENERATE(true, false);
    CAPTURE(extension, withNormals);
    TempFolder folder;
    TriangleMesh mesh = awkwardSphere();
    if (!withNormals) mesh.normals.clear();
    addVertex(mesh, {9, 9, 9});  // an isolated vertex survives too
    if (withNormals) mesh.normals.push_back({0, 0, 1});
    const fs::path path = folder / ("mesh" + extension);
    const auto written = writeMesh(mesh, path);
    REQUIRE(written);
    const auto read = readMesh(path);
    REQUIRE(read);
    CHECK(read.diagnostics().empty());
    CHECK(read->positions == mesh.positions);
    CHECK(read->triangles == mesh.triangles);
    CHECK(read->normals == mesh.normals);
    CHECK(folderEntries(folder.path()) == 1);  // no temporary file left behind
}

TEST_CASE("writeMesh/readMesh: binary STL round trip welds to the same mesh", "[libgeom][io]") {
    TempFolder folder;
    const TriangleMesh mesh = awkwardSphere();
    const fs::path path = folder / "mesh.stl";
    REQUIRE(writeMesh(mesh, path));
    CHECK(fs::file_size(path) == 84 + 50 * mesh.triangles.size());
    const auto read = readMesh(path);
    REQUIRE(read);
    CHECK_FALSE(read->hasNormals());
    REQUIRE(read->positions.size() == mesh.positions.size());
    REQUIRE(read->triangles.size() == mesh.triangles.size());
    // The vertex order may differ: map each read vertex to the original by position.
    std::map<std::array<float, 3>, std::uint32_t> original;
    for (std::uint32_t i = 0; i < mesh.positions.size(); ++i) {
        auto p = mesh.positions[i];
        for (float& v : p) v += 0.0f;
        original.emplace(p, i);
    }
    bool same = true;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
        for (std::size_t k = 0; k < 3; ++k) {
            auto p = read->positions[read->triangles[f][k]];
            const auto it = original.find(p);
            same = same && it != original.end() && it->second == mesh.triangles[f][k];
        }
    CHECK(same);
    CHECK(analyseTopology(*read).watertight());
}

TEST_CASE("writeMesh: STL facet normals come from the triangle geometry", "[libgeom][io]") {
    TempFolder folder;
    TriangleMesh mesh = box({0, 0, 0}, {1, 1, 1});
    mesh.normals.assign(mesh.positions.size(), {0, 0, 1});  // deliberately wrong vertex normals
    const fs::path path = folder / "box.stl";
    REQUIRE(writeMesh(mesh, path));
    const std::string bytes = readFileBytes(path);
    REQUIRE(bytes.size() == 84 + 50 * 12);
    float n[3];
    std::memcpy(n, bytes.data() + 84, sizeof(n));  // first triangle lies in x = 0
    CHECK(n[0] == -1.0f);
    CHECK(n[1] == 0.0f);
    CHECK(n[2] == 0.0f);
}

TEST_CASE("writeMesh: PLY header is binary little-endian with float xyz and uchar/int faces", "[libgeom][io]") {
    TempFolder folder;
    const fs::path path = folder / "t.ply";
    REQUIRE(writeMesh(tetrahedron(), path));
    const std::string bytes = readFileBytes(path);
    CHECK_THAT(bytes, Catch::StartsWith("ply\nformat binary_little_endian 1.0\n"));
    CHECK_THAT(bytes, Catch::Contains("element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"));
    CHECK_THAT(bytes, Catch::Contains("element face 4\nproperty list uchar int vertex_indices\nend_header\n"));
    const auto headerEnd = bytes.find("end_header\n") + 11;
    CHECK(bytes.size() == headerEnd + 4 * 12 + 4 * 13);
}

TEST_CASE("writeMesh: a failed write leaves an existing target untouched and no temporary file", "[libgeom][io]") {
    TempFolder folder;
    const TriangleMesh mesh = tetrahedron();

    SECTION("target in a missing folder") {
        const fs::path path = folder / "missing" / "mesh.ply";
        const auto status = writeMesh(mesh, path);
        REQUIRE_FALSE(status);
        CHECK_THAT(status.errorText(), Catch::Contains("mesh.ply"));
        CHECK(folderEntries(folder.path()) == 0);
    }
    SECTION("rename onto a non-empty folder fails") {
        const fs::path target = folder / "mesh.obj";
        fs::create_directory(target);
        writeFileBytes(target / "keep.txt", "precious");
        const auto status = writeMesh(mesh, target);
        REQUIRE_FALSE(status);
        CHECK_THAT(status.errorText(), Catch::Contains("mesh.obj"));
        CHECK(readFileBytes(target / "keep.txt") == "precious");
        CHECK(folderEntries(folder.path()) == 1);
    }
    SECTION("invalid mesh") {
        const fs::path target = folder / "mesh.stl";
        writeFileBytes(target, "old contents");
        TriangleMesh bad = mesh;
        bad.triangles.push_back({0, 1, 7});
        const auto status = writeMesh(bad, target);
        REQUIRE_FALSE(status);
        CHECK_THAT(status.errorText(), Catch::Contains("mesh.stl") && Catch::Contains("out of range"));
        CHECK(readFileBytes(target) == "old contents");
        CHECK(folderEntries(folder.path()) == 1);
    }
    SECTION("unknown extension") {
        const auto status = writeMesh(mesh, folder / "mesh.xyz");
        REQUIRE_FALSE(status);
        CHECK_THAT(status.errorText(), Catch::Contains("mesh.xyz"));
    }
}

TEST_CASE("writeMesh: overwriting replaces the old file atomically", "[libgeom][io]") {
    TempFolder folder;
    const fs::path path = folder / "m.ply";
    writeFileBytes(path, "old");
    REQUIRE(writeMesh(octahedron(), path));
    const auto read = readMesh(path);
    REQUIRE(read);
    CHECK(read->triangles.size() == 8);
    CHECK(folderEntries(folder.path()) == 1);
}

TEST_CASE("readMesh: empty, truncated and garbage files fail with the file name", "[libgeom][io]") {
    TempFolder folder;
    const TriangleMesh mesh = uvSphere(5, 6, 8);
    std::map<std::string, std::string> valid;
    for (const char* name : {"good.ply", "good.stl", "good.obj"}) {
        REQUIRE(writeMesh(mesh, folder / name));
        valid[name] = readFileBytes(folder / name);
    }

    std::vector<std::pair<std::string, std::string>> cases = {
        {"empty.ply", ""},
        {"empty.stl", ""},
        {"empty.obj", ""},
        {"short.stl", std::string(40, 'x')},
        {"garbage.ply", "this is not a mesh\n\x01\x02\x03"},
        {"garbage.stl", std::string(200, '\x7f')},
        {"garbage.obj", "v 1 2 3\nv 1 2\nf 1 2 3\n"},
        {"badindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"},
        {"zeroindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"},
        {"headeronly.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"},
        {"hugecount.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                          "property float y\nproperty float z\nend_header\n" + std::string(64, '\0')},
        {"hugecount.stl", std::string(80, ' ') + std::string("\xff\xff\xff\x7f", 4) + std::string(100, '\0')},
        {"unknown.xyz", "1 2 3\n"},
    };
    // Truncations of valid files at a few points (keep the header, cut the body).
    for (const auto& [name, bytes] : valid)
        for (double fraction : {0.3, 0.9, 0.999}) {
            const auto cut = static_cast<std::size_t>(static_cast<double>(bytes.size()) * fraction);
            if (name == "good.obj") continue;  // a cut OBJ is usually still a valid (smaller) OBJ
            cases.emplace_back("cut" + std::to_string(static_cast<int>(fraction * 1000)) + "-" + name, bytes.substr(0, cut));
        }
    // A PLY face that points past the vertices.
    {
        std::string bytes = valid["good.ply"];
        const auto body = bytes.find("end_header\n") + 11;
        const std::int32_t bad = 1000;
        std::memcpy(bytes.data() + body + 12 * 2 * mesh.positions.size() + 1, &bad, 4);
        cases.emplace_back("badindex.ply", bytes);
    }

    for (const auto& [name, bytes] : cases) {
        CAPTURE(name);
        const fs::path path = folder / name;
        writeFileBytes(path, bytes);
        const auto result = readMesh(path);
        CHECK_FALSE(result);
        CHECK_THAT(result.errorText(), Catch::Contains(name));
    }

    const auto missing = readMesh(folder / "nothere.ply");
    REQUIRE_FALSE(missing);
    CHECK_THAT(missing.errorText(), Catch::Contains("nothere.ply"));
}

TEST_CASE("readMesh: OBJ with texture coordinates, negative indices and polygons", "[libgeom][io]") {
    TempFolder folder;
    const fs::path path = folder / "quad.obj";
    writeFileBytes(path,
               "# a unit square as one quad, then a triangle by relative indices\n"
               "o square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1.0\n"
               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
               "usemtl skin\ns off\n"
               "f 1/1/1 2/2/1 3/3/1 4/4/1\r\n"
               "v 2 0 0\n"
               "f -4/1 -1/2 -3/3\n");
    const auto read = readMesh(path);
    REQUIRE(read);
    REQUIRE(read->positions.size() == 5);
    REQUIRE(read->triangles.size() == 3);
    CHECK(read->triangles[0] == std::array<std::uint32_t, 3>{0, 1, 2});
    CHECK(read->triangles[1] == std::array<std::uint32_t, 3>{0, 2, 3});
    CHECK(read->triangles[2] == std::array<std::uint32_t, 3>{1, 4, 2});
    CHECK_FALSE(read->hasNormals());  // the last face has no normals
    CHECK(read->positions[3] == std::array<float, 3>{0, 1, 0});
}

TEST_CASE("readMesh: ASCII PLY with extra vertex properties and a quad", "[libgeom][io]") {
    TempFolder folder;
    const fs::path path = folder / "ascii.ply";
    writeFileBytes(path,
               "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nelement vertex 4\r\n"
               "property double x\r\nproperty double y\r\nproperty double z\r\nproperty uchar red\r\n"
               "property float confidence\r\nelement face 1\r\nproperty list uchar uint vertex_index\r\n"
               "property uchar flags\r\nend_header\r\n"
               "0 0 0 255 0.5\r\n1 0 0 0 1\r\n1 1 0 7 1\r\n0 1 0 9 1\r\n4 0 1 2 3 0\r\n");
    const auto read = readMesh(path);
    REQUIRE(read);
    CHECK(read->positions.size() == 4);
    CHECK(read->triangles.size() == 2);
    CHECK(surfaceAreaMm2(*read) == Approx(1.0));
}

TEST_CASE("readMesh: ASCII STL is read and welded", "[libgeom][io]") {
    TempFolder folder;
    const fs::path path = folder / "two.stl";
    writeFileBytes(path,
               "solid two\n"
               " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n  endloop\n endfacet\n"
               " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n endfacet\n"
               "endsolid two\n");
    const auto read = readMesh(path);
    REQUIRE(read);
    CHECK(read->positions.size() == 4);
    CHECK(read->triangles.size() == 2);
    CHECK(analyseTopology(*read).boundaryEdges == 4);
}

TEST_CASE("writeMesh/readMesh: a million-triangle sphere round trips through every format", "[libgeom][io][.slow]") {
    TempFolder folder;
    const TriangleMesh mesh = uvSphere(50, 500, 1000);
    INFO("triangles: " << mesh.triangles.size());
    for (const char* name : {"big.ply", "big.stl", "big.obj"}) {
        CAPTURE(name);
        REQUIRE(writeMesh(mesh, folder / name));
        const auto read = readMesh(folder / name);
        REQUIRE(read);
        CHECK(read->triangles.size() == mesh.triangles.size());
        CHECK(read->positions.size() == mesh.positions.size());
    }
}

TEST_CASE("readMesh: randomly corrupted files never crash and fail or read in range", "[libgeom][io]") {
    TempFolder folder;
    const TriangleMesh mesh = uvSphere(5, 5, 7);
    std::mt19937 random(12345);
    for (const char* name : {"m.ply", "m.stl", "m.obj"}) {
        REQUIRE(writeMesh(mesh, folder / name));
        const std::string good = readFileBytes(folder / name);
        for (int trial = 0; trial < 200; ++trial) {
            std::string bytes = good;
            const int edits = 1 + static_cast<int>(random() % 8);
            for (int e = 0; e < edits; ++e) {
                const std::size_t at = random() % bytes.size();
                switch (random() % 3) {
                    case 0: bytes[at] = static_cast<char>(random()); break;
                    case 1: bytes.erase(at, 1 + random() % 16); break;
                    default: bytes.insert(at, std::string(1 + random() % 4, static_cast<char>(random()))); break;
                }
                if (bytes.empty()) bytes.push_back('x');
            }
            std::string badName = "bad-";
            badName += name;
            const fs::path path = folder / badName;
            writeFileBytes(path, bytes);
            const auto result = readMesh(path);
            if (!result) {
                CHECK_THAT(result.errorText(), Catch::Contains("bad-"));
                continue;
            }
            bool inRange = true;
            for (const auto& t : result->triangles)
                for (auto v : t) inRange = inRange && v < result->positions.size();
            CHECK(inRange);
        }
    }
}

TEST_CASE("writeMesh/readMesh: OBJ keeps the corner normals of a creased mesh exactly", "[libgeom][io]") {
    TempFolder folder;
    const TriangleMesh mesh = isolab::geom::cylinder({.radius = 2.5, .height = 4, .segments = 20});
    REQUIRE(mesh.hasCornerNormals());
    const fs::path path = folder / "cylinder.obj";
    REQUIRE(writeMesh(mesh, path));
    const auto read = readMesh(path);
    REQUIRE(read);
    CHECK(read.diagnostics().empty());
    CHECK(read->positions == mesh.positions);
    CHECK(read->triangles == mesh.triangles);
    CHECK(read->cornerNormals == mesh.cornerNormals);
    // The vertex normals are the normalised sums of the distinct corner normals: what the
    // tessellation stored.
    REQUIRE(read->normals.size() == mesh.normals.size());
    for (std::size_t v = 0; v < mesh.normals.size(); ++v)
        for (int k = 0; k < 3; ++k) CHECK(read->normals[v][static_cast<std::size_t>(k)] == Approx(mesh.normals[v][static_cast<std::size_t>(k)]).margin(1e-6));
    // PLY has no corner normals: vertex normals only, still the same surface.
    REQUIRE(writeMesh(mesh, folder / "cylinder.ply"));
    const auto ply = readMesh(folder / "cylinder.ply");
    REQUIRE(ply);
    CHECK_FALSE(ply->hasCornerNormals());
    CHECK(ply->normals == mesh.normals);
}
