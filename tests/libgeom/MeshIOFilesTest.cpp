// Mesh files from other programs: hand-written files for each defect of "Real-world files" part 8,
// and every PLY/STL/OBJ/OFF model Debian's assimp-testmodels ships, read by readMesh and by a peer
// (OpenMesh's own IO). A file either loads with the faces the peer (or the count written here)
// says it holds, or is refused with a message naming it; what is skipped is said in a warning.
#include <catch2/catch.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>

#include "RunProcess.h"
#include "TestMeshes.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"

using namespace isolab;
using namespace isolab::geom;
using namespace isolab::geom::test;
namespace fs = std::filesystem;

namespace {

/// All diagnostics' texts, one per line, for CHECK_THAT on warnings.
std::string allText(const Result<TriangleMesh>& r) {
    std::string s;
    for (const auto& d : r.diagnostics()) s += d.text() + "\n";
    return s;
}

std::size_t warningCount(const Result<TriangleMesh>& r) {
    std::size_t n = 0;
    for (const auto& d : r.diagnostics()) n += d.severity == Severity::Warning;
    return n;
}

/// @p text (ASCII) as UTF-16 with a byte-order mark.
std::string utf16(const std::string& text, bool little) {
    std::string out = little ? "\xFF\xFE" : "\xFE\xFF";
    for (char c : text) {
        out.push_back(little ? c : '\0');
        out.push_back(little ? '\0' : c);
    }
    return out;
}

const std::string kBoxObj =
    "# a unit cube as six quads\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

Result<TriangleMesh> readText(const TempFolder& folder, const std::string& name, const std::string& bytes) {
    writeFileBytes(folder / name, bytes);
    return readMesh(folder / name);
}

/// The peer: OpenMesh's reader; its faces counted as triangles (n - 2 per n-gon). nullopt when it
/// fails or throws (it throws std::bad_alloc on a huge vertex count).
std::optional<std::size_t> peerTriangles(const fs::path& path) {
    omerr().disable();
    omlog().disable();
    omout().disable();
    OpenMesh::PolyMesh_ArrayKernelT<> mesh;
    try {
        if (!OpenMesh::IO::read_mesh(mesh, path.string())) return std::nullopt;
    } catch (const std::exception&) {
        return std::nullopt;
    }
    std::size_t n = 0;
    for (auto f : mesh.faces()) n += mesh.valence(f) - 2;
    return n;
}

}  // namespace

TEST_CASE("readMesh: an ASCII STL with two solids reads both and says so", "[libgeom][io][files]") {
    TempFolder folder;
    const std::string facet1 = " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n  endloop\n endfacet\n";
    const std::string facet2 = " facet normal 0 0 1\n  outer loop\n   vertex 3 3 0\n   vertex 2 3 0\n   vertex 0 2 0\n  endloop\n endfacet\n";
    const auto two = readText(folder, "two.stl", "solid part one\n" + facet1 + "endsolid part one\nsolid second\n" + facet2 + "endsolid\n");
    REQUIRE(two);
    CHECK(two->triangleCount() == 2);
    CHECK(two->vertexCount() == 6);
    CHECK_THAT(allText(two), Catch::Contains("2 solids") && Catch::Contains("'part one'") && Catch::Contains("'second'"));

    const auto withEmpty = readText(folder, "empty-second.stl", "solid a\n" + facet1 + "endsolid a\nsolid empty\nendsolid empty\n");
    REQUIRE(withEmpty);
    CHECK(withEmpty->triangleCount() == 1);
    CHECK_THAT(allText(withEmpty), Catch::Contains("2 solids"));

    const auto one = readText(folder, "one.stl", "solid a\n" + facet1 + "endsolid a\n");
    REQUIRE(one);
    CHECK(one.diagnostics().empty());  // one solid: nothing to say

    const auto trailing = readText(folder, "trailing.stl", "solid a\n" + facet1 + "endsolid a\ngarbage here\n");
    REQUIRE(trailing);
    CHECK_THAT(allText(trailing), Catch::Contains("after the last endsolid") || Catch::Contains("follows the last endsolid"));

    const auto unclosed = readText(folder, "unclosed.stl", "solid a\n" + facet1 + "solid b\n" + facet2 + "endsolid b\n");
    REQUIRE_FALSE(unclosed);
    CHECK_THAT(unclosed.errorText(), Catch::Contains("unclosed.stl") && Catch::Contains("missing endsolid"));
}

TEST_CASE("readMesh: OBJ text with a byte-order mark is decoded, UTF-16 without one is refused", "[libgeom][io][files]") {
    TempFolder folder;
    const auto plain = readText(folder, "box.obj", kBoxObj);
    REQUIRE(plain);
    REQUIRE(plain->triangleCount() == 12);
    CHECK(plain->vertexCount() == 8);

    for (const bool little : {true, false}) {
        CAPTURE(little);
        const auto decoded = readText(folder, "box16.obj", utf16(kBoxObj, little));
        REQUIRE(decoded);
        CHECK(decoded->triangles == plain->triangles);
        CHECK(decoded->positions == plain->positions);
        CHECK_THAT(allText(decoded), Catch::Contains(little ? "UTF-16 LE" : "UTF-16 BE") && Catch::Contains("box16.obj"));
    }
    const auto utf8 = readText(folder, "bom8.obj", "\xEF\xBB\xBF" + kBoxObj);
    REQUIRE(utf8);
    CHECK(utf8->triangles == plain->triangles);

    // UTF-16 without a mark, UTF-32, a cut UTF-16 file: refused with a reason, never an empty mesh.
    std::string noMark = utf16(kBoxObj, true).substr(2);
    const auto bare = readText(folder, "bare16.obj", noMark);
    REQUIRE_FALSE(bare);
    CHECK_THAT(bare.errorText(), Catch::Contains("bare16.obj") && Catch::Contains("NUL") && Catch::Contains("UTF-16"));
    const auto utf32 = readText(folder, "box32.obj", std::string("\xFF\xFE\0\0", 4) + std::string("v\0\0\0", 4));
    REQUIRE_FALSE(utf32);
    CHECK_THAT(utf32.errorText(), Catch::Contains("UTF-32"));
    const auto odd = readText(folder, "odd16.obj", utf16(kBoxObj, true) + "x");
    REQUIRE_FALSE(odd);
    CHECK_THAT(odd.errorText(), Catch::Contains("odd number of bytes"));
    // PLY and OFF text with a mark too.
    const auto ply16 = readText(folder, "tri16.ply", utf16("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                                           "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", false));
    REQUIRE(ply16);
    CHECK(ply16->triangleCount() == 1);
    const auto off8 = readText(folder, "tri8.off", "\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    REQUIRE(off8);
    CHECK(off8->triangleCount() == 1);
}

TEST_CASE("readMesh: a PLY header line that is not PLY syntax (Blender 2.4) is skipped with a warning naming it", "[libgeom][io][files]") {
    TempFolder folder;
    const auto read = readText(folder, "blender.ply",
                               "ply\nformat ascii 1.0\nCreated by Blender3D 249 - www.blender.org, source file: 'cube.blend'\n"
                               "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                               "element face 1\nproperty list uchar uint vertex_indices\nend_header\n"
                               "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    REQUIRE(read);
    CHECK(read->triangleCount() == 2);
    CHECK(surfaceAreaMm2(*read) == Approx(1.0));
    CHECK_THAT(allText(read), Catch::Contains("blender.ply") && Catch::Contains("line 3") && Catch::Contains("Created by Blender3D 249"));
    CHECK_THAT(allText(read), Catch::Contains("triangulated 1 faces"));
}

TEST_CASE("readMesh: a file that yields no faces is refused, saying what it held", "[libgeom][io][files]") {
    TempFolder folder;
    const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"points.obj", vertices + "p 1 2 3\n"},
        {"lines.obj", vertices + "l 1 2 3\n"},
        {"cloud.obj", vertices},
        {"curve.obj", vertices + "cstype bezier\ndeg 3\ncurv 0 1 1 2 3 1\nend\n"},
        {"cloud.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 1 1\n"},
        {"noface.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n"},
        {"empty.stl", "solid nothing\nendsolid nothing\n"},
        {"zero.stl", std::string(80, 'x') + std::string(4, '\0')},
        {"nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"},
        {"edges.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"},
    };
    for (const auto& [name, bytes] : cases) {
        CAPTURE(name);
        const auto read = readText(folder, name, bytes);
        REQUIRE_FALSE(read);
        CHECK_THAT(read.errorText(), Catch::Contains(name) && Catch::Contains("no faces"));
    }
    // The warnings say what was there instead.
    const auto points = readText(folder, "points.obj", vertices + "p 1 2 3\np 1\n");
    CHECK_THAT(allText(points), Catch::Contains("skipped 2 point statements (p)"));
    const auto curve = readText(folder, "curve.obj", vertices + "cstype bezier\ndeg 3\ncurv 0 1 1 2 3 1\nend\n");
    CHECK_THAT(allText(curve), Catch::Contains("free-form"));
}

TEST_CASE("readMesh: what a triangle mesh cannot hold is skipped with a warning, never silently", "[libgeom][io][files]") {
    TempFolder folder;
    SECTION("OBJ") {
        const auto read = readText(folder, "mixed.obj",
                                   "mtllib a.mtl\nv 0 0 0 1 0 0\nv 1 0 0 1 0 0\nv 1 1 0 1 0 0\nv 0 1 0 1 0 0\nvt 0 0\n"
                                   "usemtl red\nf 1 2 3 4\nl 1 3\np 2\ncstype bspline\ncurv 0 1 1 2\nend\nfrobnicate 7\n"
                                   "f 1 2 \\\n 3\n");
        REQUIRE(read);
        CHECK(read->triangleCount() == 3);  // the quad (2) and the continued triangle
        const std::string text = allText(read);
        CHECK_THAT(text, Catch::Contains("1 line statements (l)") && Catch::Contains("1 point statements (p)"));
        CHECK_THAT(text, Catch::Contains("free-form") && Catch::Contains("cstype"));
        CHECK_THAT(text, Catch::Contains("unknown statements") && Catch::Contains("'frobnicate' at line 14"));
        CHECK_THAT(text, Catch::Contains("vertex colours not kept (4 vertices)"));
        CHECK_THAT(text, Catch::Contains("texture coordinates not kept (1 vt)"));
        CHECK_THAT(text, Catch::Contains("materials not kept"));
        CHECK_THAT(text, Catch::Contains("triangulated 1 faces with more than three corners into 2 triangles"));
    }
    SECTION("PLY") {
        const auto read = readText(folder, "extra.ply",
                                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                   "property uchar red\nproperty float nx\nelement face 2\nproperty list uchar int vertex_indices\n"
                                   "property uchar flags\nelement edge 1\nproperty int vertex1\nproperty int vertex2\n"
                                   "element material 0\nproperty float shine\nend_header\n"
                                   "0 0 0 9 1\n1 0 0 9 1\n0 1 0 9 1\n3 0 1 2 5\n2 0 1 5\n0 1\n42\n");
        REQUIRE(read);
        CHECK(read->triangleCount() == 1);
        CHECK_FALSE(read->hasNormals());  // nx alone is not a normal
        const std::string text = allText(read);
        CHECK_THAT(text, Catch::Contains("vertex properties not kept: red, nx"));
        CHECK_THAT(text, Catch::Contains("face properties not kept: flags"));
        CHECK_THAT(text, Catch::Contains("elements skipped: edge (1)"));
        CHECK_THAT(text, !Catch::Contains("material"));  // no items: nothing lost
        CHECK_THAT(text, Catch::Contains("skipped 1 faces with fewer than three distinct corners"));
        CHECK_THAT(text, Catch::Contains("'42'") && Catch::Contains("after the last PLY element"));
    }
    SECTION("binary STL with bytes after its triangles, or a zero count") {
        TriangleMesh mesh = tetrahedron();
        REQUIRE(writeMesh(mesh, folder / "t.stl"));
        std::string bytes = readFileBytes(folder / "t.stl");
        const auto extra = readText(folder, "extra.stl", bytes + "tail");
        REQUIRE(extra);
        CHECK(extra->triangleCount() == 4);
        CHECK_THAT(allText(extra), Catch::Contains("ignored 4 bytes"));
        bytes.replace(80, 4, std::string(4, '\0'));
        const auto zero = readText(folder, "zerocount.stl", bytes);
        REQUIRE(zero);
        CHECK(zero->triangleCount() == 4);
        CHECK_THAT(allText(zero), Catch::Contains("header says 0 triangles"));
    }
}

TEST_CASE("readMesh: a non-convex face is ear-clipped, keeping its area and orientation", "[libgeom][io][files]") {
    TempFolder folder;
    // A U of area 5 in z = 0, counter-clockwise, starting at a corner that does not see the whole
    // face: a fan from it would fold over the notch.
    const auto read = readText(folder, "u.obj",
                               "v 2 2 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 3 0 0\nv 3 2 0\nf 1 2 3 4 5 6 7 8\n");
    REQUIRE(read);
    REQUIRE(read->triangleCount() == 6);
    CHECK(surfaceAreaMm2(*read) == Approx(5.0));
    for (const auto& t : read->triangles) {
        const auto& a = read->positions[t[0]];
        const auto& b = read->positions[t[1]];
        const auto& c = read->positions[t[2]];
        CHECK((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0);
    }
    CHECK_THAT(allText(read), Catch::Contains("1 non-convex faces by ear clipping"));
    // The same face clockwise in a PLY (normal -z) and as OFF: the same area.
    const auto off = readText(folder, "u.off", "OFF\n8 1 0\n2 2 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n0 0 0\n3 0 0\n3 2 0\n8 7 6 5 4 3 2 1 0\n");
    REQUIRE(off);
    CHECK(surfaceAreaMm2(*off) == Approx(5.0));
    // A face that runs round the same four corners many times is reduced to one loop.
    std::string loop = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf";
    for (int i = 0; i < 50; ++i) loop += " 1 2 3 4";
    const auto looped = readText(folder, "loop.obj", loop + "\n");
    REQUIRE(looped);
    CHECK(looped->triangleCount() == 2);
    CHECK(surfaceAreaMm2(*looped) == Approx(1.0));
    CHECK_THAT(allText(looped), Catch::Contains("removed repeated corners from 1 faces"));
}

TEST_CASE("readMesh: OFF header variants", "[libgeom][io][files]") {
    TempFolder folder;
    const std::string body = "3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n";
    const auto noff = readText(folder, "n.off", "NOFF\n" + body);
    REQUIRE(noff);
    REQUIRE(noff->hasNormals());
    CHECK(noff->normals[1] == std::array<float, 3>{0, 0, 1});
    CHECK(noff.diagnostics().empty());
    const auto coff = readText(folder, "c.off", "COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n0 1 0 1 0 0 1\n3 0 1 2 0.5 0.5 0.5\n");
    REQUIRE(coff);
    CHECK_THAT(allText(coff), Catch::Contains("vertex colours not kept (COFF)") && Catch::Contains("face colours not kept (1 faces)"));
    const auto four = readText(folder, "h.off", "4OFF\n3 1 0\n0 0 0 2\n2 0 0 2\n0 2 0 2\n3 0 1 2\n");
    REQUIRE(four);
    CHECK(four->positions[1] == std::array<float, 3>{1, 0, 0});
    const auto bare = readText(folder, "bare.off", "3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");  // the keyword is optional
    REQUIRE(bare);
    CHECK(bare->triangleCount() == 1);
    const auto binary = readText(folder, "b.off", std::string("OFF BINARY\n") + std::string(12, '\0'));
    REQUIRE_FALSE(binary);
    CHECK_THAT(binary.errorText(), Catch::Contains("b.off") && Catch::Contains("binary OFF"));
    const auto fourD = readText(folder, "d.off", "nOFF\n4\n1 1 0\n0 0 0 0\n3 0 0 0\n");
    REQUIRE_FALSE(fourD);
    CHECK_THAT(fourD.errorText(), Catch::Contains("dimension 4"));
}

TEST_CASE("readMesh: Isolab's own files read back with no warnings", "[libgeom][io][files]") {
    TempFolder folder;
    const TriangleMesh mesh = uvSphere(3, 6, 9);
    for (const char* name : {"s.ply", "s.stl", "s.obj", "s.off"}) {
        CAPTURE(name);
        REQUIRE(writeMesh(mesh, folder / name));
        const auto read = readMesh(folder / name);
        REQUIRE(read);
        CHECK(read->triangleCount() == mesh.triangleCount());
        CHECK(warningCount(read) == 0);
    }
}

// Every model of our four formats in Debian's assimp-testmodels. The counts below were checked by
// hand against the files; where OpenMesh reads a different count, the reason is given.
TEST_CASE("readMesh: every assimp test model loads with the peer's face count or is refused with a reason", "[libgeom][io][files]") {
    const char* env = std::getenv("ISOLAB_ASSIMP_MODELS");
    const fs::path root = env ? fs::path(env) : fs::path("/usr/share/assimp/models");
    if (!fs::is_directory(root)) {
        WARN("assimp-testmodels not installed (no " << root.string() << "): skipped; scripts/setup installs it");
        return;
    }
    struct Expected {
        long triangles;          ///< -1: refused
        const char* reason;      ///< text the refusal must hold, or why the peer differs (nullptr: it agrees)
    };
    const std::map<std::string, Expected> expected = {
        {"STL/triangle_with_two_solids.stl", {2, nullptr}},
        {"STL/triangle_with_empty_solid.stl", {1, nullptr}},
        {"STL/Spider_ascii.stl", {1368, "1368 facets in the file; OpenMesh drops the 56 that repeat a vertex or make a complex edge"}},
        {"STL/Spider_binary.stl", {1368, "the same 1368 facets, binary"}},
        {"OBJ/box_UTF16BE.obj", {12, "UTF-16 BE: OpenMesh reads no faces"}},
        {"OBJ/concave_polygon.obj", {64, "one 66-corner keyhole face (a bridge visits two vertices twice): 64 triangles; OpenMesh merges the repeats"}},
        {"OBJ/space_in_material_name.obj", {64, "the same keyhole face"}},
        {"OBJ/box_longline.obj", {12, nullptr}},
        {"OBJ/point_cloud.obj", {-1, "no faces"}},
        {"OBJ/testpoints.obj", {-1, "no faces"}},
        {"OBJ/testline.obj", {-1, "no faces"}},
        {"OBJ/number_formats.obj", {-1, "bad coordinate '3.1+e2'"}},
        {"PLY/Wuson.ply", {3732, nullptr}},
        {"PLY/points.ply", {-1, "no faces"}},
        {"PLY/pond.0.ply", {-1, "truncated"}},
        {"PLY/issue623.ply", {-1, "not a whole number"}},
        {"OFF/invalid.off", {-1, "out of range"}},
        {"invalid/OutOfMemory.off", {-1, "exceed the file size"}},
        {"invalid/empty.off", {-1, "empty"}},
        {"invalid/empty.obj", {-1, "empty"}},
        {"invalid/empty.ply", {-1, "empty"}},
        {"invalid/malformed.obj", {-1, "bad index '0'"}},
        {"invalid/malformed2.obj", {10, nullptr}},
    };
    std::map<std::string, std::pair<int, int>> perFormat;  // extension: loaded, refused
    std::size_t files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        if (!entry.is_regular_file()) continue;
        std::string ext = entry.path().extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (ext != ".ply" && ext != ".stl" && ext != ".obj" && ext != ".off") continue;
        ++files;
        const std::string name = fs::relative(entry.path(), root).generic_string();
        CAPTURE(name);
        const auto ours = readMesh(entry.path());
        INFO(allText(ours));
        const auto peer = peerTriangles(entry.path());
        const auto it = expected.find(name);
        if (ours) {
            ++perFormat[ext].first;
            bool inRange = true;
            for (const auto& t : ours->triangles)
                for (auto v : t) inRange = inRange && v < ours->vertexCount();
            CHECK(inRange);
            if (it != expected.end()) {
                CHECK(static_cast<long>(ours->triangleCount()) == it->second.triangles);
                if (!it->second.reason) CHECK(peer == ours->triangleCount());
            } else {
                CHECK(peer == ours->triangleCount());
            }
        } else {
            ++perFormat[ext].second;
            CHECK_THAT(ours.errorText(), Catch::Contains(entry.path().filename().string()));
            if (it != expected.end()) {
                CHECK(it->second.triangles == -1);
                CHECK_THAT(ours.errorText(), Catch::Contains(it->second.reason));
            }
        }
    }
    CHECK(files >= 40);
    std::string summary;
    for (const auto& [ext, counts] : perFormat)
        summary += ext + ": " + std::to_string(counts.first) + " load, " + std::to_string(counts.second) + " refused; ";
    WARN("assimp-testmodels (" << files << " files): " << summary);
}

#ifdef ISOLAB_CLI
TEST_CASE("isolab-cli: the mesh verbs take .off in and out, and print the reader's warnings", "[libgeom][io][files][cli]") {
    if (!fs::exists(ISOLAB_CLI) || !fs::exists(ISOLAB_EXAMPLE_PLUGIN)) {
        WARN("isolab-cli or the example plugin not built (" ISOLAB_CLI "): skipped; build isolab-cli and isolab_plugin_example");
        return;
    }
    TempFolder folder;
    const fs::path input = folder / "cube.off";
    writeFileBytes(input, "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                          "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n");
    const fs::path output = folder / "big.off";
    const auto r = isolab::test::runProcess(ISOLAB_CLI, {"scale-mesh", input.string(), "-o", output.string(), "--factor", "2"},
                                    {{"HOME", (folder / "home").string()}, {"ISOLAB_PLUGIN_PATH", ""}});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("\"triangles\": 12"));
    CHECK_THAT(r.err, Catch::Contains("warning") && Catch::Contains("cube.off") && Catch::Contains("triangulated 6 faces"));
    const auto back = readMesh(output);
    REQUIRE(back);
    CHECK(enclosedVolumeMm3(*back) == Approx(8.0));
}
#endif
