// The scene fuzz target (fuzz_scenes): the readers of scene files and what reads the scene after
// them. The first byte picks the kind: an "isolab-scene" document read with the core and ray-tracer
// node types, the same read without types (as JSON keeps them), a POV-Ray-subset file through the
// ray tracer's importer, or a ray tracer JSON scene. Documents are read as the application reads a
// session (loadSceneFile: with the workspace; mesh file references resolve in the input's folder,
// where there are none, so each must fail with a message naming the mesh file). A document that
// loads is then checked (plugin::checkScene; its curves and surfaces read as NURBS), walked (plugin::walkScene) and built for rendering
// (the ray tracer's buildDocumentScene): each must succeed or fail with a message that names the node.
// Label map nodes' segments text is read as the application reads it (LabelMapDocument.cpp, built in),
// in loaded documents and, as the fifth kind, alone.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>

#include "DocumentScene.h"
#include "FuzzTargets.h"
#include "PovImport.h"
#include "core/LabelMapDocument.h"
#include "SceneJson.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::fuzz {
namespace fs = std::filesystem;

namespace {
const char* const kSceneNames[] = {"in.json", "untyped.json", "in.pov", "raytrace.json", "segments.json"};
constexpr std::size_t kSceneKinds = sizeof kSceneNames / sizeof kSceneNames[0];

[[noreturn]] void violation(const std::string& detail) {
    std::fprintf(stderr, "fuzz contract violation: scene: %s\n", detail.c_str());
    std::abort();
}

const plugin::NodeTypes& nodeTypes() {
    static const plugin::NodeTypes types = [] {
        plugin::NodeTypes t;
        for (auto& spec : plugin::coreNodeTypes()) (void)t.add(std::move(spec));
        for (auto& spec : raytracer::raytracerNodeTypes()) (void)t.add(std::move(spec));
        return t;
    }();
    return types;
}

template <class T>
void expectNamed(const Result<T>& r, const std::string& name, const char* what) {
    if (r) return;
    const std::string text = r.errorText();
    if (text.empty() || text == "unknown error") violation(std::string(what) + ": a failure without a message");
    if (!name.empty() && text.find(name) == std::string::npos) violation(std::string(what) + ": message does not name " + name + ": " + text);
}

/// A label map's segments text as the application reads it (LabelMapDocument.h): unique labels
/// 1..65535, colours in [0, 1], and the text written back reads the same; or a failure with a message.
void readSegmentsText(const std::string& text) {
    auto segments = app::segmentsFromText(text);
    if (!segments) {
        if (segments.errorText().empty()) violation("segmentsFromText failed without a message");
        return;
    }
    std::set<volume::Label> labels;
    for (const auto& s : *segments) {
        if (s.label < 1 || !labels.insert(s.label).second) violation("segmentsFromText: a label 0 or listed twice");
        for (double c : s.colour)
            if (!(c >= 0 && c <= 1)) violation("segmentsFromText: a colour outside [0, 1]");
    }
    auto again = app::segmentsFromText(app::segmentsToText(*segments));
    if (!again || *again != *segments) violation("segmentsToText does not read back as the same segments");
}

/// Every label map node's segments.
void readSegments(const plugin::Scene& scene) {
    for (const plugin::NodeId id : scene.findByType("labelmap"))
        if (const plugin::Value* text = scene.node(id).property("segments"); text && std::holds_alternative<std::string>(*text))
            readSegmentsText(std::get<std::string>(*text));
}

/// What every consumer does with a scene that loaded: check, walk, build for the ray tracer.
void readScene(const plugin::Scene& scene) {
    readSegments(scene);
    // A loaded mesh's colours (scene format 3, inline or from a mesh file): one per vertex, finite
    // (inline ones may pass 1: a scene keeps what it was given, SceneFileTest's "outside [0, 1]").
    for (const plugin::NodeId id : scene.nodeIds()) {
        const auto& mesh = scene.node(id).mesh;
        if (!mesh || mesh->colours.empty()) continue;
        if (mesh->colours.size() != mesh->positions.size()) violation("a loaded mesh's colours are not one per vertex");
        for (const auto& c : mesh->colours)
            for (const float x : c)
                if (!std::isfinite(x)) violation("a loaded mesh has a colour that is not finite");
    }
    const Status checked = plugin::checkScene(scene);
    if (!checked) {
        for (const auto& d : checked.diagnostics())
            if (d.severity == Severity::Error && d.location.empty()) violation("checkScene failed without naming the node: " + d.message);
        return;
    }
    std::size_t visited = 0;
    const Status walked = plugin::walkScene(scene, [&](const plugin::SceneItem&) {
        ++visited;
        return Status(Ok{});
    });
    if (!walked) violation("walkScene failed on a checked scene: " + walked.errorText());
    if (visited == 0) violation("walkScene visited nothing (the root is always visible or hidden as a whole)");
    // A checked scene's curves and surfaces read as NURBS in the world (their checks passed).
    for (plugin::NodeId id : scene.nodeIds()) {
        const std::string& type = scene.node(id).type;
        if (type == "curve" && !plugin::worldCurve(scene, id)) violation("worldCurve failed on a checked scene");
        if (type == "surface" && !plugin::worldSurface(scene, id)) violation("worldSurface failed on a checked scene");
    }
    plugin::Context context;
    expectNamed(raytracer::buildDocumentScene(scene, context), "", "buildDocumentScene");
    // The scene at a time (its animation nodes evaluated): a failure names the node or the time.
    for (double t : {0.0, 0.5, 1e9}) {
        auto evaluated = plugin::sceneAtTime(scene, t);
        expectNamed(evaluated, "", "sceneAtTime");
        if (evaluated && !plugin::checkScene(*evaluated)) violation("sceneAtTime gave a scene checkScene refuses");
    }
}
}  // namespace

std::string sceneFileNameFor(uint8_t selector) { return kSceneNames[selector % kSceneKinds]; }

int runSceneOne(const uint8_t* data, std::size_t size, const fs::path& scratchDir) {
    if (size == 0) return 0;
    const std::size_t kind = data[0] % kSceneKinds;
    const fs::path path = writeFuzzInput(data, size, scratchDir, sceneFileNameFor(data[0]));
    const std::string name = path.filename().string();
    if (kind == 0 || kind == 1) {
        auto loaded = plugin::loadSceneFile(path, kind == 0 ? &nodeTypes() : nullptr);
        expectNamed(loaded, name, "loadSceneFile");
        for (const auto& d : loaded.diagnostics())
            if (d.severity == Severity::Error && d.location.size() >= 10 && d.location.compare(d.location.size() - 10, 10, "/mesh/file") == 0 &&
                d.message.find("mesh file") == std::string::npos)
                violation("a mesh file reference refused without naming the mesh file: " + d.text());
        if (loaded) readScene(loaded->scene);
    } else if (kind == 2) {
        plugin::Context context;
        auto tree = raytracer::importPovFile(path, context);
        expectNamed(tree, "", "importPovFile");
        if (tree) {
            plugin::Scene scene;
            scene.setNodeTypes(&nodeTypes());
            plugin::NodeTree nodes = std::move(*tree);
            scene.assignIds(nodes);
            if (scene.insertTree(std::move(nodes), scene.rootId())) readScene(scene);
        }
    } else if (kind == 3) {
        expectNamed(raytracer::readSceneJson(path), "", "readSceneJson");
    } else {  // a label map node's "segments" text alone
        readSegmentsText(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
    }
    return 0;
}

}  // namespace isolab::fuzz
