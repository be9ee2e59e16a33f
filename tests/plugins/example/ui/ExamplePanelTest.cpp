// The example's ui module: found beside its plugin, its panel built from the parameter table and
// run through a PanelHost; the Help > Plugins dialog lists it.
#include <catch2/catch.hpp>

#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>

#include <memory>

#include "isolab/plugin/Version.h"
#include "PluginTestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/ui/PanelFactory.h"
#include "isolab/plugin/ui/ParameterForm.h"
#include "isolab/plugin/ui/PluginsDialog.h"

using namespace isolab;
using namespace isolab::plugin;

namespace {
QApplication& app() {
    static int argc = 1;
    static char name[] = "test_plugins_ui";
    static char* argv[] = {name, nullptr};
    qputenv("QT_QPA_PLATFORM", "offscreen");
    static QApplication application(argc, argv);
    return application;
}
}  // namespace

TEST_CASE("PanelRegistry: the example's ui module is found beside the plugin", "[plugins][ui]") {
    app();
    PluginHost host;
    REQUIRE(host.loadPlugin(ISOLAB_EXAMPLE_PLUGIN));
    PanelRegistry panels;
    panels.load(host);
    CHECK(panels.failed().empty());
    REQUIRE(panels.factories().size() == 1);
    const PanelFactory* factory = panels.factoryFor("example.scale-mesh");
    REQUIRE(factory);
    CHECK(factory->title().toStdString() == "Scale mesh (example)");
}

TEST_CASE("ExamplePanel: the form runs scale-mesh and the result lands in the undo stack", "[plugins][ui]") {
    app();
    PluginHost host;
    REQUIRE(host.loadPlugin(ISOLAB_EXAMPLE_PLUGIN));
    PanelRegistry panels;
    panels.load(host);
    const PanelFactory* factory = panels.factoryFor("example.scale-mesh");
    REQUIRE(factory);

    test::TempDir dir;
    REQUIRE(geom::writeMesh(test::tetrahedron(), dir / "t.ply"));
    Scene scene;
    scene.setNodeTypes(&host.registry().nodeTypes());
    UndoStack undo(scene);
    SynchronousPanelHost panelHost(host.registry(), &undo);
    std::unique_ptr<QWidget> panel(factory->createPanel(panelHost, nullptr));
    REQUIRE(panel);
    auto* form = panel->findChild<ParameterForm*>();
    REQUIRE(form);
    // Widgets follow the table: the factor's range excludes 0, the default is 2.
    auto* factor = qobject_cast<QDoubleSpinBox*>(form->editor("factor"));
    REQUIRE(factor);
    CHECK(factor->value() == 2.0);
    CHECK(factor->minimum() > 0.0);
    CHECK(qobject_cast<QComboBox*>(form->editor("about"))->count() == 3);

    // Run without an output: the validation message names the parameter; nothing changes.
    qobject_cast<QLineEdit*>(form->editor("input"))->setText(QString::fromStdString((dir / "t.ply").string()));
    auto* run = panel->findChild<QPushButton*>("run");
    auto* status = panel->findChild<QLabel*>("status");
    REQUIRE(run);
    REQUIRE(status);
    run->click();
    CHECK_THAT(status->text().toStdString(), Catch::Contains("parameter 'output' is required"));
    CHECK(undo.count() == 0);

    qobject_cast<QLineEdit*>(form->editor("output"))->setText(QString::fromStdString((dir / "big.ply").string()));
    factor->setValue(3.0);
    form->setValues({{"add-to-scene", Value(true)}});
    run->click();
    CHECK_THAT(status->text().toStdString(), Catch::Contains("Wrote"));
    auto out = geom::readMesh(dir / "big.ply");
    REQUIRE(out);
    CHECK(geom::enclosedVolumeMm3(*out) == Approx(729.0).epsilon(1e-5));
    CHECK(undo.count() == 1);
    CHECK(scene.findByType("mesh").size() == 1);
}

TEST_CASE("PluginsDialog: lists the loaded and the skipped plugins", "[plugins][ui]") {
    app();
    PluginHost host;
    host.loadFolders({ISOLAB_FIXTURE_PLUGIN_DIR});
    REQUIRE(host.loadPlugin(ISOLAB_EXAMPLE_PLUGIN));
    PanelRegistry panels;
    panels.load(host);
    PluginsDialog dialog(host, &panels);
    auto* text = dialog.findChild<QPlainTextEdit*>("pluginReport");
    REQUIRE(text);
    const std::string report = text->toPlainText().toStdString();
    CHECK_THAT(report, Catch::Contains("example 1.0.0 (API " + isolab::plugin::apiVersionText(isolab::plugin::kApiVersionMajor, isolab::plugin::kApiVersionMinor) + ")") && Catch::Contains("verbs: scale-mesh"));
    CHECK_THAT(report, Catch::Contains("fixture_wrong_api.so: built for plugin API 2.0"));
    CHECK_THAT(report, Catch::Contains("Scale mesh (example) (example.scale-mesh)"));
}
