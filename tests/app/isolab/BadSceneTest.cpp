// Bad scenes, one table, every consumer of the scene (issue 11: "one scene-query API"): the ray
// tracer, isolab-view, the app's 3-D view (PluginPanels) and CSG editor each refuse each scene with
// the same diagnostic, the one plugin::checkScene gives: the node named as describeNode names it and
// the rule that was broken. From files, isolab-view, `isolab-cli render` and the app's File > Open
// Scene print the same line.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>

#include "DocumentScene.h"
#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "SceneNodes.h"
#include "SceneLoader.h"
#include "TempDir.h"
#include "docks/CsgEditor.h"
#include "isolab/geom/Primitives.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;
using plugin::Node;
using plugin::NodeId;
using plugin::NodeRef;
using plugin::Value;

namespace {

using Properties = test::NodeProperties;

const std::vector<double> kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
const std::vector<double> kSingular{1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

/// A node; primitives get a small sphere as their mesh payload (what the app's panels store).
Node node(NodeId id, std::string type, std::string name, Properties properties = {}, std::vector<NodeId> children = {}) {
    Node n = test::sceneNode(id, std::move(type), std::move(name), std::move(properties), std::move(children));
    if (n.type == "primitive") n.mesh = std::make_shared<const geom::TriangleMesh>(geom::uvSphere({.radius = 1, .rings = 6, .segments = 8}));
    return n;
}

/// A scene of a root group (node 1, "Scene") over @p nodes (the root's children listed in @p top).
plugin::Scene sceneOf(std::vector<NodeId> top, std::vector<Node> nodes) {
    nodes.insert(nodes.begin(), node(1, "group", "Scene", {}, std::move(top)));
    plugin::Scene scene;
    REQUIRE(scene.reset(nodes, 1, 100));
    return scene;
}

struct BadScene {
    std::string what;
    std::function<plugin::Scene()> make;
    std::string message;  ///< the rule that is broken
    NodeId node;          ///< the node the diagnostic names
    bool csg = false;     ///< the CSG editor reads it (the first csg node, id 2)
};

std::vector<BadScene> badScenes() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto primitive = [](Properties p) { return [p] { return sceneOf({2}, {node(2, "primitive", "ball", p)}); }; };
    std::vector<double> nonAffine = kIdentity;
    nonAffine[14] = 1;
    std::vector<double> notFinite = kIdentity;
    notFinite[3] = nan;
    return {
        {"a singular transform", primitive({{"transform", kSingular}}), "property 'transform' is singular", 2},
        {"a projective transform", primitive({{"transform", nonAffine}}), "property 'transform' must be affine (last row 0 0 0 1)", 2},
        {"a NaN in a transform", primitive({{"transform", notFinite}}), "property 'transform' must be finite", 2},
        {"a transform of 15 numbers", primitive({{"transform", std::vector<double>(kIdentity.begin(), kIdentity.end() - 1)}}),
         "property 'transform' must have 16 numbers (a row-major 4x4 matrix), not 15", 2},
        {"a transform as text", primitive({{"transform", std::string("identity")}}), "property 'transform' must be a list of 16 numbers, not text", 2},
        {"a hidden node's singular transform", primitive({{"transform", kSingular}, {"visible", false}}), "property 'transform' is singular", 2},
        {"visible as a number", primitive({{"visible", std::int64_t{1}}}), "property 'visible' must be true or false, not a whole number", 2},
        {"a singular transform above the drawn node",
         [] { return sceneOf({2}, {node(2, "group", "frame", {{"transform", kSingular}}, {3}), node(3, "primitive", "ball")}); },
         "property 'transform' is singular", 2},
        {"a material that is not in the scene", primitive({{"material", NodeRef{42}}}), "its material refers to node 42, which is not in the scene", 2},
        {"a material that is a group", primitive({{"material", NodeRef{1}}}), "its material refers to group 'Scene' (node 1), which is not a material node", 2},
        {"a material as a number", primitive({{"material", 3.0}}), "property 'material' must refer to a material node, not be a number", 2},
        {"a transparency of 2",
         [] { return sceneOf({2, 3}, {node(2, "material", "glass", {{"transparency", 2.0}}), node(3, "primitive", "ball", {{"material", NodeRef{2}}})}); },
         "property 'transparency' must lie in [0, 1]", 2},
        {"an unknown CSG operation",
         [] { return sceneOf({2}, {node(2, "csg", "cut", {{"operation", std::string("xor")}}, {3, 4}), node(3, "primitive", "a"), node(4, "primitive", "b")}); },
         "unknown CSG operation 'xor' (union, merge, intersection or difference)", 2, true},
        {"a CSG node without operands",
         [] { return sceneOf({2}, {node(2, "csg", "cut", {{"operation", std::string("difference")}}, {3}), node(3, "light", "lamp")}); },
         "a CSG node needs operands (children)", 2, true},
        {"a CSG operand with a singular transform",
         [] {
             return sceneOf({2}, {node(2, "csg", "cut", {{"operation", std::string("union")}}, {3, 4}), node(3, "primitive", "a", {{"visible", false}}),
                                  node(4, "primitive", "b", {{"visible", false}, {"transform", kSingular}})});
         },
         "property 'transform' is singular", 4, true},
        {"a camera looking at itself",
         [] { return sceneOf({2}, {node(2, "camera", "eye", {{"position", plugin::Vec3{1, 2, 3}}, {"target", plugin::Vec3{1, 2, 3}}})}); },
         "the camera's target must differ from its position", 2},
        {"a camera with a field of view of 180 degrees", [] { return sceneOf({2}, {node(2, "camera", "eye", {{"fov", 180.0}})}); },
         "the camera's fov must lie in (0, 180) degrees", 2},
        // Animation tracks (SceneTime.h) are checked against their parent by checkScene too.
        {"an animation whose key times go back",
         [] {
             return sceneOf({2}, {node(2, "primitive", "ball", {}, {3}),
                                  node(3, "animation", "bounce", {{"property", std::string("radius")}, {"times", std::vector<double>{0, 2, 1}}, {"values", std::vector<double>{1, 2, 3}}})});
         },
         "property 'times' must be strictly increasing", 3},
        {"an animation with a value too many",
         [] {
             return sceneOf({2}, {node(2, "primitive", "ball", {}, {3}),
                                  node(3, "animation", "bounce", {{"property", std::string("radius")}, {"times", std::vector<double>{0, 1}}, {"values", std::vector<double>{1, 2, 3}}})});
         },
         "property 'values' must hold 1 number(s) per key (2 keys), not 3", 3},
        {"an animated text property",
         [] {
             return sceneOf({2}, {node(2, "primitive", "ball", {{"shape", std::string("sphere")}}, {3}),
                                  node(3, "animation", "morph", {{"property", std::string("shape")}, {"times", std::vector<double>{0}}, {"values", std::vector<double>{1}}})});
         },
         "property 'shape' of primitive 'ball' (node 2) is text, which cannot be animated", 3},
        {"an animation key that is a singular transform",
         [] {
             std::vector<double> values = kIdentity;
             values.insert(values.end(), kSingular.begin(), kSingular.end());
             return sceneOf({2}, {node(2, "primitive", "ball", {}, {3}),
                                  node(3, "animation", "squash", {{"property", std::string("transform")}, {"times", std::vector<double>{0, 1}}, {"values", values}})});
         },
         "key 1: property 'transform' is singular", 3},
        // Spline curves and surfaces (SceneQuery.h curveFromNode, surfaceFromNode; geom::checkNurbs*).
        {"a B-spline curve whose knots go back",
         [] {
             return sceneOf({2}, {node(2, "curve", "path", {{"kind", std::string("bspline")}, {"degree", std::int64_t{2}},
                                                            {"points", std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}},
                                                            {"knots", std::vector<double>{0, 0, 0, 2, 1, 1, 1}}})});
         },
         "knots[4]: decreases (1.000000 after 2.000000)", 2},
        {"a NURBS surface with a zero weight",
         [] {
             return sceneOf({2}, {node(2, "surface", "sheet", {{"kind", std::string("nurbs")}, {"count_u", std::int64_t{2}}, {"count_v", std::int64_t{2}},
                                                               {"degree_u", std::int64_t{1}}, {"degree_v", std::int64_t{1}},
                                                               {"points", std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}},
                                                               {"weights", std::vector<double>{1, 1, 0, 1}}})});
         },
         "weights[2]: must be a finite number above 0 (it is 0.000000)", 2},
        {"a directional light without a direction",
         [] { return sceneOf({2}, {node(2, "light", "sun", {{"kind", std::string("directional")}, {"direction", plugin::Vec3{0, 0, 0}}})}); },
         "property 'direction' must not be the zero vector", 2},
    };
}

/// The one error of a failed result.
template <class T>
Diagnostic errorOf(const Result<T>& r) {
    REQUIRE_FALSE(r);
    for (const auto& d : r.diagnostics())
        if (d.severity == Severity::Error) return d;
    FAIL("no error diagnostic");
    return {};
}

/// The stderr line of a program, less its "PROGRAM: " prefix and the newline.
std::string errorLine(const test::ProcessRun& r, const std::string& program) {
    std::string line = r.err;
    if (line.rfind(program + ": ", 0) == 0) line = line.substr(program.size() + 2);
    while (!line.empty() && line.back() == '\n') line.pop_back();
    return line;
}

}  // namespace

TEST_CASE("Bad scenes: the ray tracer, isolab-view and the CSG editor refuse each the same way, naming the node", "[scene][query]") {
    for (const BadScene& c : badScenes()) {
        CAPTURE(c.what);
        const plugin::Scene scene = c.make();
        const std::string where = plugin::describeNode(scene.node(c.node));

        const Diagnostic checked = errorOf(plugin::checkScene(scene));
        CHECK(checked.message == c.message);
        CHECK(checked.location == where);

        plugin::Context context;
        const Diagnostic traced = errorOf(raytracer::buildDocumentScene(scene, context));
        CHECK(traced.message == c.message);
        CHECK(traced.location == where);

        const Diagnostic viewed = errorOf(view::drawableScene(scene, "scene.json"));
        CHECK(viewed.message == c.message);
        CHECK(viewed.location == "scene.json: " + where);

        if (c.csg) {
            const Diagnostic edited = errorOf(app::csg::operandsOf(scene, 2));
            CHECK(edited.message == c.message);
            CHECK(edited.location == where);
        }
    }
}

TEST_CASE("Bad scene files: isolab-view, isolab-cli render and the app print the same line", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);  // before the shared plugin host loads
    test::guiApplication();
    test::PanelsWindow w;
    test::TempDir dir;
    int index = 0, files = 0, named = 0;
    for (const BadScene& c : badScenes()) {
        CAPTURE(c.what);
        const plugin::Scene scene = c.make();
        const std::string where = plugin::describeNode(scene.node(c.node));

        // In memory: the app refuses the edit that would make the scene, and keeps its own.
        const plugin::Scene before = *w.panels->scene();
        const Diagnostic pushed = errorOf(w.panels->push(std::make_unique<plugin::ReplaceSceneCommand>(scene.state(), "bad")));
        CHECK(pushed.message == c.message);
        CHECK(pushed.location == where);
        CHECK(*w.panels->scene() == before);

        // From a file (those JSON can hold: NaN cannot be written). A scene the node types already
        // refuse (a choice or range) is refused by the scene file reader first: by all alike.
        const auto file = dir / ("bad-" + std::to_string(++index) + ".json");
        if (!plugin::saveScene(scene, file)) continue;
        ++files;
        const test::ProcessRun viewRun = test::runProcess(ISOLAB_VIEW, {file.string(), "--snapshot", (dir / "o.png").string()}, {{"DISPLAY", ""}});
        const test::ProcessRun renderRun = test::runProcess(ISOLAB_CLI, {"render", file.string(), "-o", (dir / "o.png").string()});
        const auto opened = w.panels->openScene(file.string());
        CHECK(viewRun.status == 3);
        CHECK(renderRun.status == 3);
        const std::string line = errorLine(viewRun, "isolab-view");
        CHECK(errorLine(renderRun, "isolab-cli") == line);
        CHECK(opened.errorText() == line);
        if (line.find(c.message) != std::string::npos) {
            CHECK(line == file.string() + ": " + where + ": " + c.message);
            ++named;
        }
        CHECK_FALSE(std::filesystem::exists(dir / "o.png"));
        CHECK(*w.panels->scene() == before);
    }
    CHECK(files >= 14);  // all but the NaN case and the text transform, which JSON or the types refuse
    CHECK(named >= 8);   // those the node types accept reach SceneQuery's rules
    CHECK(w.errors.isEmpty());
}
