// Scene file format versions 2 and 3 (SceneFile.h): meshes in sidecar PLY files beside the scene
// file, the workspace block, vertex colours inline and in mesh files, the version written, pruning
// old mesh files, failed saves that lose nothing, and every bad mesh file reference refused with the
// node's JSON path and the file.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "PluginTestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab;
using namespace isolab::plugin;
namespace fs = std::filesystem;

namespace {

using MeshPtr = std::shared_ptr<const geom::TriangleMesh>;

std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void writeBytes(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary);
    out << bytes;
}

/// Every regular file below @p dir, by relative path, with its bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = readBytes(e.path());
    return files;
}

/// The names of the files in a payload folder (none when there is no folder).
std::vector<std::string> filesIn(const fs::path& folder) {
    std::vector<std::string> names;
    if (!fs::is_directory(folder)) return names;
    for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool sameMeshBits(const geom::TriangleMesh& a, const geom::TriangleMesh& b) {
    return sameBits(a.positions, b.positions) && sameBits(a.normals, b.normals) && sameBits(a.colours, b.colours) &&
           sameBits(a.triangles, b.triangles);
}

/// FNV-1a 64 as its authors define it, over a byte string.
std::uint64_t fnv1a64(const std::vector<std::uint8_t>& bytes) {
    std::uint64_t h = 14695981039346656037ull;
    for (std::uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
    return h;
}

/// The sidecar name SceneFile.h documents, computed from the mesh independently of the library.
std::string expectedSidecarName(const geom::TriangleMesh& m) {
    std::vector<std::uint8_t> bytes;
    const auto put = [&bytes](const void* p, std::size_t n) {  // the test machine is little-endian (x86-64, aarch64)
        const auto* b = static_cast<const std::uint8_t*>(p);
        bytes.insert(bytes.end(), b, b + n);
    };
    const std::uint64_t counts[2] = {m.positions.size(), m.triangles.size()};
    put(counts, sizeof counts);
    put(m.positions.data(), m.positions.size() * 12);
    put(m.normals.data(), m.normals.size() * 12);
    put(m.colours.data(), m.colours.size() * 12);
    put(m.triangles.data(), m.triangles.size() * 12);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
    return std::string("mesh-") + hex + ".ply";
}

NodeId addMesh(Scene& scene, const std::string& name, MeshPtr mesh) {
    NodeTree tree = singleNode("mesh", name, {}, std::move(mesh));
    scene.assignIds(tree);
    const NodeId id = tree.nodes[0].id;
    REQUIRE(scene.insertTree(std::move(tree), scene.rootId()));
    return id;
}

/// The tetrahedron with floats that a decimal or double round trip would change.
geom::TriangleMesh awkwardMesh() {
    geom::TriangleMesh m = test::tetrahedron();
    m.positions[1] = {0.1f, 1e-7f, -3.4028235e38f};
    m.positions[2] = {1e-45f, -0.0f, 1.0f / 3.0f};
    return m;
}

/// Another mesh, with normals that are not round numbers.
geom::TriangleMesh meshWithNormals(float shift = 0.0f) {
    geom::TriangleMesh m = test::tetrahedron();
    for (auto& p : m.positions) p[0] += shift + 0.7f;
    m.normals = {{0.6f, 0.8f, 0}, {0.57735026f, -0.57735026f, 0.57735026f}, {std::nextafter(1.0f, 2.0f), 0, 0}, {0, -1e-30f, -1}};
    return m;
}

/// meshWithNormals with vertex colours whose floats a decimal, double or 8-bit trip would change.
geom::TriangleMesh colouredMesh() {
    geom::TriangleMesh m = meshWithNormals(0.25f);
    m.colours = {{1.0f / 3.0f, 0.0031308f, 1e-45f}, {1, 0, 0}, {std::nextafter(1.0f, 0.0f), 0.5f, 0.2158605f}, {0, 0.1f, 0.9f}};
    return m;
}

int versionOf(const fs::path& p) { return nlohmann::json::parse(readBytes(p))["version"].get<int>(); }

const std::string kWorkspace = R"({"views": [{"kind": "slice", "axis": 2, "window_hu": [40.5, 400]}], "level_hu": 300, "layout": "2x2"})";

}  // namespace

TEST_CASE("SceneFile v2: meshes in sidecar files round-trip bit for bit, identical meshes share one file", "[plugins][scene]") {
    CHECK(fnv1a64({'a'}) == 0xaf63dc4c8601ec8cull);  // the published FNV-1a 64 value of "a": the reference above is right
    Scene scene;
    const auto shared = std::make_shared<const geom::TriangleMesh>(awkwardMesh());
    const NodeId a = addMesh(scene, "skull", shared);
    const NodeId b = addMesh(scene, "skull copy", std::make_shared<const geom::TriangleMesh>(awkwardMesh()));  // equal, not the same object
    const NodeId c = addMesh(scene, "implant", std::make_shared<const geom::TriangleMesh>(meshWithNormals()));

    test::TempDir dir;
    const fs::path path = dir / "session.json";
    REQUIRE(saveScene(scene, path, {.meshSidecars = true, .workspace = kWorkspace}));
    CHECK(versionOf(path) == 2);
    const std::vector<std::string> expected = {expectedSidecarName(awkwardMesh()), expectedSidecarName(meshWithNormals())};
    CHECK(filesIn(dir / "session.json.payload") == std::vector<std::string>{std::min(expected[0], expected[1]), std::max(expected[0], expected[1])});
    const auto j = nlohmann::json::parse(readBytes(path));
    for (const auto& node : j["nodes"]) {
        if (!node.contains("mesh")) continue;
        CHECK_FALSE(node["mesh"].contains("positions"));
        CHECK(node["mesh"]["vertices"] == 4);
        CHECK(node["mesh"]["triangles"] == 4);
    }

    auto loaded = loadSceneFile(path);
    REQUIRE(loaded);
    CHECK(loaded.diagnostics().empty());
    CHECK(loaded->scene == scene);
    CHECK(sameMeshBits(*loaded->scene.node(a).mesh, awkwardMesh()));
    CHECK(sameMeshBits(*loaded->scene.node(b).mesh, awkwardMesh()));
    CHECK(sameMeshBits(*loaded->scene.node(c).mesh, meshWithNormals()));
    CHECK(loaded->scene.node(a).mesh == loaded->scene.node(b).mesh);  // one file, read once
    CHECK(loaded->workspace == nlohmann::json::parse(kWorkspace).dump());
    // loadScene reads the same scene and drops the workspace; saving what was read gives the same bytes.
    auto plain = loadScene(path);
    REQUIRE(plain);
    CHECK(*plain == scene);
    REQUIRE(saveScene(loaded->scene, dir / "again.json", {.meshSidecars = true, .workspace = loaded->workspace}));
    std::string again = readBytes(dir / "again.json");
    const std::string old = "session.json.payload/", renamed = "again.json.payload/";
    for (auto at = again.find(renamed); at != std::string::npos; at = again.find(renamed)) again.replace(at, renamed.size(), old);
    CHECK(again == readBytes(path));
}

TEST_CASE("SceneFile v2: the version written is the lowest that reads the file", "[plugins][scene]") {
    test::TempDir dir;
    Scene empty;
    Scene withMesh;
    addMesh(withMesh, "m", std::make_shared<const geom::TriangleMesh>(awkwardMesh()));

    REQUIRE(saveScene(withMesh, dir / "inline.json"));
    CHECK(versionOf(dir / "inline.json") == 1);
    CHECK(readBytes(dir / "inline.json") == sceneToJson(withMesh));  // what version 1 wrote
    CHECK(nlohmann::json::parse(sceneToJson(withMesh))["version"] == 1);

    REQUIRE(saveScene(empty, dir / "nomesh.json", {.meshSidecars = true}));
    CHECK(versionOf(dir / "nomesh.json") == 1);
    CHECK(readBytes(dir / "nomesh.json") == sceneToJson(empty));
    CHECK_FALSE(fs::exists(dir / "nomesh.json.payload"));

    REQUIRE(saveScene(withMesh, dir / "files.json", {.meshSidecars = true}));
    CHECK(versionOf(dir / "files.json") == 2);

    REQUIRE(saveScene(withMesh, dir / "workspace.json", {.workspace = "{}"}));
    CHECK(versionOf(dir / "workspace.json") == 2);
    CHECK_FALSE(fs::exists(dir / "workspace.json.payload"));
    auto read = loadSceneFile(dir / "workspace.json");
    REQUIRE(read);
    CHECK(read->workspace == "{}");
    CHECK(read->scene == withMesh);

    // A mesh the PLY reader would not give back (a triangle with a repeated corner) stays inline.
    geom::TriangleMesh degenerate = test::tetrahedron();
    degenerate.triangles.push_back({1, 1, 2});
    Scene odd;
    addMesh(odd, "sliver", std::make_shared<const geom::TriangleMesh>(degenerate));
    REQUIRE(saveScene(odd, dir / "odd.json", {.meshSidecars = true}));
    CHECK(versionOf(dir / "odd.json") == 1);
    CHECK_FALSE(fs::exists(dir / "odd.json.payload"));
    auto oddRead = loadScene(dir / "odd.json");
    REQUIRE(oddRead);
    CHECK(*oddRead == odd);
}

TEST_CASE("SceneFile v2: version 1 files still read, version 2 features in a version 1 file are refused", "[plugins][scene]") {
    test::TempDir dir;
    const std::string v1 = R"({"format": "isolab-scene", "version": 1, "generator": "Isolab", "root": 1, "next_id": 3,
 "nodes": [
  {"id": 1, "type": "group", "name": "Scene", "children": [2], "properties": {}},
  {"id": 2, "type": "mesh", "name": "t", "children": [], "properties": {}, "mesh": {"positions": [0,0,0, 3,0,0, 0,6,0, 0,0,9], "normals": [], "triangles": [0,2,1, 0,1,3, 0,3,2, 1,2,3]}}
 ]}
)";
    writeBytes(dir / "v1.json", v1);
    auto read = loadSceneFile(dir / "v1.json");
    REQUIRE(read);
    CHECK(read->workspace.empty());
    REQUIRE(read->scene.node(2).mesh);
    CHECK(sameMeshBits(*read->scene.node(2).mesh, test::tetrahedron()));
    CHECK(nlohmann::json::parse(sceneToJson(read->scene)) == nlohmann::json::parse(v1));  // written back as it was, version 1

    auto withWorkspace = nlohmann::json::parse(v1);
    withWorkspace["workspace"] = nlohmann::json::object();
    CHECK(sceneFromJson(withWorkspace.dump(), "s.json").errorText() ==
          "s.json: /workspace: a workspace needs scene format version 2 (this file is version 1)");
    auto withFile = nlohmann::json::parse(v1);
    withFile["nodes"][1]["mesh"] = {{"file", "s.json.payload/mesh-0000000000000000.ply"}, {"vertices", 4}, {"triangles", 4}};
    CHECK(sceneFileFromJson(withFile.dump(), "s.json", nullptr, dir.path()).errorText() ==
          "s.json: /nodes/1/mesh/file: mesh files need scene format version 2 (this file is version 1)");
}

TEST_CASE("SceneFile v2: a resave writes only new meshes and deletes the mesh files no longer named", "[plugins][scene]") {
    test::TempDir dir;
    const fs::path path = dir / "s.json", folder = dir / "s.json.payload";
    Scene scene;
    const auto kept = std::make_shared<const geom::TriangleMesh>(awkwardMesh());
    addMesh(scene, "a", kept);
    addMesh(scene, "a again", kept);
    const NodeId changing = addMesh(scene, "b", std::make_shared<const geom::TriangleMesh>(meshWithNormals()));
    REQUIRE(saveScene(scene, path, {.meshSidecars = true}));
    const std::string keptName = expectedSidecarName(awkwardMesh()), oldName = expectedSidecarName(meshWithNormals()),
                      newName = expectedSidecarName(meshWithNormals(5.0f));
    REQUIRE(filesIn(folder).size() == 2);
    const std::string keptBytes = readBytes(folder / keptName);
    const auto past = fs::last_write_time(folder / keptName) - std::chrono::hours(24);
    fs::last_write_time(folder / keptName, past);

    REQUIRE(scene.setMesh(changing, std::make_shared<const geom::TriangleMesh>(meshWithNormals(5.0f))));
    const Status saved = saveScene(scene, path, {.meshSidecars = true});
    REQUIRE(saved);
    CHECK(saved.diagnostics().empty());
    auto names = filesIn(folder);
    CHECK(std::find(names.begin(), names.end(), oldName) == names.end());
    CHECK(names.size() == 2);
    CHECK(std::find(names.begin(), names.end(), newName) != names.end());
    CHECK(readBytes(folder / keptName) == keptBytes);
    CHECK(fs::last_write_time(folder / keptName) == past);  // the unchanged mesh was not written again
    auto loaded = loadScene(path);
    REQUIRE(loaded);
    CHECK(*loaded == scene);
    CHECK(sameMeshBits(*loaded->node(changing).mesh, meshWithNormals(5.0f)));

    // Other files in the folder are not the scene's to delete; saving inline prunes the rest.
    writeBytes(folder / "notes.txt", "mine");
    REQUIRE(saveScene(scene, path));
    CHECK(filesIn(folder) == std::vector<std::string>{"notes.txt"});
    CHECK(versionOf(path) == 1);
    fs::remove(folder / "notes.txt");
    REQUIRE(saveScene(scene, path));
    CHECK_FALSE(fs::exists(folder));
}

TEST_CASE("SceneFile v2: a failed save leaves the old file and its mesh files byte for byte", "[plugins][scene]") {
    test::TempDir dir;
    const fs::path path = dir / "s.json";
    Scene before;
    addMesh(before, "old", std::make_shared<const geom::TriangleMesh>(awkwardMesh()));
    Scene after = before.detachedCopy();
    addMesh(after, "new 1", std::make_shared<const geom::TriangleMesh>(meshWithNormals(1.0f)));
    addMesh(after, "new 2", std::make_shared<const geom::TriangleMesh>(meshWithNormals(2.0f)));
    const std::string new1 = expectedSidecarName(meshWithNormals(1.0f)), new2 = expectedSidecarName(meshWithNormals(2.0f));

    SECTION("a mesh file cannot be written: the ones this save wrote are deleted") {
        REQUIRE(saveScene(before, path, {.meshSidecars = true, .workspace = kWorkspace}));
        fs::create_directory(dir / "s.json.payload" / std::max(new1, new2));  // the second file written cannot replace a folder
        const auto files = snapshot(dir.path());
        const Status failed = saveScene(after, path, {.meshSidecars = true});
        REQUIRE_FALSE(failed);
        CHECK(failed.diagnostics().front().location == path.string());
        CHECK_THAT(failed.errorText(), Catch::Contains("cannot write the mesh file 's.json.payload/" + std::max(new1, new2) + "'"));
        CHECK(snapshot(dir.path()) == files);
        CHECK(fs::is_directory(dir / "s.json.payload" / std::max(new1, new2)));
    }
    SECTION("the scene file cannot be written (its path is a folder): the new mesh files are deleted") {
        REQUIRE(saveScene(before, path, {.meshSidecars = true}));
        fs::rename(path, dir / "s.json.old");
        fs::create_directory(path);
        writeBytes(path / "inside", "x");
        const auto files = snapshot(dir.path());
        const Status failed = saveScene(after, path, {.meshSidecars = true});
        REQUIRE_FALSE(failed);
        CHECK_THAT(failed.errorText(), Catch::Contains(path.string()));
        CHECK(snapshot(dir.path()) == files);
        CHECK(filesIn(dir / "s.json.payload") == std::vector<std::string>{expectedSidecarName(awkwardMesh())});
    }
    SECTION("into a new folder: nothing is left behind") {
        const fs::path folderPath = dir / "sub";
        fs::create_directory(folderPath);
        fs::create_directory(folderPath / "s.json");
        writeBytes(folderPath / "s.json" / "inside", "x");
        REQUIRE_FALSE(saveScene(after, folderPath / "s.json", {.meshSidecars = true}));
        CHECK_FALSE(fs::exists(folderPath / "s.json.payload"));
    }
    if (::geteuid() != 0) {  // root writes into read-only folders
        SECTION("the scene's folder is read-only") {
            REQUIRE(saveScene(before, path, {.meshSidecars = true}));
            const auto files = snapshot(dir.path());
            fs::permissions(dir.path(), fs::perms::owner_write, fs::perm_options::remove);
            const Status failed = saveScene(after, path, {.meshSidecars = true});
            fs::permissions(dir.path(), fs::perms::owner_write, fs::perm_options::add);
            REQUIRE_FALSE(failed);
            CHECK_THAT(failed.errorText(), Catch::Contains(path.string()));
            CHECK(snapshot(dir.path()) == files);
        }
    }
}

TEST_CASE("SceneFile v2: bad mesh file references are refused naming the node and the file", "[plugins][scene]") {
    test::TempDir dir;
    const fs::path path = dir / "s.json";
    fs::create_directory(dir / "s.json.payload");
    fs::create_directory(dir / "renamed.json.payload");
    REQUIRE(geom::writeMesh(test::tetrahedron(), dir / "s.json.payload/mesh-0123456789abcdef.ply", geom::MeshFormat::Ply));
    fs::copy_file(dir / "s.json.payload/mesh-0123456789abcdef.ply", dir / "renamed.json.payload/mesh-0123456789abcdef.ply");
    const std::string good = readBytes(dir / "s.json.payload/mesh-0123456789abcdef.ply");
    writeBytes(dir / "s.json.payload/mesh-00000000000000aa.ply", good.substr(0, good.size() - 10));
    const auto text = [](const std::string& file, std::uint64_t vertices, std::uint64_t triangles) {
        nlohmann::json mesh = {{"file", file}, {"vertices", vertices}, {"triangles", triangles}};
        return R"({"format": "isolab-scene", "version": 2, "root": 1, "next_id": 3, "nodes": [{"id": 1, "type": "group", "children": [2]},
                  {"id": 2, "type": "mesh", "mesh": )" + mesh.dump() + "}]}";
    };

    // The good references: the scene's own folder, and a folder beside it of another name (a
    // scene file renamed without its folder).
    for (const std::string file : {"s.json.payload/mesh-0123456789abcdef.ply", "renamed.json.payload/mesh-0123456789abcdef.ply"}) {
        writeBytes(path, text(file, 4, 4));
        auto read = loadSceneFile(path);
        REQUIRE(read);
        CHECK(sameMeshBits(*read->scene.node(2).mesh, test::tetrahedron()));
    }

    struct Case {
        std::string file;
        std::uint64_t vertices, triangles;
        std::string problem;
    };
    const std::string absolute = (dir / "s.json.payload/mesh-0123456789abcdef.ply").string();
    const auto c = GENERATE_COPY(
        Case{absolute, 4, 4, "is an absolute path"},
        Case{"s.json.payload/../s.json.payload/mesh-0123456789abcdef.ply", 4, 4, "leaves the scene's folder ('..')"},
        Case{"../x.payload/mesh-0123456789abcdef.ply", 4, 4, "leaves the scene's folder ('..')"},
        Case{"mesh-0123456789abcdef.ply", 4, 4, "is not a file 'mesh-*.ply' in a .payload folder"},
        Case{"s.json.payload/sub/mesh-0123456789abcdef.ply", 4, 4, "is not a file 'mesh-*.ply' in a .payload folder"},
        Case{"s.json.payload/notes.txt", 4, 4, "is not a file 'mesh-*.ply' in a .payload folder"},
        Case{"s.json.payload/mesh-ffffffffffffffff.ply", 4, 4, "is missing"},
        Case{"s.json.payload/mesh-0123456789abcdef.ply", 4, 12, "has 4 triangles, the scene says 12"},
        Case{"s.json.payload/mesh-0123456789abcdef.ply", 5, 4, "has 4 vertices, the scene says 5"},
        Case{"s.json.payload/mesh-00000000000000aa.ply", 4, 4, "cannot be read: "},
        Case{"s.json.payload/mesh-0123456789abcdef.ply", 1000000, 4, "too small for 1000000 vertices and 4 triangles"},
        Case{"s.json.payload/mesh-0123456789abcdef.ply", 4000000000, 4, "more than the 4 GiB a mesh file may hold"});
    CAPTURE(c.file, c.vertices, c.triangles);
    writeBytes(path, text(c.file, c.vertices, c.triangles));
    auto read = loadSceneFile(path);
    REQUIRE_FALSE(read);
    const Diagnostic& d = read.diagnostics().front();
    CHECK(d.location == path.string() + ": /nodes/1/mesh/file");
    CHECK_THAT(d.message, Catch::StartsWith("the mesh file '" + c.file + "' ") && Catch::Contains(c.problem));
    if (c.file.find("00aa") != std::string::npos) CHECK_THAT(d.message, Catch::Contains("truncated"));
    // Without a folder (scene text alone) a reference is an error too, at the same place.
    auto noFolder = sceneFromJson(text(c.file, c.vertices, c.triangles), "s.json");
    REQUIRE_FALSE(noFolder);
    CHECK_THAT(noFolder.errorText(), Catch::StartsWith("s.json: /nodes/1/mesh/file: the mesh file '" + c.file + "'"));
}

TEST_CASE("SceneFile v2: a workspace must be a JSON object, on reading and on writing", "[plugins][scene]") {
    CHECK_THAT(sceneFromJson(R"({"format": 7, "version": 1})", "s.json").errorText(), Catch::Contains("not an Isolab scene"));
    auto j = nlohmann::json::parse(sceneToJson(Scene{}));
    j["version"] = 2;
    for (const auto& bad : {nlohmann::json::array({1, 2}), nlohmann::json("views"), nlohmann::json(nullptr)}) {
        j["workspace"] = bad;
        auto r = sceneFileFromJson(j.dump(), "s.json", nullptr, {});
        REQUIRE_FALSE(r);
        CHECK(r.errorText() == std::string("s.json: /workspace: the workspace needs a JSON object, not a value of type ") + bad.type_name());
    }
    std::string deep = R"({"format": "isolab-scene", "version": 2, "root": 1, "next_id": 2, "nodes": [{"id": 1, "type": "group"}], "workspace": )";
    for (int i = 0; i < 300; ++i) deep += "{\"a\": ";
    deep += "1" + std::string(300, '}') + "}";
    CHECK_THAT(sceneFileFromJson(deep, "s.json", nullptr, {}).errorText(), Catch::Contains("s.json: /workspace: the workspace nests deeper than"));

    test::TempDir dir;
    const fs::path path = dir / "s.json";
    REQUIRE(saveScene(Scene{}, path));
    const std::string before = readBytes(path);
    for (const std::string bad : {"[1, 2]", "42", "{\"views\": ", "\"text\""}) {
        CAPTURE(bad);
        const Status failed = saveScene(Scene{}, path, {.workspace = bad});
        REQUIRE_FALSE(failed);
        CHECK(failed.diagnostics().front().location == path.string());
        CHECK_THAT(failed.errorText(), Catch::Contains("workspace"));
        CHECK(readBytes(path) == before);
    }
}

TEST_CASE("SceneFile v3: vertex colours round-trip bit for bit, inline and in mesh files", "[plugins][scene][colour]") {
    Scene scene;
    const NodeId coloured = addMesh(scene, "lit by radiosity", std::make_shared<const geom::TriangleMesh>(colouredMesh()));
    const NodeId plain = addMesh(scene, "plain", std::make_shared<const geom::TriangleMesh>(meshWithNormals()));
    test::TempDir dir;

    SECTION("inline: \"colours\" beside the positions, version 3") {
        REQUIRE(saveScene(scene, dir / "inline.json"));
        CHECK(versionOf(dir / "inline.json") == 3);
        CHECK(readBytes(dir / "inline.json") == sceneToJson(scene));
        const auto j = nlohmann::json::parse(readBytes(dir / "inline.json"));
        std::size_t withColours = 0;
        for (const auto& node : j["nodes"]) {
            if (!node.contains("mesh")) continue;
            if (node["mesh"].contains("colours")) {
                ++withColours;
                CHECK(node["mesh"]["colours"].size() == 12);
            }
        }
        CHECK(withColours == 1);  // the plain mesh is written as before
        auto read = loadScene(dir / "inline.json");
        REQUIRE(read);
        CHECK(*read == scene);
        CHECK(sameMeshBits(*read->node(coloured).mesh, colouredMesh()));
        CHECK(read->node(plain).mesh->colours.empty());
    }
    SECTION("mesh files: float red, green, blue in the PLY, the hash over the colours too") {
        REQUIRE(saveScene(scene, dir / "files.json", {.meshSidecars = true}));
        CHECK(versionOf(dir / "files.json") == 3);
        const std::vector<std::string> expected = {expectedSidecarName(colouredMesh()), expectedSidecarName(meshWithNormals())};
        CHECK(filesIn(dir / "files.json.payload") == std::vector<std::string>{std::min(expected[0], expected[1]), std::max(expected[0], expected[1])});
        const std::string ply = readBytes(dir / "files.json.payload" / expectedSidecarName(colouredMesh()));
        CHECK_THAT(ply, Catch::Contains("property float nz\nproperty float red\nproperty float green\nproperty float blue\n"));
        CHECK_THAT(readBytes(dir / "files.json"), !Catch::Contains("\"colours\""));
        auto read = loadSceneFile(dir / "files.json");
        REQUIRE(read);
        CHECK(read.diagnostics().empty());
        CHECK(read->scene == scene);
        CHECK(sameMeshBits(*read->scene.node(coloured).mesh, colouredMesh()));
        // Saving what was read changes nothing, and writes no mesh file again.
        const auto before = snapshot(dir.path());
        REQUIRE(saveScene(read->scene, dir / "files.json", {.meshSidecars = true}));
        CHECK(snapshot(dir.path()) == before);
    }
    SECTION("a colour outside [0, 1] (which the PLY reader would clamp) keeps its mesh inline") {
        geom::TriangleMesh bright = colouredMesh();
        bright.colours[1] = {1.5f, -0.0f, 2};
        Scene hdr;
        const NodeId id = addMesh(hdr, "bright", std::make_shared<const geom::TriangleMesh>(bright));
        REQUIRE(saveScene(hdr, dir / "hdr.json", {.meshSidecars = true}));
        CHECK(versionOf(dir / "hdr.json") == 3);
        CHECK_FALSE(fs::exists(dir / "hdr.json.payload"));
        auto read = loadScene(dir / "hdr.json");
        REQUIRE(read);
        CHECK(sameMeshBits(*read->node(id).mesh, bright));
    }
}

TEST_CASE("SceneFile v3: colours need version 3 and one per position, and nodes differing only in colours differ", "[plugins][scene][colour]") {
    Scene scene;
    const NodeId id = addMesh(scene, "m", std::make_shared<const geom::TriangleMesh>(colouredMesh()));
    auto j = nlohmann::json::parse(sceneToJson(scene));
    REQUIRE(j["version"] == 3);
    std::size_t index = 0;
    while (j["nodes"][index]["id"] != id) ++index;
    const std::string pointer = "s.json: /nodes/" + std::to_string(index) + "/mesh/colours: ";
    for (const int version : {1, 2}) {
        j["version"] = version;
        CHECK(sceneFromJson(j.dump(), "s.json").errorText() ==
              pointer + "vertex colours need scene format version 3 (this file is version " + std::to_string(version) + ")");
    }
    j["version"] = 3;
    auto shortList = j;
    shortList["nodes"][index]["mesh"]["colours"] = {0.5, 0.5, 0.5};
    CHECK(sceneFromJson(shortList.dump(), "s.json").errorText() == pointer + "needs one colour (r, g, b) per position");
    auto notNumbers = j;
    notNumbers["nodes"][index]["mesh"]["colours"][4] = "red";
    CHECK(sceneFromJson(notNumbers.dump(), "s.json").errorText() == pointer + "element 4 is not a number");

    Scene other;
    geom::TriangleMesh recoloured = colouredMesh();
    recoloured.colours[2][1] = std::nextafter(0.5f, 1.0f);
    addMesh(other, "m", std::make_shared<const geom::TriangleMesh>(recoloured));
    CHECK_FALSE(other == scene);
    geom::TriangleMesh uncoloured = colouredMesh();
    uncoloured.colours.clear();
    Scene none;
    addMesh(none, "m", std::make_shared<const geom::TriangleMesh>(uncoloured));
    CHECK_FALSE(none == scene);
}
