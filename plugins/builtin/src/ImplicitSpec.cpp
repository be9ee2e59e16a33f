// Strict parsing of the implicit-surface spec (docs/implicit-spec.md), through the one spec reader
// of plugins/shared (SpecReader.h): the same checks and JSON-pointer messages as the CSG and sweep
// specs.
#include "ImplicitSpec.h"

#include <algorithm>

#include "isolab/spec/SpecReader.h"

namespace isolab::builtin {
namespace {

using nlohmann::json;
using spec::ObjectReader;
using spec::Range;
using spec::SpecError;

[[noreturn]] void error(const std::string& path, const std::string& message) { throw SpecError{path, message}; }

geom::Vec3d vec3(ObjectReader& r, const std::string& key) {
    const auto v = r.numbers(key, 3);
    return {v[0], v[1], v[2]};
}

geom::ImplicitSource parseSource(const json& j, const std::string& path) {
    ObjectReader r(j, path);
    geom::ImplicitSource s;
    const std::string type = r.text("type");
    const std::string kernel = r.text("kernel");
    auto k = geom::implicitKernelFromName(kernel);
    if (!k) error(r.pathOf("kernel"), "unknown kernel \"" + kernel + "\" (blinn, wyvill, metaball or distance)");
    s.kernel = *k;
    std::vector<std::string> keys{"type", "kernel", "strength", "name"};
    if (s.kernel == geom::ImplicitKernel::Blinn) keys.push_back("blobbiness");
    if (type == "point") {
        s.shape = geom::SourceShape::Point;
        keys.insert(keys.end(), {"centre", "radius"});
        r.allowOnly(keys);
        s.centreMm = vec3(r, "centre");
        s.radiusMm = r.number("radius", std::nullopt, Range::positive());
    } else if (type == "ellipsoid") {
        s.shape = geom::SourceShape::Ellipsoid;
        keys.insert(keys.end(), {"centre", "axes"});
        r.allowOnly(keys);
        s.centreMm = vec3(r, "centre");
        const auto axes = r.numbers("axes", 3, std::nullopt, Range::positive());
        s.axesMm = {axes[0], axes[1], axes[2]};
    } else if (type == "segment") {
        s.shape = geom::SourceShape::Segment;
        keys.insert(keys.end(), {"endpoints", "radius"});
        r.allowOnly(keys);
        const json& ends = r.required("endpoints");
        const std::string endsPath = r.pathOf("endpoints");
        if (!ends.is_array() || ends.size() != 2) error(endsPath, "must be an array of 2 points");
        const auto a = spec::checkedNumbers(ends[0], spec::childPath(endsPath, std::size_t{0}), 3);
        const auto b = spec::checkedNumbers(ends[1], spec::childPath(endsPath, std::size_t{1}), 3);
        s.startMm = {a[0], a[1], a[2]};
        s.endMm = {b[0], b[1], b[2]};
        s.radiusMm = r.number("radius", std::nullopt, Range::positive());
    } else {
        error(r.pathOf("type"), "unknown source type \"" + type + "\" (point, ellipsoid or segment)");
    }
    if (r.has("strength")) {
        s.strength = r.number("strength");
        if (s.strength == 0) error(r.pathOf("strength"), "must not be 0");
        if (s.kernel == geom::ImplicitKernel::Distance && s.strength < 0) error(r.pathOf("strength"), "must be positive for the distance kernel");
    }
    if (r.has("blobbiness")) s.blobbiness = r.number("blobbiness", std::nullopt, Range::positive());
    (void)r.text("name", "");
    r.finish();
    if (auto bad = geom::validateSource(s)) error(path, *bad);  // defence in depth; the checks above say where
    return s;
}

struct TreeContext {
    const std::vector<geom::ImplicitSource>& sources;
    const std::optional<ImplicitVolumeSpec>& volume;
    bool volumeUsed = false;
    double volumeBlendMm = 0;
};

bool containsVolume(const geom::ImplicitNode& n) {
    if (n.op == geom::ImplicitOp::External) return true;
    for (const auto& c : n.children)
        if (containsVolume(c)) return true;
    return false;
}

geom::ImplicitNode parseNode(const json& j, const std::string& path, TreeContext& context) {
    if (j.is_number_integer() || j.is_number_unsigned()) {
        const auto index = j.get<long long>();
        if (index < 0 || index >= static_cast<long long>(context.sources.size()))
            error(path, "source index " + std::to_string(index) + " is out of range (there are " + std::to_string(context.sources.size()) + " sources)");
        return geom::ImplicitNode::leaf(context.sources[static_cast<std::size_t>(index)]);
    }
    if (j.is_string()) {
        if (j.get<std::string>() != "volume") error(path, "a leaf is a source index or \"volume\", not \"" + j.get<std::string>() + "\"");
        if (!context.volume) error(path, "\"volume\" is used but /volume is not given");
        context.volumeUsed = true;
        return geom::ImplicitNode::external(nullptr, context.volume->gain);
    }
    if (!j.is_object()) error(path, std::string("must be a source index, \"volume\" or an operator object, not ") + spec::jsonKind(j));
    ObjectReader r(j, path);
    const std::string op = r.text("op");
    geom::ImplicitOp kind;
    if (op == "sum") kind = geom::ImplicitOp::Sum;
    else if (op == "union") kind = geom::ImplicitOp::Union;
    else if (op == "intersection") kind = geom::ImplicitOp::Intersection;
    else if (op == "difference") kind = geom::ImplicitOp::Difference;
    else if (op == "smooth-union") kind = geom::ImplicitOp::SmoothUnion;
    else error(r.pathOf("op"), "unknown operator \"" + op + "\" (sum, union, intersection, difference or smooth-union)");
    r.allowOnly(kind == geom::ImplicitOp::SmoothUnion ? std::vector<std::string>{"op", "of", "blend"} : std::vector<std::string>{"op", "of"});
    const json& of = r.required("of");
    const std::size_t needed = kind == geom::ImplicitOp::Difference || kind == geom::ImplicitOp::SmoothUnion ? 2 : 1;
    if (!of.is_array() || of.size() < needed)
        error(r.pathOf("of"), std::string("must be an array of ") + (needed == 2 ? "two or more" : "one or more") + " operands");
    std::vector<geom::ImplicitNode> children;
    for (std::size_t i = 0; i < of.size(); ++i) children.push_back(parseNode(of[i], spec::childPath(r.pathOf("of"), i), context));
    double blend = 0;
    if (kind == geom::ImplicitOp::SmoothUnion) blend = r.number("blend", std::nullopt, Range::positive());
    geom::ImplicitNode node = geom::ImplicitNode::combine(kind, std::move(children), blend);
    if (kind == geom::ImplicitOp::SmoothUnion && containsVolume(node))
        context.volumeBlendMm = std::max(context.volumeBlendMm, blend / context.volume->gain);
    return node;
}

}  // namespace

void attachVolumeDistance(geom::ImplicitNode& node, const std::shared_ptr<const geom::DistanceFunction>& distance) {
    if (node.op == geom::ImplicitOp::External) node.distance = distance;
    for (auto& c : node.children) attachVolumeDistance(c, distance);
}

Result<ImplicitSpec> parseImplicitSpec(const json& spec, const std::filesystem::path& specFolder) {
    try {
        ObjectReader r(spec, "");
        r.allowOnly({"level", "resolution", "sources", "combine", "volume"});
        ImplicitSpec out;
        out.level = r.number("level", out.level);
        if (r.has("resolution")) out.resolutionMm = r.number("resolution", std::nullopt, Range::positive());
        std::vector<geom::ImplicitSource> sources;
        if (const json* list = r.optional("sources")) {
            if (!list->is_array()) error(r.pathOf("sources"), std::string("must be an array, not ") + spec::jsonKind(*list));
            for (std::size_t i = 0; i < list->size(); ++i) sources.push_back(parseSource((*list)[i], spec::childPath(r.pathOf("sources"), i)));
        }
        if (const json* v = r.optional("volume")) {
            ObjectReader vr(*v, r.pathOf("volume"));
            vr.allowOnly({"path", "level", "gain", "series"});
            ImplicitVolumeSpec vs;
            const std::filesystem::path p = vr.text("path");
            if (p.empty()) error(vr.pathOf("path"), "must not be empty");
            vs.path = p.is_absolute() ? p : specFolder / p;
            vs.level = vr.number("level");
            vs.gain = vr.number("gain", vs.gain, Range::positive());
            if (vr.has("series")) vs.series = vr.text("series");
            out.volume = vs;
        }
        TreeContext context{sources, out.volume};
        if (const json* combine = r.optional("combine")) {
            out.root = parseNode(*combine, r.pathOf("combine"), context);
            if (out.volume && !context.volumeUsed) error(r.pathOf("volume"), "is given but \"volume\" appears nowhere in /combine");
        } else {
            // Default: the classic blobby blend of all sources, united with the volume's surface.
            std::vector<geom::ImplicitNode> leaves;
            for (const auto& s : sources) leaves.push_back(geom::ImplicitNode::leaf(s));
            if (leaves.empty() && !out.volume) error(r.pathOf("sources"), "there is nothing to polygonise: no sources and no volume");
            std::vector<geom::ImplicitNode> top;
            if (!leaves.empty()) top.push_back(leaves.size() == 1 ? leaves.front() : geom::ImplicitNode::combine(geom::ImplicitOp::Sum, std::move(leaves)));
            if (out.volume) top.push_back(geom::ImplicitNode::external(nullptr, out.volume->gain));
            out.root = top.size() == 1 ? top.front() : geom::ImplicitNode::combine(geom::ImplicitOp::Union, std::move(top));
        }
        out.volumeBlendMm = context.volumeBlendMm;
        return out;
    } catch (const SpecError& e) {
        return Result<ImplicitSpec>::failure(e.message, spec::displayPath(e.path));
    }
}

}  // namespace isolab::builtin
