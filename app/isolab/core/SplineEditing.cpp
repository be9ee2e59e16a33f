#include "core/SplineEditing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "isolab/geom/NurbsCurveOps.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsSurfaceOps.h"

namespace isolab::app::splines {

using geom::Point3;
using geom::Vector3;
using plugin::Node;
using plugin::NodeId;
using plugin::Scene;
using plugin::Value;

const char* joinRuleName(JoinRule rule) {
    switch (rule) {
        case JoinRule::Free: return "C0";
        case JoinRule::G1: return "G1";
        case JoinRule::C1: return "C1";
    }
    return "C0";
}

namespace {

/// One line of control points through which joins are found: a curve, or one row or column of a
/// surface. index[e] is the node point behind expanded point e (the periodic wrap repeats points).
struct Line {
    std::vector<std::size_t> index;
    const std::vector<double>* knots = nullptr;
    int degree = 1;
};

/// The joins of @p line: interior knots of multiplicity == degree (> 1: a polyline has no
/// tangent handles), and for a closed piecewise Bezier loop its wrap point.
void addJoins(const Line& line, bool wrapJoin, std::vector<Join>& out) {
    const auto& t = *line.knots;
    const int p = line.degree;
    if (p < 2) return;
    const std::size_t n = line.index.size();
    const std::size_t first = static_cast<std::size_t>(p) + 1, last = n;  // interior knots t_{p+1} .. t_{n-1}
    for (std::size_t k = first; k < last;) {
        std::size_t run = 1;
        while (k + run < last && t[k + run] == t[k]) ++run;
        if (run == static_cast<std::size_t>(p) && k >= 2) {
            const std::size_t j = k - 1;
            Join join;
            join.before = line.index[j - 1];
            join.at = line.index[j];
            join.after = line.index[j + 1];
            join.spanBefore = t[j + static_cast<std::size_t>(p)] - t[j];
            join.spanAfter = t[j + static_cast<std::size_t>(p) + 1] - t[j + 1];
            join.knot = t[k];
            join.degree = p;
            if (join.spanBefore > 0 && join.spanAfter > 0) out.push_back(join);
        }
        k += run;
    }
    if (wrapJoin && n >= 3) {
        // Expanded point n-1 repeats point 0: the loop's last piece ends where the first begins.
        Join join;
        join.before = line.index[n - 2];
        join.at = line.index[0];
        join.after = line.index[1];
        join.spanBefore = t[n] - t[n - 1];  // the last span (t_{n+p} - t_n of the last piece, clamped)
        join.spanAfter = t[static_cast<std::size_t>(p) + 1] - t[static_cast<std::size_t>(p)];
        join.knot = t[static_cast<std::size_t>(p)];
        join.degree = p;
        if (join.spanBefore > 0 && join.spanAfter > 0) out.push_back(join);
    }
}

/// The handle opposite @p moved across @p join, placed by @p rule.
Point3 oppositeHandle(const Join& join, const std::vector<Point3>& pts, const std::vector<double>& w, bool movedIsBefore, JoinRule rule) {
    const std::size_t moved = movedIsBefore ? join.before : join.after;
    const std::size_t other = movedIsBefore ? join.after : join.before;
    const Point3& pj = pts[join.at];
    const Vector3 out = pj - pts[moved];  // from the moved handle through the join
    const double len = length(out);
    if (rule == JoinRule::Free || !(len > 0)) return pts[other];
    if (rule == JoinRule::G1) {
        const double keep = length(pts[other] - pj);
        return pj + out * ((keep > 0 ? keep : len) / len);
    }
    // C1: p (w_m / w_j)(P_j − P_m) / span_m = p (w_o / w_j)(P_o − P_j) / span_o.
    const double spanMoved = movedIsBefore ? join.spanBefore : join.spanAfter;
    const double spanOther = movedIsBefore ? join.spanAfter : join.spanBefore;
    return pj + out * ((w[moved] / w[other]) * (spanOther / spanMoved));
}

}  // namespace

Result<ControlNet> controlNet(const Scene& scene, NodeId id) {
    const Node* node = scene.find(id);
    if (!node) return Result<ControlNet>::failure("no node " + std::to_string(id));
    auto world = plugin::worldTransform(scene, id);
    if (!world) return Result<ControlNet>::failureFrom(world);
    return controlNet(*node, *world);
}

Result<ControlNet> controlNet(const Node& node, const geom::Transform& worldFromNode) {
    using R = Result<ControlNet>;
    if (node.type != "curve" && node.type != "surface")
        return R::failure("is not a curve or surface", plugin::describeNode(node));
    ControlNet net;
    net.node = node.id;
    net.type = node.type;
    net.worldFromNode = worldFromNode;
    if (net.isCurve()) {
        auto desc = plugin::curveFromNode(node);
        if (!desc) return R::failureFrom(desc);
        net.curve = std::move(*desc);
        net.kind = net.curve.kind;
        net.closed = net.curve.closed;
        // The node's own points: the expanded curve repeats the first ones when closed.
        const auto& c = net.curve.curve;
        std::size_t own = c.points.size();
        if (net.closed) own -= (net.kind == "bspline" || net.kind == "nurbs") ? static_cast<std::size_t>(c.degree) : 1;
        net.points.assign(c.points.begin(), c.points.begin() + static_cast<std::ptrdiff_t>(own));
        net.weights.assign(c.weights.begin(), c.weights.begin() + static_cast<std::ptrdiff_t>(own));
        net.countU = static_cast<int>(own);
        Line line;
        line.knots = &c.knots;
        line.degree = c.degree;
        for (std::size_t e = 0; e < c.points.size(); ++e) line.index.push_back(e % own);
        addJoins(line, net.closed && net.kind == "bezier", net.joins);
    } else {
        auto desc = plugin::surfaceFromNode(node);
        if (!desc) return R::failureFrom(desc);
        net.surface = std::move(*desc);
        net.kind = net.surface.kind;
        const auto& s = net.surface.surface;
        net.points = s.points;
        net.weights = s.weights;
        net.countU = s.countU;
        net.countV = s.countV;
        // Along u each column j (point i * countV + j), along v each row i (stride 1).
        const auto lines = [&](int lineCount, int length, std::size_t lineStride, std::size_t pointStride, const std::vector<double>& knots, int degree) {
            for (int k = 0; k < lineCount; ++k) {
                Line line;
                line.knots = &knots;
                line.degree = degree;
                for (int i = 0; i < length; ++i) line.index.push_back(static_cast<std::size_t>(k) * lineStride + static_cast<std::size_t>(i) * pointStride);
                addJoins(line, false, net.joins);
            }
        };
        const auto countV = static_cast<std::size_t>(s.countV);
        lines(s.countV, s.countU, 1, countV, s.knotsU, s.degreeU);
        lines(s.countU, s.countV, countV, 1, s.knotsV, s.degreeV);
    }
    return net;
}

std::vector<Point3> movedPoints(const ControlNet& net, std::size_t index, const Point3& local, JoinRule rule) {
    std::vector<Point3> pts = net.points;
    if (index >= pts.size()) return pts;
    const Vector3 delta = local - pts[index];
    pts[index] = local;
    const auto& w = net.weights;
    for (const Join& join : net.joins) {
        if (join.at == index) {
            // The join point carries its handles: the differences, and so the continuity, stay.
            if (join.before != index) pts[join.before] = net.points[join.before] + delta;
            if (join.after != index) pts[join.after] = net.points[join.after] + delta;
        }
    }
    for (const Join& join : net.joins) {
        if (join.at == index) continue;
        if (join.before == index && join.after != index) pts[join.after] = oppositeHandle(join, pts, w, true, rule);
        else if (join.after == index && join.before != index) pts[join.before] = oppositeHandle(join, pts, w, false, rule);
    }
    return pts;
}

std::vector<Point3> enforcedJoins(const ControlNet& net, JoinRule rule) {
    std::vector<Point3> pts = net.points;
    if (rule == JoinRule::Free) return pts;
    const auto& w = net.weights;
    for (const Join& join : net.joins) pts[join.after] = oppositeHandle(join, pts, w, true, rule);
    return pts;
}

std::vector<JoinRule> joinContinuity(const ControlNet& net, double tolerance) {
    std::vector<JoinRule> out;
    for (const Join& join : net.joins) {
        const double p = join.degree;
        const Vector3 left = (net.points[join.at] - net.points[join.before]) * (p * net.weights[join.before] / net.weights[join.at] / join.spanBefore);
        const Vector3 right = (net.points[join.after] - net.points[join.at]) * (p * net.weights[join.after] / net.weights[join.at] / join.spanAfter);
        const double scale = std::max({length(left), length(right), std::numeric_limits<double>::min()});
        if (length(left - right) <= tolerance * scale) out.push_back(JoinRule::C1);
        else if (length(left) > 0 && length(right) > 0 && length(cross(left, right)) <= tolerance * length(left) * length(right) &&
                 dot(left, right) > 0)
            out.push_back(JoinRule::G1);
        else out.push_back(JoinRule::Free);
    }
    return out;
}

EditOverlay editOverlay(const ControlNet& net, const OverlayOptions& options, int selected) {
    EditOverlay o;
    o.selected = selected;
    for (std::size_t i = 0; i < net.points.size(); ++i) o.controlPoints.push_back(net.worldPoint(i));
    for (const Join& join : net.joins) o.joinPoints.push_back(o.controlPoints[join.at]);
    if (options.polygon) {
        if (net.isCurve()) {
            std::vector<Point3> line = o.controlPoints;
            if (net.closed && !line.empty()) line.push_back(line.front());
            o.polygon.push_back(std::move(line));
        } else {
            for (int i = 0; i < net.countU; ++i) {
                std::vector<Point3> row;
                for (int j = 0; j < net.countV; ++j) row.push_back(o.controlPoints[static_cast<std::size_t>(i) * net.countV + j]);
                o.polygon.push_back(std::move(row));
            }
            for (int j = 0; j < net.countV; ++j) {
                std::vector<Point3> column;
                for (int i = 0; i < net.countU; ++i) column.push_back(o.controlPoints[static_cast<std::size_t>(i) * net.countV + j]);
                o.polygon.push_back(std::move(column));
            }
        }
    }
    const auto distinct = [](const std::vector<double>& knots, int degree) {
        std::vector<double> out;
        for (std::size_t k = static_cast<std::size_t>(degree); k + static_cast<std::size_t>(degree) < knots.size(); ++k)
            if (out.empty() || knots[k] > out.back()) out.push_back(knots[k]);
        return out;
    };
    if (net.isCurve()) {
        auto eval = geom::CurveEvaluator::create(net.curve.curve);
        if (!eval) return o;
        const auto knots = distinct(eval->knots(), eval->degree());
        if (options.knots)
            for (double t : knots) o.knotPoints.push_back(net.worldFromNode(eval->point(t)));
        if (options.comb && knots.size() >= 2) {
            // Teeth along −κN (pointing away from the centre of curvature), the longest
            // options.combScale of the net's size.
            struct Tooth {
                Point3 at;
                Vector3 away;
            };
            std::vector<Tooth> teeth;
            double largest = 0;
            const int n = std::max(2, options.combSamplesPerSpan);
            for (std::size_t s = 0; s + 1 < knots.size(); ++s) {
                for (int k = 0; k <= n; ++k) {
                    if (k == n && s + 2 < knots.size()) continue;  // the next span's first sample
                    const double t = knots[s] + (knots[s + 1] - knots[s]) * k / n;
                    const geom::CurvePoint d = eval->derivatives(t);
                    const Vector3 d1 = net.worldFromNode(d.first), d2 = net.worldFromNode(d.second);
                    const double speed = length(d1);
                    if (!(speed > 0)) continue;
                    // κ N = (C'' − (C''·T) T) / |C'|², T = C' / |C'|.
                    const Vector3 tangent = d1 / speed;
                    const Vector3 kappaN = (d2 - tangent * dot(d2, tangent)) / (speed * speed);
                    teeth.push_back({net.worldFromNode(d.point), kappaN * -1.0});
                    largest = std::max(largest, length(kappaN));
                }
            }
            double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
            for (const Point3& p : o.controlPoints)
                for (int a = 0; a < 3; ++a) {
                    lo[a] = std::min(lo[a], p[a]);
                    hi[a] = std::max(hi[a], p[a]);
                }
            const double size = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
            const double scale = largest > 0 ? options.combScale * size / largest : 0;
            for (const Tooth& t : teeth) {
                const Point3 tip = t.at + t.away * scale;
                o.comb.push_back({t.at, tip});
                o.combOutline.push_back(tip);
            }
        }
    } else if (options.knots) {
        auto eval = geom::SurfaceEvaluator::create(net.surface.surface);
        if (!eval) return o;
        for (double u : distinct(eval->knotsU(), eval->degreeU()))
            for (double v : distinct(eval->knotsV(), eval->degreeV())) o.knotPoints.push_back(net.worldFromNode(eval->point(u, v)));
    }
    return o;
}

Result<Node> editedNode(const Scene& scene, NodeId id, const std::map<std::string, Value>& changes) {
    const Node* node = scene.find(id);
    if (!node) return Result<Node>::failure("no node " + std::to_string(id));
    Node copy = *node;
    for (const auto& [key, value] : changes) copy.properties[key] = value;
    if (copy.type == "curve") {
        if (auto ok = plugin::curveFromNode(copy); !ok) return Result<Node>::failureFrom(ok);
    } else if (copy.type == "surface") {
        if (auto ok = plugin::surfaceFromNode(copy); !ok) return Result<Node>::failureFrom(ok);
    } else {
        return Result<Node>::failure("is not a curve or surface", plugin::describeNode(*node));
    }
    return copy;
}

Result<std::unique_ptr<plugin::Command>> editCommand(const Scene& scene, NodeId id, const std::map<std::string, Value>& changes,
                                                     const std::string& text) {
    using R = Result<std::unique_ptr<plugin::Command>>;
    if (auto ok = editedNode(scene, id, changes); !ok) return R::failureFrom(ok);
    // A macro, even for one property: successive edits stay separate undo steps.
    auto macro = std::make_unique<plugin::MacroCommand>(text);
    for (const auto& [key, value] : changes) macro->add(std::make_unique<plugin::SetPropertyCommand>(id, key, value));
    return R(std::unique_ptr<plugin::Command>(std::move(macro)));
}

std::map<std::string, Value> rationalProperties(const ControlNet& net) {
    if (net.isCurve()) {
        auto properties = plugin::curveProperties(net.curve.curve);
        properties["closed"] = false;
        return properties;
    }
    return plugin::surfaceProperties(net.surface.surface);
}

Result<std::map<std::string, Value>> insertedKnotProperties(const ControlNet& net, bool alongV, double t) {
    using R = Result<std::map<std::string, Value>>;
    if (net.isCurve()) {
        auto curve = geom::insertKnot(net.curve.curve, t, 1);
        if (!curve) return R::failureFrom(curve);
        auto properties = plugin::curveProperties(*curve);
        properties["closed"] = false;
        return properties;
    }
    auto surface = geom::insertSurfaceKnot(net.surface.surface, alongV ? geom::SurfaceDirection::V : geom::SurfaceDirection::U, t, 1);
    if (!surface) return R::failureFrom(surface);
    return plugin::surfaceProperties(*surface);
}

Result<std::map<std::string, Value>> elevatedDegreeProperties(const ControlNet& net, bool alongV) {
    using R = Result<std::map<std::string, Value>>;
    if (net.isCurve()) {
        auto curve = geom::elevateDegree(net.curve.curve, 1);
        if (!curve) return R::failureFrom(curve);
        auto properties = plugin::curveProperties(*curve);
        properties["closed"] = false;
        return properties;
    }
    auto surface = geom::elevateSurfaceDegree(net.surface.surface, alongV ? geom::SurfaceDirection::V : geom::SurfaceDirection::U, 1);
    if (!surface) return R::failureFrom(surface);
    return plugin::surfaceProperties(*surface);
}

std::vector<double> pointsValue(const std::vector<Point3>& points) {
    std::vector<double> flat;
    flat.reserve(points.size() * 3);
    for (const Point3& p : points) {
        flat.push_back(p.x);
        flat.push_back(p.y);
        flat.push_back(p.z);
    }
    return flat;
}

}  // namespace isolab::app::splines
