// Scene files: versioned JSON, written atomically, read with JSON-path diagnostics.
#include "isolab/plugin/SceneFile.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "isolab/geom/AtomicFile.h"
#include "isolab/plugin/Json.h"
#include "isolab/plugin/NodeType.h"

namespace isolab::plugin {

using nlohmann::json;

namespace {

json meshToJson(const geom::TriangleMesh& mesh) {
    json positions = json::array(), normals = json::array(), triangles = json::array();
    for (const auto& p : mesh.positions)
        for (float c : p) positions.push_back(c);
    for (const auto& n : mesh.normals)
        for (float c : n) normals.push_back(c);
    for (const auto& t : mesh.triangles)
        for (auto i : t) triangles.push_back(i);
    return {{"positions", positions}, {"normals", normals}, {"triangles", triangles}};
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

struct Reader {
    std::string location;
    const NodeTypes* types;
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
            const json& m = j["mesh"];
            auto mesh = std::make_shared<geom::TriangleMesh>();
            std::string problem;
            if (!m.is_object()) return Result<Node>::failure({at(pointer + "/mesh", "needs an object")});
            if (!readTriples(m.value("positions", json::array()), mesh->positions, problem))
                return Result<Node>::failure({at(pointer + "/mesh/positions", problem)});
            if (!readTriples(m.value("normals", json::array()), mesh->normals, problem))
                return Result<Node>::failure({at(pointer + "/mesh/normals", problem)});
            if (!readTriples(m.value("triangles", json::array()), mesh->triangles, problem))
                return Result<Node>::failure({at(pointer + "/mesh/triangles", problem)});
            if (!mesh->normals.empty() && mesh->normals.size() != mesh->positions.size())
                return Result<Node>::failure({at(pointer + "/mesh/normals", "needs one normal per position")});
            for (std::size_t t = 0; t < mesh->triangles.size(); ++t)
                for (auto index : mesh->triangles[t])
                    if (index >= mesh->positions.size())
                        return Result<Node>::failure({at(pointer + "/mesh/triangles", "triangle " + std::to_string(t) + " uses vertex " +
                                                                                          std::to_string(index) + " of " +
                                                                                          std::to_string(mesh->positions.size()))});
            n.mesh = std::move(mesh);
        }
        return n;
    }
};

}  // namespace

std::string sceneToJson(const Scene& scene) {
    json nodes = json::array();
    for (NodeId id : scene.nodeIds()) {
        const Node& n = scene.node(id);
        json j{{"id", n.id}, {"type", n.type}, {"name", n.name}, {"children", n.children}};
        json props = json::object();
        for (const auto& [key, value] : n.properties) props[key] = valueToJson(value);
        j["properties"] = props;
        if (n.mesh) j["mesh"] = meshToJson(*n.mesh);
        nodes.push_back(std::move(j));
    }
    // One line per node: compact, yet a change to one node is a one-line diff.
    std::string text = "{\"format\": " + json(kSceneFormatName).dump() + ", \"version\": " + std::to_string(kSceneFormatVersion) +
                       ", \"generator\": \"Isolab\", \"root\": " + std::to_string(scene.rootId()) +
                       ", \"next_id\": " + std::to_string(scene.nextId()) + ",\n \"nodes\": [\n";
    for (std::size_t i = 0; i < nodes.size(); ++i) text += "  " + nodes[i].dump() + (i + 1 < nodes.size() ? ",\n" : "\n");
    text += " ]}\n";
    return text;
}

Result<Scene> sceneFromJson(std::string_view text, const std::string& location, const NodeTypes* types) {
    json j;
    try {
        j = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        return Result<Scene>::failure(std::string("not valid JSON: ") + e.what(), location);
    }
    if (!j.is_object() || j.value("format", std::string()) != kSceneFormatName)
        return Result<Scene>::failure(std::string("not an Isolab scene (no \"format\": \"") + kSceneFormatName + "\")", location);
    if (!j.contains("version") || !j["version"].is_number_integer())
        return Result<Scene>::failure("no format version", location + ": /version");
    const auto version = j["version"].get<std::int64_t>();
    if (version > kSceneFormatVersion)
        return Result<Scene>::failure("scene format version " + std::to_string(version) + " is newer than this Isolab reads (up to " +
                                          std::to_string(kSceneFormatVersion) + "); open it with a newer Isolab",
                                      location + ": /version");
    if (version < 1) return Result<Scene>::failure("invalid scene format version " + std::to_string(version), location + ": /version");
    if (!j.contains("nodes") || !j["nodes"].is_array()) return Result<Scene>::failure("needs an array of nodes", location + ": /nodes");
    if (!j.contains("root") || !j["root"].is_number_unsigned()) return Result<Scene>::failure("needs the root node id", location + ": /root");
    if (!j.contains("next_id") || !j["next_id"].is_number_unsigned())
        return Result<Scene>::failure("needs the next node id", location + ": /next_id");
    Reader reader{location, types, {}};
    std::vector<Node> nodes;
    for (std::size_t i = 0; i < j["nodes"].size(); ++i) {
        auto n = reader.node(j["nodes"][i], "/nodes/" + std::to_string(i));
        if (!n) return Result<Scene>::failureFrom(n);
        nodes.push_back(std::move(*n));
    }
    Scene scene;
    if (auto ok = scene.reset(std::move(nodes), j["root"].get<NodeId>(), j["next_id"].get<NodeId>()); !ok)
        return Result<Scene>::failure(ok.errorText(), location + ": /nodes");
    return Result<Scene>(std::move(scene), std::move(reader.warnings));
}

Status saveScene(const Scene& scene, const std::filesystem::path& path) {
    const std::string text = sceneToJson(scene);
    AtomicFile file(path);
    if (auto ok = file.open(); !ok) return ok;
    file.write(text.data(), text.size());
    return file.commit();
}

Result<Scene> loadScene(const std::filesystem::path& path, const NodeTypes* types) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Result<Scene>::failure("cannot open the file", path.string());
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) return Result<Scene>::failure("read error", path.string());
    return sceneFromJson(text.str(), path.string(), types);
}

}  // namespace isolab::plugin
