// Strict parsing of the implicit-surface spec (docs/implicit-spec.md).
#include "ImplicitSpec.h"

#include <cmath>
#include <set>

namespace isolab::cli {
namespace {

using nlohmann::json;

struct SpecError {
    std::string path, message;
};

[[noreturn]] void error(const std::string& path, const std::string& message) { throw SpecError{path, message}; }

std::string typeName(const json& j) {
    if (j.is_boolean()) return "a boolean";
    if (j.is_number()) return "a number";
    if (j.is_string()) return "a string";
    if (j.is_array()) return "an array";
    if (j.is_object()) return "an object";
    return "null";
}

void allowKeys(const json& object, const std::string& path, const std::set<std::string>& allowed, const std::string& what) {
    for (auto it = object.begin(); it != object.end(); ++it) {
        if (allowed.count(it.key())) continue;
        std::string hint;
        if (it.key() == "center") hint = " (did you mean \"centre\"?)";
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        error(path + "." + it.key(), "unknown key for " + what + hint + "; allowed: " + list);
    }
}

const json& require(const json& object, const std::string& path, const std::string& key) {
    if (!object.contains(key)) error(path, "missing key \"" + key + "\"");
    return object.at(key);
}

double number(const json& j, const std::string& path) {
    if (!j.is_number()) error(path, "must be a number, not " + typeName(j));
    const double d = j.get<double>();
    if (!std::isfinite(d)) error(path, "must be a finite number");
    return d;
}

double positive(const json& j, const std::string& path) {
    const double d = number(j, path);
    if (!(d > 0)) error(path, "must be positive");
    return d;
}

std::string string(const json& j, const std::string& path) {
    if (!j.is_string()) error(path, "must be a string, not " + typeName(j));
    return j.get<std::string>();
}

geom::Vec3d vec3(const json& j, const std::string& path) {
    if (!j.is_array() || j.size() != 3) error(path, "must be an array of 3 numbers (LPS mm)");
    return {number(j[0], path + "[0]"), number(j[1], path + "[1]"), number(j[2], path + "[2]")};
}

geom::ImplicitSource parseSource(const json& j, const std::string& path) {
    if (!j.is_object()) error(path, "must be an object, not " + typeName(j));
    geom::ImplicitSource s;
    const std::string type = string(require(j, path, "type"), path + ".type");
    const std::string kernel = string(require(j, path, "kernel"), path + ".kernel");
    auto k = geom::implicitKernelFromName(kernel);
    if (!k) error(path + ".kernel", "unknown kernel \"" + kernel + "\" (blinn, wyvill, metaball or distance)");
    s.kernel = *k;
    std::set<std::string> keys{"type", "kernel", "strength", "name"};
    if (s.kernel == geom::ImplicitKernel::Blinn) keys.insert("blobbiness");
    if (type == "point") {
        s.shape = geom::SourceShape::Point;
        keys.insert({"centre", "radius"});
        allowKeys(j, path, keys, "a point source");
        s.centreMm = vec3(require(j, path, "centre"), path + ".centre");
        s.radiusMm = positive(require(j, path, "radius"), path + ".radius");
    } else if (type == "ellipsoid") {
        s.shape = geom::SourceShape::Ellipsoid;
        keys.insert({"centre", "axes"});
        allowKeys(j, path, keys, "an ellipsoid source (its size is \"axes\")");
        s.centreMm = vec3(require(j, path, "centre"), path + ".centre");
        s.axesMm = vec3(require(j, path, "axes"), path + ".axes");
        for (int a = 0; a < 3; ++a)
            if (!(s.axesMm[a] > 0)) error(path + ".axes[" + std::to_string(a) + "]", "must be positive");
    } else if (type == "segment") {
        s.shape = geom::SourceShape::Segment;
        keys.insert({"endpoints", "radius"});
        allowKeys(j, path, keys, "a segment source");
        const json& ends = require(j, path, "endpoints");
        if (!ends.is_array() || ends.size() != 2) error(path + ".endpoints", "must be an array of 2 points");
        s.startMm = vec3(ends[0], path + ".endpoints[0]");
        s.endMm = vec3(ends[1], path + ".endpoints[1]");
        s.radiusMm = positive(require(j, path, "radius"), path + ".radius");
    } else {
        error(path + ".type", "unknown source type \"" + type + "\" (point, ellipsoid or segment)");
    }
    if (j.contains("strength")) {
        s.strength = number(j.at("strength"), path + ".strength");
        if (s.strength == 0) error(path + ".strength", "must not be 0");
        if (s.kernel == geom::ImplicitKernel::Distance && s.strength < 0) error(path + ".strength", "must be positive for the distance kernel");
    }
    if (j.contains("blobbiness")) s.blobbiness = positive(j.at("blobbiness"), path + ".blobbiness");
    if (j.contains("name")) (void)string(j.at("name"), path + ".name");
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
        if (!context.volume) error(path, "\"volume\" is used but $.volume is not given");
        context.volumeUsed = true;
        return geom::ImplicitNode::external(nullptr, context.volume->gain);
    }
    if (!j.is_object()) error(path, "must be a source index, \"volume\" or an operator object, not " + typeName(j));
    const std::string op = string(require(j, path, "op"), path + ".op");
    geom::ImplicitOp kind;
    if (op == "sum") kind = geom::ImplicitOp::Sum;
    else if (op == "union") kind = geom::ImplicitOp::Union;
    else if (op == "intersection") kind = geom::ImplicitOp::Intersection;
    else if (op == "difference") kind = geom::ImplicitOp::Difference;
    else if (op == "smooth-union") kind = geom::ImplicitOp::SmoothUnion;
    else error(path + ".op", "unknown operator \"" + op + "\" (sum, union, intersection, difference or smooth-union)");
    allowKeys(j, path, kind == geom::ImplicitOp::SmoothUnion ? std::set<std::string>{"op", "of", "blend"} : std::set<std::string>{"op", "of"},
              "a " + op + " node");
    const json& of = require(j, path, "of");
    const std::size_t needed = kind == geom::ImplicitOp::Difference || kind == geom::ImplicitOp::SmoothUnion ? 2 : 1;
    if (!of.is_array() || of.size() < needed)
        error(path + ".of", std::string("must be an array of ") + (needed == 2 ? "two or more" : "one or more") + " operands");
    std::vector<geom::ImplicitNode> children;
    for (std::size_t i = 0; i < of.size(); ++i) children.push_back(parseNode(of[i], path + ".of[" + std::to_string(i) + "]", context));
    double blend = 0;
    if (kind == geom::ImplicitOp::SmoothUnion) blend = positive(require(j, path, "blend"), path + ".blend");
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
        const std::string root = "$";
        if (!spec.is_object()) error(root, "the spec must be a JSON object, not " + typeName(spec));
        allowKeys(spec, root, {"level", "resolution", "sources", "combine", "volume"}, "the spec");
        ImplicitSpec out;
        if (spec.contains("level")) out.level = number(spec.at("level"), "$.level");
        if (spec.contains("resolution")) out.resolutionMm = positive(spec.at("resolution"), "$.resolution");
        std::vector<geom::ImplicitSource> sources;
        if (spec.contains("sources")) {
            const json& list = spec.at("sources");
            if (!list.is_array()) error("$.sources", "must be an array, not " + typeName(list));
            for (std::size_t i = 0; i < list.size(); ++i) sources.push_back(parseSource(list[i], "$.sources[" + std::to_string(i) + "]"));
        }
        if (spec.contains("volume")) {
            const json& v = spec.at("volume");
            if (!v.is_object()) error("$.volume", "must be an object, not " + typeName(v));
            allowKeys(v, "$.volume", {"path", "level", "gain", "series"}, "the volume");
            ImplicitVolumeSpec vs;
            const std::filesystem::path p = string(require(v, "$.volume", "path"), "$.volume.path");
            if (p.empty()) error("$.volume.path", "must not be empty");
            vs.path = p.is_absolute() ? p : specFolder / p;
            vs.level = number(require(v, "$.volume", "level"), "$.volume.level");
            if (v.contains("gain")) vs.gain = positive(v.at("gain"), "$.volume.gain");
            if (v.contains("series")) vs.series = string(v.at("series"), "$.volume.series");
            out.volume = vs;
        }
        TreeContext context{sources, out.volume};
        if (spec.contains("combine")) {
            out.root = parseNode(spec.at("combine"), "$.combine", context);
            if (out.volume && !context.volumeUsed) error("$.volume", "is given but \"volume\" appears nowhere in $.combine");
        } else {
            // Default: the classic blobby blend of all sources, united with the volume's surface.
            std::vector<geom::ImplicitNode> leaves;
            for (const auto& s : sources) leaves.push_back(geom::ImplicitNode::leaf(s));
            if (leaves.empty() && !out.volume) error("$.sources", "there is nothing to polygonise: no sources and no volume");
            std::vector<geom::ImplicitNode> top;
            if (!leaves.empty()) top.push_back(leaves.size() == 1 ? leaves.front() : geom::ImplicitNode::combine(geom::ImplicitOp::Sum, std::move(leaves)));
            if (out.volume) top.push_back(geom::ImplicitNode::external(nullptr, out.volume->gain));
            out.root = top.size() == 1 ? top.front() : geom::ImplicitNode::combine(geom::ImplicitOp::Union, std::move(top));
        }
        out.volumeBlendMm = context.volumeBlendMm;
        return out;
    } catch (const SpecError& e) {
        return Result<ImplicitSpec>::failure(e.message, e.path);
    }
}

}  // namespace isolab::cli
