// The cubic kinds of animation keys (SceneTime.h): Catmull-Rom, Kochanek-Bartels and Bezier
// against analytic truth (cubics and quadratics they must reproduce, Hermite values at mid
// interval, slopes at the keys), and squad on transform keys (keys hit exactly, constant angular
// speed on one axis, a continuous angular velocity through a key off the axis).
#include <catch2/catch.hpp>

#include <cmath>

#include "SceneNodes.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

using namespace isolab;
using namespace isolab::plugin;
using Catch::Matchers::WithinAbs;

namespace {

using Properties = test::NodeProperties;
using test::sceneNode;

/// A number property "radius" of node 2, animated by node 3 with @p track.
Scene radiusTrack(Properties track) {
    Scene scene;
    REQUIRE(scene.reset({sceneNode(1, "group", "Scene", {}, {2}), sceneNode(2, "primitive", "target", {{"radius", 5.0}}, {3}),
                         sceneNode(3, "animation", "track", std::move(track))},
                        1, 10));
    return scene;
}

Properties keys(std::vector<double> times, std::vector<double> values, const std::string& interpolation) {
    return {{"property", std::string("radius")}, {"times", std::move(times)}, {"values", std::move(values)}, {"interpolation", interpolation}};
}

double radiusAt(const Scene& scene, double t) {
    auto evaluated = sceneAtTime(scene, t);
    REQUIRE(evaluated);
    return std::get<double>(*evaluated->node(2).property("radius"));
}

double slopeAt(const Scene& scene, double t, double h = 1e-6) { return (radiusAt(scene, t + h) - radiusAt(scene, t - h)) / (2 * h); }

std::string errorOf(const Scene& scene) {
    auto r = sceneAtTime(scene, 0);
    REQUIRE_FALSE(r);
    return r.diagnostics().front().message;
}

}  // namespace

TEST_CASE("Scene curves: Catmull-Rom passes through its keys and reproduces a quadratic between interior keys", "[scene][time][curves]") {
    // f(t) = 2 + t + t^2 / 2 keyed at t = 0..4: the central slope is f' exactly, so the Hermite
    // cubic between interior keys is f itself.
    const auto f = [](double t) { return 2 + t + t * t / 2; };
    std::vector<double> times{0, 1, 2, 3, 4}, values;
    for (double t : times) values.push_back(f(t));
    const Scene scene = radiusTrack(keys(times, values, "catmull-rom"));
    for (double t : times) CHECK_THAT(radiusAt(scene, t), WithinAbs(f(t), 1e-12));
    for (double t : {1.25, 1.5, 2.1, 2.75}) CHECK_THAT(radiusAt(scene, t), WithinAbs(f(t), 1e-12));
    // The slope is continuous through the keys and equals the central difference there.
    for (double t : {1.0, 2.0, 3.0}) CHECK_THAT(slopeAt(scene, t), WithinAbs(1 + t, 1e-5));
    // Held outside the keys.
    CHECK(radiusAt(scene, -1) == f(0));
    CHECK(radiusAt(scene, 9) == f(4));
}

TEST_CASE("Scene curves: Catmull-Rom on unevenly spaced keys reproduces a straight line and keeps a continuous slope", "[scene][time][curves]") {
    std::vector<double> times{0, 0.5, 2, 2.25, 5}, values;
    for (double t : times) values.push_back(30 - 2 * t);
    const Scene line = radiusTrack(keys(times, values, "catmull-rom"));
    for (double t : {0.1, 0.7, 1.9, 2.2, 4.0}) CHECK_THAT(radiusAt(line, t), WithinAbs(30 - 2 * t, 1e-12));

    const Scene bumpy = radiusTrack(keys({0, 0.5, 2, 2.25, 5}, {1, 4, 2, 3, 1}, "catmull-rom"));
    const auto left = [](const Scene& s, double t) { return (radiusAt(s, t) - radiusAt(s, t - 1e-7)) / 1e-7; };
    const auto right = [](const Scene& s, double t) { return (radiusAt(s, t + 1e-7) - radiusAt(s, t)) / 1e-7; };
    for (double t : {0.5, 2.0, 2.25}) CHECK_THAT(left(bumpy, t), WithinAbs(right(bumpy, t), 1e-4));
    // The slope at key 1 is (v2 - v0) / (t2 - t0).
    CHECK_THAT(slopeAt(bumpy, 0.5), WithinAbs((2.0 - 1.0) / 2.0, 1e-5));
}

TEST_CASE("Scene curves: Kochanek-Bartels tension, continuity and bias shape the slopes by the paper's formulas", "[scene][time][curves]") {
    const std::vector<double> times{0, 1, 2, 3}, values{0, 2, 1, 3};
    // Zero TCB is Catmull-Rom.
    Properties zero = keys(times, values, "kochanek-bartels");
    zero["tcb"] = std::vector<double>{0, 0, 0};
    const Scene kb0 = radiusTrack(zero), cr = radiusTrack(keys(times, values, "catmull-rom"));
    for (double t : {0.3, 1.5, 2.7}) CHECK_THAT(radiusAt(kb0, t), WithinAbs(radiusAt(cr, t), 1e-12));

    // Tension 1 stops at every key: zero slopes, and mid-interval the Hermite average.
    Properties tight = keys(times, values, "kochanek-bartels");
    tight["tcb"] = std::vector<double>{1, 0, 0};
    const Scene kb1 = radiusTrack(tight);
    CHECK_THAT(slopeAt(kb1, 1), WithinAbs(0, 1e-5));
    CHECK_THAT(radiusAt(kb1, 1.5), WithinAbs(1.5, 1e-12));

    // Bias +1 at key 1 (per-key tcb): both slopes follow the interval before it, (2 - 0) / 1.
    Properties biased = keys(times, values, "kochanek-bartels");
    biased["tcb"] = std::vector<double>{0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0};
    const Scene kbb = radiusTrack(biased);
    CHECK_THAT((radiusAt(kbb, 1) - radiusAt(kbb, 1 - 1e-7)) / 1e-7, WithinAbs(2, 1e-4));
    CHECK_THAT((radiusAt(kbb, 1 + 1e-7) - radiusAt(kbb, 1)) / 1e-7, WithinAbs(2, 1e-4));

    // Continuity -1 at key 1: the slope in is d_out = -1 and the slope out d_in = 2 (a corner).
    Properties corner = keys(times, values, "kochanek-bartels");
    corner["tcb"] = std::vector<double>{0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0};
    const Scene kbc = radiusTrack(corner);
    const double left = (radiusAt(kbc, 1) - radiusAt(kbc, 1 - 1e-7)) / 1e-7, right = (radiusAt(kbc, 1 + 1e-7) - radiusAt(kbc, 1)) / 1e-7;
    CHECK_THAT(left, WithinAbs(-1, 1e-4));
    CHECK_THAT(right, WithinAbs(2, 1e-4));
}

TEST_CASE("Scene curves: Bezier keys take their handles as slopes, and without handles Catmull-Rom's", "[scene][time][curves]") {
    // One interval [1, 3], values 2 and 6, slopes 4 out of the first and -2 into the second: the
    // cubic Hermite at mid interval is (v0 + v1) / 2 + (m0 - m1) dt / 8 = 4 + 6 * 2 / 8 = 5.5.
    Properties handles = keys({1, 3}, {2, 6}, "bezier");
    handles["tangents"] = std::vector<double>{0, 4, -2, 0};  // key 0: in 0, out 4; key 1: in -2, out 0
    const Scene bez = radiusTrack(handles);
    CHECK_THAT(radiusAt(bez, 2), WithinAbs(5.5, 1e-12));
    CHECK_THAT(slopeAt(bez, 1 + 1e-6, 1e-7), WithinAbs(4, 1e-4));
    CHECK_THAT(slopeAt(bez, 3 - 1e-6, 1e-7), WithinAbs(-2, 1e-4));
    // A cubic keyed with its own slopes comes back exactly.
    const auto g = [](double t) { return 10 + t * t * t - 2 * t; };
    const auto dg = [](double t) { return 3 * t * t - 2; };
    Properties cubic = keys({-1, 0.5, 2}, {g(-1), g(0.5), g(2)}, "bezier");
    cubic["tangents"] = std::vector<double>{dg(-1), dg(-1), dg(0.5), dg(0.5), dg(2), dg(2)};
    const Scene exact = radiusTrack(cubic);
    for (double t : {-0.7, 0.0, 0.9, 1.6}) CHECK_THAT(radiusAt(exact, t), WithinAbs(g(t), 1e-12));

    const Scene automatic = radiusTrack(keys({0, 1, 2, 3}, {0, 2, 1, 3}, "bezier"));
    const Scene cr = radiusTrack(keys({0, 1, 2, 3}, {0, 2, 1, 3}, "catmull-rom"));
    for (double t : {0.4, 1.2, 2.9}) CHECK_THAT(radiusAt(automatic, t), WithinAbs(radiusAt(cr, t), 1e-12));
}

TEST_CASE("Scene curves: a 3-vector follows the same curve in every component", "[scene][time][curves]") {
    Scene scene;
    REQUIRE(scene.reset({sceneNode(1, "group", "Scene", {}, {2}), sceneNode(2, "light", "lamp", {{"position", Vec3{0, 0, 0}}}, {3}),
                         sceneNode(3, "animation", "track",
                                   {{"property", std::string("position")}, {"times", std::vector<double>{0, 1, 2, 3}},
                                    {"values", std::vector<double>{0, 0, 0, 1, 10, -1, 4, 20, -4, 9, 30, -9}},
                                    {"interpolation", std::string("catmull-rom")}})},
                        1, 10));
    auto at = sceneAtTime(scene, 1.5);
    REQUIRE(at);
    const Vec3 p = std::get<Vec3>(*at->node(2).property("position"));
    // x = t^2 (a quadratic between interior keys), y = 10 t (a line), z = -t^2.
    CHECK_THAT(p[0], WithinAbs(2.25, 1e-12));
    CHECK_THAT(p[1], WithinAbs(15, 1e-12));
    CHECK_THAT(p[2], WithinAbs(-2.25, 1e-12));
}

TEST_CASE("Scene curves: squad hits its rotation keys, turns at a constant speed about one axis and smoothly through a key off it", "[scene][time][curves]") {
    const auto transformScene = [](const std::vector<geom::Transform>& ts, const std::vector<double>& times) {
        std::vector<double> values;
        for (const auto& t : ts) {
            const auto m = transformValue(t);
            values.insert(values.end(), m.begin(), m.end());
        }
        Scene scene;
        REQUIRE(scene.reset({sceneNode(1, "group", "Scene", {}, {2}), sceneNode(2, "primitive", "target", {{"radius", 1.0}}, {3}),
                             sceneNode(3, "animation", "track",
                                       {{"property", std::string("transform")}, {"times", times}, {"values", values},
                                        {"interpolation", std::string("catmull-rom")}})},
                            1, 10));
        return scene;
    };
    const auto matrixAt = [](const Scene& scene, double t) {
        auto at = sceneAtTime(scene, t);
        REQUIRE(at);
        return std::get<std::vector<double>>(*at->node(2).property("transform"));
    };
    const double deg = M_PI / 180;
    // About z at 0, 40, 80, 120 degrees with a translation along x that grows as t^2.
    std::vector<geom::Transform> ts;
    for (int k = 0; k < 4; ++k) ts.push_back(geom::Transform::translate({double(k * k), 0, 0}) * geom::Transform::rotateZ(40 * k * deg));
    const Scene spin = transformScene(ts, {0, 1, 2, 3});
    for (double t : {0.0, 1.0, 2.0, 3.0}) {
        const auto m = matrixAt(spin, t);
        const auto want = transformValue(ts[static_cast<int>(t)]);
        for (int i = 0; i < 16; ++i) CHECK_THAT(m[i], WithinAbs(want[i], 1e-9));
    }
    for (double t : {0.3, 1.5, 2.8}) {
        const auto m = matrixAt(spin, t);
        CHECK_THAT(std::atan2(m[4], m[0]), WithinAbs(40 * t * deg, 1e-9));  // constant angular speed
        CHECK_THAT(m[10], WithinAbs(1, 1e-12));                              // stays about z
    }
    CHECK_THAT(matrixAt(spin, 1.5)[3], WithinAbs(2.25, 1e-12));  // the translation: Catmull-Rom on t^2

    // Off one axis: the rotation stays a rotation, and its rate of change is continuous at key 1.
    const Scene wobble = transformScene({geom::Transform{}, geom::Transform::rotateX(50 * deg), geom::Transform::rotateX(50 * deg) * geom::Transform::rotateY(60 * deg),
                                         geom::Transform::rotateZ(30 * deg)},
                                        {0, 1, 2, 3});
    for (double t : {0.5, 1.7, 2.9}) {
        const auto m = matrixAt(wobble, t);
        const double det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) + m[2] * (m[4] * m[9] - m[5] * m[8]);
        CHECK_THAT(det, WithinAbs(1, 1e-9));
    }
    const double h = 1e-5;
    const auto before = matrixAt(wobble, 1 - h), at = matrixAt(wobble, 1), after = matrixAt(wobble, 1 + h);
    for (int i = 0; i < 12; ++i) CHECK_THAT((at[i] - before[i]) / h, WithinAbs((after[i] - at[i]) / h, 2e-3));
}

TEST_CASE("Scene curves: bad tension, continuity, bias and handles are refused naming the animation node", "[scene][time][curves]") {
    Properties wrongCount = keys({0, 1}, {1, 2}, "kochanek-bartels");
    wrongCount["tcb"] = std::vector<double>{0, 0};
    CHECK(errorOf(radiusTrack(wrongCount)) == "property 'tcb' must hold 3 numbers (tension, continuity, bias) for every key, or 3 per key (2 keys), not 2");
    Properties tcbOnLinear = keys({0, 1}, {1, 2}, "linear");
    tcbOnLinear["tcb"] = std::vector<double>{0, 0, 0};
    CHECK(errorOf(radiusTrack(tcbOnLinear)) == "property 'tcb' (tension, continuity, bias) applies to kochanek-bartels interpolation only");
    Properties handles = keys({0, 1}, {1, 2}, "bezier");
    handles["tangents"] = std::vector<double>{1, 1, 1};
    CHECK(errorOf(radiusTrack(handles)) == "property 'tangents' must hold 2 numbers per key (in slopes, then out slopes; 2 keys), not 3");
    handles["tangents"] = std::vector<double>{1, 1, NAN, 1};
    CHECK(errorOf(radiusTrack(handles)) == "property 'tangents' must be finite");
    // An overshoot below the range is reported for the node it lands on: handles -10 out of the
    // first key and +10 into the second dip to 1 + (-10 - 10) / 8 = -1.5 mid interval.
    Properties dip = keys({0, 1}, {1, 1}, "bezier");
    dip["tangents"] = std::vector<double>{0, -10, 10, 0};
    auto low = sceneAtTime(radiusTrack(dip), 0.5);
    if (low) WARN("radius " << std::get<double>(*low->node(2).property("radius")));
    REQUIRE_FALSE(low);
    CHECK(low.diagnostics().front().location == "primitive 'target' (node 2)");
}
