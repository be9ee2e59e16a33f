#include "SceneDocument.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

namespace isolab::app {

using namespace plugin;

namespace {

// The 3-D view's look (as RenderDock's assembly: specular 0.35, power 30).
constexpr double kSpecular = 0.35;
constexpr double kShininess = 30;

const std::string* textOf(const Node& node, const std::string& key) {
    const Value* v = node.property(key);
    return v ? std::get_if<std::string>(v) : nullptr;
}

double realOf(const Node& node, const std::string& key, double fallback) {
    const Value* v = node.property(key);
    if (!v) return fallback;
    if (const auto* d = std::get_if<double>(v)) return *d;
    if (const auto* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
    return fallback;
}

std::string describe(const Node& node) {
    return "node " + std::to_string(node.id) + (node.name.empty() ? std::string() : " '" + node.name + "'");
}

}  // namespace

double linearFromDisplay(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double displayFromLinear(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

Status addVolumeNodes(Scene& scene, const SceneVolume& volume) {
    NodeTree tree = singleNode("volume", volume.name, {{"path", volume.path}, {"series", volume.series}});
    std::vector<const SurfaceLayer*> layers;
    for (const auto& layer : volume.layers) {
        if (!layer.mesh) continue;
        nlohmann::json parameters = {{"level", layer.level},
                                     {"smooth", layer.post.smoothIterations},
                                     {"decimate", layer.post.decimateFraction},
                                     {"largest", layer.post.largest}};
        NodeTree mesh = singleNode("mesh", layer.name,
                                   {{"source", std::string("isosurface")},
                                    {"algorithm", std::string(kIsosurfaceAlgorithm)},
                                    {"parameters", parameters.dump()},
                                    {"visible", layer.visible}},
                                   layer.mesh);
        mesh.nodes[0].id = static_cast<NodeId>(layers.size() + 1);  // tree-local ids, renumbered below
        tree.nodes[0].children.push_back(mesh.nodes[0].id);
        tree.nodes.push_back(std::move(mesh.nodes[0]));
        layers.push_back(&layer);
    }
    scene.assignIds(tree);
    std::vector<NodeId> meshIds;
    for (std::size_t i = 1; i < tree.nodes.size(); ++i) meshIds.push_back(tree.nodes[i].id);
    if (auto ok = scene.insertTree(std::move(tree), scene.rootId()); !ok) return ok;
    // The materials, after the volume (no reference inside the tree to renumber).
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const SurfaceLayer& layer = *layers[i];
        const Vec3 diffuse{linearFromDisplay(layer.colour[0]), linearFromDisplay(layer.colour[1]), linearFromDisplay(layer.colour[2])};
        NodeTree material = singleNode("material", layer.name + " material",
                                       {{"diffuse", diffuse},
                                        {"specular", Vec3{kSpecular, kSpecular, kSpecular}},
                                        {"shininess", kShininess},
                                        {"transparency", std::clamp(1.0 - layer.opacity, 0.0, 1.0)}});
        scene.assignIds(material);
        const NodeId materialId = material.nodes[0].id;
        if (auto ok = scene.insertTree(std::move(material), scene.rootId()); !ok) return ok;
        if (auto ok = scene.setProperty(meshIds[i], "material", Value(NodeRef{materialId})); !ok) return Status::failureFrom(ok);
    }
    return Ok{};
}

std::vector<NodeId> documentVolumeNodes(const Scene& scene) {
    std::vector<NodeId> out;
    for (NodeId child : scene.node(scene.rootId()).children)
        if (scene.node(child).type == "volume") out.push_back(child);
    return out;
}

Result<SceneVolume> volumeFromNode(const Scene& scene, NodeId id) {
    const Node& node = scene.node(id);
    SceneVolume out;
    out.name = node.name;
    if (const std::string* path = textOf(node, "path")) out.path = *path;
    if (const std::string* series = textOf(node, "series")) out.series = *series;
    if (out.path.empty()) return Result<SceneVolume>::failure("the volume " + describe(node) + " names no file (property 'path')");
    std::vector<Diagnostic> warnings;
    for (NodeId childId : node.children) {
        const Node& child = scene.node(childId);
        if (child.type != "mesh" || !child.mesh) {
            warnings.push_back({Severity::Warning, "not an isosurface (a mesh node with a mesh): not opened as a layer", describe(child)});
            continue;
        }
        SurfaceLayer layer;
        layer.name = child.name;
        layer.mesh = child.mesh;
        if (const Value* v = child.property("visible"); v && std::holds_alternative<bool>(*v)) layer.visible = std::get<bool>(*v);
        if (const std::string* text = textOf(child, "parameters")) {
            const auto json = nlohmann::json::parse(*text, nullptr, false);
            if (json.is_discarded() || !json.is_object())
                return Result<SceneVolume>::failure("the isosurface parameters are not a JSON object", describe(child));
            const auto number = [&](const char* key, double fallback) -> Result<double> {
                if (!json.contains(key)) return fallback;
                if (!json.at(key).is_number()) return Result<double>::failure(std::string("parameter '") + key + "' is not a number", describe(child));
                return json.at(key).get<double>();
            };
            auto level = number("level", 0), smooth = number("smooth", 0), decimate = number("decimate", 1);
            for (const auto* r : {&level, &smooth, &decimate})
                if (!*r) return Result<SceneVolume>::failureFrom(*r);
            if (*smooth < 0 || *decimate <= 0 || *decimate > 1)
                return Result<SceneVolume>::failure("smooth must be >= 0 and decimate in (0, 1]", describe(child));
            layer.level = *level;
            layer.post.smoothIterations = static_cast<int>(std::lround(*smooth));
            layer.post.decimateFraction = *decimate;
            if (json.contains("largest")) {
                if (!json.at("largest").is_boolean())
                    return Result<SceneVolume>::failure("parameter 'largest' is not true or false", describe(child));
                layer.post.largest = json.at("largest").get<bool>();
            }
        } else {
            warnings.push_back({Severity::Warning, "records no isosurface level (property 'parameters'): level 0", describe(child)});
        }
        if (const Value* v = child.property("material"); v && std::holds_alternative<NodeRef>(*v)) {
            if (const Node* material = scene.find(std::get<NodeRef>(*v).id); material && material->type == "material") {
                if (const Value* d = material->property("diffuse"); d && std::holds_alternative<Vec3>(*d)) {
                    const Vec3& c = std::get<Vec3>(*d);
                    layer.colour = {displayFromLinear(c[0]), displayFromLinear(c[1]), displayFromLinear(c[2])};
                }
                layer.opacity = std::clamp(1.0 - realOf(*material, "transparency", 0.0), 0.0, 1.0);
            }
        }
        out.layers.push_back(std::move(layer));
    }
    return Result<SceneVolume>(std::move(out), std::move(warnings));
}

std::vector<Node> nodesWithout(const Scene& scene, const std::vector<NodeId>& volumes) {
    std::set<NodeId> dropped;
    for (NodeId v : volumes)
        for (NodeId id : scene.nodeIds())
            if (scene.isInSubtree(id, v)) dropped.insert(id);
    // Materials referred to by the dropped nodes alone go with them.
    std::set<NodeId> referencedByDropped, referencedByKept;
    for (NodeId id : scene.nodeIds())
        for (const auto& [key, value] : scene.node(id).properties)
            if (const auto* ref = std::get_if<NodeRef>(&value)) (dropped.count(id) ? referencedByDropped : referencedByKept).insert(ref->id);
    for (NodeId m : referencedByDropped) {
        const Node* material = scene.find(m);
        if (material && material->type == "material" && material->children.empty() && m != scene.rootId() && !referencedByKept.count(m))
            dropped.insert(m);
    }
    std::vector<Node> nodes;
    for (NodeId id : scene.nodeIds()) {
        if (dropped.count(id)) continue;
        Node n = scene.node(id);
        n.children.erase(std::remove_if(n.children.begin(), n.children.end(), [&](NodeId c) { return dropped.count(c) != 0; }), n.children.end());
        nodes.push_back(std::move(n));
    }
    return nodes;
}

}  // namespace isolab::app
