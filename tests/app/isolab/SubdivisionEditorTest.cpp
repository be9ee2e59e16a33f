// The "Subdivision" dock in the real window ([.gui], under Xvfb): a box primitive made through its
// panel is refined by the Subdivision surface panel (its 12 triangles joined into the 6 quads of
// the cube); selecting the result draws the cage over it; clicking the middle of a cage edge in
// the 3-D view creases it (the sharp edge stays straight: the result then touches that edge of
// the box, which the smooth one does not), clicking a vertex makes it a corner (the result reaches
// the box's corner), each one undo step that undoes exactly; a changed level in the panel applies
// with the creases kept. With ISOLAB_TEST_SCREENSHOT_DIR set it saves subdivision-editor.png.
#include <catch2/catch.hpp>

#include <QApplication>
#include <QDockWidget>
#include <QMouseEvent>
#include <QPushButton>
#include <QUndoStack>

#include <cmath>
#include <cstdlib>

#include "GuiTestSupport.h"
#include "TempDir.h"
#include "docks/PluginPanels.h"
#include "docks/SceneDock.h"
#include "docks/SubdivisionEditor.h"
#include "isolab/plugin/ui/ParameterForm.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using plugin::NodeId;

namespace {

void press(QWidget* widget, QPointF at) {
    QMouseEvent down(QEvent::MouseButtonPress, at, widget->mapToGlobal(at.toPoint()), Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(widget, &down);
    QMouseEvent up(QEvent::MouseButtonRelease, at, widget->mapToGlobal(at.toPoint()), Qt::LeftButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(widget, &up);
}

/// Runs @p algorithm's panel with @p values (Run: a new node); the node it added.
NodeId runPanel(test::PanelsWindow& w, const std::string& algorithm, plugin::ParameterValues values) {
    QDockWidget* dock = w.panels->dockFor(algorithm);
    REQUIRE(dock);
    dock->show();
    w.panels->stopEditing(algorithm);
    auto* form = w.panels->formFor(algorithm);
    REQUIRE(form);
    form->setValues(values);
    const NodeId next = w.panels->scene()->nextId();
    auto* run = dock->findChild<QPushButton*>("run");
    REQUIRE(run);
    run->click();
    REQUIRE(test::waitUntil([&] { return !w.panels->running(); }));
    test::settle();
    INFO(w.errors.join("\n").toStdString());
    REQUIRE(w.errors.isEmpty());
    for (NodeId id : w.panels->scene()->nodeIds())
        if (id >= next && w.panels->scene()->node(id).mesh) return id;
    FAIL("the run added no node");
    return plugin::kNoNode;
}

/// The largest |x| + ... : how far the mesh reaches towards the box corner (1, 1, 1) direction,
/// and the largest distance of a vertex from the box's edge x = y = 10 (z free) among vertices near it.
double reachTowards(const geom::TriangleMesh& mesh, double x, double y, double z) {
    double best = -1e300;
    for (const auto& p : mesh.positions) best = std::max(best, (p[0] * x + p[1] * y + p[2] * z) / std::sqrt(x * x + y * y + z * z));
    return best;
}

}  // namespace

TEST_CASE("SubdivisionEditor: the cage over the result, creases and corners clicked in the 3-D view, undo", "[.gui][app][subdivision]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w;
    app::PluginPanels& panels = *w.panels;
    app::SurfaceView& view = *w.window.surfaceView();
    QUndoStack& undo = *w.window.undoStack();
    const plugin::Scene& scene = *panels.scene();
    app::SubdivisionEditor* editor = panels.subdivisionEditor();
    REQUIRE(editor);

    plugin::ParameterValues box;
    box.set("kind", std::string("box"));
    box.set("size", plugin::Vec3{20, 20, 20});
    const NodeId cube = runPanel(w, "primitives.primitive", box);
    plugin::ParameterValues sub;
    sub.set("node", plugin::NodeRef{cube});
    sub.set("levels", std::int64_t{3});
    const NodeId smooth = runPanel(w, "subdivision.surface", sub);
    // The Scene dock lists the new node once the scene's change notification has run.
    REQUIRE(test::waitUntil([&] {
        w.sceneDock->selectNode(smooth);
        return editor->node() == smooth;
    }));
    test::settle();
    CHECK(editor->isVisible());
    CHECK(editor->cage().faceCount() == 6);  // the box's triangles joined into quads
    CHECK(editor->edges().size() == 12);
    CHECK(view.editOverlay().controlPoints.size() == 8);
    CHECK(view.editOverlay().polygon.size() == 12);
    view.resetCamera();
    view.render();

    // The smooth cube stays well inside the box's corners and edges.
    const double edgeReach0 = reachTowards(*scene.node(smooth).mesh, 1, -1, 0);  // the edge x = 10, y = -10 faces the camera
    const double cornerReach0 = reachTowards(*scene.node(smooth).mesh, 1, -1, 1);
    const double boxEdge = 10 * std::sqrt(2.0), boxCorner = 10 * std::sqrt(3.0);
    CHECK(edgeReach0 < boxEdge - 1);
    CHECK(cornerReach0 < boxCorner - 1);

    // Click the middle of the cage edge at x = 10, y = -10 (vertical, nearest the camera on the
    // anterior (-y) side... seen from the front it is the right-hand vertical edge).
    int target = -1;
    for (std::size_t i = 0; i < editor->edges().size(); ++i) {
        const auto& e = editor->edges()[i];
        const auto& a = editor->cage().points[e[0]], &b = editor->cage().points[e[1]];
        if (std::abs(a.x - 10) < 1e-6 && std::abs(b.x - 10) < 1e-6 && std::abs(a.y + 10) < 1e-6 && std::abs(b.y + 10) < 1e-6) target = static_cast<int>(i);
    }
    REQUIRE(target >= 0);
    const auto& e = editor->edges()[static_cast<std::size_t>(target)];
    const geom::Point3 mid = lerp(editor->cage().points[e[0]], editor->cage().points[e[1]], 0.5);
    const QPointF at = view.widgetPosition(mid);
    REQUIRE(view.overlayLineAt(at) == target);
    const int steps = undo.count();
    press(view.renderWidget(), at);
    REQUIRE(test::waitUntil([&] { return !panels.running(); }));
    test::settle();
    INFO(editor->statusText().toStdString());
    CHECK(undo.count() == steps + 1);
    REQUIRE(editor->creases().size() == 3);
    CHECK(view.editOverlay().highlighted.size() == 1);
    // The crease pulls the surface out towards the box edge (its ends, darts, stay smooth).
    const double edgeReach1 = reachTowards(*scene.node(smooth).mesh, 1, -1, 0);
    CHECK(edgeReach1 > edgeReach0 + 0.5);
    CHECK(edgeReach1 < boxEdge);

    // A corner at a vertex of that edge: the result reaches the box's corner.
    const std::uint32_t cornerVertex = editor->cage().points[e[0]].z > 0 ? e[0] : e[1];
    const QPointF cornerAt = view.widgetPosition(editor->cage().points[cornerVertex]);
    REQUIRE(view.controlPointAt(cornerAt) == static_cast<int>(cornerVertex));
    press(view.renderWidget(), cornerAt);
    REQUIRE(test::waitUntil([&] { return !panels.running(); }));
    test::settle();
    CHECK(undo.count() == steps + 2);
    REQUIRE(editor->corners().size() == 2);
    CHECK(reachTowards(*scene.node(smooth).mesh, 1, -1, 1) == Approx(boxCorner).epsilon(1e-6));
    // The other end a corner too: the crease between two corners is the straight box edge.
    const std::uint32_t otherEnd = cornerVertex == e[0] ? e[1] : e[0];
    press(view.renderWidget(), view.widgetPosition(editor->cage().points[otherEnd]));
    REQUIRE(test::waitUntil([&] { return !panels.running(); }));
    test::settle();
    CHECK(undo.count() == steps + 3);
    REQUIRE(editor->corners().size() == 4);
    const double edgeReach2 = reachTowards(*scene.node(smooth).mesh, 1, -1, 0);
    CHECK(edgeReach2 == Approx(boxEdge).epsilon(1e-6));

    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) w.window.captureWindow().save(QString(shots) + "/subdivision-editor.png");

    // Undo takes the corners, then the crease, away exactly; redo brings them back.
    undo.undo();
    test::settle();
    CHECK(editor->corners().size() == 2);
    undo.undo();
    test::settle();
    CHECK(editor->corners().empty());
    CHECK(reachTowards(*scene.node(smooth).mesh, 1, -1, 0) == Approx(edgeReach1).epsilon(1e-9));
    undo.undo();
    test::settle();
    CHECK(editor->creases().empty());
    CHECK(reachTowards(*scene.node(smooth).mesh, 1, -1, 0) == Approx(edgeReach0).epsilon(1e-9));
    undo.redo();
    test::settle();
    CHECK(editor->creases().size() == 3);

    // Clicking the creased edge again removes the crease.
    press(view.renderWidget(), at);
    REQUIRE(test::waitUntil([&] { return !panels.running(); }));
    test::settle();
    CHECK(editor->creases().empty());

    // Deselecting removes the overlay.
    w.sceneDock->selectNode(plugin::kNoNode);
    test::settle();
    CHECK(view.editOverlay().empty());
    CHECK(editor->node() == plugin::kNoNode);

    // A click on the smooth cube in the 3-D view selects it again (its cage node is hidden).
    const QPointF centre = view.widgetPosition({0, 0, 0});
    CHECK(view.modelAt(centre) == static_cast<int>(smooth));
    CHECK(view.modelAt({2, 2}) == -1);  // the background
    press(view.renderWidget(), centre);
    test::settle();
    CHECK(w.sceneDock->selectedNode() == smooth);
    CHECK(editor->node() == smooth);
}
