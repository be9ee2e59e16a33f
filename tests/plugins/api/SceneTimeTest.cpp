// The scene at a time t (SceneTime.h): animation nodes evaluated against analytic truth — linear
// and step keys, whole numbers, colours, transforms blended by translation, rotation (slerp, the
// shorter arc) and stretch — and bad tracks refused naming the node.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "SceneNodes.h"
#include "TempDir.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

using namespace isolab;
using namespace isolab::plugin;
using Catch::Matchers::WithinAbs;

namespace {

using Properties = test::NodeProperties;
using test::sceneNode;

/// Root group 1 over node 2 (of @p type, with @p properties), whose one child 3 is an animation.
Scene animated(const std::string& type, Properties properties, Properties track) {
    Scene scene;
    REQUIRE(scene.reset({sceneNode(1, "group", "Scene", {}, {2}), sceneNode(2, type, "target", std::move(properties), {3}),
                         sceneNode(3, "animation", "track", std::move(track))},
                        1, 10));
    return scene;
}

Value at(const Scene& scene, double t, const std::string& key) {
    auto evaluated = sceneAtTime(scene, t);
    REQUIRE(evaluated);
    const Value* v = evaluated->node(2).property(key);
    REQUIRE(v);
    return *v;
}

std::vector<double> matrixOf(const geom::Transform& t) { return transformValue(t); }

std::vector<double> keys(const std::vector<geom::Transform>& transforms) {
    std::vector<double> out;
    for (const auto& t : transforms) {
        const auto m = matrixOf(t);
        out.insert(out.end(), m.begin(), m.end());
    }
    return out;
}

void checkMatrix(const Value& value, const geom::Transform& expected) {
    const auto& got = std::get<std::vector<double>>(value);
    const auto want = matrixOf(expected);
    REQUIRE(got.size() == 16);
    for (int i = 0; i < 16; ++i) CHECK_THAT(got[i], WithinAbs(want[i], 1e-9));
}

std::string errorOf(const Result<Scene>& r) {
    REQUIRE_FALSE(r);
    return r.diagnostics().front().location + ": " + r.diagnostics().front().message;
}

}  // namespace

TEST_CASE("Scene time: linear and step keys of a number, held before the first and after the last", "[scene][time]") {
    const Scene scene = animated("primitive", {{"radius", 5.0}}, {{"property", std::string("radius")}, {"times", std::vector<double>{1, 3}},
                                                                  {"values", std::vector<double>{2, 6}}});
    CHECK(std::get<double>(at(scene, 0, "radius")) == 2);    // before the first key
    CHECK(std::get<double>(at(scene, 1, "radius")) == 2);
    CHECK_THAT(std::get<double>(at(scene, 2.5, "radius")), WithinAbs(5, 1e-12));  // 2 + 0.75 * 4
    CHECK(std::get<double>(at(scene, 3, "radius")) == 6);
    CHECK(std::get<double>(at(scene, 99, "radius")) == 6);  // after the last

    Scene step = animated("primitive", {{"radius", 5.0}}, {{"property", std::string("radius")}, {"times", std::vector<double>{1, 3}},
                                                           {"values", std::vector<double>{2, 6}}, {"interpolation", std::string("step")}});
    CHECK(std::get<double>(at(step, 2.999, "radius")) == 2);
    CHECK(std::get<double>(at(step, 3, "radius")) == 6);
    // The original is untouched, and a scene without tracks comes back equal.
    CHECK(std::get<double>(*scene.node(2).property("radius")) == 5);
    Scene still;
    auto same = sceneAtTime(still, 4);
    REQUIRE(same);
    CHECK(*same == still);
}

TEST_CASE("Scene time: whole numbers stay whole and colours blend per component", "[scene][time]") {
    const Scene segments = animated("primitive", {{"resolution", std::int64_t{8}}},
                                    {{"property", std::string("resolution")}, {"times", std::vector<double>{0, 1}}, {"values", std::vector<double>{3, 10}}});
    const Value half = at(segments, 0.5, "resolution");
    REQUIRE(std::holds_alternative<std::int64_t>(half));
    CHECK(std::get<std::int64_t>(half) == 7);  // 6.5 rounded to nearest

    const Scene fade = animated("material", {{"diffuse", Vec3{1, 0, 0}}},
                                {{"property", std::string("diffuse")}, {"times", std::vector<double>{0, 2}}, {"values", std::vector<double>{1, 0, 0, 0, 0, 1}}});
    const Vec3 c = std::get<Vec3>(at(fade, 0.5, "diffuse"));
    CHECK_THAT(c[0], WithinAbs(0.75, 1e-12));
    CHECK(c[1] == 0);
    CHECK_THAT(c[2], WithinAbs(0.25, 1e-12));
}

TEST_CASE("Scene time: a transform blends by translation, rotation (slerp) and stretch, never entry by entry", "[scene][time]") {
    using geom::Transform;
    const double pi = std::acos(-1.0);
    const Transform start = Transform::translate({0, 0, 0});
    const Transform end = Transform::translate({10, -4, 2}) * Transform::rotateZ(pi / 2) * Transform::scale(3);
    const Scene scene = animated("group", {}, {{"property", std::string("transform")}, {"times", std::vector<double>{0, 1}},
                                               {"values", keys({start, end})}});
    // Halfway: half the translation, 45 degrees, scale 2 (entry by entry would give cos = sin = 1.5·0.5: a shrunken rotation).
    checkMatrix(at(scene, 0.5, "transform"), Transform::translate({5, -2, 1}) * Transform::rotateZ(pi / 4) * Transform::scale(2));
    checkMatrix(at(scene, 0.25, "transform"), Transform::translate({2.5, -1, 0.5}) * Transform::rotateZ(pi / 8) * Transform::scale(1.5));
    checkMatrix(at(scene, 1, "transform"), end);
    // The world transform of the evaluated scene is the evaluated one (every query reads the copy).
    auto evaluated = sceneAtTime(scene, 0.5);
    REQUIRE(evaluated);
    auto world = worldTransform(*evaluated, 2);
    REQUIRE(world);
    const geom::Point3 p = (*world)(geom::Point3{1, 0, 0});
    CHECK_THAT(p.x, WithinAbs(5 + 2 * std::cos(pi / 4), 1e-9));
    CHECK_THAT(p.y, WithinAbs(-2 + 2 * std::sin(pi / 4), 1e-9));

    // 170 degrees to -170 degrees turns through 180 (the shorter arc of 20 degrees), not back through 0.
    const Scene wrap = animated("group", {}, {{"property", std::string("transform")}, {"times", std::vector<double>{0, 1}},
                                              {"values", keys({Transform::rotateZ(170 * pi / 180), Transform::rotateZ(-170 * pi / 180)})}});
    checkMatrix(at(wrap, 0.5, "transform"), Transform::rotateZ(pi));

    // A mirrored pair (both keys mirror) blends; shear is kept in the stretch.
    const Transform mirror = Transform::scale(-1, 1, 1);
    const Scene mirrored = animated("group", {}, {{"property", std::string("transform")}, {"times", std::vector<double>{0, 1}},
                                                  {"values", keys({mirror, mirror * Transform::scale(3)})}});
    checkMatrix(at(mirrored, 0.5, "transform"), mirror * Transform::scale(2));
}

TEST_CASE("Scene time: bad tracks are refused naming the animation node", "[scene][time]") {
    const auto track = [](Properties p) { return animated("primitive", {{"radius", 1.0}, {"shape", std::string("sphere")}}, std::move(p)); };
    const std::string where = "animation 'track' (node 3): ";
    CHECK(errorOf(sceneAtTime(track({{"property", std::string("radius")}, {"times", std::vector<double>{0, 2, 1}}, {"values", std::vector<double>{1, 2, 3}}}), 0)) ==
          where + "property 'times' must be strictly increasing");
    CHECK(errorOf(sceneAtTime(track({{"property", std::string("radius")}, {"times", std::vector<double>{0, 1}}, {"values", std::vector<double>{1, 2, 3}}}), 0)) ==
          where + "property 'values' must hold 1 number(s) per key (2 keys), not 3");
    CHECK(errorOf(sceneAtTime(track({{"property", std::string("shape")}, {"times", std::vector<double>{0}}, {"values", std::vector<double>{1}}}), 0)) ==
          where + "property 'shape' of primitive 'target' (node 2) is text, which cannot be animated");
    CHECK(errorOf(sceneAtTime(track({{"property", std::string("radius")}, {"times", std::vector<double>{}}, {"values", std::vector<double>{}}}), 0)) ==
          where + "property 'times' needs at least one key");
    CHECK(errorOf(sceneAtTime(track({{"property", std::string("radius")}, {"times", std::vector<double>{0}}, {"values", std::vector<double>{1}},
                                     {"interpolation", std::string("cubic")}}),
                              0)) == where + "unknown interpolation 'cubic' (step, linear, catmull-rom, kochanek-bartels or bezier)");
    std::vector<double> singular = matrixOf(geom::Transform{});
    singular[5] = 0;
    std::vector<double> bad = keys({geom::Transform{}});
    bad.insert(bad.end(), singular.begin(), singular.end());
    CHECK(errorOf(sceneAtTime(track({{"property", std::string("transform")}, {"times", std::vector<double>{0, 1}}, {"values", bad}}), 0)) ==
          where + "key 1: property 'transform' is singular");
    std::vector<double> flip = keys({geom::Transform{}, geom::Transform::scale(-1, 1, 1)});
    CHECK(errorOf(sceneAtTime(track({{"property", std::string("transform")}, {"times", std::vector<double>{0, 1}}, {"values", flip}}), 0)) ==
          where + "keys 0 and 1 differ in handedness (one mirrors) and cannot be blended: use step interpolation");
    CHECK(sceneAtTime(track({{"property", std::string("transform")}, {"times", std::vector<double>{0, 1}}, {"values", flip}, {"interpolation", std::string("step")}}), 0.5));
    CHECK(errorOf(sceneAtTime(track({{"property", std::string("radius")}, {"times", std::vector<double>{0}}, {"values", std::vector<double>{1}}}),
                              std::numeric_limits<double>::infinity())) == "scene: the time must be a finite number of seconds");
}

TEST_CASE("Scene time: keys that land outside a property's range fail at the node they land on, and checkScene checks every track", "[scene][time]") {
    // Transparency 0 at t = 0, 2 at t = 1: fine at 0.25 (0.5), refused at 1 for the material.
    const Scene glass = animated("material", {}, {{"property", std::string("transparency")}, {"times", std::vector<double>{0, 1}},
                                                  {"values", std::vector<double>{0, 2}}});
    CHECK(sceneAtTime(glass, 0.25));
    CHECK(errorOf(sceneAtTime(glass, 1)) == "material 'target' (node 2): property 'transparency' 2 is outside the range [0, 1] at 1 s (animated by animation 'track' (node 3))");
    CHECK(checkScene(glass));  // the track itself is well formed

    // Two tracks of one property: the second is refused.
    Scene twice;
    const Properties radius{{"property", std::string("radius")}, {"times", std::vector<double>{0}}, {"values", std::vector<double>{1}}};
    REQUIRE(twice.reset({sceneNode(1, "group", "Scene", {}, {2}), sceneNode(2, "primitive", "ball", {}, {3, 4}), sceneNode(3, "animation", "a", radius),
                         sceneNode(4, "animation", "b", radius)},
                        1, 10));
    auto checked = checkScene(twice);
    REQUIRE_FALSE(checked);
    CHECK(checked.diagnostics().front().location == "animation 'b' (node 4)");
    CHECK(checked.diagnostics().front().message == "property 'radius' of its parent is animated by animation 'a' (node 3) already");

    // An animation node is never a CSG operand.
    Scene csg;
    REQUIRE(csg.reset({sceneNode(1, "group", "Scene", {}, {2}), sceneNode(2, "csg", "cut", {{"operation", std::string("union")}}, {3, 4}),
                       sceneNode(3, "primitive", "ball"), sceneNode(4, "animation", "spin", {{"property", std::string("voxel_size")}, {"times", std::vector<double>{0}}, {"values", std::vector<double>{0.5}}})},
                      1, 10));
    auto operands = csgOperands(csg, 2);
    REQUIRE(operands);
    CHECK(operands->operands == std::vector<NodeId>{3});
}

TEST_CASE("Scene time: animation nodes round-trip through a scene file, with the key range", "[scene][time]") {
    NodeTypes types;
    for (auto& t : coreNodeTypes()) REQUIRE(types.add(std::move(t)));
    Scene scene = animated("primitive", {{"radius", 1.0}}, {{"property", std::string("radius")}, {"times", std::vector<double>{-0.5, 4}},
                                                            {"values", std::vector<double>{1, 9}}});
    scene.setNodeTypes(&types);
    test::TempDir dir;
    const auto path = dir / "animated.json";
    REQUIRE(saveScene(scene, path));
    auto loaded = loadScene(path, &types);
    REQUIRE(loaded);
    for (NodeId id : scene.nodeIds()) {
        CAPTURE(id);
        CHECK(loaded->node(id).type == scene.node(id).type);
        for (const auto& [k, v] : scene.node(id).properties) {
            CAPTURE(k, formatValue(v));
            const Value* w = loaded->node(id).property(k);
            REQUIRE(w);
            CHECK(formatValue(*w) == formatValue(v));
            CHECK(w->index() == v.index());
        }
    }
    // The reader fills in the type's defaults: a track interpolates linearly unless it says otherwise.
    CHECK(std::get<std::string>(*loaded->node(3).property("interpolation")) == "linear");
    CHECK(loaded->nextId() == scene.nextId());
    const auto range = animationRange(*loaded);
    REQUIRE(range);
    CHECK(range->first == -0.5);
    CHECK(range->second == 4);
    CHECK_FALSE(animationRange(Scene{}));
    CHECK_THAT(std::get<double>(at(*loaded, 1.75, "radius")), WithinAbs(5, 1e-12));
}

TEST_CASE("Scene time: every node takes animation children, even a type without children of its own", "[scene][time]") {
    NodeTypes types;
    for (auto& t : coreNodeTypes()) REQUIRE(types.add(std::move(t)));
    Scene scene;
    scene.setNodeTypes(&types);
    UndoStack undo(scene);
    auto camera = std::make_unique<AddNodeCommand>(singleNode("camera", "eye"));
    AddNodeCommand* added = camera.get();
    REQUIRE(undo.push(std::move(camera)));
    const NodeId eye = added->nodeId();
    const NodeTree dolly = singleNode("animation", "dolly", {{"property", std::string("position")}, {"times", std::vector<double>{0, 1}},
                                                            {"values", std::vector<double>{0, 0, 500, 0, 0, 100}}});
    CHECK(undo.push(std::make_unique<AddNodeCommand>(dolly, eye)));
    auto ball = undo.push(std::make_unique<AddNodeCommand>(singleNode("primitive", "ball"), eye));
    REQUIRE_FALSE(ball);
    CHECK(ball.errorText().find("a 'camera' node has no children") != std::string::npos);
    auto at = sceneAtTime(scene, 0.5);
    REQUIRE(at);
    CHECK(std::get<Vec3>(*at->node(eye).property("position")) == Vec3{0, 0, 300});
}
