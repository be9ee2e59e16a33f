// The plugins' scene as a document in the app ([.gui], run by "SliceView: widget tests pass under
// Xvfb"): a primitive made through its panel is re-edited (same node, new mesh of the analytic
// volume, one undo step that restores the old mesh exactly), a CSG node re-run with another voxel
// size, an extrusion with another height, the Scene dock's rename / visibility / delete undo round
// trips, and File > Save Scene As / Open Scene (equal scene after the round trip, a newer format
// version refused, unknown node types kept). With ISOLAB_TEST_SCREENSHOT_DIR set, the first case
// saves scene-dock.png there (docs/screenshots/scene-dock.png).
#include <catch2/catch.hpp>

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTreeWidget>
#include <QUndoStack>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "GuiTestSupport.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "window/MainWindow.h"
#include "docks/PluginPanels.h"
#include "docks/SceneDock.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/ui/ParameterForm.h"
#include "views/SurfaceView.h"

using namespace isolab;
using plugin::NodeId;

namespace {

using geom::kPi;
using test::hasModel;
using test::settle;

double numberProperty(const plugin::Node& node, const std::string& key) { return test::propertyOf<double>(node, key); }

/// The newest node of @p scene with a mesh (the highest id), or kNoNode.
NodeId newestMeshNode(const plugin::Scene& scene) {
    NodeId found = plugin::kNoNode;
    for (NodeId id : scene.nodeIds())
        if (scene.node(id).mesh && id > found) found = id;
    return found;
}

struct Window : test::PanelsWindow {
    QDockWidget* showPanel(const std::string& algorithmId) {
        QDockWidget* dock = panels->dockFor(algorithmId);
        REQUIRE(dock);
        dock->show();
        dock->raise();
        return dock;
    }
    void click(QDockWidget* dock, const char* button) {
        auto* b = dock->findChild<QPushButton*>(button);
        REQUIRE(b);
        b->click();
        REQUIRE(test::waitUntil([&] { return !panels->running(); }));
        settle();
    }
    /// The panel's Preview, which must succeed and add a mesh node: the newest one.
    NodeId preview(QDockWidget* dock) {
        click(dock, "preview");
        REQUIRE(errors.isEmpty());
        const NodeId id = newestMeshNode(*panels->scene());
        REQUIRE(id != plugin::kNoNode);
        return id;
    }
};

/// The tests' window and what they reach through it (test::PanelsFixture).
using Fixture = test::PanelsFixture<Window>;

}  // namespace

TEST_CASE_METHOD(Fixture, "SceneDock: a primitive is re-edited from its panel as one undo step", "[.gui]") {
    w.sceneDock->show();

    QDockWidget* dock = w.showPanel("primitives.primitive");
    auto* form = panels.formFor("primitives.primitive");
    auto [kind, radius] = test::primitiveEditors(form);
    kind->setCurrentText("sphere");
    radius->setValue(10);
    const NodeId id = w.preview(dock);
    CHECK(scene.node(id).type == "primitive");
    CHECK(panels.editorOf(id) == "primitives.primitive");
    const auto oldMesh = scene.node(id).mesh;
    const geom::TriangleMesh oldCopy = *oldMesh;
    const double v10 = 4.0 / 3.0 * kPi * 1000.0;
    CHECK(geom::enclosedVolumeMm3(*oldMesh) == Approx(v10).epsilon(0.02));

    // Selecting the node in the Scene dock opens it in its panel.
    REQUIRE(test::waitUntil([&] { return w.sceneDock->itemOf(id) != nullptr; }));
    w.sceneDock->selectNode(id);
    CHECK(panels.editedNode("primitives.primitive") == id);
    CHECK(panels.highlightedNode() == id);
    auto* editing = dock->findChild<QLabel*>("editing");
    REQUIRE(editing);
    CHECK(editing->isVisible());
    CHECK(editing->text().toStdString() == "Editing sphere");
    CHECK(radius->value() == 10);

    // Preview shows the re-run's mesh on the node's model; the document is unchanged.
    const int steps = undo.count();
    radius->setValue(15);
    w.click(dock, "preview");
    CHECK(w.errors.isEmpty());
    CHECK(undo.count() == steps);
    CHECK(scene.node(id).mesh == oldMesh);
    REQUIRE(panels.livePreviewOf(id));
    const double v15 = 4.0 / 3.0 * kPi * 15.0 * 15.0 * 15.0;
    CHECK(geom::enclosedVolumeMm3(*panels.livePreviewOf(id)) == Approx(v15).epsilon(0.02));
    CHECK(hasModel(view, id));
    CHECK(view.modelIds().size() == 1);

    // Apply: the same node, the new mesh and parameters, one undo step.
    w.click(dock, "apply");
    CHECK(w.errors.isEmpty());
    CHECK(undo.count() == steps + 1);
    REQUIRE(scene.contains(id));
    CHECK(scene.node(id).mesh != oldMesh);
    CHECK(geom::enclosedVolumeMm3(*scene.node(id).mesh) == Approx(v15).epsilon(0.02));
    CHECK(numberProperty(scene.node(id), "radius") == 15);
    CHECK_THAT(std::get<std::string>(*scene.node(id).property("parameters")), Catch::Contains("\"radius\":15"));
    CHECK_FALSE(panels.livePreviewOf(id));
    CHECK(panels.editedNode("primitives.primitive") == id);
    const auto newMesh = scene.node(id).mesh;

    undo.undo();
    settle();
    CHECK(scene.node(id).mesh == oldMesh);
    CHECK(scene.node(id).mesh->positions == oldCopy.positions);
    CHECK(scene.node(id).mesh->triangles == oldCopy.triangles);
    CHECK(numberProperty(scene.node(id), "radius") == 10);
    CHECK_THAT(std::get<std::string>(*scene.node(id).property("parameters")), Catch::Contains("\"radius\":10"));
    undo.redo();
    settle();
    CHECK(scene.node(id).mesh == newMesh);
    CHECK(numberProperty(scene.node(id), "radius") == 15);

    // New: the panel adds nodes again (the edited node stays beside the new one).
    w.click(dock, "new");
    CHECK(panels.editedNode("primitives.primitive") == plugin::kNoNode);
    CHECK_FALSE(editing->isVisible());
    radius->setValue(5);
    w.click(dock, "preview");
    CHECK(scene.contains(id));
    CHECK(newestMeshNode(scene) > id);
    CHECK(view.modelIds().size() == 2);

    // A click on the sphere, still selected in the Scene dock, opens it again.
    QTreeWidget* tree = w.sceneDock->tree();
    REQUIRE(w.sceneDock->selectedNode() == id);
    QTreeWidgetItem* item = w.sceneDock->itemOf(id);
    REQUIRE(item);
    const QRect typeCell = tree->visualItemRect(item).adjusted(tree->columnViewportPosition(1), 0, 0, 0);
    QTest::mouseClick(tree->viewport(), Qt::LeftButton, Qt::NoModifier, typeCell.center());
    CHECK(panels.editedNode("primitives.primitive") == id);
    CHECK(radius->value() == 15);

    const QImage shot = w.window.captureWindow();
    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) {
        // A torus around the sphere, then back to editing the sphere: both docks shown.
        w.click(dock, "new");
        kind->setCurrentText("torus");
        w.click(dock, "preview");
        w.sceneDock->selectNode(id);
        REQUIRE(panels.editNode(id));
        settle();
        w.window.captureWindow().save(QString(shots) + "/scene-dock.png");
    }
    CHECK_FALSE(shot.isNull());
}

TEST_CASE_METHOD(Fixture, "SceneDock: a CSG node from a spec file is re-run with another voxel size", "[.gui]") {
    test::TempDir dir;
    const auto spec = dir / "cube-minus-ball.csg.json";
    std::ofstream(spec) << R"({"version": 1, "root": {"op": "difference", "children": [
        {"primitive": "box", "size": [10, 10, 10]}, {"primitive": "sphere", "radius": 6}]}})";

    QDockWidget* dock = w.showPanel("primitives.csg");
    auto* form = panels.formFor("primitives.csg");
    REQUIRE(form);
    auto* specEdit = qobject_cast<QLineEdit*>(form->editor("spec"));
    auto* voxel = qobject_cast<QDoubleSpinBox*>(form->editor("voxel"));
    REQUIRE(specEdit);
    REQUIRE(voxel);
    specEdit->setText(QString::fromStdString(spec.string()));
    voxel->setValue(1.0);
    const NodeId id = w.preview(dock);
    CHECK(scene.node(id).type == "mesh");
    const auto coarse = scene.node(id).mesh;

    REQUIRE(panels.editNode(id));
    CHECK(voxel->value() == 1.0);
    CHECK(specEdit->text().toStdString() == spec.string());
    voxel->setValue(0.5);
    const int steps = undo.count();
    w.click(dock, "apply");
    REQUIRE(w.errors.isEmpty());
    CHECK(undo.count() == steps + 1);
    const auto fine = scene.node(id).mesh;
    CHECK(fine != coarse);
    CHECK(fine->triangleCount() > coarse->triangleCount());  // half the voxel: about four times the faces
    CHECK_THAT(std::get<std::string>(*scene.node(id).property("parameters")), Catch::Contains("\"voxel\":0.5"));
    undo.undo();
    settle();
    CHECK(scene.node(id).mesh == coarse);
    CHECK_THAT(std::get<std::string>(*scene.node(id).property("parameters")), Catch::Contains("\"voxel\":1.0"));
}

TEST_CASE_METHOD(Fixture, "SceneDock: rename, visibility and delete are undo steps, scenes save and open", "[.gui]") {
    app::SceneDock& sceneDock = *w.sceneDock;
    sceneDock.show();

    QDockWidget* dock = w.showPanel("primitives.primitive");
    qobject_cast<QComboBox*>(panels.formFor("primitives.primitive")->editor("kind"))->setCurrentText("box");
    panels.formFor("primitives.primitive")->setValues({{"centre", plugin::Vec3{0, 0, 30}}});
    const NodeId id = w.preview(dock);
    // The 3-D view shows the 20 mm box where its node's transform puts it: z in [20, 40].
    const geom::TriangleMesh* shown = panels.shownMesh(id);
    REQUIRE(shown);
    float zMin = 1e9f, zMax = -1e9f;
    for (const auto& p : shown->positions) {
        zMin = std::min(zMin, p[2]);
        zMax = std::max(zMax, p[2]);
    }
    CHECK(zMin == Approx(20.0));
    CHECK(zMax == Approx(40.0));
    REQUIRE(test::waitUntil([&] { return sceneDock.itemOf(id) != nullptr; }));
    CHECK(sceneDock.itemOf(id)->text(1) == "primitive");
    CHECK(sceneDock.itemOf(id)->checkState(0) == Qt::Checked);

    // Rename by editing the item's text.
    int steps = undo.count();
    sceneDock.itemOf(id)->setText(0, "crate");
    settle();
    CHECK(scene.node(id).name == "crate");
    CHECK(undo.count() == steps + 1);
    CHECK(sceneDock.itemOf(id)->text(0) == "crate");
    undo.undo();
    settle();
    CHECK(scene.node(id).name == "box");
    CHECK(sceneDock.itemOf(id)->text(0) == "box");
    undo.redo();
    settle();
    CHECK(scene.node(id).name == "crate");

    // Visibility by the check box: the model leaves the 3-D view and comes back with undo.
    steps = undo.count();
    sceneDock.itemOf(id)->setCheckState(0, Qt::Unchecked);
    settle();
    CHECK(std::get<bool>(*scene.node(id).property("visible")) == false);
    CHECK(undo.count() == steps + 1);
    CHECK_FALSE(hasModel(view, id));
    undo.undo();
    settle();
    CHECK(std::get<bool>(*scene.node(id).property("visible")) == true);
    CHECK(hasModel(view, id));
    CHECK(sceneDock.itemOf(id)->checkState(0) == Qt::Checked);

    // Delete, undo, redo.
    const plugin::Scene before = scene;
    sceneDock.selectNode(id);
    sceneDock.deleteSelected();
    settle();
    CHECK_FALSE(scene.contains(id));
    CHECK_FALSE(sceneDock.itemOf(id));
    CHECK_FALSE(hasModel(view, id));
    CHECK(panels.editedNode("primitives.primitive") == plugin::kNoNode);
    undo.undo();
    settle();
    CHECK(scene == before);
    CHECK(hasModel(view, id));
    REQUIRE(sceneDock.itemOf(id));

    // Save, change, open: the saved scene again (one undo step), still re-editable.
    test::TempDir dir;
    const auto file = dir / "scene.json";
    REQUIRE(panels.saveScene(file.string()));
    const plugin::Scene saved = scene;
    sceneDock.selectNode(id);
    sceneDock.deleteSelected();
    settle();
    const plugin::Scene changed = scene;
    CHECK_FALSE(changed == saved);
    steps = undo.count();
    panels.openSceneDialog(QString::fromStdString(file.string()));
    settle();
    CHECK(w.errors.isEmpty());
    CHECK(scene == saved);
    CHECK(undo.count() == steps + 1);
    CHECK(hasModel(view, id));
    CHECK(panels.editorOf(id) == "primitives.primitive");
    REQUIRE(panels.editNode(id));
    undo.undo();
    settle();
    CHECK(scene == changed);
    undo.redo();
    settle();
    CHECK(scene == saved);

    // A file of a newer format version is refused with the loader's message; nothing changes.
    std::string text = test::readText(file);
    const std::regex version("\"version\"\\s*:\\s*1");
    REQUIRE(std::regex_search(text, version));
    text = std::regex_replace(text, version, "\"version\": 99", std::regex_constants::format_first_only);
    const auto newer = dir / "newer.json";
    std::ofstream(newer) << text;
    steps = undo.count();
    const int index = undo.index();
    panels.openSceneDialog(QString::fromStdString(newer.string()));
    settle();
    REQUIRE(w.errors.size() == 1);
    CHECK_THAT(w.errors.front().toStdString(), Catch::Contains("Cannot open the scene"));
    CHECK_THAT(w.errors.front().toStdString(), Catch::Contains("version 99"));
    CHECK(scene == saved);
    CHECK(undo.count() == steps);
    CHECK(undo.index() == index);
    w.errors.clear();

    // Nodes of types no plugin knows are kept, and saved again.
    const auto future = dir / "future.json";
    std::ofstream(future) << R"({"format": "isolab-scene", "version": 1, "root": 1, "next_id": 3, "nodes": [
        {"id": 1, "type": "group", "name": "Scene", "children": [2]},
        {"id": 2, "type": "future.hologram", "name": "hologram", "properties": {"flicker": 0.25}}]})";
    panels.openSceneDialog(QString::fromStdString(future.string()));
    settle();
    CHECK(w.errors.isEmpty());
    REQUIRE(scene.contains(2));
    CHECK(scene.node(2).type == "future.hologram");
    REQUIRE(sceneDock.itemOf(2));
    CHECK(sceneDock.itemOf(2)->text(1) == "future.hologram");
    const auto again = dir / "again.json";
    REQUIRE(panels.saveScene(again.string()));
    CHECK_THAT(test::readText(again), Catch::Contains("future.hologram") && Catch::Contains("flicker"));
    undo.undo();  // back to the saved scene
    settle();
    CHECK(scene == saved);
}

TEST_CASE_METHOD(Fixture, "SceneDock: an extrusion is re-edited to another height, the prism's volume follows", "[.gui]") {

    QDockWidget* dock = w.showPanel("sweeps.extrude");
    auto* form = panels.formFor("sweeps.extrude");
    REQUIRE(form);
    auto* height = qobject_cast<QDoubleSpinBox*>(form->editor("height"));
    REQUIRE(height);
    height->setValue(20);  // the default section: a 10 mm square
    const NodeId id = w.preview(dock);
    CHECK(geom::enclosedVolumeMm3(*scene.node(id).mesh) == Approx(2000.0).epsilon(1e-6));

    REQUIRE(panels.editNode(id));
    CHECK(dock->findChild<QLabel*>("editing")->isVisible());
    height->setValue(45);
    w.click(dock, "apply");
    REQUIRE(w.errors.isEmpty());
    CHECK(newestMeshNode(scene) == id);
    CHECK(geom::enclosedVolumeMm3(*scene.node(id).mesh) == Approx(4500.0).epsilon(1e-6));
    undo.undo();
    settle();
    CHECK(geom::enclosedVolumeMm3(*scene.node(id).mesh) == Approx(2000.0).epsilon(1e-6));
}
