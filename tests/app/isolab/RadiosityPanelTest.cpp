// The Radiosity panel ([.gui], run by "SliceView: widget tests pass under Xvfb"): the generated
// panel of radiosity.solve lights the open document (the Cornell box scene) and bakes the
// solution into every lit node's mesh as vertex colours, one undo step; the 3-D view draws them
// unlit: the red wall red, the green wall green. With ISOLAB_TEST_SCREENSHOT_DIR set it saves the
// window (docs/screenshots/radiosity-panel.png comes from it).
#include <catch2/catch.hpp>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QImage>
#include <QLabel>
#include <QPushButton>
#include <QUndoStack>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "GuiTestSupport.h"
#include "docks/PluginPanels.h"
#include "isolab/plugin/ui/ParameterForm.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;

namespace {

/// The nodes whose baked_lighting is true, with a mesh payload that has one colour per vertex.
std::vector<plugin::NodeId> bakedNodes(const plugin::Scene& scene) {
    std::vector<plugin::NodeId> out;
    for (const plugin::NodeId id : scene.nodeIds()) {
        const plugin::Node& node = scene.node(id);
        const plugin::Value* baked = node.property("baked_lighting");
        if (!baked || !std::holds_alternative<bool>(*baked) || !std::get<bool>(*baked)) continue;
        if (node.mesh && node.mesh->hasColours()) out.push_back(id);
    }
    return out;
}

/// The mean colour of @p image over the pixel rectangle [x0, x1) x [y0, y1) (fractions of its size).
std::array<double, 3> meanColour(const QImage& image, double x0, double x1, double y0, double y1) {
    std::array<double, 3> sum{};
    int count = 0;
    for (int y = static_cast<int>(y0 * image.height()); y < static_cast<int>(y1 * image.height()); ++y)
        for (int x = static_cast<int>(x0 * image.width()); x < static_cast<int>(x1 * image.width()); ++x) {
            const QRgb c = image.pixel(x, y);
            sum[0] += qRed(c), sum[1] += qGreen(c), sum[2] += qBlue(c);
            ++count;
        }
    for (double& s : sum) s /= count;
    return sum;
}

}  // namespace

TEST_CASE("Radiosity panel: lights the open scene, bakes every lit surface in one undo step, drawn unlit", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w(1600, 1000);
    const std::filesystem::path scene =
        std::filesystem::path(ISOLAB_TEST_DATA_DIR).parent_path().parent_path() / "data-synth" / "scenes" / "cornell-box.scene.json";
    REQUIRE(w.panels->openScene(scene.string()));
    test::settle();
    REQUIRE(bakedNodes(*w.panels->scene()).empty());

    QDockWidget* dock = w.panels->dockFor("radiosity.solve");
    REQUIRE(dock);
    dock->toggleViewAction()->trigger();
    REQUIRE(test::waitUntil([&] { return dock->isVisible(); }));
    dock->raise();
    auto* form = dock->findChild<plugin::ParameterForm*>();
    REQUIRE(form);
    auto* solver = qobject_cast<QComboBox*>(form->editor("solver"));
    auto* elementSize = qobject_cast<QDoubleSpinBox*>(form->editor("element-size"));
    auto* addToScene = qobject_cast<QCheckBox*>(form->editor("add-to-scene"));
    auto* run = dock->findChild<QPushButton*>("run");
    auto* status = dock->findChild<QLabel*>("status");
    REQUIRE(solver);
    REQUIRE(elementSize);
    REQUIRE(addToScene);
    REQUIRE(run);
    REQUIRE(status);
    CHECK(solver->currentText() == "hierarchical");  // the default
    elementSize->setValue(40);
    addToScene->setChecked(true);

    QUndoStack& undo = *w.window.undoStack();
    const int before = undo.count();
    run->click();
    REQUIRE(test::waitUntil([&] { return !w.panels->running(); }, 300000));
    test::settle();
    CAPTURE(status->text().toStdString());
    CHECK(w.errors.isEmpty());
    CHECK(undo.count() == before + 1);
    // Every surface of the box (five walls, two blocks, the light) baked.
    const auto baked = bakedNodes(*w.panels->scene());
    CHECK(baked.size() == 8);
    CHECK_THAT(status->text().toStdString(), Catch::Contains("residual"));

    // Through the scene's camera, the 3-D view alone: into the box, the red wall on the left, the green one on the right.
    w.window.setLayoutMode(app::ViewLayout::Single, 3);
    REQUIRE(w.window.lookThroughSceneCamera());
    test::settle();
    app::SurfaceView& view = *w.window.surfaceView();
    const QImage image = view.grabImage();
    const auto left = meanColour(image, 0.15, 0.22, 0.4, 0.6), right = meanColour(image, 0.78, 0.85, 0.4, 0.6);
    CAPTURE(left, right);
    CHECK(left[0] > 2 * left[1]);  // the red wall's reflectance (0.63, 0.065, 0.05), lit
    CHECK(right[1] > 1.3 * right[0]);  // the green wall's (0.14, 0.45, 0.09)
    CHECK(right[1] > 2 * right[2]);
    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) {
        w.window.captureWindow().save(QString(shots) + "/radiosity-panel.png");
        image.save(QString(shots) + "/radiosity-panel-view.png");
    }

    // Undo: the scene as it was, nothing baked.
    undo.undo();
    test::settle();
    CHECK(bakedNodes(*w.panels->scene()).empty());
}
