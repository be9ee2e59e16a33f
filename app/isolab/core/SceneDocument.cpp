// The document's clinical content as scene nodes: the volume node and its isosurface layers.
#include "SceneDocument.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "isolab/geom/Srgb.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::app {

using namespace plugin;

namespace {

// The 3-D view's look (SurfaceView: specular 0.35, power 30), so renders match the view.
constexpr double kSpecular = 0.35;
constexpr double kShininess = 30;

}  // namespace

double linearFromDisplay(double c) { return geom::linearFromSrgb(c); }

double displayFromLinear(double c) { return geom::srgbFromLinear(c); }

std::vector<NodeId> documentVolumeNodes(const Scene& scene) {
    std::vector<NodeId> out;
    for (NodeId child : scene.node(scene.rootId()).children)
        if (scene.node(child).type == "volume") out.push_back(child);
    return out;
}

NodeId reserveNodeId(Scene& scene) {
    NodeTree reserve = singleNode("group", "");
    scene.assignIds(reserve);
    return reserve.nodes[0].id;
}

Result<VolumeNodeData> volumeNodeData(const Scene& scene, NodeId id, const std::filesystem::path& folder) {
    using R = Result<VolumeNodeData>;
    const Node& node = scene.node(id);
    auto path = textProperty(node, "path", "");
    auto series = textProperty(node, "series", "");
    auto index = realProperty(node, "volume_index", 0);
    if (!path) return R::failureFrom(path);
    if (!series) return R::failureFrom(series);
    if (!index) return R::failureFrom(index);
    if (path->empty()) return R::failure("names no file (property 'path')", describeNode(node));
    VolumeNodeData out;
    out.path = *path;
    if (out.path.is_relative()) out.path = folder / out.path;
    out.path = out.path.lexically_normal();
    out.series = *series;
    out.volumeIndex = std::max(0, static_cast<int>(*index));
    return out;
}

NodeTree volumeNodeTree(const std::string& name, const std::string& path, const std::string& series, int volumeIndex) {
    return singleNode("volume", name,
                      {{"path", path}, {"series", series}, {"volume_index", static_cast<std::int64_t>(std::max(volumeIndex, 0))}});
}

NodeId overlayNode(const Scene& scene, NodeId volume) {
    if (!scene.contains(volume)) return kNoNode;
    for (NodeId child : scene.node(volume).children)
        if (scene.node(child).type == "overlay") return child;
    return kNoNode;
}

NodeTree overlayNodeTree(const std::string& name, const std::string& path, const std::string& series, std::shared_ptr<const volume::Volume> voxels) {
    NodeTree tree = singleNode("overlay", name, {{"path", path}, {"series", series}, {"volume_index", std::int64_t{0}}});
    tree.nodes[0].volume = std::move(voxels);
    return tree;
}

LayerProperties layerProperties(const SurfaceLayer& layer) {
    const nlohmann::json parameters = {{"level", layer.level},
                                       {"smooth", layer.post.smoothIterations},
                                       {"decimate", layer.post.decimateFraction},
                                       {"largest", layer.post.largest}};
    LayerProperties out;
    out.parameters = parameters.dump();
    out.diffuse = {linearFromDisplay(layer.colour[0]), linearFromDisplay(layer.colour[1]), linearFromDisplay(layer.colour[2])};
    out.transparency = std::clamp(1.0 - layer.opacity, 0.0, 1.0);
    return out;
}

NodeTree layerTree(const SurfaceLayer& layer, NodeId materialId) {
    const LayerProperties p = layerProperties(layer);
    NodeTree tree = singleNode("mesh", layer.name,
                               {{"source", std::string("isosurface")},
                                {"algorithm", std::string(kIsosurfaceAlgorithm)},
                                {"parameters", p.parameters},
                                {"visible", layer.visible},
                                {"material", NodeRef{materialId}}},
                               layer.mesh);
    tree.nodes[0].id = static_cast<NodeId>(layer.id);
    Node material = singleNode("material", layer.name + " material",
                               {{"diffuse", p.diffuse},
                                {"specular", Vec3{kSpecular, kSpecular, kSpecular}},
                                {"shininess", kShininess},
                                {"transparency", p.transparency}})
                        .nodes[0];
    material.id = materialId;
    tree.nodes[0].children.push_back(materialId);
    tree.nodes.push_back(std::move(material));
    return tree;
}

bool isLayerNode(const Scene& scene, NodeId id) {
    const Node* node = scene.find(id);
    if (!node || node->type != "mesh" || node->parent == kNoNode) return false;
    const Node& parent = scene.node(node->parent);
    return parent.type == "volume" && parent.parent == scene.rootId();
}

Result<SurfaceLayer> layerFromNode(const Scene& scene, NodeId id) {
    using R = Result<SurfaceLayer>;
    const Node& node = scene.node(id);
    const std::string where = describeNode(node);
    SurfaceLayer layer;
    layer.id = static_cast<int>(id);
    layer.name = node.name;
    layer.mesh = node.mesh;
    auto visible = boolProperty(node, "visible", true);
    if (!visible) return R::failureFrom(visible);
    layer.visible = *visible;
    auto baked = boolProperty(node, "baked_lighting", false);
    if (!baked) return R::failureFrom(baked);
    layer.bakedLighting = *baked;
    std::vector<Diagnostic> warnings;
    auto text = textProperty(node, "parameters", "");
    if (!text) return R::failureFrom(text);
    if (!text->empty()) {
        const auto json = nlohmann::json::parse(*text, nullptr, false);
        if (json.is_discarded() || !json.is_object()) return R::failure("the isosurface parameters are not a JSON object", where);
        const auto number = [&](const char* key, double fallback) -> Result<double> {
            if (!json.contains(key)) return fallback;
            if (!json.at(key).is_number()) return Result<double>::failure(std::string("parameter '") + key + "' is not a number", where);
            return json.at(key).get<double>();
        };
        auto level = number("level", 0), smooth = number("smooth", 0), decimate = number("decimate", 1);
        for (const auto* r : {&level, &smooth, &decimate})
            if (!*r) return R::failureFrom(*r);
        if (!std::isfinite(*level)) return R::failure("parameter 'level' is not a finite number", where);
        if (!(*smooth >= 0 && *smooth <= 10000) || !(*decimate > 0 && *decimate <= 1))
            return R::failure("smooth must be from 0 to 10000 and decimate in (0, 1]", where);
        layer.level = *level;
        layer.post.smoothIterations = static_cast<int>(std::lround(*smooth));
        layer.post.decimateFraction = *decimate;
        if (json.contains("largest")) {
            if (!json.at("largest").is_boolean()) return R::failure("parameter 'largest' is not true or false", where);
            layer.post.largest = json.at("largest").get<bool>();
        }
    } else {
        warnings.push_back({Severity::Warning, "records no isosurface level (property 'parameters'): level 0", where});
    }
    auto material = ownMaterial(scene, node);
    if (!material) return R::failureFrom(material);
    if (*material) {
        auto desc = materialFromNode(**material);
        if (!desc) return R::failureFrom(desc);
        layer.colour = {displayFromLinear(desc->diffuse[0]), displayFromLinear(desc->diffuse[1]), displayFromLinear(desc->diffuse[2])};
        layer.opacity = std::clamp(1.0 - desc->transparency, 0.0, 1.0);
    }
    return R(std::move(layer), std::move(warnings));
}

}  // namespace isolab::app
