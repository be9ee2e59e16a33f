// isolab-view draws a transparent material translucent: the meshes behind a glass one show through
// it (blended after the opaque ones, farthest first), as the app's 3-D view draws them.
#include <map>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "TempDir.h"
#include "ViewTestSupport.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab::test::view;
namespace plugin = isolab::plugin;

namespace {

plugin::NodeId addNode(plugin::Scene& scene, const std::string& type, const std::string& name, std::map<std::string, plugin::Value> properties) {
    plugin::NodeTree tree = plugin::singleNode(type, name, std::move(properties));
    scene.assignIds(tree);
    const plugin::NodeId id = tree.nodes[0].id;
    REQUIRE(scene.insertTree(std::move(tree), scene.rootId()));
    return id;
}

/// A white ball of @p transparency in front of a red box, seen from the front (-y): the centre pixel.
std::array<int, 3> centreThroughBall(double transparency, const TempDir& dir) {
    plugin::Scene s;
    const plugin::NodeId white = addNode(s, "material", "white", {{"diffuse", plugin::Vec3{0.9, 0.9, 0.9}}, {"transparency", transparency}});
    const plugin::NodeId red = addNode(s, "material", "red", {{"diffuse", plugin::Vec3{0.9, 0.05, 0.05}}});
    addNode(s, "primitive", "ball", {{"shape", std::string("sphere")}, {"radius", 6.0}, {"material", plugin::NodeRef{white}}});
    addNode(s, "primitive", "wall",
            {{"shape", std::string("box")}, {"size", plugin::Vec3{30, 2, 30}},
             {"transform", std::vector<double>{1, 0, 0, 0, 0, 1, 0, 20, 0, 0, 1, 0, 0, 0, 0, 1}}, {"material", plugin::NodeRef{red}}});
    addNode(s, "camera", "front", {{"position", plugin::Vec3{0, -60, 0}}, {"target", plugin::Vec3{0, 0, 0}}, {"up", plugin::Vec3{0, 0, 1}}, {"fov", 40.0}});
    addNode(s, "light", "key", {{"kind", std::string("point")}, {"position", plugin::Vec3{-10, -60, 10}}});
    const std::string name = "glass-" + std::to_string(static_cast<int>(transparency * 100));
    const auto doc = dir / (name + ".json");
    REQUIRE(plugin::saveScene(s, doc));
    const Snapshot snap = snapshot(doc, {"--width", "160", "--height", "120"}, dir, name + ".png");
    return snap.image.at(80, 60);
}

}  // namespace

TEST_CASE("isolab-view scene: a transparent material is drawn translucent, what lies behind showing through", "[view][scene][transparency]") {
    REQUIRE_XVFB();
    TempDir dir;
    const auto opaque = centreThroughBall(0.0, dir);
    const auto glass = centreThroughBall(0.6, dir);
    CAPTURE(opaque, glass);
    // Opaque: the white ball alone (no red cast). Glass: the ball blended over the red wall.
    CHECK(std::abs(opaque[0] - opaque[1]) < 20);
    CHECK(glass[0] - glass[1] > 60);
    CHECK(glass[1] < opaque[1] - 30);  // (its back faces are blended too: about 64 % of the ball)
}
