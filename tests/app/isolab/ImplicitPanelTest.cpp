// The implicit surface panel (issue 11, part 4; [.gui], run by "SliceView: widget tests pass under
// Xvfb"): with Live preview on, every change of the form re-polygonises the blobs a moment later,
// blended with the open CT through the document's volume node (the loaded voxels, not a re-read
// file), replacing the previous preview; the mesh is the one isolab-cli blobs makes from the file;
// a value that gives no surface fails quietly (no dialog, the preview stays); undo takes it away.
#include <catch2/catch.hpp>

#include <QCheckBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QUndoStack>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/ui/ParameterForm.h"

using namespace isolab;

TEST_CASE("Implicit surface panel: live preview of blobs blended with the open CT, quiet failures, undo", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::TempDir dir;
    const auto path = test::writeSphereVolume(dir.path());  // radius 15 at (5, -4, 6): its top at z = 21
    test::PanelsWindow w;
    w.window.openPath(QString::fromStdString(path.string()));
    REQUIRE(test::waitUntil([&] { return w.window.document().hasVolume() && !w.window.loading() && !w.window.surfaceJobsRunning(); }));
    const plugin::Scene& scene = w.window.document().scene();
    REQUIRE(scene.node(w.window.document().volumeNode()).volume);  // the loaded voxels, for the plugins

    QDockWidget* dock = w.panels->dockFor("implicit.blobs");
    REQUIRE(dock);
    dock->show();
    auto* live = dock->findChild<QCheckBox*>("livePreview");
    REQUIRE(live);
    CHECK(live->isChecked());
    plugin::ParameterForm* form = w.panels->formFor("implicit.blobs");
    REQUIRE(form);
    auto* withVolume = qobject_cast<QCheckBox*>(form->editor("with-volume"));
    auto* volumeLevel = qobject_cast<QDoubleSpinBox*>(form->editor("volume-level"));
    auto* level = qobject_cast<QDoubleSpinBox*>(form->editor("level"));
    auto* sources = qobject_cast<QLineEdit*>(form->editor("sources"));
    REQUIRE(withVolume);
    REQUIRE(volumeLevel);
    REQUIRE(level);
    REQUIRE(sources);
    QUndoStack& undo = *w.window.undoStack();
    const int stepsBefore = undo.count();
    const std::size_t nodesBefore = scene.size();

    // A blob above the sphere, apart from it: the preview appears without pressing anything.
    volumeLevel->setValue(500);
    sources->setText("5,-4,30,10");
    withVolume->setChecked(true);
    REQUIRE(test::waitUntil([&] { return w.panels->previewOf("implicit.blobs") != plugin::kNoNode && !w.panels->running(); }, 60000));
    const plugin::NodeId first = w.panels->previewOf("implicit.blobs");
    const plugin::Node& node = scene.node(first);
    CHECK(*plugin::textProperty(node, "algorithm", "") == "implicit.blobs");
    REQUIRE(node.mesh);
    CHECK(geom::analyseTopology(*node.mesh).components == 2);  // the sphere's surface and the blob

    // The same mesh as isolab-cli blobs from the file.
    const auto cliMesh = dir / "cli.ply";
    const std::vector<std::string> args{"blobs", "--sources=5,-4,30,10", "--with-volume", "--volume-file", path.string(),
                                        "--volume-level", "500", "-o", cliMesh.string()};
    const auto cli = test::runProcess(ISOLAB_CLI, args, {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
    INFO(cli.err);
    REQUIRE(cli.status == 0);
    auto expected = geom::readMesh(cliMesh);
    REQUIRE(expected);
    CHECK(node.mesh->positions == expected->positions);
    CHECK(node.mesh->triangles == expected->triangles);

    // Another change: a new preview replaces the first (one preview node in the scene).
    sources->setText("5,-4,28,10");
    REQUIRE(test::waitUntil([&] { return w.panels->previewOf("implicit.blobs") != first && !w.panels->running(); }, 60000));
    std::size_t blobs = 0;
    for (plugin::NodeId id : scene.nodeIds())
        if (*plugin::textProperty(scene.node(id), "algorithm", "") == "implicit.blobs") ++blobs;
    CHECK(blobs == 1);
    const plugin::NodeId second = w.panels->previewOf("implicit.blobs");

    // Without the volume, a level no source reaches: the run fails in the status bar, no dialog,
    // the preview stays (both changes in one go: one run after the last).
    withVolume->setChecked(false);
    level->setValue(5);
    QTest::qWait(1500);
    REQUIRE(test::waitUntil([&] { return !w.panels->running(); }));
    CHECK(w.errors.isEmpty());
    CHECK(w.panels->previewOf("implicit.blobs") == second);
    CHECK(scene.contains(second));

    // Undo takes the previews away again, step by step; the isosurface stays.
    REQUIRE(undo.count() > stepsBefore);
    while (undo.count() > stepsBefore && undo.canUndo() && undo.index() > stepsBefore) undo.undo();
    QTest::qWait(20);
    CHECK(scene.size() == nodesBefore);
    CHECK_FALSE(scene.contains(second));
    CHECK(w.window.document().surfaces().size() == 1);
    live->setChecked(false);
}
