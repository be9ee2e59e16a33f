// The plugins' dock panels in the main window ([.gui], run by "SliceView: widget tests pass under
// Xvfb"): the primitives panel from the build's plugin folder, its Preview shown in the 3-D view as
// a model with isolab-cli's triangle count, undo, Run, and a bad parameter that changes nothing.
#include <catch2/catch.hpp>

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPushButton>
#include <QUndoStack>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "GuiTestSupport.h"
#include "TestSupport.h"
#include "window/MainWindow.h"
#include "docks/PluginPanels.h"
#include "isolab/plugin/ui/ParameterForm.h"
#include "views/SurfaceView.h"

using namespace isolab;

namespace {


long long jsonInteger(const std::string& json, const std::string& key) {
    std::smatch match;
    REQUIRE(std::regex_search(json, match, std::regex("\"" + key + "\"\\s*:\\s*([0-9]+)")));
    return std::stoll(match[1].str());
}

long long totalModelTriangles(const app::SurfaceView& view) {
    long long n = 0;
    for (int id : view.modelIds()) n += view.modelTriangleCount(id);
    return n;
}

}  // namespace

TEST_CASE("PluginPanels: the primitives panel previews a torus in the 3-D view, undo removes it", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);  // before the shared plugin host loads
    test::guiApplication();
    app::MainWindow window;
    test::showWindow(window);
    app::PluginPanels* panels = window.pluginPanels();
    REQUIRE(panels);
    QStringList errors;
    panels->setErrorReporter([&](const QString& title, const QString& text) { errors << title + ": " + text; });

    // Docked, hidden until picked in View > Plugin panels.
    QDockWidget* dock = panels->dockFor("primitives.primitive");
    REQUIRE(dock);
    CHECK(panels->dockFor("primitives.csg"));
    CHECK(window.dockWidgetArea(dock) == Qt::RightDockWidgetArea);
    CHECK_FALSE(dock->isVisible());
    CHECK(panels->menu()->isEnabled());
    CHECK(panels->menu()->actions().contains(dock->toggleViewAction()));
    dock->toggleViewAction()->trigger();
    REQUIRE(test::waitUntil([&] { return dock->isVisible(); }));
    dock->raise();

    auto* form = dock->findChild<plugin::ParameterForm*>();
    REQUIRE(form);
    auto* kind = qobject_cast<QComboBox*>(form->editor("kind"));
    auto* major = qobject_cast<QDoubleSpinBox*>(form->editor("major"));
    auto* minor = qobject_cast<QDoubleSpinBox*>(form->editor("minor"));
    auto* preview = dock->findChild<QPushButton*>("preview");
    auto* run = dock->findChild<QPushButton*>("run");
    auto* status = dock->findChild<QLabel*>("status");
    REQUIRE(kind);
    REQUIRE(major);
    REQUIRE(minor);
    REQUIRE(preview);
    REQUIRE(run);
    REQUIRE(status);
    app::SurfaceView& view = *window.surfaceView();
    QUndoStack& undo = *window.undoStack();
    const int undoBefore = undo.count();

    kind->setCurrentText("torus");
    REQUIRE(kind->currentText() == "torus");
    major->setValue(20);
    minor->setValue(5);
    preview->click();
    REQUIRE(test::waitUntil([&] { return !panels->running(); }));
    CHECK(errors.isEmpty());
    test::TempDir dir;
    const long long cliTriangles =
        jsonInteger(test::cliStdout("primitive --kind torus --major 20 --minor 5 -o '" + (dir / "cli.ply").string() + "'"), "triangles");
    REQUIRE(view.modelIds().size() == 1);
    CHECK(view.modelTriangleCount(view.modelIds().front()) == cliTriangles);
    CHECK(panels->previewOf("primitives.primitive") == static_cast<plugin::NodeId>(view.modelIds().front()));
    CHECK(undo.count() == undoBefore + 1);
    CHECK_THAT(status->text().toStdString(), Catch::Contains("triangles: " + std::to_string(cliTriangles)));
    const QImage shot = window.captureWindow();
    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) shot.save(QString(shots) + "/plugin-panels.png");

    // A second preview replaces the first (still one model), as one more undo step.
    minor->setValue(8);
    preview->click();
    REQUIRE(test::waitUntil([&] { return !panels->running(); }));
    REQUIRE(view.modelIds().size() == 1);
    CHECK(undo.count() == undoBefore + 2);
    undo.undo();  // back to the first preview
    REQUIRE(view.modelIds().size() == 1);
    CHECK(view.modelTriangleCount(view.modelIds().front()) == cliTriangles);
    undo.undo();  // Ctrl+Z removes it
    CHECK(view.modelIds().empty());
    undo.redo();
    CHECK(view.modelIds().size() == 1);
    undo.undo();
    CHECK(view.modelIds().empty());

    // A bad parameter: the error in the dialog and the panel, nothing changes.
    const int undoAfter = undo.count();
    const int undoIndex = undo.index();
    minor->setValue(30);
    preview->click();
    REQUIRE(test::waitUntil([&] { return !panels->running(); }));
    REQUIRE(errors.size() == 1);
    CHECK_THAT(errors.front().toStdString(), Catch::Contains("minor radius must be smaller than the major radius"));
    CHECK_THAT(status->text().toStdString(), Catch::Contains("Failed"));
    CHECK(view.modelIds().empty());
    CHECK(undo.count() == undoAfter);
    CHECK(undo.index() == undoIndex);

    // Run writes the file as the CLI does and its mesh stays shown beside a later preview.
    const auto out = dir / "torus.ply";
    minor->setValue(5);
    qobject_cast<QLineEdit*>(form->editor("output"))->setText(QString::fromStdString(out.string()));
    run->click();
    REQUIRE(test::waitUntil([&] { return !panels->running(); }));
    CHECK(errors.size() == 1);
    CHECK(std::filesystem::exists(out));
    REQUIRE(view.modelIds().size() == 1);
    CHECK(totalModelTriangles(view) == cliTriangles);
    qobject_cast<QLineEdit*>(form->editor("output"))->clear();
    preview->click();
    REQUIRE(test::waitUntil([&] { return !panels->running(); }));
    CHECK(view.modelIds().size() == 2);
    CHECK(totalModelTriangles(view) == 2 * cliTriangles);
}

TEST_CASE("PluginPanels: the built-in algorithms have generated panels, on the open volume's file", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);  // before the shared plugin host loads
    test::guiApplication();
    test::PanelsWindow w;
    test::TempDir dir;
    const auto path = test::writeSphereVolume(dir.path());
    test::openVolume(w.window, path);
    REQUIRE(test::waitUntil([&] { return !w.window.surfaceJobsRunning() && !w.window.document().surfaces().empty(); }));
    app::PluginPanels& panels = *w.panels;
    for (const char* id : {"volume.info", "volume.iso", "volume.slice", "volume.implicit"}) {
        CAPTURE(id);
        CHECK(panels.dockFor(id));
    }
    QDockWidget* dock = panels.dockFor("volume.iso");
    REQUIRE(dock);
    dock->toggleViewAction()->trigger();
    REQUIRE(test::waitUntil([&] { return dock->isVisible(); }));
    dock->raise();
    plugin::ParameterForm* form = panels.formFor("volume.iso");
    REQUIRE(form);
    // The open volume's file is filled in; the user's own choice would be kept.
    REQUIRE(test::waitUntil([&] { return form->values().has("input"); }));
    CHECK(std::filesystem::path(form->values().getString("input")) == path);
    // Info has no Preview (it adds nothing to the scene); iso has one.
    CHECK_FALSE(panels.dockFor("volume.info")->findChild<QPushButton*>("preview")->isVisibleTo(panels.dockFor("volume.info")));
    auto* preview = dock->findChild<QPushButton*>("preview");
    auto* status = dock->findChild<QLabel*>("status");
    REQUIRE(preview);
    REQUIRE(status);
    CHECK(preview->isVisibleTo(dock));

    plugin::ParameterValues values = form->values();
    values.set("level", plugin::Value(500.0));
    form->setValues(values);
    QUndoStack& undo = *w.window.undoStack();
    const int undoBefore = undo.count();
    const std::size_t nodesBefore = panels.scene()->nodeIds().size();
    preview->click();
    REQUIRE(test::waitUntil([&] { return !panels.running(); }));
    CHECK(w.errors.join("\n").toStdString() == "");
    const long long cliTriangles = jsonInteger(test::cliStdout("iso '" + path.string() + "' --level 500"), "triangles");
    CHECK(undo.count() == undoBefore + 1);
    REQUIRE(panels.scene()->nodeIds().size() == nodesBefore + 1);
    plugin::NodeId added = plugin::kNoNode;
    for (plugin::NodeId id : panels.scene()->nodeIds())
        if (panels.scene()->node(id).name == "sphere.nii.gz at 500") added = id;
    REQUIRE(added != plugin::kNoNode);
    REQUIRE(panels.scene()->node(added).mesh);
    CHECK(static_cast<long long>(panels.scene()->node(added).mesh->triangles.size()) == cliTriangles);
    CHECK_THAT(status->text().toStdString(), Catch::Contains("triangles: " + std::to_string(cliTriangles)));
    CHECK_THAT(status->text().toStdString(), Catch::Contains("watertight: true"));
    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) w.window.captureWindow().save(QString(shots) + "/builtin-iso-panel.png");
    undo.undo();
    REQUIRE(test::waitUntil([&] { return panels.scene()->nodeIds().size() == nodesBefore; }));
}
