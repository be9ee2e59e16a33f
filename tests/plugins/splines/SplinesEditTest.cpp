// The editing operations of the splines plugin through the plugin host users get: insert-knot,
// elevate-degree and refine-knots on curve and surface nodes change the representation, not the
// shape (< 1e-12 at many parameters), as one undo step that restores the node exactly.
#include <catch2/catch.hpp>

#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;
using namespace isolab::plugin;

namespace {

PluginHost& host() {
    static PluginHost h;
    static const bool loaded = h.loadPlugin(ISOLAB_SPLINES_PLUGIN);
    REQUIRE(loaded);
    return h;
}

/// A scene with a closed cubic B-spline curve node (periodic: the scene wraps its points) and the
/// exact NURBS torus as a surface node.
Scene editScene(NodeId& curve, NodeId& surface) {
    Scene scene;
    scene.setNodeTypes(&host().registry().nodeTypes());
    UndoStack undo(scene);
    const NodeId firstNew = scene.nextId();
    REQUIRE(undo.push(std::make_unique<AddNodeCommand>(singleNode(
        "curve", "loop",
        {{"kind", Value(std::string("bspline"))}, {"closed", Value(true)}, {"degree", Value(std::int64_t(3))},
         {"points", Value(std::vector<double>{0, 0, 0, 10, 2, 1, 20, 0, 0, 25, 10, -2, 10, 15, 0, -3, 8, 1})}}))));
    curve = firstNew;
    auto torus = geom::nurbsTorus({1, 2, 3}, {0, 0, 1}, 20, 5);
    REQUIRE(torus);
    REQUIRE(undo.push(std::make_unique<AddNodeCommand>(singleNode("surface", "torus", surfaceProperties(*torus)))));
    surface = curve + 1;
    return scene;
}

double curveDeviation(const geom::NurbsCurve& a, const geom::NurbsCurve& b) {
    auto ea = geom::CurveEvaluator::create(a), eb = geom::CurveEvaluator::create(b);
    REQUIRE(ea);
    REQUIRE(eb);
    CHECK(ea->uMin() == eb->uMin());
    CHECK(ea->uMax() == eb->uMax());
    double worst = 0;
    for (int k = 0; k <= 997; ++k) {
        const double u = ea->uMin() + (ea->uMax() - ea->uMin()) * k / 997;
        worst = std::max(worst, length(ea->point(u) - eb->point(u)));
    }
    return worst;
}

double surfaceDeviation(const geom::NurbsSurface& a, const geom::NurbsSurface& b) {
    auto ea = geom::SurfaceEvaluator::create(a), eb = geom::SurfaceEvaluator::create(b);
    REQUIRE(ea);
    REQUIRE(eb);
    double worst = 0;
    for (int i = 0; i <= 61; ++i)
        for (int j = 0; j <= 59; ++j) {
            const double u = ea->uMin() + (ea->uMax() - ea->uMin()) * i / 61, v = ea->vMin() + (ea->vMax() - ea->vMin()) * j / 59;
            worst = std::max(worst, length(ea->point(u, v) - eb->point(u, v)));
        }
    return worst;
}

}  // namespace

TEST_CASE("splines edits: insert-knot, elevate-degree, refine-knots keep the shape and undo exactly", "[splines][plugin][edit]") {
    struct Case {
        std::string id;
        std::map<std::string, Value> extra;
        bool surface;
    };
    const std::vector<Case> cases{
        {"splines.insert-knot", {{"u", Value(5.37)}, {"times", Value(std::int64_t(2))}}, false},
        {"splines.elevate-degree", {{"by", Value(std::int64_t(2))}}, false},
        {"splines.refine", {{"per-span", Value(std::int64_t(3))}}, false},
        {"splines.insert-knot", {{"u", Value(0.3)}, {"direction", Value(std::string("v"))}}, true},
        {"splines.elevate-degree", {{"by", Value(std::int64_t(1))}, {"direction", Value(std::string("u"))}}, true},
        {"splines.refine", {{"per-span", Value(std::int64_t(2))}, {"direction", Value(std::string("v"))}}, true},
    };
    for (const auto& c : cases) {
        CAPTURE(c.id, c.surface);
        NodeId curve = kNoNode, surface = kNoNode;
        Scene scene = editScene(curve, surface);
        const NodeId target = c.surface ? surface : curve;
        const Node original = scene.node(target);
        const auto* algorithm = host().registry().algorithm(c.id);
        REQUIRE(algorithm);
        ParameterValues values;
        values.set("node", Value(NodeRef{target}));
        for (const auto& [k, v] : c.extra) values.set(k, v);
        Context context({}, &scene, &host().registry());
        auto result = runAlgorithm(*algorithm, values, context);
        INFO(result.errorText());
        REQUIRE(result);
        REQUIRE(result->command);
        CHECK(std::get<double>(result->report.at("max_deviation_mm")) < 1e-12);
        UndoStack undo(scene);
        REQUIRE(undo.push(std::move(result->command)));
        CHECK(undo.count() == 1);
        const Node& edited = scene.node(target);
        CHECK_FALSE(edited == original);
        if (c.surface) {
            auto before = surfaceFromNode(original), after = surfaceFromNode(edited);
            REQUIRE(before);
            REQUIRE(after);
            CHECK(surfaceDeviation(before->surface, after->surface) < 1e-12);
            CHECK(after->surface.points.size() > before->surface.points.size());
        } else {
            auto before = curveFromNode(original), after = curveFromNode(edited);
            REQUIRE(before);
            REQUIRE(after);
            CHECK(curveDeviation(before->curve, after->curve) < 1e-12);
            CHECK(after->curve.points.size() > before->curve.points.size());
            CHECK(after->kind == "nurbs");
        }
        REQUIRE(undo.undo());
        CHECK(scene.node(target) == original);
    }
}

TEST_CASE("splines edits: a knot outside the domain or a missing node is refused, the scene unchanged", "[splines][plugin][edit]") {
    NodeId curve = kNoNode, surface = kNoNode;
    Scene scene = editScene(curve, surface);
    const auto state = scene.state();
    const auto* insert = host().registry().algorithm("splines.insert-knot");
    REQUIRE(insert);
    Context context({}, &scene, &host().registry());
    for (const auto& [node, u] : std::vector<std::pair<NodeId, double>>{{curve, 12.5}, {surface + 40, 0.5}, {scene.rootId(), 0.5}}) {
        ParameterValues values;
        values.set("node", Value(NodeRef{node}));
        values.set("u", Value(u));
        auto result = runAlgorithm(*insert, values, context);
        CHECK_FALSE(result);
        CHECK_THAT(result.errorText(), Catch::Contains(node == curve ? "u" : "node"));
    }
    CHECK(scene.state().nodes == state.nodes);
}
