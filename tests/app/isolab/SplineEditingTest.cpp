// The Spline dock's editing rules (core/SplineEditing.h), Qt-free: joins found from the knots, the
// continuity a moved handle keeps, checked on the curve itself (its one-sided derivatives from
// libgeom's evaluator, not the formula the rule uses), the overlay against analytic truth (the
// circle's comb, knot points on the curve), and edits the node refuses leave the scene unchanged.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/SplineEditing.h"
#include "isolab/geom/Math.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;
using app::splines::JoinRule;
using geom::Point3;
using geom::Vector3;
using plugin::NodeId;
using plugin::Value;

namespace {

/// A scene with one curve node of @p properties, placed by @p transform (row-major) when given.
struct CurveScene {
    plugin::Scene scene;
    NodeId id = plugin::kNoNode;
    explicit CurveScene(std::map<std::string, Value> properties, const std::string& type = "curve") {
        plugin::AddNodeCommand add(plugin::singleNode(type, "edited", std::move(properties)));
        REQUIRE(add.redo(scene));
        id = add.nodeId();
    }
    app::splines::ControlNet net() const {
        auto n = app::splines::controlNet(scene, id);
        REQUIRE(n);
        return *n;
    }
    void setPoints(const std::vector<Point3>& points) {
        plugin::SetPropertyCommand set(id, "points", app::splines::pointsValue(points));
        REQUIRE(set.redo(scene));
    }
};

/// Two cubic Bezier segments joined at point 3, the second one shorter in parameter when
/// knots are given (a B-spline with an interior knot of multiplicity 3).
std::map<std::string, Value> twoSegments(bool nonUniform) {
    std::vector<double> points{0, 0, 0, 1, 2, 0, 3, 2, 0, 4, 0, 0, 5, -1, 0, 7, 1, 0, 8, 0, 0};
    if (!nonUniform) return {{"kind", std::string("bezier")}, {"degree", std::int64_t{3}}, {"points", points}};
    return {{"kind", std::string("nurbs")},
            {"degree", std::int64_t{3}},
            {"points", points},
            {"knots", std::vector<double>{0, 0, 0, 0, 1, 1, 1, 3, 3, 3, 3}},
            {"weights", std::vector<double>{1, 1, 2, 1, 0.5, 1, 1}}};
}

/// The curve's derivative just before and just after @p t (libgeom's evaluator).
std::pair<Vector3, Vector3> sides(const geom::NurbsCurve& curve, double t) {
    auto eval = geom::CurveEvaluator::create(curve);
    REQUIRE(eval);
    const double h = 1e-9;
    return {eval->derivatives(t - h).first, eval->derivatives(t + h).first};
}

}  // namespace

TEST_CASE("SplineEditing: joins are the knots of multiplicity equal to the degree", "[app][splines]") {
    CurveScene bezier(twoSegments(false));
    const auto net = bezier.net();
    REQUIRE(net.joins.size() == 1);
    CHECK(net.joins[0].before == 2);
    CHECK(net.joins[0].at == 3);
    CHECK(net.joins[0].after == 4);
    CHECK(net.joins[0].knot == 1);
    // A uniform cubic B-spline has no joins (C2 everywhere); a closed Bezier loop has its wrap join.
    CurveScene smooth({{"kind", std::string("bspline")}, {"points", std::vector<double>{0, 0, 0, 1, 1, 0, 2, 0, 0, 3, 1, 0, 4, 0, 0}}});
    CHECK(smooth.net().joins.empty());
    CurveScene loop({{"kind", std::string("bezier")},
                     {"degree", std::int64_t{2}},
                     {"closed", true},
                     {"points", std::vector<double>{1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0, -1, 0, 0, -1, -1, 0, 0, -1, 0, 1, -1, 0}}});
    const auto loopNet = loop.net();
    CHECK(loopNet.points.size() == 8);
    CHECK(loopNet.joins.size() == 4);  // at points 2, 4, 6 and the wrap at 0
    bool wrap = false;
    for (const auto& j : loopNet.joins) wrap = wrap || (j.at == 0 && j.before == 7 && j.after == 1);
    CHECK(wrap);
}

TEST_CASE("SplineEditing: a moved handle keeps C1 or G1 at the join, checked on the curve", "[app][splines]") {
    for (const bool nonUniform : {false, true}) {
        CAPTURE(nonUniform);
        CurveScene s(twoSegments(nonUniform));
        // First make the join C1 (the untouched data is only C0), then drag the handle before it.
        auto net = s.net();
        s.setPoints(app::splines::enforcedJoins(net, JoinRule::C1));
        net = s.net();
        REQUIRE(app::splines::joinContinuity(net) == std::vector<JoinRule>{JoinRule::C1});
        const auto [l0, r0] = sides(net.curve.curve, net.joins[0].knot);
        CHECK(length(l0 - r0) < 1e-5 * length(l0));

        s.setPoints(app::splines::movedPoints(net, 2, {2.5, 3, 1}, JoinRule::C1));
        net = s.net();
        CHECK(net.points[2] == Point3{2.5, 3, 1});
        const auto [l1, r1] = sides(net.curve.curve, net.joins[0].knot);
        CHECK(length(l1 - r1) < 1e-5 * length(l1));
        CHECK(length(l1 - l0) > 0.1);  // the tangent did change

        // G1: the opposite handle keeps its distance from the join, the directions agree.
        const double keep = length(net.points[2] - net.points[3]);
        s.setPoints(app::splines::movedPoints(net, 4, {5, -2, 0.5}, JoinRule::G1));
        net = s.net();
        CHECK(length(net.points[2] - net.points[3]) == Approx(keep).epsilon(1e-12));
        const auto [l2, r2] = sides(net.curve.curve, net.joins[0].knot);
        CHECK(length(cross(l2, r2)) < 1e-5 * length(l2) * length(r2));
        CHECK(dot(l2, r2) > 0);
        CHECK(app::splines::joinContinuity(net, 1e-9)[0] == JoinRule::G1);

        // Moving the join point carries both handles: the continuity stays G1.
        const Vector3 before = net.points[2] - net.points[3], after = net.points[4] - net.points[3];
        s.setPoints(app::splines::movedPoints(net, 3, {4, 1, 1}, JoinRule::Free));
        net = s.net();
        CHECK(length((net.points[2] - net.points[3]) - before) < 1e-12);
        CHECK(length((net.points[4] - net.points[3]) - after) < 1e-12);
        // Free handles: only the moved point changes.
        const auto free = app::splines::movedPoints(net, 2, {0, 5, 0}, JoinRule::Free);
        for (std::size_t i = 0; i < free.size(); ++i)
            if (i != 2) CHECK(free[i] == net.points[i]);
    }
}

TEST_CASE("SplineEditing: surface joins hold along every row and column", "[app][splines]") {
    // A bicubic Bezier surface of 2 x 1 patches: 7 x 4 points, the join row at i = 3.
    std::vector<double> points;
    for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 4; ++j) points.insert(points.end(), {double(i), double(j), (i == 2 ? 1.0 : 0.0) + 0.1 * j * i});
    CurveScene s({{"kind", std::string("bezier")}, {"count_u", std::int64_t{7}}, {"count_v", std::int64_t{4}}, {"points", points}}, "surface");
    auto net = s.net();
    CHECK(net.joins.size() == 4);  // one per column
    s.setPoints(app::splines::enforcedJoins(net, JoinRule::C1));
    net = s.net();
    s.setPoints(app::splines::movedPoints(net, 2 * 4 + 1, {2, 1, 3}, JoinRule::C1));  // point (2, 1)
    net = s.net();
    auto eval = geom::SurfaceEvaluator::create(net.surface.surface);
    REQUIRE(eval);
    const double t = net.joins[0].knot;
    for (double v : {0.0, 0.3, 0.7, 1.0}) {
        const auto a = eval->pointAndPartials(t - 1e-9, v), b = eval->pointAndPartials(t + 1e-9, v);
        CHECK(length(a.du - b.du) < 1e-5 * length(a.du));
    }
}

TEST_CASE("SplineEditing: the overlay of a circle (comb, knot points, net)", "[app][splines]") {
    const auto circle = geom::nurbsCircle(Point3{1, 2, 3}, 5);
    REQUIRE(circle);
    CurveScene s(plugin::curveProperties(*circle));
    const auto net = s.net();
    app::splines::OverlayOptions options;
    options.comb = true;
    const auto o = app::splines::editOverlay(net, options, 2);
    CHECK(o.selected == 2);
    CHECK(o.controlPoints.size() == 9);
    REQUIRE(o.polygon.size() == 1);
    CHECK(o.polygon[0].size() == 9);
    // Knot points lie on the circle; constant curvature makes every tooth equally long, pointing
    // outward (away from the centre).
    CHECK(o.knotPoints.size() == 5);
    for (const Point3& k : o.knotPoints) CHECK(distance(k, Point3{1, 2, 3}) == Approx(5).epsilon(1e-12));
    REQUIRE(o.comb.size() > 20);
    const double first = distance(o.comb[0][0], o.comb[0][1]);
    CHECK(first > 0);
    for (const auto& tooth : o.comb) {
        CHECK(distance(tooth[0], Point3{1, 2, 3}) == Approx(5).epsilon(1e-9));
        CHECK(distance(tooth[0], tooth[1]) == Approx(first).epsilon(1e-6));
        CHECK(distance(tooth[1], Point3{1, 2, 3}) == Approx(5 + first).epsilon(1e-6));
    }
}

TEST_CASE("SplineEditing: refused edits name the field and change nothing", "[app][splines]") {
    CurveScene s(twoSegments(true));
    const plugin::Node before = s.scene.node(s.id);
    auto bad = app::splines::editCommand(s.scene, s.id, {{"knots", std::vector<double>{0, 1, 0.5, 2}}}, "Change knots");
    REQUIRE_FALSE(bad);
    CHECK_THAT(bad.errorText(), Catch::Contains("knots"));
    auto zero = app::splines::editCommand(s.scene, s.id, {{"weights", std::vector<double>{1, 1, 0, 1, 1, 1, 1}}}, "Change weight");
    REQUIRE_FALSE(zero);
    CHECK_THAT(zero.errorText(), Catch::Contains("weight"));
    CHECK(s.scene.node(s.id) == before);
    // A good edit is one command that undoes exactly.
    auto good = app::splines::editCommand(s.scene, s.id, {{"points", app::splines::pointsValue(std::vector<Point3>(7, Point3{1, 1, 1}))}}, "Move");
    REQUIRE(good);
    REQUIRE((*good)->redo(s.scene));
    CHECK_FALSE(s.scene.node(s.id) == before);
    (*good)->undo(s.scene);
    CHECK(s.scene.node(s.id) == before);
}

TEST_CASE("SplineEditing: knot insertion and degree elevation keep the shape", "[app][splines]") {
    CurveScene s(twoSegments(true));
    const auto net = s.net();
    auto inserted = app::splines::insertedKnotProperties(net, false, 2.2);
    REQUIRE(inserted);
    auto elevated = app::splines::elevatedDegreeProperties(net, false);
    REQUIRE(elevated);
    auto eval = geom::CurveEvaluator::create(net.curve.curve);
    REQUIRE(eval);
    for (const auto* properties : {&*inserted, &*elevated}) {
        CurveScene t(*properties);
        auto other = geom::CurveEvaluator::create(t.net().curve.curve);
        REQUIRE(other);
        for (int k = 0; k <= 30; ++k) {
            const double u = 3.0 * k / 30;
            CHECK(distance(eval->point(u), other->point(u)) < 1e-12);
        }
    }
    CHECK_FALSE(app::splines::insertedKnotProperties(net, false, 7.0));  // outside the domain
}
