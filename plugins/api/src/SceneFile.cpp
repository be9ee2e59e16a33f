// Scene files: versioned JSON (version 1; version 2 adds mesh files and the workspace; version 3
// vertex colours), written atomically, read with JSON-path diagnostics. The mesh files themselves:
// SceneFilePayload.cpp.
#include "isolab/plugin/SceneFile.h"

#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "SceneFilePayload.h"
#include "isolab/geom/AtomicFile.h"
#include "isolab/plugin/Json.h"
#include "isolab/plugin/NodeType.h"

namespace isolab::plugin {

using nlohmann::json;
using MeshPtr = std::shared_ptr<const geom::TriangleMesh>;

namespace {

/// The first version with mesh files and a workspace.
constexpr int kVersionWithPayload = 2;
/// The first version with vertex colours (inline "colours", colour properties in mesh files).
constexpr int kVersionWithColours = 3;
/// A workspace nested deeper is refused: keeping it as text (dump) recurses once per level.
constexpr std::size_t kMaxWorkspaceDepth = 256;

json floatTriples(const std::vector<std::array<float, 3>>& values) {
    json out = json::array();
    for (const auto& v : values)
        for (float c : v) out.push_back(c);
    return out;
}

/// Inline arrays; "colours" only when the mesh has them (a mesh without is what version 1 wrote).
json meshToJson(const geom::TriangleMesh& mesh) {
    json triangles = json::array();
    for (const auto& t : mesh.triangles)
        for (auto i : t) triangles.push_back(i);
    json j{{"positions", floatTriples(mesh.positions)}, {"normals", floatTriples(mesh.normals)}, {"triangles", triangles}};
    if (mesh.hasColours()) j["colours"] = floatTriples(mesh.colours);
    return j;
}

bool anyColours(const Scene& scene) {
    for (NodeId id : scene.nodeIds())
        if (const Node& n = scene.node(id); n.mesh && n.mesh->hasColours()) return true;
    return false;
}

/// Reads a flat array of numbers in groups of three.
template <class T>
bool readTriples(const json& j, std::vector<std::array<T, 3>>& out, std::string& problem) {
    if (!j.is_array() || j.size() % 3 != 0) {
        problem = "needs an array of numbers, a multiple of three long";
        return false;
    }
    out.resize(j.size() / 3);
    for (std::size_t i = 0; i < j.size(); ++i) {
        const json& e = j[i];
        if constexpr (std::is_integral_v<T>) {
            if (!e.is_number_unsigned() || e.get<std::uint64_t>() > UINT32_MAX) {
                problem = "element " + std::to_string(i) + " is not a vertex index";
                return false;
            }
        } else if (!e.is_number()) {
            problem = "element " + std::to_string(i) + " is not a number";
            return false;
        }
        out[i / 3][i % 3] = e.get<T>();
    }
    return true;
}

/// How deep @p j nests (a number: 0, [] or {}: 1), without recursion; stops past the limit.
std::size_t nestingDepth(const json& j) {
    std::size_t deepest = 0;
    std::vector<std::pair<const json*, std::size_t>> stack{{&j, 0}};
    while (!stack.empty() && deepest <= kMaxWorkspaceDepth) {
        const auto [value, depth] = stack.back();
        stack.pop_back();
        if (!value->is_structured()) continue;
        deepest = std::max(deepest, depth + 1);
        for (const json& child : *value) stack.emplace_back(&child, depth + 1);
    }
    return deepest;
}

/// Why @p j cannot be a workspace block (empty: it can).
std::string workspaceProblem(const json& j) {
    if (!j.is_object()) return std::string("the workspace needs a JSON object, not a value of type ") + j.type_name();
    if (nestingDepth(j) > kMaxWorkspaceDepth) return "the workspace nests deeper than " + std::to_string(kMaxWorkspaceDepth) + " levels";
    return {};
}

struct Reader {
    std::string location;
    const NodeTypes* types;
    std::int64_t version;
    detail::SidecarReader sidecars;
    std::vector<Diagnostic> warnings;

    Diagnostic at(const std::string& pointer, const std::string& message) const {
        return {Severity::Error, message, location + ": " + pointer};
    }

    Result<Node> node(const json& j, const std::string& pointer) {
        if (!j.is_object()) return Result<Node>::failure({at(pointer, "a node must be an object")});
        Node n;
        if (!j.contains("id") || !j["id"].is_number_unsigned() || j["id"].get<NodeId>() == kNoNode)
            return Result<Node>::failure({at(pointer + "/id", "needs a positive whole number")});
        n.id = j["id"].get<NodeId>();
        if (!j.contains("type") || !j["type"].is_string() || j["type"].get<std::string>().empty())
            return Result<Node>::failure({at(pointer + "/type", "needs the node type name")});
        n.type = j["type"].get<std::string>();
        if (j.contains("name")) {
            if (!j["name"].is_string()) return Result<Node>::failure({at(pointer + "/name", "needs text")});
            n.name = j["name"].get<std::string>();
        }
        if (j.contains("children")) {
            if (!j["children"].is_array()) return Result<Node>::failure({at(pointer + "/children", "needs an array of node ids")});
            for (std::size_t i = 0; i < j["children"].size(); ++i) {
                const json& c = j["children"][i];
                if (!c.is_number_unsigned()) return Result<Node>::failure({at(pointer + "/children/" + std::to_string(i), "needs a node id")});
                n.children.push_back(c.get<NodeId>());
            }
        }
        const NodeTypeSpec* spec = types ? types->find(n.type) : nullptr;
        if (types && !spec)
            warnings.push_back({Severity::Warning, "node type '" + n.type + "' is not known (is its plugin missing?); kept as it is",
                                location + ": " + pointer + "/type"});
        const std::vector<ParameterSpec> properties = spec ? allProperties(*spec) : std::vector<ParameterSpec>{};
        if (j.contains("properties")) {
            const json& props = j["properties"];
            if (!props.is_object()) return Result<Node>::failure({at(pointer + "/properties", "needs an object")});
            for (const auto& [key, item] : props.items()) {
                const std::string where = pointer + "/properties/" + key;
                const ParameterSpec* property = spec ? findParameter(properties, key) : nullptr;
                if (spec && !property)
                    return Result<Node>::failure({at(where, "unknown property '" + key + "' for node type '" + n.type + "'")});
                auto value = valueFromJson(item, property, location + ": " + where);
                if (!value) return Result<Node>::failure(value.diagnostics());
                n.properties.emplace(key, std::move(*value));
            }
        }
        if (spec) {
            ParameterValues given;
            for (const auto& [key, value] : n.properties) given.set(key, value);
            auto checked = validateParameters(properties, given, location + ": " + pointer);
            if (!checked) return Result<Node>::failure(checked.diagnostics());
            n.properties = checked->all();
        }
        if (j.contains("mesh")) {
            auto mesh = meshPayload(j["mesh"], pointer + "/mesh");
            if (!mesh) return Result<Node>::failureFrom(mesh);
            n.mesh = std::move(*mesh);
        }
        return n;
    }

    /// A node's "mesh": inline arrays, or (version 2) a mesh file.
    Result<MeshPtr> meshPayload(const json& m, const std::string& pointer) {
        if (!m.is_object()) return Result<MeshPtr>::failure({at(pointer, "needs an object")});
        if (m.contains("file")) {
            if (version < kVersionWithPayload)
                return Result<MeshPtr>::failure({at(pointer + "/file", "mesh files need scene format version 2 (this file is version " +
                                                                          std::to_string(version) + ")")});
            if (m.contains("positions") || m.contains("normals") || m.contains("colours"))
                return Result<MeshPtr>::failure({at(pointer, "has both a mesh file and inline positions, normals or colours")});
            return sidecars.read(m, location, pointer, warnings);
        }
        auto mesh = std::make_shared<geom::TriangleMesh>();
        std::string problem;
        if (!readTriples(m.value("positions", json::array()), mesh->positions, problem))
            return Result<MeshPtr>::failure({at(pointer + "/positions", problem)});
        if (!readTriples(m.value("normals", json::array()), mesh->normals, problem))
            return Result<MeshPtr>::failure({at(pointer + "/normals", problem)});
        if (!readTriples(m.value("triangles", json::array()), mesh->triangles, problem))
            return Result<MeshPtr>::failure({at(pointer + "/triangles", problem)});
        if (!mesh->normals.empty() && mesh->normals.size() != mesh->positions.size())
            return Result<MeshPtr>::failure({at(pointer + "/normals", "needs one normal per position")});
        if (m.contains("colours")) {
            if (version < kVersionWithColours)
                return Result<MeshPtr>::failure({at(pointer + "/colours", "vertex colours need scene format version 3 (this file is version " +
                                                                             std::to_string(version) + ")")});
            if (!readTriples(m["colours"], mesh->colours, problem)) return Result<MeshPtr>::failure({at(pointer + "/colours", problem)});
            if (mesh->colours.size() != mesh->positions.size())
                return Result<MeshPtr>::failure({at(pointer + "/colours", "needs one colour (r, g, b) per position")});
        }
        for (std::size_t t = 0; t < mesh->triangles.size(); ++t)
            for (auto index : mesh->triangles[t])
                if (index >= mesh->positions.size())
                    return Result<MeshPtr>::failure({at(pointer + "/triangles", "triangle " + std::to_string(t) + " uses vertex " +
                                                                                  std::to_string(index) + " of " +
                                                                                  std::to_string(mesh->positions.size()))});
        return MeshPtr(std::move(mesh));
    }
};

/// The file's text. One line per node: compact, yet a change to one node is a one-line diff.
/// @p meshJson gives a node's "mesh" (inline arrays or a mesh file reference); @p workspace is
/// the workspace block's JSON text, or empty.
template <class MeshJson>
std::string sceneText(const Scene& scene, int version, const MeshJson& meshJson, const std::string& workspace) {
    json nodes = json::array();
    for (NodeId id : scene.nodeIds()) {
        const Node& n = scene.node(id);
        json j{{"id", n.id}, {"type", n.type}, {"name", n.name}, {"children", n.children}};
        json props = json::object();
        for (const auto& [key, value] : n.properties) props[key] = valueToJson(value);
        j["properties"] = props;
        if (n.mesh) j["mesh"] = meshJson(n);
        nodes.push_back(std::move(j));
    }
    std::string text = "{\"format\": " + json(kSceneFormatName).dump() + ", \"version\": " + std::to_string(version) +
                       ", \"generator\": \"Isolab\", \"root\": " + std::to_string(scene.rootId()) +
                       ", \"next_id\": " + std::to_string(scene.nextId()) + ",\n \"nodes\": [\n";
    for (std::size_t i = 0; i < nodes.size(); ++i) text += "  " + nodes[i].dump() + (i + 1 < nodes.size() ? ",\n" : "\n");
    text += " ]";
    if (!workspace.empty()) text += ",\n \"workspace\": " + workspace;
    text += "}\n";
    return text;
}

/// The scene of a scene file's contents, with the diagnostics (the workspace dropped).
Result<Scene> sceneOnly(Result<SceneFileContents> contents) {
    if (!contents) return Result<Scene>::failureFrom(contents);
    return Result<Scene>(std::move(contents->scene), contents.diagnostics());
}

}  // namespace

std::string sceneToJson(const Scene& scene) {
    return sceneText(scene, anyColours(scene) ? kVersionWithColours : 1, [](const Node& n) { return meshToJson(*n.mesh); }, std::string());
}

Result<SceneFileContents> sceneFileFromJson(std::string_view text, const std::string& location, const NodeTypes* types,
                                            const std::filesystem::path& baseDir) {
    using R = Result<SceneFileContents>;
    json j;
    try {
        j = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        return R::failure(std::string("not valid JSON: ") + e.what(), location);
    }
    // find, not value(): value() throws when "format" is there but not text.
    if (!j.is_object() || j.find("format") == j.end() || *j.find("format") != kSceneFormatName)
        return R::failure(std::string("not an Isolab scene (no \"format\": \"") + kSceneFormatName + "\")", location);
    if (!j.contains("version") || !j["version"].is_number_integer())
        return R::failure("no format version", location + ": /version");
    const auto version = j["version"].get<std::int64_t>();
    if (version > kSceneFormatVersion)
        return R::failure("scene format version " + std::to_string(version) + " is newer than this Isolab reads (up to " +
                              std::to_string(kSceneFormatVersion) + "); open it with a newer Isolab",
                          location + ": /version");
    if (version < 1) return R::failure("invalid scene format version " + std::to_string(version), location + ": /version");
    if (!j.contains("nodes") || !j["nodes"].is_array()) return R::failure("needs an array of nodes", location + ": /nodes");
    if (!j.contains("root") || !j["root"].is_number_unsigned()) return R::failure("needs the root node id", location + ": /root");
    if (!j.contains("next_id") || !j["next_id"].is_number_unsigned())
        return R::failure("needs the next node id", location + ": /next_id");
    SceneFileContents contents;
    if (const auto workspace = j.find("workspace"); workspace != j.end()) {
        if (version < kVersionWithPayload)
            return R::failure("a workspace needs scene format version 2 (this file is version " + std::to_string(version) + ")",
                              location + ": /workspace");
        if (const std::string problem = workspaceProblem(*workspace); !problem.empty()) return R::failure(problem, location + ": /workspace");
        contents.workspace = workspace->dump();
    }
    Reader reader{location, types, version, detail::SidecarReader(baseDir), {}};
    std::vector<Node> nodes;
    for (std::size_t i = 0; i < j["nodes"].size(); ++i) {
        auto n = reader.node(j["nodes"][i], "/nodes/" + std::to_string(i));
        if (!n) return R::failureFrom(n);
        nodes.push_back(std::move(*n));
    }
    if (auto ok = contents.scene.reset(std::move(nodes), j["root"].get<NodeId>(), j["next_id"].get<NodeId>()); !ok)
        return R::failure(ok.errorText(), location + ": /nodes");
    return R(std::move(contents), std::move(reader.warnings));
}

Result<Scene> sceneFromJson(std::string_view text, const std::string& location, const NodeTypes* types) {
    return sceneOnly(sceneFileFromJson(text, location, types, {}));
}


Status saveScene(const Scene& scene, const std::filesystem::path& path, const SceneWriteOptions& options) {
    const std::string where = path.string();
    std::string workspace;
    if (!options.workspace.empty()) {
        json block;
        try {
            block = json::parse(options.workspace);
        } catch (const json::parse_error& e) {
            return Status::failure(std::string("the workspace is not valid JSON: ") + e.what(), where);
        }
        if (const std::string problem = workspaceProblem(block); !problem.empty()) return Status::failure(problem, where);
        workspace = block.dump();
    }
    detail::SidecarPlan sidecars(path);
    std::map<NodeId, std::string> files;
    if (options.meshSidecars)
        for (NodeId id : scene.nodeIds())
            if (const Node& n = scene.node(id); n.mesh)
                if (std::string file = sidecars.add(n.mesh); !file.empty()) files.emplace(id, std::move(file));
    const int version = anyColours(scene) ? kVersionWithColours : files.empty() && workspace.empty() ? 1 : kVersionWithPayload;
    std::string text;
    try {
        text = sceneText(scene, version, [&files](const Node& n) {
            const auto file = files.find(n.id);
            if (file == files.end()) return meshToJson(*n.mesh);
            return json{{"file", file->second}, {"vertices", n.mesh->vertexCount()}, {"triangles", n.mesh->triangleCount()}};
        }, workspace);
    } catch (const json::exception& e) {  // text that is not UTF-8 (a name, a property, the file name)
        return Status::failure(std::string("cannot write the scene as JSON: ") + e.what(), where);
    }

    // Mesh files first, then the scene file that names them; the old ones after it.
    if (auto written = sidecars.write(); !written) return written;
    AtomicFile file(path);
    Status written = file.open();
    if (written) {
        file.write(text.data(), text.size());
        written = file.commit();
    }
    if (!written) {
        sidecars.rollBack();
        return written;
    }
    return Status(Ok{}, sidecars.removeStale());
}

Result<SceneFileContents> loadSceneFile(const std::filesystem::path& path, const NodeTypes* types) {
    using R = Result<SceneFileContents>;
    std::ifstream in(path, std::ios::binary);
    if (!in) return R::failure("cannot open the file", path.string());
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) return R::failure("read error", path.string());
    return sceneFileFromJson(text.str(), path.string(), types, path.has_parent_path() ? path.parent_path() : std::filesystem::path("."));
}

Result<Scene> loadScene(const std::filesystem::path& path, const NodeTypes* types) { return sceneOnly(loadSceneFile(path, types)); }

}  // namespace isolab::plugin
