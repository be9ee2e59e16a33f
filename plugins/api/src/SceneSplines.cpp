// Curve and surface nodes as NURBS (SceneQuery.h, "curves and surfaces"): every kind of curve or
// surface node becomes one geom::NurbsCurve / NurbsSurface, checked once by geom::checkNurbs*.
#include <algorithm>

#include "isolab/plugin/SceneQuery.h"

namespace isolab::plugin {

namespace {

template <class T>
Result<T> bad(const Node& node, std::string message) {
    return Result<T>::failure(std::move(message), describeNode(node));
}

/// The "points" property as control points (a multiple of 3 numbers).
Result<std::vector<geom::Point3>> pointsOf(const Node& node) {
    auto flat = listProperty(node, "points");
    if (!flat) return Result<std::vector<geom::Point3>>::failureFrom(flat);
    if (flat->size() % 3 != 0)
        return bad<std::vector<geom::Point3>>(node, "points: needs x, y, z per control point, not " + std::to_string(flat->size()) + " numbers");
    std::vector<geom::Point3> points;
    points.reserve(flat->size() / 3);
    for (std::size_t i = 0; i + 2 < flat->size(); i += 3) points.push_back({(*flat)[i], (*flat)[i + 1], (*flat)[i + 2]});
    return points;
}

/// A degree property within what a spline can have (the check refuses < 1; 32 bounds the work).
Result<int> degreeOf(const Node& node, const std::string& key) {
    auto d = integerProperty(node, key, 3);
    if (!d) return Result<int>::failureFrom(d);
    if (*d < 1 || *d > 32) return bad<int>(node, key + ": must lie in [1, 32] (it is " + std::to_string(*d) + ")");
    return static_cast<int>(*d);
}

/// Refuses a non-empty list the kind does not use ("a bezier curve has no knots").
Status unused(const Node& node, const std::string& key, const std::string& kind, const std::string& what) {
    auto l = listProperty(node, key);
    if (!l) return Status::failureFrom(l);
    if (!l->empty()) return Status::failure(key + ": a " + kind + " " + what + " has no " + key + " of its own", describeNode(node));
    return Ok{};
}

Result<std::string> kindOf(const Node& node, const std::vector<std::string>& kinds, const std::string& fallback) {
    auto kind = textProperty(node, "kind", fallback);
    if (!kind) return kind;
    if (std::find(kinds.begin(), kinds.end(), *kind) == kinds.end()) {
        std::string list;
        for (const auto& k : kinds) list += (list.empty() ? "" : ", ") + k;
        return bad<std::string>(node, "kind: unknown kind '" + *kind + "' (" + list + ")");
    }
    return kind;
}

/// Knots along one direction: bezier's from the point count; given ones; else uniform clamped.
Result<std::vector<double>> knotsOf(const Node& node, const std::string& key, const std::string& kind, int degree, std::size_t count,
                                    const std::string& what) {
    if (kind == "bezier") {
        if (auto ok = unused(node, key, kind, what); !ok) return Result<std::vector<double>>::failureFrom(ok);
        if (count < 2 || (count - 1) % static_cast<std::size_t>(degree) != 0)
            return bad<std::vector<double>>(node, "points: a degree-" + std::to_string(degree) + " Bezier " + what + " needs k x " +
                                                      std::to_string(degree) + " + 1 control points" +
                                                      (key == "knots" ? "" : " along " + key.substr(6)) + " (it has " + std::to_string(count) + ")");
        return geom::piecewiseBezierKnots(static_cast<int>((count - 1) / static_cast<std::size_t>(degree)), degree);
    }
    auto given = listProperty(node, key);
    if (!given) return given;
    if (!given->empty() || count <= static_cast<std::size_t>(degree)) return given;  // (the check reports too few points)
    return geom::clampedUniformKnots(static_cast<int>(count), degree);
}

Result<std::vector<double>> weightsOf(const Node& node, const std::string& kind, std::size_t count, const std::string& what) {
    if (kind != "nurbs") {
        if (auto ok = unused(node, "weights", kind, what); !ok) return Result<std::vector<double>>::failureFrom(ok);
        return std::vector<double>(count, 1.0);
    }
    auto w = listProperty(node, "weights");
    if (!w) return w;
    if (w->empty()) w->assign(count, 1.0);
    return w;
}

/// Node @p id of @p type read by @p read, its control points (@p points) moved into the scene.
template <class Desc, class Read, class Points>
Result<Desc> placed(const Scene& scene, NodeId id, const std::string& type, Read read, Points points) {
    const Node* n = scene.find(id);
    if (!n) return Result<Desc>::failure("there is no node " + std::to_string(id), "scene");
    if (n->type != type) return bad<Desc>(*n, "is not a " + type);
    Result<Desc> desc = read(*n);
    if (!desc) return desc;
    auto world = worldTransform(scene, id);
    if (!world) return Result<Desc>::failureFrom(world);
    for (auto& p : points(*desc)) p = (*world)(p);
    return desc;
}

}  // namespace

Result<CurveDesc> curveFromNode(const Node& node) {
    using R = Result<CurveDesc>;
    CurveDesc desc;
    desc.node = node.id;
    auto kind = kindOf(node, {"polyline", "bezier", "bspline", "nurbs"}, "polyline");
    if (!kind) return R::failureFrom(kind);
    desc.kind = *kind;
    auto closed = boolProperty(node, "closed", false);
    if (!closed) return R::failureFrom(closed);
    desc.closed = *closed;
    auto points = pointsOf(node);
    if (!points) return R::failureFrom(points);
    geom::NurbsCurve& c = desc.curve;
    c.points = std::move(*points);

    if (desc.kind == "polyline") {
        if (auto ok = unused(node, "weights", desc.kind, "curve"); !ok) return R::failureFrom(ok);
        if (auto ok = unused(node, "knots", desc.kind, "curve"); !ok) return R::failureFrom(ok);
        if (desc.closed && !c.points.empty()) c.points.push_back(c.points.front());
        c.degree = 1;
        c.weights.assign(c.points.size(), 1.0);
        for (std::size_t i = 0; i < c.points.size(); ++i) c.knots.push_back(double(i));
        if (!c.knots.empty()) {
            c.knots.insert(c.knots.begin(), 0.0);
            c.knots.push_back(c.knots.back());
        }
    } else {
        auto degree = degreeOf(node, "degree");
        if (!degree) return R::failureFrom(degree);
        c.degree = *degree;
        auto weights = weightsOf(node, desc.kind, c.points.size(), "curve");
        if (!weights) return R::failureFrom(weights);
        c.weights = std::move(*weights);
        const bool periodic = desc.closed && desc.kind != "bezier";
        if (desc.closed && !c.points.empty() && c.weights.size() == c.points.size()) {
            // A loop: Bezier closes through its first point; a periodic spline wraps its first p.
            const std::size_t wrap = periodic ? std::min<std::size_t>(static_cast<std::size_t>(c.degree), c.points.size()) : 1;
            for (std::size_t i = 0; i < wrap; ++i) {
                c.points.push_back(c.points[i]);
                c.weights.push_back(c.weights[i]);
            }
        }
        auto given = listProperty(node, "knots");
        if (!given) return R::failureFrom(given);
        if (periodic && given->empty() && c.points.size() > static_cast<std::size_t>(c.degree))
            c.knots = geom::uniformKnots(static_cast<int>(c.points.size()), c.degree);
        else {
            auto knots = knotsOf(node, "knots", desc.kind, c.degree, c.points.size(), "curve");
            if (!knots) return R::failureFrom(knots);
            c.knots = std::move(*knots);
        }
    }
    if (auto ok = geom::checkNurbsCurve(c, describeNode(node)); !ok) return R::failureFrom(ok);
    return desc;
}

Result<CurveDesc> worldCurve(const Scene& scene, NodeId id) {
    return placed<CurveDesc>(scene, id, "curve", &curveFromNode, [](CurveDesc& d) -> auto& { return d.curve.points; });
}

Result<SurfaceDesc> surfaceFromNode(const Node& node) {
    using R = Result<SurfaceDesc>;
    SurfaceDesc desc;
    desc.node = node.id;
    auto kind = kindOf(node, {"bezier", "bspline", "nurbs"}, "bspline");
    if (!kind) return R::failureFrom(kind);
    desc.kind = *kind;
    geom::NurbsSurface& s = desc.surface;
    auto countU = integerProperty(node, "count_u", 4), countV = integerProperty(node, "count_v", 4);
    if (!countU) return R::failureFrom(countU);
    if (!countV) return R::failureFrom(countV);
    if (*countU < 1 || *countU > 100000) return bad<SurfaceDesc>(node, "count_u: must lie in [1, 100000] (it is " + std::to_string(*countU) + ")");
    if (*countV < 1 || *countV > 100000) return bad<SurfaceDesc>(node, "count_v: must lie in [1, 100000] (it is " + std::to_string(*countV) + ")");
    s.countU = static_cast<int>(*countU);
    s.countV = static_cast<int>(*countV);
    auto degreeU = degreeOf(node, "degree_u"), degreeV = degreeOf(node, "degree_v");
    if (!degreeU) return R::failureFrom(degreeU);
    if (!degreeV) return R::failureFrom(degreeV);
    s.degreeU = *degreeU;
    s.degreeV = *degreeV;
    auto points = pointsOf(node);
    if (!points) return R::failureFrom(points);
    s.points = std::move(*points);
    if (s.points.size() != static_cast<std::size_t>(s.countU) * static_cast<std::size_t>(s.countV))
        return bad<SurfaceDesc>(node, "points: needs count_u x count_v = " + std::to_string(s.countU) + " x " + std::to_string(s.countV) +
                                          " control points, not " + std::to_string(s.points.size()));
    auto weights = weightsOf(node, desc.kind, s.points.size(), "surface");
    if (!weights) return R::failureFrom(weights);
    s.weights = std::move(*weights);
    auto knotsU = knotsOf(node, "knots_u", desc.kind, s.degreeU, static_cast<std::size_t>(s.countU), "surface");
    if (!knotsU) return R::failureFrom(knotsU);
    auto knotsV = knotsOf(node, "knots_v", desc.kind, s.degreeV, static_cast<std::size_t>(s.countV), "surface");
    if (!knotsV) return R::failureFrom(knotsV);
    s.knotsU = std::move(*knotsU);
    s.knotsV = std::move(*knotsV);
    if (auto ok = geom::checkNurbsSurface(s, describeNode(node)); !ok) return R::failureFrom(ok);
    return desc;
}

Result<SurfaceDesc> worldSurface(const Scene& scene, NodeId id) {
    return placed<SurfaceDesc>(scene, id, "surface", &surfaceFromNode, [](SurfaceDesc& d) -> auto& { return d.surface.points; });
}

namespace {
std::vector<double> flat(const std::vector<geom::Point3>& points) {
    std::vector<double> out;
    out.reserve(points.size() * 3);
    for (const auto& p : points) out.insert(out.end(), {p.x, p.y, p.z});
    return out;
}
}  // namespace

std::map<std::string, Value> curveProperties(const geom::NurbsCurve& curve) {
    return {{"kind", std::string("nurbs")}, {"degree", std::int64_t{curve.degree}}, {"points", flat(curve.points)},
            {"weights", curve.weights},      {"knots", curve.knots},                 {"closed", false}};
}

std::map<std::string, Value> surfaceProperties(const geom::NurbsSurface& surface) {
    return {{"kind", std::string("nurbs")},           {"count_u", std::int64_t{surface.countU}},   {"count_v", std::int64_t{surface.countV}},
            {"degree_u", std::int64_t{surface.degreeU}}, {"degree_v", std::int64_t{surface.degreeV}}, {"points", flat(surface.points)},
            {"weights", surface.weights},             {"knots_u", surface.knotsU},                 {"knots_v", surface.knotsV}};
}

}  // namespace isolab::plugin
