// The Timeline dock ([.gui], run by "SliceView: widget tests pass under Xvfb"): keys set on a
// sphere selected in the Scene dock move its model in the 3-D view as the time changes (the
// model's bounds follow the keyed transform exactly), every key edit is one undo step, the
// interpolation is set on the track, and playback wraps when looping and stops at the end when
// not; a CMU capture opened from its mocap scene walks in the 3-D view as the time changes. With
// ISOLAB_TEST_SCREENSHOT_DIR set it saves the window (docs/screenshots/timeline.png, the figure).
#include <catch2/catch.hpp>

#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QUndoStack>

#include <array>
#include <cmath>
#include <cstdlib>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "docks/PluginPanels.h"
#include "docks/PoseEditor.h"
#include "docks/SceneDock.h"
#include "docks/TimelineDock.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneKeys.h"
#include "isolab/plugin/SceneQuery.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using Catch::Matchers::WithinAbs;

TEST_CASE("Timeline dock: keys move the selected model with the time, each edit one undo step, playback loops", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w(1600, 1000);
    app::PluginPanels& panels = *w.panels;
    QUndoStack& undo = *w.window.undoStack();
    app::TimelineDock* timeline = panels.timeline();
    REQUIRE(timeline);
    timeline->toggleViewAction()->trigger();
    REQUIRE(test::waitUntil([&] { return timeline->isVisible(); }));

    // A sphere of radius 10 about the origin.
    const plugin::NodeId ball = test::addSelectedBall(w, 10);
    REQUIRE(timeline->node() == ball);
    CHECK(timeline->property() == "transform");
    CHECK(timeline->keys().empty());

    // Key it at 0 s where it is, and at 2 s moved 60 mm along x.
    const int before = undo.count();
    timeline->setTime(0);
    REQUIRE(timeline->setKey());
    REQUIRE(panels.push(std::make_unique<plugin::SetPropertyCommand>(ball, "transform", plugin::Value(plugin::transformValue(geom::Transform::translate({60, 0, 0}))))));
    timeline->setTime(2);
    REQUIRE(timeline->setKey());
    test::settle();
    CHECK(undo.count() == before + 3);
    CHECK(timeline->keys() == std::vector<double>{0, 2});
    CHECK_THAT(timeline->statusText().toStdString(), Catch::Contains("Keyed transform at 2.000 s"));

    // Two keys are a straight line in time: at 0.5 s the sphere's centre is at x = 15.
    app::SurfaceView& view = *w.window.surfaceView();
    const auto centreX = [&] {
        test::settle();
        auto b = view.modelBounds(static_cast<int>(ball));
        REQUIRE(b);
        return ((*b)[0] + (*b)[1]) / 2;
    };
    timeline->setTime(0.5);
    CHECK(panels.time() == 0.5);
    CHECK_THAT(centreX(), WithinAbs(15, 0.05));
    timeline->setTime(2);
    CHECK_THAT(centreX(), WithinAbs(60, 0.05));
    CHECK(timeline->startTime() == 0);
    CHECK(timeline->endTime() == 2);  // the keys' range

    // Previous and next key; the interpolation of the track.
    timeline->setTime(1);
    CHECK(timeline->previousKey());
    CHECK(timeline->time() == 0);
    CHECK(timeline->nextKey());
    CHECK(timeline->time() == 2);
    CHECK_FALSE(timeline->nextKey());
    REQUIRE(timeline->setInterpolation("step"));
    timeline->setTime(1.9);
    CHECK_THAT(centreX(), WithinAbs(0, 0.05));  // step: the key at or before t
    auto* interpolation = timeline->findChild<QComboBox*>("timelineInterpolation");
    REQUIRE(interpolation);
    CHECK(interpolation->currentText() == "step");

    // Undo takes back the interpolation, then the second key.
    undo.undo();
    test::settle();
    CHECK_THAT(centreX(), WithinAbs(1.9 / 2 * 60, 0.05));
    undo.undo();
    test::settle();
    CHECK(timeline->keys() == std::vector<double>{0});

    // Playback: looping wraps into the range, without looping it stops at the end.
    undo.redo();
    test::settle();
    timeline->setTime(1.5);
    timeline->setLooping(true);
    timeline->play();
    CHECK(timeline->playing());
    timeline->advance(1.0);
    CHECK_THAT(timeline->time(), WithinAbs(0.5, 1e-9));
    timeline->setLooping(false);
    timeline->advance(5.0);
    CHECK(timeline->time() == 2);
    CHECK_FALSE(timeline->playing());

    // Bad keys are refused with a reason and change nothing.
    timeline->setNode(plugin::kNoNode);
    const int count = undo.count();
    CHECK_FALSE(timeline->setKey());
    CHECK(undo.count() == count);

    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) {
        timeline->setNode(ball);
        timeline->setTime(1.2);
        view.resetCamera();
        test::settle();
        w.window.captureWindow().save(QString(shots) + "/timeline-keys.png");
    }
}

TEST_CASE("Timeline dock: a motion-captured figure opened from its scene file plays in the 3-D view", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::TempDir dir;
    const auto figure = dir / "walk.scene.json";
    const auto made = test::runProcess(ISOLAB_CLI, {"mocap", "/usr/share/assimp/models/BVH/01_01.bvh", "--height", "1750", "--end", "4", "-o", figure.string()},
                                       {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
    INFO(made.err);
    REQUIRE(made.status == 0);
    test::PanelsWindow w(1600, 1000);
    REQUIRE(w.panels->openScene(figure.string()));
    app::TimelineDock* timeline = w.panels->timeline();
    timeline->toggleViewAction()->trigger();
    test::settle();
    CHECK(timeline->startTime() == 0);
    CHECK(timeline->endTime() == Approx(4));  // the keys' range
    // The head's joint sphere: where it is at 0 s and at 3 s (the subject walks toward the camera).
    plugin::NodeId head = plugin::kNoNode;
    for (plugin::NodeId id : w.panels->scene()->nodeIds())
        if (w.panels->scene()->node(id).name == "Head joint") head = id;
    REQUIRE(head != plugin::kNoNode);
    app::SurfaceView& view = *w.window.surfaceView();
    const auto centre = [&] {
        test::settle();
        auto b = view.modelBounds(static_cast<int>(head));
        REQUIRE(b);
        return std::array<double, 3>{((*b)[0] + (*b)[1]) / 2, ((*b)[2] + (*b)[3]) / 2, ((*b)[4] + (*b)[5]) / 2};
    };
    timeline->setTime(0);
    const auto before = centre();
    timeline->setTime(3);
    const auto after = centre();
    CAPTURE(before, after);
    CHECK(std::hypot(after[0] - before[0], after[1] - before[1]) > 500);  // walked more than half a metre
    CHECK(before[2] > 1400);  // the head stands about 1.6 m up (+z) at both times
    CHECK(after[2] > 1400);
    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) {
        w.window.setLayoutMode(app::ViewLayout::Single, 3);
        REQUIRE(w.window.lookThroughSceneCamera());
        timeline->setTime(2);
        test::settle();
        w.window.captureWindow().save(QString(shots) + "/timeline.png");
        // The Pose dock on the same figure: its joints over the view, the left hand the effector.
        plugin::NodeId hand = plugin::kNoNode;
        for (plugin::NodeId id : w.panels->scene()->nodeIds())
            if (w.panels->scene()->node(id).name == "LeftHand" && w.panels->scene()->node(id).type == "group") hand = id;
        REQUIRE(hand != plugin::kNoNode);
        w.sceneDock->show();
        w.sceneDock->selectNode(hand);
        test::settle();
        REQUIRE(w.panels->poseEditor()->effector() == hand);
        w.panels->poseEditor()->setChainLength(3);
        test::settle();
        w.window.captureWindow().save(QString(shots) + "/pose.png");
    }
}
