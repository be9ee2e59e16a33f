// The spline an algorithm works on: a file's shape or a document node (SplineSource.h).
#include "SplineSource.h"

#include "SplineSupport.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::splines {

using namespace plugin;

std::vector<ParameterSpec> sourceParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions(kExchangeExtensions).makeOptional()
            .withHelp("a STEP or IGES file (or give --node)"),
        param::nodeRef("node").makeOptional().withHelp("a curve or surface node of the document (--scene DOC.json on the command line)"),
        param::integer("index", 0).withRange(0, 1000000).withHelp("which curve or surface of the file, from 0 in file order"),
    };
}

Result<SplineSource> splineSource(const ParameterValues& values, Context& context, const std::string& algorithmId, bool world) {
    using R = Result<SplineSource>;
    const bool hasInput = values.has("input"), hasNode = values.has("node");
    if (hasInput == hasNode)
        return R::failure({parameterError(hasInput ? "node" : "input", hasInput ? "and --input exclude each other: give one"
                                                                                : "is required (a STEP or IGES file), or --node with --scene",
                                          algorithmId)});
    SplineSource source;
    if (hasInput) {
        auto shapes = readExchange(values.getString("input"));
        if (!shapes) return R::failureFrom(shapes);
        source.shapes = std::move(*shapes);
        const auto index = static_cast<std::size_t>(values.getInt("index"));
        if (index >= source.shapes.size())
            return R::failure({parameterError("index", "is " + std::to_string(index) + ", but " + values.getString("input") + " holds " +
                                                           std::to_string(source.shapes.size()) + " curves and surfaces",
                                              algorithmId)});
        source.index = index;
        return source;
    }
    const Scene* scene = context.scene();
    if (!scene) return R::failure({parameterError("node", "needs a document (--scene DOC.json)", algorithmId)});
    const NodeId id = values.getNodeRef("node").id;
    const Node* node = scene->find(id);
    if (!node) return R::failure({parameterError("node", "is " + std::to_string(id) + ": the document has no such node", algorithmId)});
    source.node = id;
    if (node->type == "curve") {
        auto desc = world ? worldCurve(*scene, id) : curveFromNode(*node);
        if (!desc) return R::failureFrom(desc);
        source.shapes.push_back({node->name, desc->curve});
    } else if (node->type == "surface") {
        auto desc = world ? worldSurface(*scene, id) : surfaceFromNode(*node);
        if (!desc) return R::failureFrom(desc);
        source.shapes.push_back({node->name, desc->surface});
    } else {
        return R::failure({parameterError("node", "is " + describeNode(*node) + ", not a curve or surface", algorithmId)});
    }
    return source;
}

}  // namespace isolab::splines
