// STEP and IGES files as scene nodes (SplineAlgorithms.h): the registry's scene importer and
// exporter, so File > Import/Export, isolab-view and every other host read and write them.
#include "SplineAlgorithms.h"
#include "SplineSupport.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::splines {

using namespace plugin;

namespace {

/// The tessellation tolerance of imported surfaces' mesh payloads (what the views draw), mm.
constexpr double kImportToleranceMm = 0.01;

Result<NodeTree> importFile(const std::filesystem::path& path, Context& context) {
    auto shapes = readExchange(path);
    if (!shapes) return Result<NodeTree>::failureFrom(shapes);
    for (const Diagnostic& d : shapes.diagnostics())
        if (d.severity == Severity::Warning) context.warn(d.message, d.location);
    NodeTree tree;
    tree.nodes.push_back(singleNode("group", path.filename().string()).nodes.front());
    tree.nodes[0].id = 1;
    for (std::size_t i = 0; i < shapes->size(); ++i) {
        if (!context.progress(double(i) / double(shapes->size()), "tessellating"))
            return Result<NodeTree>::failure({cancelledDiagnostic("splines.import")});
        const SplineShape& shape = (*shapes)[i];
        const std::string name = shape.name.empty() ? (shape.isCurve() ? "curve " : "surface ") + std::to_string(i + 1) : shape.name;
        Node node;
        if (shape.isCurve()) {
            node = singleNode("curve", name, curveNodeProperties(shape.curve())).nodes.front();
        } else {
            auto mesh = geom::tessellateSurface(shape.surface(), {.chordalToleranceMm = kImportToleranceMm, .threads = 0});
            if (!mesh) return Result<NodeTree>::failure(path.string() + ": surface " + std::to_string(i + 1) + ": " + mesh.errorText());
            node = singleNode("surface", name, surfaceNodeProperties(shape.surface()),
                              std::make_shared<const geom::TriangleMesh>(std::move(mesh->mesh)))
                       .nodes.front();
        }
        node.id = static_cast<NodeId>(tree.nodes.size() + 1);
        node.parent = 1;
        tree.nodes[0].children.push_back(node.id);
        tree.nodes.push_back(std::move(node));
    }
    return tree;
}

Status exportFile(const Scene& scene, NodeId subtree, const std::filesystem::path& path, Context& context) {
    std::vector<SplineShape> shapes;
    Status failed = Ok{};
    const auto visit = [&](auto& self, NodeId id) -> void {
        if (!failed) return;
        const Node* node = scene.find(id);
        if (!node) return;
        if (node->type == "curve") {
            auto curve = worldCurve(scene, id);
            if (!curve) failed = Status::failureFrom(curve);
            else shapes.push_back({node->name, curve->curve});
        } else if (node->type == "surface") {
            auto surface = worldSurface(scene, id);
            if (!surface) failed = Status::failureFrom(surface);
            else shapes.push_back({node->name, surface->surface});
        }
        for (NodeId child : node->children) self(self, child);
    };
    visit(visit, subtree == kNoNode ? scene.rootId() : subtree);
    if (!failed) return failed;
    if (shapes.empty()) return Status::failure("nothing to export: there are no curve or surface nodes", path.string());
    context.progress(0.5, "writing");
    return writeExchange(shapes, path);
}

}  // namespace

SceneImporter makeExchangeImporter() {
    return {.id = "splines.exchange", .label = "STEP or IGES curves and surfaces", .extensions = kExchangeExtensions, .read = importFile};
}

SceneExporter makeExchangeExporter() {
    return {.id = "splines.exchange", .label = "STEP or IGES curves and surfaces", .extensions = kExchangeExtensions, .write = exportFile};
}

}  // namespace isolab::splines
