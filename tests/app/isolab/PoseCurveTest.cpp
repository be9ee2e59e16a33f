// The Timeline's curve editor and the Pose dock ([.gui], run by "SliceView: widget tests pass
// under Xvfb"): dragging a key in the curve editor moves it in time and value as one undo step
// (Shift: in time only), double-click keys, Delete removes; pressing a figure's joint in the 3-D
// view and dragging it turns the chain above it by inverse kinematics so that the joint lands
// under the release pixel, keyed at the Timeline's time as one undo step.
#include <catch2/catch.hpp>

#include <QAction>
#include <QKeyEvent>
#include <QUndoStack>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "GuiTestSupport.h"
#include "TempDir.h"
#include "docks/CurveEditor.h"
#include "docks/PluginPanels.h"
#include "docks/PoseEditor.h"
#include "docks/SceneDock.h"
#include "docks/TimelineDock.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneKeys.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using Catch::Matchers::WithinAbs;

namespace {

double radiusAt(const plugin::Scene& scene, plugin::NodeId id, double t) {
    auto at = plugin::sceneAtTime(scene, t);
    REQUIRE(at);
    return std::get<double>(*at->node(id).property("radius"));
}

geom::Point3 worldOrigin(const plugin::Scene& scene, plugin::NodeId id, double t) {
    auto at = plugin::sceneAtTime(scene, t);
    REQUIRE(at);
    auto world = plugin::worldTransform(*at, id);
    REQUIRE(world);
    return (*world)(geom::Point3{0, 0, 0});
}

}  // namespace

TEST_CASE("Curve editor: a dragged key moves in time and value as one undo step, double-click keys, Delete removes", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w(1600, 1000);
    app::PluginPanels& panels = *w.panels;
    QUndoStack& undo = *w.window.undoStack();
    app::TimelineDock* timeline = panels.timeline();
    timeline->toggleViewAction()->trigger();
    REQUIRE(test::waitUntil([&] { return timeline->isVisible(); }));
    const plugin::NodeId ball = test::addSelectedBall(w, 10, 16);
    REQUIRE(timeline->node() == ball);
    timeline->setProperty("radius");
    REQUIRE(timeline->property() == "radius");
    timeline->setTime(0);
    REQUIRE(timeline->setKey());
    REQUIRE(panels.push(std::make_unique<plugin::SetPropertyCommand>(ball, "radius", plugin::Value(20.0))));
    timeline->setTime(2);
    REQUIRE(timeline->setKey());
    REQUIRE(timeline->setInterpolation("linear"));
    test::settle();

    app::CurveEditor* curves = timeline->curves();
    REQUIRE(curves);
    REQUIRE(curves->track());
    REQUIRE(curves->components().size() == 1);
    // The plot maps back what it draws: each key's handle sits at its own time and value.
    for (std::size_t k = 0; k < 2; ++k) {
        const QPointF at = curves->keyPosition(k, 0);
        CHECK_THAT(curves->timeAt(at.x()), WithinAbs(k == 0 ? 0 : 2, 1e-9));
        CHECK_THAT(curves->valueAt(at.y()), WithinAbs(k == 0 ? 10 : 20, 1e-9));
    }

    // Drag the second key to about 1 s and value 15 (where the pixel grid lands them).
    const int before = undo.count();
    const QPointF from = curves->keyPosition(1, 0);
    const double x = from.x() - (curves->keyPosition(1, 0).x() - curves->keyPosition(0, 0).x()) / 2;
    const double y = (curves->keyPosition(0, 0).y() + from.y()) / 2;
    const double t1 = curves->timeAt(x), v1 = curves->valueAt(y);  // the plot's scale before the move rescales it
    test::gui::drag(curves, from, QPointF(x, y), Qt::LeftButton);
    test::settle();
    CHECK(undo.count() == before + 1);
    const auto keys = timeline->keys();
    REQUIRE(keys.size() == 2);
    CHECK_THAT(keys[1], WithinAbs(t1, 1e-9));
    CHECK_THAT(keys[1], WithinAbs(1, 0.05));
    CHECK_THAT(radiusAt(*panels.scene(), ball, keys[1]), WithinAbs(v1, 1e-9));
    CHECK_THAT(v1, WithinAbs(15, 0.5));
    CHECK_THAT(timeline->statusText().toStdString(), Catch::Contains("Moved the key of radius"));

    // Shift-drag: the first key moves in time only (to before 0.5 s), its value kept.
    const QPointF first = curves->keyPosition(0, 0);
    const QPointF later = curves->keyPosition(1, 0);
    const QPointF to(first.x() + (later.x() - first.x()) / 4, first.y() - 40);
    test::gui::mouse(curves, QEvent::MouseButtonPress, first, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 5; ++i) test::gui::mouse(curves, QEvent::MouseMove, first + (to - first) * (i / 5.0), Qt::NoButton, Qt::LeftButton);
    test::gui::mouse(curves, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton, Qt::ShiftModifier);
    test::settle();
    CHECK(undo.count() == before + 2);
    CHECK(timeline->keys()[0] > 0.1);
    CHECK_THAT(radiusAt(*panels.scene(), ball, timeline->keys()[0]), WithinAbs(10, 1e-12));

    // Undo twice: the keys are back at 0 and 2 s with their values.
    undo.undo();
    undo.undo();
    test::settle();
    CHECK(timeline->keys() == std::vector<double>{0, 2});
    CHECK_THAT(radiusAt(*panels.scene(), ball, 2), WithinAbs(20, 1e-12));

    // Dropping a key on another is refused with a reason, nothing changed.
    const int count = undo.count();
    CHECK_FALSE(timeline->moveKey(2, 0));
    test::settle();
    CHECK(undo.count() == count);
    CHECK(timeline->keys() == std::vector<double>{0, 2});
    CHECK_THAT(timeline->statusText().toStdString(), Catch::Contains("already has a key"));

    // Double-click on the plot keys there; Delete removes the selected key.
    const QPointF middle((curves->keyPosition(0, 0).x() + curves->keyPosition(1, 0).x()) / 2, curves->keyPosition(0, 0).y() - 30);
    QMouseEvent dbl(QEvent::MouseButtonDblClick, middle, curves->mapToGlobal(middle.toPoint()), Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(curves, &dbl);
    test::settle();
    REQUIRE(timeline->keys().size() == 3);
    CHECK_THAT(timeline->keys()[1], WithinAbs(curves->timeAt(middle.x()), 1e-9));
    test::gui::click(curves, curves->keyPosition(1, 0));
    CHECK(curves->selectedKey() == 1);
    QKeyEvent del(QEvent::KeyPress, Qt::Key_Delete, Qt::NoModifier);
    QApplication::sendEvent(curves, &del);
    test::settle();
    CHECK(timeline->keys() == std::vector<double>{0, 2});

    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) {
        REQUIRE(timeline->setInterpolation("catmull-rom"));
        timeline->setTime(0);
        REQUIRE(panels.push(std::make_unique<plugin::SetPropertyCommand>(ball, "radius", plugin::Value(4.0))));
        timeline->setTime(1.3);
        REQUIRE(timeline->setKey());
        timeline->setTime(0.8);
        test::settle();
        w.window.captureWindow().save(QString(shots) + "/timeline-curves.png");
    }
}

TEST_CASE("Pose dock: a figure's joint dragged in the 3-D view is reached by inverse kinematics and keyed", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w(1600, 1000);
    app::PluginPanels& panels = *w.panels;
    QUndoStack& undo = *w.window.undoStack();
    // An arm along +x: shoulder at the origin, elbow 100 mm out, wrist 100 mm beyond.
    const auto group = [&](const char* name, plugin::NodeId parent, double x) {
        REQUIRE(panels.push(std::make_unique<plugin::AddNodeCommand>(
            plugin::singleNode("group", name, {{"transform", plugin::Value(plugin::transformValue(geom::Transform::translate({x, 0, 0})))}}), parent)));
        for (plugin::NodeId id : panels.scene()->nodeIds())
            if (panels.scene()->node(id).name == name) return id;
        return plugin::kNoNode;
    };
    const plugin::NodeId arm = group("arm", panels.scene()->rootId(), 0);
    const plugin::NodeId shoulder = group("shoulder", arm, 0);
    const plugin::NodeId elbow = group("elbow", shoulder, 100);
    const plugin::NodeId wrist = group("wrist", elbow, 100);
    // A bone to see and click: a sphere at the wrist.
    REQUIRE(panels.push(std::make_unique<plugin::AddNodeCommand>(plugin::singleNode(
        "primitive", "hand", {{"shape", plugin::Value(std::string("sphere"))}, {"radius", plugin::Value(8.0)}, {"resolution", plugin::Value(std::int64_t{16})}}), wrist)));
    test::settle();
    CHECK(app::figureOf(*panels.scene(), wrist) == arm);
    CHECK(app::figureOf(*panels.scene(), panels.scene()->rootId()) == plugin::kNoNode);

    panels.timeline()->toggleViewAction()->trigger();
    panels.timeline()->setTime(0);
    w.sceneDock->show();
    w.sceneDock->selectNode(wrist);
    test::settle();
    app::PoseEditor* pose = panels.poseEditor();
    REQUIRE(pose);
    CHECK(pose->isVisible());
    REQUIRE(pose->figure() == arm);
    REQUIRE(pose->joints() == std::vector<plugin::NodeId>{shoulder, elbow, wrist});
    CHECK(pose->effector() == wrist);
    app::SurfaceView& view = *w.window.surfaceView();
    view.resetCamera();
    test::settle();
    REQUIRE(view.editOverlay().controlPoints.size() == 3);
    CHECK_THAT(view.editOverlay().controlPoints[2].x, WithinAbs(200, 1e-9));

    // Drag the wrist up and in on the screen; release; the elbow and shoulder turn (one undo step).
    pose->setChainLength(2);
    const int before = undo.count();
    QWidget* gl = view.renderWidget();
    const QPointF press = view.widgetPosition(view.editOverlay().controlPoints[2]);
    REQUIRE(view.controlPointAt(press) == 2);
    const QPointF release = view.widgetPosition(geom::Point3{100, 0, 120});
    test::gui::drag(gl, press, release, Qt::LeftButton);
    test::settle();
    INFO(pose->statusText().toStdString() << " effector " << pose->effector() << " errors " << w.errors.join("; ").toStdString());
    CHECK(undo.count() == before + 1);
    const geom::Point3 target = view.worldAtDepthOf(release, geom::Point3{200, 0, 0});
    const geom::Point3 reached = worldOrigin(*panels.scene(), wrist, 0);
    INFO("target " << target.x << " " << target.y << " " << target.z << " reached " << reached.x << " " << reached.y << " " << reached.z);
    CHECK(std::hypot(reached.x - target.x, reached.y - target.y, reached.z - target.z) < 0.5);
    const geom::Point3 bend = worldOrigin(*panels.scene(), elbow, 0);
    CHECK_THAT(std::hypot(reached.x - bend.x, reached.y - bend.y, reached.z - bend.z), WithinAbs(100, 1e-6));  // the forearm keeps its length
    CHECK(plugin::keyTimes(*panels.scene(), shoulder, "transform") == std::vector<double>{0});
    CHECK(plugin::keyTimes(*panels.scene(), elbow, "transform") == std::vector<double>{0});
    CHECK(std::abs(view.editOverlay().controlPoints[2].z - reached.z) < 1e-9);  // the overlay shows the new pose

    // Undo puts the arm back straight.
    undo.undo();
    test::settle();
    CHECK_THAT(worldOrigin(*panels.scene(), wrist, 0).x, WithinAbs(200, 1e-9));

    // A chain longer than the figure: refused with the reason, nothing keyed.
    pose->setChainLength(5);
    const int count = undo.count();
    CHECK_FALSE(pose->reach({50, 0, 50}));
    test::settle();
    CHECK(undo.count() == count);
    CHECK_THAT(pose->statusText().toStdString(), Catch::Contains("joint(s) above it"));
}

TEST_CASE("Timeline dock: the scene time is saved in the session and restored", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w(1200, 800);
    app::PluginPanels& panels = *w.panels;
    REQUIRE(panels.push(std::make_unique<plugin::AddNodeCommand>(plugin::singleNode(
        "primitive", "ball", {{"shape", plugin::Value(std::string("sphere"))}, {"radius", plugin::Value(10.0)}, {"resolution", plugin::Value(std::int64_t{16})}}))));
    const plugin::NodeId ball = panels.scene()->findByType("primitive").front();
    for (auto [t, r] : {std::pair{0.0, 10.0}, std::pair{3.0, 30.0}}) {
        REQUIRE(panels.push(std::make_unique<plugin::SetPropertyCommand>(ball, "radius", plugin::Value(r))));
        auto key = plugin::setKeyCommand(*panels.scene(), ball, "radius", t);
        REQUIRE(key);
        REQUIRE(panels.push(std::move(*key)));
    }
    panels.timeline()->setTime(1.25);
    test::settle();
    REQUIRE(panels.time() == 1.25);
    test::TempDir dir;
    const QString session = QString::fromStdString((dir.path() / "keyed.isolab.json").string());
    REQUIRE(w.window.saveSession(session));
    app::MainWindow reopened;
    test::showWindow(reopened);
    REQUIRE(reopened.openSession(session));
    test::settle();
    CHECK(reopened.pluginPanels()->time() == 1.25);
    CHECK(reopened.pluginPanels()->timeline()->time() == 1.25);
    // The view shows the ball at that time: radius 10 + 20 * 1.25 / 3 (two keys: a straight line).
    const auto bounds = reopened.surfaceView()->modelBounds(static_cast<int>(reopened.pluginPanels()->scene()->findByType("primitive").front()));
    REQUIRE(bounds);
    const double half = std::max({(*bounds)[1] - (*bounds)[0], (*bounds)[3] - (*bounds)[2], (*bounds)[5] - (*bounds)[4]}) / 2;
    CHECK_THAT(half, WithinAbs(10 + 20 * 1.25 / 3, 0.3));
}
