// Editing animation keys as commands (SceneKeys.h): the first key makes the track, later keys
// insert in time order or replace, the scene at t follows, every step undoes, the last key's
// deletion removes the track, and what cannot be keyed is refused naming the node.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "SceneNodes.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneKeys.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

using namespace isolab;
using namespace isolab::plugin;
using Catch::Matchers::WithinAbs;

namespace {

Scene sphereScene() {
    Scene scene;
    REQUIRE(scene.reset({test::sceneNode(1, "group", "Scene", {}, {2}),
                         test::sceneNode(2, "primitive", "ball", {{"shape", std::string("sphere")}, {"radius", 4.0}, {"resolution", std::int64_t{16}}})},
                        1, 10));
    return scene;
}

void key(UndoStack& undo, Scene& scene, const std::string& property, double t) {
    auto command = setKeyCommand(scene, 2, property, t);
    REQUIRE(command);
    REQUIRE(undo.push(std::move(*command)));
}

double radiusAt(const Scene& scene, double t) {
    auto at = sceneAtTime(scene, t);
    INFO((at ? std::string() : at.errorText()));
    REQUIRE(at);
    return std::get<double>(*at->node(2).property("radius"));
}

}  // namespace

TEST_CASE("Scene keys: keys set from the stored value make a track that the scene follows, each one undoable", "[scene][time][keys]") {
    Scene scene = sphereScene();
    UndoStack undo(scene);
    const auto keyable = keyableProperties(scene, 2);
    REQUIRE(keyable.size() >= 3);
    CHECK(keyable.front() == "transform");
    CHECK(std::find(keyable.begin(), keyable.end(), "radius") != keyable.end());
    CHECK(std::find(keyable.begin(), keyable.end(), "shape") == keyable.end());  // text

    key(undo, scene, "radius", 0);
    const NodeId track = trackOf(scene, 2, "radius");
    REQUIRE(track != kNoNode);
    CHECK(scene.node(track).parent == 2);
    CHECK(keyTimes(scene, 2, "radius") == std::vector<double>{0});

    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(2, "radius", Value(8.0))));
    key(undo, scene, "radius", 2);
    CHECK(keyTimes(scene, 2, "radius") == std::vector<double>{0, 2});
    CHECK_THAT(radiusAt(scene, 1), WithinAbs(6, 1e-12));  // two keys: Catmull-Rom is the straight line

    // A key between the two, inserted in time order; one at an existing time replaces it.
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(2, "radius", Value(5.0))));
    key(undo, scene, "radius", 1);
    CHECK(keyTimes(scene, 2, "radius") == std::vector<double>{0, 1, 2});
    CHECK_THAT(radiusAt(scene, 1), WithinAbs(5, 1e-12));
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(2, "radius", Value(7.0))));
    key(undo, scene, "radius", 2 + 1e-9);
    CHECK(keyTimes(scene, 2, "radius") == std::vector<double>{0, 1, 2});
    CHECK_THAT(radiusAt(scene, 2), WithinAbs(7, 1e-12));
    undo.undo();
    CHECK_THAT(radiusAt(scene, 2), WithinAbs(8, 1e-12));

    // Deleting keys; the last one takes the track with it, and undo brings it back.
    auto del = deleteKeyCommand(scene, 2, "radius", 1);
    REQUIRE(del);
    REQUIRE(undo.push(std::move(*del)));
    CHECK(keyTimes(scene, 2, "radius") == std::vector<double>{0, 2});
    for (double t : {0.0, 2.0}) {
        auto d = deleteKeyCommand(scene, 2, "radius", t);
        REQUIRE(d);
        REQUIRE(undo.push(std::move(*d)));
    }
    CHECK(trackOf(scene, 2, "radius") == kNoNode);
    undo.undo();
    CHECK(keyTimes(scene, 2, "radius") == std::vector<double>{2});
}

TEST_CASE("Scene keys: a transform key without a stored transform is the identity, and transforms blend by squad", "[scene][time][keys]") {
    Scene scene = sphereScene();
    UndoStack undo(scene);
    key(undo, scene, "transform", 0);
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(2, "transform", Value(transformValue(geom::Transform::translate({10, 0, 0}))))));
    key(undo, scene, "transform", 1);
    auto half = sceneAtTime(scene, 0.5);
    REQUIRE(half);
    CHECK_THAT(std::get<std::vector<double>>(*half->node(2).property("transform"))[3], WithinAbs(5, 1e-12));
}

TEST_CASE("Scene keys: what cannot be keyed is refused naming the node", "[scene][time][keys]") {
    Scene scene = sphereScene();
    auto text = setKeyCommand(scene, 2, "shape", 0);
    REQUIRE_FALSE(text);
    CHECK(text.diagnostics().front().location == "primitive 'ball' (node 2)");
    CHECK(text.diagnostics().front().message == "property 'shape' is not a number, 3-vector or list of numbers, so it cannot be keyed");
    CHECK_FALSE(setKeyCommand(scene, 2, "radius", std::nan("")));
    CHECK_FALSE(setKeyCommand(scene, 99, "radius", 0));
    auto none = deleteKeyCommand(scene, 2, "radius", 0);
    REQUIRE_FALSE(none);
    CHECK(none.diagnostics().front().message == "property 'radius' has no key at 0.000000 s");
}

TEST_CASE("Scene keys: visibility is keyed as 0 or 1 and switches at its keys, whatever the interpolation", "[scene][time][keys]") {
    Scene scene = sphereScene();
    UndoStack undo(scene);
    key(undo, scene, "visible", 1);  // visible (its default) from 1 s
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(2, "visible", Value(false))));
    key(undo, scene, "visible", 2);
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(2, "visible", Value(true))));
    key(undo, scene, "visible", 3);
    const auto visibleAt = [&scene](double t) {
        auto at = sceneAtTime(scene, t);
        REQUIRE(at);
        return std::get<bool>(*at->node(2).property("visible"));
    };
    CHECK(visibleAt(0));  // before the first key: the first value
    CHECK(visibleAt(1.99));
    CHECK_FALSE(visibleAt(2));
    CHECK_FALSE(visibleAt(2.999));
    CHECK(visibleAt(3));
    // A track of another value than 0 or 1 is refused.
    const NodeId track = trackOf(scene, 2, "visible");
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(track, "values", Value(std::vector<double>{1, 0.5, 1}))));
    auto bad = sceneAtTime(scene, 0);
    REQUIRE_FALSE(bad);
    CHECK(bad.diagnostics().front().message == "property 'visible' is true or false: its keys are 0 or 1");
}

TEST_CASE("Scene keys: a moved key takes its value, handles and parameters along past other keys, and undoes", "[scene][time][keys]") {
    Scene scene = sphereScene();
    UndoStack undo(scene);
    for (auto [t, r] : {std::pair{0.0, 1.0}, std::pair{1.0, 2.0}, std::pair{2.0, 3.0}}) {
        REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(2, "radius", Value(r))));
        key(undo, scene, "radius", t);
    }
    const NodeId track = trackOf(scene, 2, "radius");
    // Per-key Bezier handles (in, out) and TCB triples, so that the reordering can be seen.
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(track, "tangents", Value(std::vector<double>{10, 11, 20, 21, 30, 31}))));
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(track, "interpolation", Value(std::string("bezier")))));
    const std::size_t before = undo.count();

    // The first key (value 1) moves past both others to 3 s with a new value 5.
    auto move = moveKeyCommand(scene, 2, "radius", 0, 3, {5});
    REQUIRE(move);
    REQUIRE(undo.push(std::move(*move)));
    CHECK(undo.count() == before + 1);
    const Node& moved = scene.node(track);
    CHECK(std::get<std::vector<double>>(*moved.property("times")) == std::vector<double>{1, 2, 3});
    CHECK(std::get<std::vector<double>>(*moved.property("values")) == std::vector<double>{2, 3, 5});
    CHECK(std::get<std::vector<double>>(*moved.property("tangents")) == std::vector<double>{20, 21, 30, 31, 10, 11});
    CHECK_THAT(radiusAt(scene, 3), WithinAbs(5, 1e-12));

    // Backwards past one key, the value kept.
    auto back = moveKeyCommand(scene, 2, "radius", 2, 0.5);
    REQUIRE(back);
    REQUIRE(undo.push(std::move(*back)));
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("times")) == std::vector<double>{0.5, 1, 3});
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("values")) == std::vector<double>{3, 2, 5});
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("tangents")) == std::vector<double>{30, 31, 20, 21, 10, 11});

    REQUIRE(undo.undo());
    REQUIRE(undo.undo());
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("times")) == std::vector<double>{0, 1, 2});
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("values")) == std::vector<double>{1, 2, 3});
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("tangents")) == std::vector<double>{10, 11, 20, 21, 30, 31});

    // Refused, naming the node: no key there, onto another key, a non-finite time or value, a wrong width.
    const auto refused = [&](double from, double to, std::vector<double> value, const std::string& words) {
        auto r = moveKeyCommand(scene, 2, "radius", from, to, value);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Matchers::Contains(words));
    };
    refused(0.7, 1.5, {}, "has no key at");
    refused(0, 1, {}, "already has a key at");
    refused(0, std::nan(""), {}, "finite");
    refused(0, 0.5, {std::numeric_limits<double>::infinity()}, "finite");
    refused(0, 0.5, {1, 2}, "holds 1 numbers, not 2");
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("times")) == std::vector<double>{0, 1, 2});

    // Kochanek-Bartels parameters per key travel with their key too.
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(track, "tangents", Value(std::vector<double>{}))));
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(track, "interpolation", Value(std::string("kochanek-bartels")))));
    REQUIRE(undo.push(std::make_unique<SetPropertyCommand>(track, "tcb", Value(std::vector<double>{0.1, 0, 0, 0.2, 0, 0, 0.3, 0, 0}))));
    auto kb = moveKeyCommand(scene, 2, "radius", 1, 2.5);
    REQUIRE(kb);
    REQUIRE(undo.push(std::move(*kb)));
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("tcb")) == std::vector<double>{0.1, 0, 0, 0.3, 0, 0, 0.2, 0, 0});
    CHECK_THAT(radiusAt(scene, 2.5), WithinAbs(2, 1e-12));

    // Setting a key between others and deleting one keep the per-key lists one entry a key.
    key(undo, scene, "radius", 1.5);
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("tcb")).size() == 12);
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("tcb"))[3] == 0);  // the new key's, Catmull-Rom's
    auto gone = deleteKeyCommand(scene, 2, "radius", 0);
    REQUIRE(gone);
    REQUIRE(undo.push(std::move(*gone)));
    CHECK(std::get<std::vector<double>>(*scene.node(track).property("tcb")) == std::vector<double>{0, 0, 0, 0.3, 0, 0, 0.2, 0, 0});
    CHECK(checkScene(scene));
}
