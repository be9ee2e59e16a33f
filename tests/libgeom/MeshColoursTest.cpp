// Vertex colours (TriangleMesh::colours, linear RGB) through libgeom: the sRGB transfer function,
// PLY files (8-bit sRGB by default, linear floats on request) read back by us and by a peer
// (OpenMesh's own PLY reader and writer), and the operations that copy, drop or reorder vertices.
#include <catch2/catch.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <cmath>
#include <random>
#include <string>

#include "TestMeshes.h"
#include "isolab/geom/Mesh.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshPostProcess.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Srgb.h"

using namespace isolab::geom;
using namespace isolab::geom::test;
namespace fs = std::filesystem;

namespace {

/// A colour that is a function of the position alone, so a vertex that survives an operation can
/// be checked wherever it went: linear RGB in [0, 1] over a sphere of radius @p r about the origin.
std::array<float, 3> colourAt(const std::array<float, 3>& p, float r) {
    std::array<float, 3> c{};
    for (std::size_t i = 0; i < 3; ++i) c[i] = std::clamp(0.5f + 0.5f * p[i] / r, 0.0f, 1.0f);
    return c;
}

TriangleMesh colouredSphere(float r = 10) {
    TriangleMesh mesh = uvSphere(r, 16, 32);
    for (const auto& p : mesh.positions) mesh.colours.push_back(colourAt(p, r));
    return mesh;
}

/// Random linear colours, with the ends of the range and values near the sRGB knee among them.
std::vector<std::array<float, 3>> randomColours(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<std::array<float, 3>> out(n);
    for (auto& c : out) c = {unit(rng), unit(rng), unit(rng)};
    if (n >= 3) {
        out[0] = {0.0f, 1.0f, 0.5f};
        out[1] = {0.0031308f, 0.0031307f, 0.04045f};
        out[2] = {1e-6f, 0.999999f, 0.2158605f};
    }
    return out;
}

/// Half an 8-bit step of sRGB, plus float rounding: how far a quantised colour may be from its source.
constexpr double kHalfCode = 0.5 / 255 + 1e-6;

/// The peer's mesh: float RGBA colours, which OpenMesh reads from and writes to uchar (code / 255,
/// rounded back) and float PLY properties alike. (Its writer cannot cast Vec3f colours, and GCC
/// warns in its property code for Vec3uc ones.)
struct PeerTraits : OpenMesh::DefaultTraits {
    using Color = OpenMesh::Vec4f;
};
using PeerMesh = OpenMesh::TriMesh_ArrayKernelT<PeerTraits>;

int peerByte(float c) { return static_cast<int>(std::lround(c * 255)); }

void quietOpenMesh() {
    omerr().disable();
    omlog().disable();
    omout().disable();
}

std::string allText(const std::vector<isolab::Diagnostic>& diagnostics) {
    std::string s;
    for (const auto& d : diagnostics) s += d.text() + "\n";
    return s;
}

}  // namespace

TEST_CASE("srgb: the IEC 61966-2-1 curve, and every 8-bit code value survives decode and encode", "[libgeom][colour]") {
    CHECK(srgbFromLinear(0) == 0);
    CHECK(srgbFromLinear(1) == Approx(1).margin(1e-12));
    CHECK(srgbFromLinear(0.5) == Approx(0.735356983).margin(1e-8));
    CHECK(srgbFromLinear(0.0031308) == Approx(0.0031308 * 12.92).margin(1e-9));  // the linear segment
    CHECK(linearFromSrgb(0.5) == Approx(0.214041140).margin(1e-8));
    CHECK(linearFromSrgb(0.04045) == Approx(0.04045 / 12.92).margin(1e-9));
    CHECK(srgbByteFromLinear(0.5) == 188);  // 187.52
    CHECK(srgbByteFromLinear(-1) == 0);
    CHECK(srgbByteFromLinear(2) == 255);
    CHECK(srgbByteFromLinear(std::nan("")) == 0);
    for (int b = 0; b < 256; ++b) {
        CAPTURE(b);
        CHECK(srgbByteFromLinear(linearFromSrgbByte(static_cast<std::uint8_t>(b))) == b);
        CHECK(srgbFromLinear(linearFromSrgb(b / 255.0)) == Approx(b / 255.0).margin(1e-12));
    }
}

TEST_CASE("writeMesh: PLY vertex colours are uchar red, green, blue after the normals, 8-bit sRGB", "[libgeom][io][colour]") {
    TempFolder folder;
    TriangleMesh mesh = tetrahedron();
    const bool withNormals = GENERATE(false, true);
    CAPTURE(withNormals);
    if (withNormals)
        for (const auto& p : mesh.positions) mesh.normals.push_back(p);
    mesh.colours = {{0, 0, 0}, {1, 0, 0}, {0.5f, 0.5f, 0.5f}, {0.2158605f, 1, 0.0031308f}};
    const fs::path path = folder / "t.ply";
    REQUIRE(writeMesh(mesh, path));
    const std::string bytes = readFileBytes(path);
    const std::string properties = std::string("property float z\n") +
                                   (withNormals ? "property float nx\nproperty float ny\nproperty float nz\n" : "") +
                                   "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 4\n";
    CHECK_THAT(bytes, Catch::Contains(properties));
    const auto headerEnd = bytes.find("end_header\n") + 11;
    const std::size_t vertexBytes = 12 + (withNormals ? 12 : 0) + 3;
    REQUIRE(bytes.size() == headerEnd + 4 * vertexBytes + 4 * 13);
    const auto rgb = [&](std::size_t v) {
        const std::size_t at = headerEnd + v * vertexBytes + vertexBytes - 3;
        return std::array<int, 3>{static_cast<unsigned char>(bytes[at]), static_cast<unsigned char>(bytes[at + 1]),
                                  static_cast<unsigned char>(bytes[at + 2])};
    };
    CHECK(rgb(0) == std::array<int, 3>{0, 0, 0});
    CHECK(rgb(1) == std::array<int, 3>{255, 0, 0});
    CHECK(rgb(2) == std::array<int, 3>{188, 188, 188});
    CHECK(rgb(3) == std::array<int, 3>{128, 255, 10});  // 0.2158605 is code 128; 0.0031308 is 10.3

    // Without colours the file is as before (no colour properties).
    mesh.colours.clear();
    REQUIRE(writeMesh(mesh, path));
    CHECK_THAT(readFileBytes(path), !Catch::Contains("red"));
}

TEST_CASE("writeMesh/readMesh: PLY colours round trip within 8-bit sRGB quantisation, floats exactly", "[libgeom][io][colour]") {
    TempFolder folder;
    TriangleMesh mesh = uvSphere(5, 12, 24);
    mesh.colours = randomColours(mesh.vertexCount(), 7);
    const fs::path path = folder / "c.ply";

    REQUIRE(writeMesh(mesh, path));
    const auto read = readMesh(path);
    REQUIRE(read);
    CHECK(read.diagnostics().empty());
    CHECK(read->positions == mesh.positions);
    CHECK(read->normals == mesh.normals);
    REQUIRE(read->hasColours());
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
        for (std::size_t i = 0; i < 3; ++i) {
            CAPTURE(v, i, mesh.colours[v][i], read->colours[v][i]);
            // Quantised in sRGB, decoded exactly: the code value's own linear value, within half a code.
            CHECK(read->colours[v][i] == linearFromSrgbByte(srgbByteFromLinear(mesh.colours[v][i])));
            CHECK(std::abs(srgbFromLinear(read->colours[v][i]) - srgbFromLinear(mesh.colours[v][i])) <= kHalfCode);
        }
    // A second trip changes nothing: the decoded values are fixed points.
    REQUIRE(writeMesh(*read, path));
    CHECK(readMesh(path)->colours == read->colours);

    REQUIRE(writeMesh(mesh, path, MeshFormat::Ply, {.plyColours = PlyColours::LinearFloat}));
    CHECK_THAT(readFileBytes(path), Catch::Contains("property float red\nproperty float green\nproperty float blue\n"));
    const auto exact = readMesh(path);
    REQUIRE(exact);
    CHECK(exact.diagnostics().empty());
    CHECK(exact->colours == mesh.colours);
    CHECK(exact->positions == mesh.positions);
}

TEST_CASE("writeMesh: STL, OBJ and OFF are written without the colours", "[libgeom][io][colour]") {
    TempFolder folder;
    const TriangleMesh mesh = colouredSphere();
    for (const char* name : {"c.stl", "c.obj", "c.off"}) {
        CAPTURE(name);
        REQUIRE(writeMesh(mesh, folder / name));
        const auto read = readMesh(folder / name);
        REQUIRE(read);
        CHECK(read->colours.empty());
        CHECK(read.diagnostics().empty());  // nothing in the file that the reader would drop
    }
}

TEST_CASE("readMesh: a peer (OpenMesh) reads our PLY colours as the sRGB bytes", "[libgeom][io][colour]") {
    quietOpenMesh();
    TempFolder folder;
    TriangleMesh mesh = uvSphere(5, 10, 20);
    mesh.colours = randomColours(mesh.vertexCount(), 11);
    const fs::path path = folder / "ours.ply";
    REQUIRE(writeMesh(mesh, path));

    PeerMesh peer;
    peer.request_vertex_colors();
    OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexColor;
    REQUIRE(OpenMesh::IO::read_mesh(peer, path.string(), options));
    REQUIRE(options.vertex_has_color());
    REQUIRE(peer.n_vertices() == mesh.vertexCount());
    CHECK(peer.n_faces() == mesh.triangleCount());
    for (const auto v : peer.vertices()) {
        const auto i = static_cast<std::size_t>(v.idx());
        const auto expected = srgbBytesFromLinear(mesh.colours[i]);
        const auto c = peer.color(v);
        CAPTURE(i);
        CHECK(std::array<int, 3>{peerByte(c[0]), peerByte(c[1]), peerByte(c[2])} == std::array<int, 3>{expected[0], expected[1], expected[2]});
        CHECK(peer.point(v)[0] == mesh.positions[i][0]);
    }

    // And with float colours: the peer reads the linear values as they are (no sRGB decoding),
    // through 8 bits of its own (truncated: within one code of them).
    REQUIRE(writeMesh(mesh, path, MeshFormat::Ply, {.plyColours = PlyColours::LinearFloat}));
    PeerMesh floats;
    floats.request_vertex_colors();
    OpenMesh::IO::Options floatOptions = OpenMesh::IO::Options::VertexColor;
    floatOptions += OpenMesh::IO::Options::ColorFloat;
    REQUIRE(OpenMesh::IO::read_mesh(floats, path.string(), floatOptions));
    REQUIRE(floats.n_vertices() == mesh.vertexCount());
    for (const auto v : floats.vertices()) {
        const auto c = floats.color(v);
        const auto& e = mesh.colours[static_cast<std::size_t>(v.idx())];
        for (std::size_t i = 0; i < 3; ++i) CHECK(c[static_cast<int>(i)] == Approx(e[i]).margin(2 * kHalfCode));
    }
}

TEST_CASE("readMesh: PLY colours a peer (OpenMesh) writes, ASCII and binary, uchar and float", "[libgeom][io][colour]") {
    quietOpenMesh();
    TempFolder folder;
    const bool binary = GENERATE(false, true);
    CAPTURE(binary);
    const TriangleMesh sphere = uvSphere(4, 8, 16);
    const auto colours = randomColours(sphere.vertexCount(), 23);
    const auto build = [&](PeerMesh& peer) {
        peer.request_vertex_colors();
        for (const auto& p : sphere.positions) peer.add_vertex({p[0], p[1], p[2]});
        for (const auto& t : sphere.triangles)
            peer.add_face(OpenMesh::VertexHandle(static_cast<int>(t[0])), OpenMesh::VertexHandle(static_cast<int>(t[1])),
                          OpenMesh::VertexHandle(static_cast<int>(t[2])));
    };
    OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexColor;
    if (binary) options += OpenMesh::IO::Options::Binary;

    SECTION("uchar: sRGB code values, decoded") {
        PeerMesh peer;
        build(peer);
        std::vector<std::array<std::uint8_t, 3>> bytes;
        for (const auto v : peer.vertices()) {
            bytes.push_back(srgbBytesFromLinear(colours[static_cast<std::size_t>(v.idx())]));
            peer.set_color(v, {bytes.back()[0] / 255.0f, bytes.back()[1] / 255.0f, bytes.back()[2] / 255.0f, 1});
        }
        const fs::path path = folder / "peer.ply";
        REQUIRE(OpenMesh::IO::write_mesh(peer, path.string(), options));
        CHECK_THAT(readFileBytes(path), Catch::Contains("property uchar red"));
        const auto read = readMesh(path);
        INFO(allText(read.diagnostics()));
        REQUIRE(read);
        REQUIRE(read->hasColours());
        REQUIRE(read->vertexCount() == bytes.size());
        for (std::size_t v = 0; v < bytes.size(); ++v)
            for (std::size_t i = 0; i < 3; ++i) CHECK(read->colours[v][i] == linearFromSrgbByte(bytes[v][i]));
    }
    SECTION("float: linear values, as they are") {
        PeerMesh peer;
        build(peer);
        for (const auto v : peer.vertices()) {
            const auto& c = colours[static_cast<std::size_t>(v.idx())];
            peer.set_color(v, {c[0], c[1], c[2], 1});
        }
        const fs::path path = folder / "peer-float.ply";
        OpenMesh::IO::Options floatOptions = options;
        floatOptions += OpenMesh::IO::Options::ColorFloat;
        REQUIRE(OpenMesh::IO::write_mesh(peer, path.string(), floatOptions));
        CHECK_THAT(readFileBytes(path), Catch::Contains("property float red"));
        const auto read = readMesh(path);
        INFO(allText(read.diagnostics()));
        REQUIRE(read);
        REQUIRE(read->hasColours());
        if (binary) CHECK(read->colours == colours);
        else
            for (std::size_t v = 0; v < colours.size(); ++v)
                for (std::size_t i = 0; i < 3; ++i) CHECK(read->colours[v][i] == Approx(colours[v][i]).margin(1e-6));
    }
}

TEST_CASE("readMesh: PLY colour properties of every kind are kept, clamped or refused with a warning", "[libgeom][io][colour]") {
    TempFolder folder;
    const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const auto read = [&](const std::string& vertexHeader, const std::string& data) {
        writeFileBytes(folder / "c.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n" +
                                             vertexHeader + faces + data + "3 0 1 2\n");
        return readMesh(folder / "c.ply");
    };
    SECTION("uchar with alpha: the colour decoded, the alpha not kept") {
        const auto r = read("property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n",
                            "0 0 0 255 0 128 255\n1 0 0 0 255 0 7\n0 1 0 188 188 188 9\n");
        REQUIRE(r);
        REQUIRE(r->hasColours());
        CHECK(r->colours[0] == std::array<float, 3>{1, 0, linearFromSrgbByte(128)});
        CHECK(r->colours[2][1] == linearFromSrgbByte(188));
        CHECK_THAT(allText(r.diagnostics()), Catch::Contains("not kept: alpha"));
    }
    SECTION("diffuse_red/green/blue (the old Stanford names) and ushort codes") {
        const auto r = read("property ushort diffuse_red\nproperty ushort diffuse_green\nproperty ushort diffuse_blue\n",
                            "0 0 0 65535 0 32768\n1 0 0 0 0 0\n0 1 0 1 2 3\n");
        REQUIRE(r);
        REQUIRE(r->hasColours());
        CHECK(r->colours[0][0] == 1);
        CHECK(r->colours[0][2] == Approx(linearFromSrgb(32768.0 / 65535)).epsilon(1e-6));
        CHECK(r.diagnostics().empty());
    }
    SECTION("floats outside [0, 1] are clamped and counted") {
        const auto r = read("property float red\nproperty float green\nproperty float blue\n", "0 0 0 1.5 -0.25 0.5\n1 0 0 nan 0 1\n0 1 0 0 0 0\n");
        REQUIRE(r);
        REQUIRE(r->hasColours());
        CHECK(r->colours[0] == std::array<float, 3>{1, 0, 0.5f});
        CHECK_THAT(allText(r.diagnostics()), Catch::Contains("3 components outside [0, 1]"));
    }
    SECTION("signed or 32-bit integers, or a missing channel: not kept, said so") {
        const auto r = read("property int red\nproperty int green\nproperty int blue\n", "0 0 0 1 2 3\n1 0 0 1 2 3\n0 1 0 1 2 3\n");
        REQUIRE(r);
        CHECK(r->colours.empty());
        CHECK_THAT(allText(r.diagnostics()), Catch::Contains("red (a signed or 32-bit integer colour)"));
        const auto two = read("property uchar red\nproperty uchar green\n", "0 0 0 1 2\n1 0 0 1 2\n0 1 0 1 2\n");
        REQUIRE(two);
        CHECK(two->colours.empty());
        CHECK_THAT(allText(two.diagnostics()), Catch::Contains("not kept: red, green"));
    }
}

TEST_CASE("readPolygonMesh: says that the colours of a coloured PLY are not kept", "[libgeom][io][colour]") {
    TempFolder folder;
    REQUIRE(writeMesh(colouredSphere(), folder / "c.ply"));
    const auto polygons = readPolygonMesh(folder / "c.ply");
    REQUIRE(polygons);
    CHECK_THAT(allText(polygons.diagnostics()), Catch::Contains("vertex colours not kept"));
}

TEST_CASE("vertex colours: the half-edge core, smoothing, decimation, components and transforms keep them with their vertices", "[libgeom][colour]") {
    const float r = 10;
    const TriangleMesh sphere = colouredSphere(r);

    const Mesh core = toOpenMesh(sphere);
    CHECK(hasVertexColours(core));
    const TriangleMesh back = fromOpenMesh(core);
    CHECK(back.colours == sphere.colours);
    CHECK_FALSE(hasVertexColours(toOpenMesh(uvSphere(r, 6, 8))));
    CHECK(fromOpenMesh(toOpenMesh(uvSphere(r, 6, 8))).colours.empty());  // a mesh never coloured gets none

    const auto decimated = decimateQuadric(sphere, {.targetFraction = 0.3});
    REQUIRE(decimated);
    REQUIRE(decimated->hasColours());
    CHECK(decimated->vertexCount() < sphere.vertexCount());
    for (std::size_t v = 0; v < decimated->vertexCount(); ++v) CHECK(decimated->colours[v] == colourAt(decimated->positions[v], r));

    const auto smoothed = smoothTaubin(sphere);
    REQUIRE(smoothed);
    CHECK(smoothed->colours == sphere.colours);

    TriangleMesh two = sphere;  // and a small second component, dropped with its colours
    const TriangleMesh small = colouredSphere(1);
    const auto offset = static_cast<std::uint32_t>(two.vertexCount());
    for (std::size_t v = 0; v < small.vertexCount(); ++v) {
        two.positions.push_back({small.positions[v][0] + 50, small.positions[v][1], small.positions[v][2]});
        two.normals.push_back(small.normals[v]);
        two.colours.push_back({0, 1, 0});
    }
    for (auto t : small.triangles) two.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    const TriangleMesh largest = largestComponent(two);
    CHECK(largest.colours == sphere.colours);

    TriangleMesh moved = sphere;
    transformMesh(moved, Transform::scale(-1, 2, 3));
    CHECK(moved.colours == sphere.colours);
}
