// Curve and surface nodes read as NURBS (SceneQuery.h, "curves and surfaces"): each kind becomes
// the one form with the knots and weights its definition gives, world control points follow the
// node's placement, and malformed nodes are refused naming the node and the field.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "SceneNodes.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/plugin/SceneDisplay.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;
using namespace isolab::plugin;

namespace {

using Properties = test::NodeProperties;
using test::sceneNode;

const std::vector<double> kSquare{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

Node curve(Properties p) { return sceneNode(2, "curve", "path", std::move(p)); }

CurveDesc read(Properties p) {
    auto c = curveFromNode(curve(std::move(p)));
    INFO(c.errorText());
    REQUIRE(c);
    return *c;
}

std::string refused(const Node& n) {
    if (n.type == "curve") {
        auto c = curveFromNode(n);
        REQUIRE_FALSE(c);
        return c.errorText();
    }
    auto s = surfaceFromNode(n);
    REQUIRE_FALSE(s);
    return s.errorText();
}

}  // namespace

TEST_CASE("Curve nodes of every kind become one NURBS curve", "[scene][splines]") {
    SECTION("a polyline is degree 1 with a knot per point") {
        const CurveDesc d = read({{"kind", std::string("polyline")}, {"points", kSquare}});
        CHECK(d.curve.degree == 1);
        CHECK(d.curve.knots == std::vector<double>{0, 0, 1, 2, 3, 3});
        CHECK(d.curve.weights == std::vector<double>(4, 1.0));
        CHECK_FALSE(d.closed);
        const CurveDesc loop = read({{"kind", std::string("polyline")}, {"points", kSquare}, {"closed", true}});
        REQUIRE(loop.curve.points.size() == 5);
        CHECK(loop.curve.points.back() == loop.curve.points.front());
        CHECK(loop.curve.uMax() == 4);
    }
    SECTION("Bezier segments joined end to end") {
        std::vector<double> seven;
        for (int i = 0; i < 7; ++i) seven.insert(seven.end(), {double(i), double(i % 2), 0});
        const CurveDesc d = read({{"kind", std::string("bezier")}, {"degree", std::int64_t{3}}, {"points", seven}});
        CHECK(d.curve.knots == std::vector<double>{0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2});
        // Closed: k·p points, the first closes the loop.
        const CurveDesc loop = read({{"kind", std::string("bezier")}, {"degree", 2.0}, {"points", kSquare}, {"closed", true}});
        CHECK(loop.curve.points.size() == 5);
        CHECK(loop.curve.knots == std::vector<double>{0, 0, 0, 1, 1, 2, 2, 2});
        CHECK(loop.closed);
    }
    SECTION("a B-spline gets open uniform knots, a closed one wraps its first degree points") {
        const CurveDesc d = read({{"kind", std::string("bspline")}, {"degree", std::int64_t{2}}, {"points", kSquare}});
        CHECK(d.curve.knots == std::vector<double>{0, 0, 0, 0.5, 1, 1, 1});
        const CurveDesc loop = read({{"kind", std::string("bspline")}, {"degree", std::int64_t{2}}, {"points", kSquare}, {"closed", true}});
        REQUIRE(loop.curve.points.size() == 6);
        CHECK(loop.curve.points[4] == loop.curve.points[0]);
        CHECK(loop.curve.points[5] == loop.curve.points[1]);
        CHECK(loop.curve.knots == std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8});
        CHECK(loop.curve.uMin() == 2);
        CHECK(loop.curve.uMax() == 6);
    }
    SECTION("NURBS keep their weights and knots") {
        const double h = std::sqrt(0.5);
        const CurveDesc d = read({{"kind", std::string("nurbs")},
                                  {"degree", std::int64_t{2}},
                                  {"points", std::vector<double>{1, 0, 0, 1, 1, 0, 0, 1, 0}},
                                  {"weights", std::vector<double>{1, h, 1}},
                                  {"knots", std::vector<double>{0, 0, 0, 1, 1, 1}}});
        CHECK(d.curve.rational());
        CHECK(d.curve.weights[1] == h);
    }
}

TEST_CASE("World curves and surfaces carry the node's placement", "[scene][splines]") {
    const std::vector<double> shift{1, 0, 0, 10, 0, 2, 0, 20, 0, 0, 1, 30, 0, 0, 0, 1};
    Scene scene;
    std::vector<double> grid;
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 3; ++j) grid.insert(grid.end(), {double(i), double(j), 0});
    REQUIRE(scene.reset({sceneNode(1, "group", "Scene", {{"transform", shift}}, {2, 3}),
                         sceneNode(2, "curve", "path", {{"kind", std::string("polyline")}, {"points", kSquare}}),
                         sceneNode(3, "surface", "sheet",
                                   {{"kind", std::string("bspline")}, {"count_u", std::int64_t{2}}, {"count_v", std::int64_t{3}},
                                    {"degree_u", std::int64_t{1}}, {"degree_v", std::int64_t{2}}, {"points", grid}})},
                        1, 10));
    REQUIRE(checkScene(scene));
    auto c = worldCurve(scene, 2);
    REQUIRE(c);
    CHECK(c->curve.points[2] == geom::Point3{11, 22, 30});
    auto s = worldSurface(scene, 3);
    REQUIRE(s);
    CHECK(s->surface.knotsV == std::vector<double>{0, 0, 0, 1, 1, 1});
    CHECK(s->surface.point(1, 2) == geom::Point3{11, 24, 30});
    CHECK_FALSE(worldSurface(scene, 2));
    CHECK_THAT(worldCurve(scene, 3).errorText(), Catch::Contains("is not a curve"));
}

TEST_CASE("Malformed curve and surface nodes are refused naming the node and the field", "[scene][splines]") {
    const std::string where = "curve 'path' (node 2): ";
    CHECK(refused(curve({{"kind", std::string("bspline")}, {"degree", std::int64_t{2}}, {"points", kSquare},
                         {"knots", std::vector<double>{0, 0, 0, 2, 1, 1, 1}}})) == where + "knots[4]: decreases (1.000000 after 2.000000)");
    CHECK(refused(curve({{"kind", std::string("bspline")}, {"degree", std::int64_t{2}}, {"points", kSquare},
                         {"knots", std::vector<double>{0, 0, 1, 1}}})) == where + "knots: needs 7 knots (control points + degree + 1), not 4");
    CHECK(refused(curve({{"kind", std::string("nurbs")}, {"degree", std::int64_t{2}}, {"points", kSquare},
                         {"weights", std::vector<double>{1, 0, 1, 1}}})) == where + "weights[1]: must be a finite number above 0 (it is 0.000000)");
    CHECK(refused(curve({{"kind", std::string("bspline")}, {"weights", std::vector<double>{1, 1, 1, 1}}, {"points", kSquare}})) ==
          where + "weights: a bspline curve has no weights of its own");
    CHECK(refused(curve({{"kind", std::string("bezier")}, {"degree", std::int64_t{2}}, {"points", kSquare}})) ==
          where + "points: a degree-2 Bezier curve needs k x 2 + 1 control points (it has 4)");
    CHECK(refused(curve({{"kind", std::string("bspline")}, {"degree", std::int64_t{5}}, {"points", kSquare}})) ==
          where + "points: a degree-5 spline needs at least 6 control points (it has 4)");
    CHECK(refused(curve({{"kind", std::string("nurbs")}, {"points", std::vector<double>{0, 0, 0, 1}}})) ==
          where + "points: needs x, y, z per control point, not 4 numbers");
    CHECK(refused(curve({{"kind", std::string("bspline")}, {"degree", 2.5}, {"points", kSquare}})) ==
          where + "property 'degree' must be a whole number, not a number");
    CHECK(refused(curve({{"kind", std::string("hermite")}})) == where + "kind: unknown kind 'hermite' (polyline, bezier, bspline, nurbs)");
    std::vector<double> nan = kSquare;
    nan[4] = std::nan("");
    CHECK(refused(curve({{"kind", std::string("polyline")}, {"points", nan}})) == where + "points[1]: is not a finite point");

    const Node sheet = sceneNode(3, "surface", "sheet", {{"count_u", std::int64_t{2}}, {"count_v", std::int64_t{3}}, {"points", kSquare}});
    CHECK(refused(sheet) == "surface 'sheet' (node 3): points: needs count_u x count_v = 2 x 3 control points, not 4");
    const Node patch = sceneNode(3, "surface", "patch",
                                 {{"kind", std::string("bezier")}, {"count_u", std::int64_t{2}}, {"count_v", std::int64_t{2}},
                                  {"degree_u", std::int64_t{1}}, {"degree_v", std::int64_t{1}}, {"points", kSquare},
                                  {"knots_v", std::vector<double>{0, 0, 1, 1}}});
    CHECK(refused(patch) == "surface 'patch' (node 3): knots_v: a bezier surface has no knots_v of its own");
}

TEST_CASE("A scene file with a bad curve is refused by the check naming the node and field", "[scene][splines]") {
    const std::string json = R"({"format": "isolab-scene", "version": 1, "root": 1, "next_id": 3, "nodes": [
        {"id": 1, "type": "group", "name": "Scene", "children": [2]},
        {"id": 2, "type": "curve", "name": "path", "properties": {"kind": "nurbs", "degree": 1,
         "points": [0, 0, 0, 1, 0, 0], "weights": [1, -2]}}]})";
    auto loaded = sceneFromJson(json, "bad.json");
    INFO(loaded.errorText());
    REQUIRE(loaded);
    auto checked = checkScene(*loaded);
    REQUIRE_FALSE(checked);
    CHECK(checked.errorText() == "curve 'path' (node 2): weights[1]: must be a finite number above 0 (it is -2.000000)");
}

TEST_CASE("Spline node properties round-trip exactly, and views draw them (SceneDisplay.h)", "[scene][splines]") {
    auto sphere = geom::nurbsSphere({1, 2, 3}, 10);
    REQUIRE(sphere);
    const Node surface = sceneNode(2, "surface", "ball", surfaceProperties(*sphere));
    auto read = surfaceFromNode(surface);
    REQUIRE(read);
    CHECK(read->surface.points == sphere->points);
    CHECK(read->surface.weights == sphere->weights);
    CHECK(read->surface.knotsU == sphere->knotsU);
    CHECK(read->surface.knotsV == sphere->knotsV);

    // The display mesh: closed, every vertex on the sphere within 1/1000 of the net's size.
    REQUIRE(hasDisplayMesh("surface"));
    auto mesh = displayMesh(surface);
    INFO(mesh.errorText());
    REQUIRE(mesh);
    CHECK(geom::analyseTopology(*mesh).watertight());
    double worst = 0;
    for (const auto& v : mesh->positions) worst = std::max(worst, std::fabs(std::hypot(v[0] - 1.0, v[1] - 2.0, v[2] - 3.0) - 10));
    CHECK(worst < 1e-5);  // vertices are points of the surface itself (stored as floats)

    // A curve is a tube of radius 1/200 of its control polygon's size about it.
    auto circle = geom::nurbsCircle({0, 0, 0}, 50);
    REQUIRE(circle);
    const Node curve = sceneNode(3, "curve", "ring", curveProperties(*circle));
    auto tube = displayMesh(curve);
    INFO(tube.errorText());
    REQUIRE(tube);
    const double size = std::hypot(100.0, 100.0);
    double lo = 1e9, hi = 0;
    for (const auto& v : tube->positions) {
        const double d = std::hypot(std::hypot(double(v[0]), double(v[1])) - 50, double(v[2]));
        lo = std::min(lo, d);
        hi = std::max(hi, d);
    }
    CHECK(hi < 5e-3 * size * 1.05);
    CHECK(lo > 5e-3 * size * 0.9);
    CHECK_FALSE(hasDisplayMesh("mesh"));
    CHECK_FALSE(displayMesh(sceneNode(4, "group", "g")));
}
