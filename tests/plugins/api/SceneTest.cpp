// The scene tree: undo/redo of every kind of change, versioned JSON with an exact round trip, a
// newer format refused, bad files reported with their JSON path.
#include <catch2/catch.hpp>

#include <fstream>

#include <nlohmann/json.hpp>

#include "PluginTestSupport.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab;
using namespace isolab::plugin;

namespace {

NodeTypes coreTypes() {
    NodeTypes types;
    for (auto& t : coreNodeTypes()) REQUIRE(types.add(std::move(t)));
    return types;
}

std::string readText(const std::filesystem::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), {}};
}

/// A scene with one of each core type, a mesh payload with awkward floats and a node reference.
void sampleScene(const NodeTypes& types, UndoStack*& undoOut, std::unique_ptr<UndoStack>& holder, Scene& scene) {
    scene.setNodeTypes(&types);
    holder = std::make_unique<UndoStack>(scene);
    undoOut = holder.get();
    auto add = [&](NodeTree tree, NodeId parent = kNoNode) {
        auto command = std::make_unique<AddNodeCommand>(std::move(tree), parent);
        AddNodeCommand* raw = command.get();
        REQUIRE(holder->push(std::move(command)));
        return raw->nodeId();
    };
    const NodeId material = add(singleNode("material", "bone", {{"diffuse", Value(Vec3{0.9, 0.85, 0.7})}}));
    auto mesh = std::make_shared<geom::TriangleMesh>(test::tetrahedron());
    mesh->positions[1] = {0.1f, 1e-7f, -3.4028235e38f};
    mesh->normals = {{0, 0, 1}, {0.6f, 0.8f, 0}, {1, 0, 0}, {0, 1, 0}};
    add(singleNode("mesh", "skull", {{"material", Value(NodeRef{material})}, {"source", Value(std::string("iso 300 HU"))}}, mesh));
    add(singleNode("volume", "CT", {{"path", Value(std::string("/data/head ct/series 1"))}, {"series", Value(std::string("1.2.840.1"))}}));
    const NodeId csg = add(singleNode("csg", "brick", {{"operation", Value(std::string("difference"))}, {"voxel_size", Value(0.1)}}));
    add(singleNode("primitive", "block", {{"shape", Value(std::string("box"))}, {"size", Value(Vec3{31.8, 15.8, 9.6})}}), csg);
    add(singleNode("primitive", "hole", {{"shape", Value(std::string("cylinder"))}, {"radius", Value(2.4)}, {"height", Value(20.0)}}), csg);
    const NodeId sweep = add(singleNode("sweep", "lamp", {{"kind", Value(std::string("revolution"))}, {"angle", Value(270.0)}}));
    add(singleNode("curve", "profile", {{"kind", Value(std::string("nurbs"))},
                                        {"points", Value(std::vector<double>{0, 0, 0, 1.0 / 3.0, 2, 0, 1e-17, 4, 0})},
                                        {"weights", Value(std::vector<double>{1, 0.7071067811865476, 1})},
                                        {"degree", Value(std::int64_t{2})}}),
        sweep);
    add(singleNode("light", "key", {{"kind", Value(std::string("spot"))}, {"position", Value(Vec3{100, -200, 300})}}));
    add(singleNode("camera", "main", {{"fov", Value(35.5)}}));
}

}  // namespace

TEST_CASE("Scene JSON: a round trip is exact (same scene, same bytes)", "[plugins][scene]") {
    const NodeTypes types = coreTypes();
    Scene scene;
    UndoStack* undo = nullptr;
    std::unique_ptr<UndoStack> holder;
    sampleScene(types, undo, holder, scene);
    REQUIRE(scene.size() == 11);

    test::TempDir dir;
    const auto path = dir / "scene.isolab.json";
    REQUIRE(saveScene(scene, path));
    auto loaded = loadScene(path, &types);
    REQUIRE(loaded);
    CHECK(loaded.diagnostics().empty());
    CHECK(*loaded == scene);
    const Node& mesh = loaded->node(scene.findByType("mesh").front());
    REQUIRE(mesh.mesh);
    CHECK(mesh.mesh->positions[1] == std::array<float, 3>{0.1f, 1e-7f, -3.4028235e38f});
    CHECK(std::get<std::vector<double>>(*loaded->node(scene.findByType("curve").front()).property("points"))[3] == 1.0 / 3.0);
    // Saving the loaded scene gives the same bytes.
    REQUIRE(saveScene(*loaded, dir / "again.json"));
    CHECK(readText(dir / "again.json") == readText(path));
    // Defaults were filled in on add, so they are stored explicitly.
    CHECK(std::get<std::int64_t>(*loaded->node(scene.findByType("primitive").front()).property("resolution")) == 32);
    // Also without the types (a reader that knows none of them): same bytes again.
    auto untyped = sceneFromJson(readText(path), "scene.isolab.json");
    REQUIRE(untyped);
    CHECK(sceneToJson(*untyped) == readText(path));
}

TEST_CASE("Scene JSON: a newer format version is refused with a message, not misread", "[plugins][scene]") {
    Scene scene;
    auto j = nlohmann::json::parse(sceneToJson(scene));
    REQUIRE(j["version"] == 1);
    j["version"] = kSceneFormatVersion + 1;
    j["nodes"][0]["properties"]["hologram"] = "a key the new version added";
    auto r = sceneFromJson(j.dump(), "future.json");
    REQUIRE_FALSE(r);
    CHECK(r.errorText() == "future.json: /version: scene format version 4 is newer than this Isolab reads (up to 3); open it with a newer Isolab");
}

TEST_CASE("Scene JSON: bad files are reported with the JSON path", "[plugins][scene]") {
    const NodeTypes types = coreTypes();
    const std::string head = R"({"format": "isolab-scene", "version": 1, "root": 1, "next_id": 5, "nodes": [)";
    struct Case {
        std::string nodes, expected;
    };
    const auto c = GENERATE(
        Case{R"({"id": 1, "type": "group", "children": [7]})", "s.json: /nodes: node 1 lists child 7, which does not exist"},
        Case{R"({"id": 1, "type": "group", "children": [2]}, {"id": 2, "type": "light", "properties": {"intensity": -1.0}})",
             "s.json: /nodes/1/properties/intensity: parameter 'intensity' -1 is outside the range [0, inf)"},
        Case{R"({"id": 1, "type": "group", "children": [2]}, {"id": 2, "type": "light", "properties": {"colour": [1, 1, 1]}})",
             "s.json: /nodes/1/properties/colour: unknown property 'colour' for node type 'light'"},
        Case{R"({"id": 1, "type": "group", "children": [2]}, {"id": 2, "type": "mesh", "mesh": {"positions": [0, 0, 0], "triangles": [0, 0, 1]}})",
             "s.json: /nodes/1/mesh/triangles: triangle 0 uses vertex 1 of 1"},
        Case{R"({"id": 1, "type": "group", "children": [2, 2]}, {"id": 2, "type": "group"})", "s.json: /nodes: node 2 has more than one parent"},
        Case{R"({"id": 1, "type": "group"}, {"id": 2, "type": "group", "children": [2]})",
             "s.json: /nodes: some nodes are not under the root (or form a cycle)"},
        Case{R"({"id": 1, "type": "group"}, {"id": 3, "type": "group", "children": [4]}, {"id": 4, "type": "group", "children": [3]})",
             "s.json: /nodes: some nodes are not under the root (or form a cycle)"},
        Case{R"({"id": 0, "type": "group"})", "s.json: /nodes/0/id: needs a positive whole number"});
    CAPTURE(c.nodes);
    auto r = sceneFromJson(head + c.nodes + "]}", "s.json", &types);
    REQUIRE_FALSE(r);
    CHECK(r.errorText() == c.expected);
    CHECK_FALSE(sceneFromJson("{\"format\": \"isolab-scene\", \"version\": ", "s.json"));
    CHECK_THAT(sceneFromJson("{\"nodes\": []}", "s.json").errorText(), Catch::Contains("not an Isolab scene"));
}

TEST_CASE("Scene JSON: nodes of unknown types are kept with a warning", "[plugins][scene]") {
    const NodeTypes types = coreTypes();
    const std::string text = R"({"format": "isolab-scene", "version": 1, "root": 1, "next_id": 3, "nodes": [
        {"id": 1, "type": "group", "children": [2]},
        {"id": 2, "type": "raytracer.area-light", "name": "sky", "properties": {"size": [1, 2, 3], "spp": 64, "on": true, "target": {"node": 1}}}]})";
    auto r = sceneFromJson(text, "s.json", &types);
    REQUIRE(r);
    REQUIRE(r.diagnostics().size() == 1);
    CHECK_THAT(r.diagnostics()[0].text(), Catch::Contains("node type 'raytracer.area-light' is not known"));
    const Node& n = r->node(2);
    CHECK(std::get<std::int64_t>(*n.property("spp")) == 64);
    CHECK(std::get<NodeRef>(*n.property("target")).id == 1);
    auto again = sceneFromJson(sceneToJson(*r), "s.json", &types);
    REQUIRE(again);
    CHECK(*again == *r);
}

TEST_CASE("Scene files: a failed save leaves the old file as it was", "[plugins][scene]") {
    test::TempDir dir;
    Scene scene;
    const auto path = dir / "scene.json";
    REQUIRE(saveScene(scene, path));
    const std::string before = readText(path);
    auto bad = saveScene(scene, dir / "missing-folder" / "scene.json");
    REQUIRE_FALSE(bad);
    CHECK_THAT(bad.errorText(), Catch::Contains("missing-folder"));
    CHECK(readText(path) == before);
    CHECK_THAT(loadScene(dir / "nope.json").errorText(), Catch::Contains("nope.json: cannot open"));
}

TEST_CASE("UndoStack: every change undoes and redoes to the exact same scene", "[plugins][undo]") {
    const NodeTypes types = coreTypes();
    Scene scene;
    UndoStack* undo = nullptr;
    std::unique_ptr<UndoStack> holder;
    sampleScene(types, undo, holder, scene);
    const Scene start = scene;
    const NodeId light = scene.findByType("light").front();
    const NodeId csg = scene.findByType("csg").front();
    const NodeId mesh = scene.findByType("mesh").front();
    const std::size_t stepsBefore = undo->count();

    std::vector<Scene> states{scene};
    auto step = [&](std::unique_ptr<Command> c) {
        REQUIRE(undo->push(std::move(c)));
        states.push_back(scene);
    };
    step(std::make_unique<SetPropertyCommand>(light, "intensity", Value(2.5)));
    step(std::make_unique<RenameNodeCommand>(light, "fill"));
    step(std::make_unique<MoveNodeCommand>(light, csg, 0));
    step(std::make_unique<SetMeshCommand>(mesh, std::make_shared<geom::TriangleMesh>()));
    step(std::make_unique<RemoveNodeCommand>(csg));  // with its children, the moved light among them
    step(std::make_unique<SetPropertyCommand>(mesh, "source", std::nullopt));
    REQUIRE(states.size() == 7);
    CHECK_FALSE(scene.contains(light));
    CHECK(scene.node(mesh).mesh->positions.empty());

    for (std::size_t i = states.size() - 1; i > 0; --i) {
        REQUIRE(undo->undo());
        CHECK(scene == states[i - 1]);
    }
    CHECK(scene == start);
    for (std::size_t i = 1; i < states.size(); ++i) {
        REQUIRE(undo->redo());
        CHECK(scene == states[i]);
    }
    CHECK_FALSE(undo->redo());
    // Undo everything, including the adds: back to an empty scene with the same next id.
    while (undo->undo()) {
    }
    CHECK(scene.size() == 1);
    CHECK(undo->index() == 0);
    CHECK(undo->count() == stepsBefore + 6);
}

/// A scene with the core node types and its undo stack (the UndoStack tests' fixture).
struct TypedScene {
    const NodeTypes types = coreTypes();
    Scene scene;
    UndoStack undo{typed(scene, types)};

    static Scene& typed(Scene& s, const NodeTypes& t) {
        s.setNodeTypes(&t);
        return s;
    }
    /// A @p type node named @p name added through the undo stack; the first node of that type.
    NodeId add(const std::string& type, const std::string& name) {
        REQUIRE(undo.push(std::make_unique<AddNodeCommand>(singleNode(type, name))));
        return scene.findByType(type).front();
    }
};

TEST_CASE_METHOD(TypedScene, "UndoStack: a failing command changes nothing and is not recorded", "[plugins][undo]") {
    const NodeId light = add("light", "key");
    const Scene before = scene;

    auto expectRefused = [&](std::unique_ptr<Command> c, const std::string& message) {
        auto status = undo.push(std::move(c));
        REQUIRE_FALSE(status);
        CHECK_THAT(status.errorText(), Catch::Contains(message));
        CHECK(scene == before);
        CHECK(undo.count() == 1);
    };
    expectRefused(std::make_unique<SetPropertyCommand>(light, "intensity", Value(-1.0)), "parameter 'intensity'");
    expectRefused(std::make_unique<SetPropertyCommand>(light, "brightness", Value(1.0)), "unknown property 'brightness'");
    expectRefused(std::make_unique<SetPropertyCommand>(light, "kind", Value(std::string("laser"))), "'laser' is not one of");
    expectRefused(std::make_unique<AddNodeCommand>(singleNode("teapot", "t")), "unknown node type 'teapot'");
    expectRefused(std::make_unique<AddNodeCommand>(singleNode("light", "l2", {{"size", Value(1.0)}})), "unknown parameter 'size'");
    expectRefused(std::make_unique<AddNodeCommand>(singleNode("group", "g"), light), "a 'light' node has no children");
    expectRefused(std::make_unique<MoveNodeCommand>(scene.rootId(), scene.rootId()), "root cannot be moved");
    expectRefused(std::make_unique<MoveNodeCommand>(light, light), "a 'light' node has no children");
    expectRefused(std::make_unique<RemoveNodeCommand>(scene.rootId()), "root cannot be removed");
    expectRefused(std::make_unique<RemoveNodeCommand>(NodeId{99}), "no node 99");
    expectRefused(std::make_unique<AddNodeCommand>(singleNode("volume", "ct")), "parameter 'path' is required");
}

TEST_CASE_METHOD(TypedScene, "UndoStack: slider drags merge, macros are one step, clean state and limits", "[plugins][undo]") {
    const NodeId camera = add("camera", "c");
    undo.setClean();
    CHECK(undo.isClean());
    for (double fov : {40.0, 50.0, 60.0}) REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(camera, "fov", Value(fov))));
    CHECK(undo.count() == 2);  // merged into one step
    CHECK_FALSE(undo.isClean());
    CHECK(std::get<double>(*scene.node(camera).property("fov")) == 60.0);
    REQUIRE(undo.undo());
    CHECK(std::get<double>(*scene.node(camera).property("fov")) == 30.0);
    CHECK(undo.isClean());
    REQUIRE(undo.redo());
    CHECK(undo.undoText() == "Set fov to 60");

    undo.beginMacro("Add rig");
    REQUIRE(undo.push(std::make_unique<AddNodeCommand>(singleNode("light", "a"))));
    REQUIRE(undo.push(std::make_unique<AddNodeCommand>(singleNode("light", "b"))));
    CHECK_FALSE(undo.canUndo());  // inside the macro
    undo.endMacro();
    CHECK(scene.findByType("light").size() == 2);
    CHECK(undo.undoText() == "Add rig");
    REQUIRE(undo.undo());
    CHECK(scene.findByType("light").empty());
    REQUIRE(undo.redo());
    CHECK(scene.findByType("light").size() == 2);

    // A new change after undo drops the redo steps.
    REQUIRE(undo.undo());
    REQUIRE(undo.push(std::make_unique<RenameNodeCommand>(camera, "main")));
    CHECK_FALSE(undo.canRedo());

    Scene small;
    UndoStack limited(small, 2);
    for (int i = 0; i < 5; ++i) REQUIRE(limited.push(std::make_unique<AddNodeCommand>(singleNode("group", std::to_string(i)))));
    CHECK(limited.count() == 2);
    while (limited.undo()) {
    }
    CHECK(small.size() == 4);  // root and the three adds beyond the limit
}

TEST_CASE("Scene: observers see every change, ids are never reused", "[plugins][scene]") {
    Scene scene;
    std::vector<NodeId> seen;
    const int token = scene.addObserver([&](NodeId id) { seen.push_back(id); });
    UndoStack undo(scene);
    auto add = std::make_unique<AddNodeCommand>(singleNode("group", "a"));
    auto* raw = add.get();
    REQUIRE(undo.push(std::move(add)));
    const NodeId first = raw->nodeId();
    REQUIRE(undo.undo());
    REQUIRE(undo.redo());
    CHECK(scene.contains(first));  // redo restores the same id
    REQUIRE(undo.push(std::make_unique<AddNodeCommand>(singleNode("group", "b"))));
    CHECK(scene.nextId() == first + 2);
    CHECK(seen.size() == 4);
    scene.removeObserver(token);
    REQUIRE(undo.undo());
    CHECK(seen.size() == 4);
}

TEST_CASE("Scene: a detached copy has no observers, ReplaceSceneCommand swaps whole scenes and undoes exactly", "[plugins][scene]") {
    Scene scene;
    const NodeTree a = singleNode("group", "a");
    NodeTree tree = a;
    scene.assignIds(tree);
    REQUIRE(scene.insertTree(std::move(tree), scene.rootId()));
    int calls = 0;
    const int token = scene.addObserver([&](NodeId) { ++calls; });
    Scene copy = scene.detachedCopy();
    CHECK(copy == scene);
    CHECK(copy.revision() == 0);
    NodeTree b = singleNode("group", "b");
    copy.assignIds(b);
    REQUIRE(copy.insertTree(std::move(b), copy.rootId()));
    CHECK(calls == 0);  // the original's observer does not hear the copy
    CHECK(scene.size() == 2);
    CHECK(copy.size() == 3);

    const Scene before = scene.detachedCopy();
    ReplaceSceneCommand replace(copy.state(), "replace");
    REQUIRE(replace.redo(scene));
    CHECK(scene == copy);
    CHECK(calls > 0);
    replace.undo(scene);
    CHECK(scene == before);  // nodes, root and next id
    CHECK(scene.nextId() == before.nextId());
    scene.removeObserver(token);
}
