// The "Spline" dock in the real window ([.gui], under Xvfb): a piecewise Bezier curve selected in
// the Scene dock shows its control polygon, knot points and comb over the 3-D view; a control
// point dragged with the mouse lands where the pointer is (its projection is the release pixel)
// with the join kept C1 (checked on the curve's one-sided derivatives), as one undo step that
// undoes exactly; table, knot and weight edits; bad knots refused with the field named and the
// scene and undo stack unchanged; knot insertion keeps the shape; the session keeps the edit.
// With ISOLAB_TEST_SCREENSHOT_DIR set it saves spline-editor.png.
#include <catch2/catch.hpp>

#include <QApplication>
#include <QLineEdit>
#include <QMouseEvent>
#include <QPushButton>
#include <QTableWidget>
#include <QUndoStack>

#include <cstdlib>

#include "GuiTestSupport.h"
#include "TempDir.h"
#include "core/SplineEditing.h"
#include "docks/PluginPanels.h"
#include "docks/SceneDock.h"
#include "docks/SplineEditor.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneQuery.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using app::splines::JoinRule;
using geom::Point3;
using plugin::NodeId;
using plugin::Value;
using geom::Vector3;

namespace {

void mouse(QWidget* widget, QEvent::Type type, QPointF at, Qt::MouseButtons buttons) {
    QMouseEvent event(type, at, widget->mapToGlobal(at.toPoint()), type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton, buttons,
                      Qt::NoModifier);
    QApplication::sendEvent(widget, &event);
}

std::vector<Point3> pointsOf(const plugin::Scene& scene, NodeId id) {
    auto net = app::splines::controlNet(scene, id);
    REQUIRE(net);
    return net->points;
}

}  // namespace

TEST_CASE("SplineEditor: drag a control point in the 3-D view, joins kept C1, undo, table and knot edits, session", "[.gui][app][splines]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w;
    app::PluginPanels& panels = *w.panels;
    app::SurfaceView& view = *w.window.surfaceView();
    QUndoStack& undo = *w.window.undoStack();
    const plugin::Scene& scene = *panels.scene();
    app::SplineEditor* editor = panels.splineEditor();
    REQUIRE(editor);

    // Two cubic Bezier segments in the coronal plane (y = 0: the anterior view looks at it).
    const std::vector<double> points{0, 0, 0, 10, 0, 20, 30, 0, 20, 40, 0, 0, 55, 0, -10, 70, 0, -10, 80, 0, 0};
    auto add = std::make_unique<plugin::AddNodeCommand>(
        plugin::singleNode("curve", "wave", {{"kind", std::string("bezier")}, {"degree", std::int64_t{3}}, {"points", points}}));
    auto* adding = add.get();
    REQUIRE(panels.push(std::move(add)));
    const NodeId id = adding->nodeId();
    // The Scene dock lists the new node once the scene's change notification has run.
    REQUIRE(test::waitUntil([&] {
        w.sceneDock->selectNode(id);
        return editor->node() == id;
    }));
    test::settle();
    CHECK(editor->isVisible());
    REQUIRE(editor->net());
    CHECK(editor->net()->joins.size() == 1);
    CHECK(view.editOverlay().controlPoints.size() == 7);
    CHECK(view.editOverlay().knotPoints.size() == 3);
    view.resetCamera();
    view.render();

    // Make the join C1 first (one undo step), then drag handle 2.
    editor->setJoinRule(JoinRule::C1);
    const int steps = undo.count();
    REQUIRE(editor->enforceJoins());
    test::settle();
    CHECK(undo.count() == steps + 1);
    REQUIRE(app::splines::joinContinuity(*editor->net()) == std::vector<JoinRule>{JoinRule::C1});
    const std::vector<Point3> before = pointsOf(scene, id);

    QWidget* gl = view.renderWidget();
    const QPointF press = view.widgetPosition(view.editOverlay().controlPoints[2]);
    REQUIRE(view.controlPointAt(press) == 2);
    const QPointF release = press + QPointF(25, -30);
    mouse(gl, QEvent::MouseButtonPress, press, Qt::LeftButton);
    CHECK(editor->selectedPoint() == 2);
    mouse(gl, QEvent::MouseMove, press + QPointF(10, -10), Qt::LeftButton);
    CHECK(panels.livePreviewOf(id) != nullptr);  // the curve follows the pointer
    mouse(gl, QEvent::MouseMove, release, Qt::LeftButton);
    mouse(gl, QEvent::MouseButtonRelease, release, Qt::NoButton);
    test::settle();
    CHECK(panels.livePreviewOf(id) == nullptr);
    CHECK(undo.count() == steps + 2);
    const std::vector<Point3> after = pointsOf(scene, id);
    // The dragged point is drawn under the release pixel, in the plane of the screen through its
    // old position (the anterior view: y stays 0); the join is still C1 on the curve itself.
    const QPointF drawn = view.widgetPosition(after[2]);
    CHECK(std::abs(drawn.x() - release.x()) < 0.5);
    CHECK(std::abs(drawn.y() - release.y()) < 0.5);
    CHECK(std::abs(after[2].y) < 1e-6);
    CHECK(after[2].z > before[2].z);  // up on the screen is superior
    CHECK_FALSE(after[4] == before[4]);  // the opposite handle followed
    {
        const auto net = *editor->net();
        auto eval = geom::CurveEvaluator::create(net.curve.curve);
        REQUIRE(eval);
        const Vector3 left = eval->derivatives(1 - 1e-9).first, right = eval->derivatives(1 + 1e-9).first;
        CHECK(length(left - right) < 1e-5 * length(left));
    }
    undo.undo();
    CHECK(pointsOf(scene, id) == before);
    undo.redo();
    CHECK(pointsOf(scene, id) == after);

    // A click without a drag only selects.
    const QPointF click = view.widgetPosition(view.editOverlay().controlPoints[5]);
    mouse(gl, QEvent::MouseButtonPress, click, Qt::LeftButton);
    mouse(gl, QEvent::MouseButtonRelease, click, Qt::NoButton);
    CHECK(editor->selectedPoint() == 5);
    CHECK(undo.count() == steps + 2);

    // The table: point 6's z typed in.
    auto* table = editor->findChild<QTableWidget*>("splinePoints");
    REQUIRE(table);
    REQUIRE(table->rowCount() == 7);
    table->item(6, 2)->setText("12.5");
    test::settle();
    CHECK(pointsOf(scene, id)[6].z == 12.5);
    CHECK(undo.count() == steps + 3);

    // Knots of a Bezier follow from its segments; as a NURBS they are editable. Bad knots are
    // refused, naming the field, with nothing changed.
    auto* toNurbs = editor->findChild<QPushButton*>("splineToNurbs");
    REQUIRE(toNurbs);
    toNurbs->click();
    test::settle();
    CHECK(std::get<std::string>(*scene.node(id).property("kind")) == "nurbs");
    const plugin::Node nurbs = scene.node(id);
    const int stepsNurbs = undo.count();
    auto* knots = editor->findChild<QLineEdit*>("splineKnotsU");
    REQUIRE(knots);
    REQUIRE(knots->isEnabled());
    knots->setText("0, 0, 0, 0, 1, 0.5, 1, 2, 2, 2, 2");
    knots->setModified(true);
    emit knots->editingFinished();
    test::settle();
    CHECK_THAT(editor->statusText().toStdString(), Catch::Contains("knots"));
    CHECK(scene.node(id) == nurbs);
    CHECK(undo.count() == stepsNurbs);
    REQUIRE(editor->setWeight(2, 3.0));
    test::settle();
    CHECK(std::get<std::vector<double>>(*scene.node(id).property("weights"))[2] == 3.0);
    CHECK_FALSE(editor->setWeight(2, -1.0));
    CHECK(std::get<std::vector<double>>(*scene.node(id).property("weights"))[2] == 3.0);

    // Knot insertion: one more control point, the same curve.
    auto shape = geom::CurveEvaluator::create(editor->net()->curve.curve);
    REQUIRE(shape);
    REQUIRE(editor->insertKnot(false, 1.5));
    test::settle();
    CHECK(editor->net()->points.size() == 8);
    auto inserted = geom::CurveEvaluator::create(editor->net()->curve.curve);
    REQUIRE(inserted);
    for (int k = 0; k <= 20; ++k) CHECK(distance(shape->point(k / 10.0), inserted->point(k / 10.0)) < 1e-9);

    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) {
        auto options = editor->overlayOptions();
        options.comb = true;
        editor->setOverlayOptions(options);
        editor->selectPoint(3);
        test::settle();
        w.window.captureWindow().save(QString(shots) + "/spline-editor.png");
    }

    // A session of this modelling workspace (no volume open) keeps the edited node and the camera.
    test::TempDir models;
    const QString modelling = QString::fromStdString((models.path() / "models.isolab.json").string());
    REQUIRE(w.window.saveSession(modelling));
    {
        const std::vector<Point3> now = pointsOf(scene, id);
        const app::CameraState camera = view.camera();
        app::MainWindow reopened;
        test::showWindow(reopened);
        REQUIRE(reopened.openSession(modelling));
        test::settle();
        const plugin::Scene& restored = *reopened.pluginPanels()->scene();
        const auto curves = restored.findByType("curve");
        REQUIRE(curves.size() == 1);
        CHECK(pointsOf(restored, curves[0]) == now);
        const app::CameraState back = reopened.surfaceView()->camera();
        CHECK(back.position.x == Approx(camera.position.x));
        CHECK(back.position.z == Approx(camera.position.z));
        CHECK(back.focalPoint.y == Approx(camera.focalPoint.y));
        CHECK_FALSE(reopened.undoStack()->canUndo());
    }

    // The session of the volume opened with it keeps the edited node too.
    test::openVolume(w.window, std::filesystem::path(ISOLAB_TEST_DATA_DIR) / "sphere-48.nii.gz");
    REQUIRE(test::waitUntil([&] { return !w.window.loading() && !w.window.surfaceJobsRunning(); }));
    test::TempDir dir;
    const QString session = QString::fromStdString((dir.path() / "spline.isolab.json").string());
    REQUIRE(w.window.saveSession(session));
    const std::vector<Point3> saved = pointsOf(scene, id);
    app::MainWindow reopened;
    test::showWindow(reopened);
    REQUIRE(reopened.openSession(session));
    REQUIRE(test::waitUntil([&] { return reopened.document().hasVolume() && !reopened.loading() && !reopened.surfaceJobsRunning(); }));
    test::settle();
    const plugin::Scene& restored = *reopened.pluginPanels()->scene();
    const auto curves = restored.findByType("curve");
    REQUIRE(curves.size() == 1);
    CHECK(pointsOf(restored, curves[0]) == saved);

    // Deselecting removes the overlay.
    w.sceneDock->selectNode(plugin::kNoNode);
    test::settle();
    CHECK(view.editOverlay().empty());
}
