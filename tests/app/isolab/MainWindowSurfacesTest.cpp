// The main window's isosurfaces ([.gui], run by "SliceView: widget tests pass
// under Xvfb"): the triangles of isolab-cli iso, the live level
// slider, smoothing, decimation and the largest component, each undoable and in the session.
#include <catch2/catch.hpp>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QSlider>
#include <QSpinBox>
#include <QUndoStack>

#include <algorithm>
#include <regex>
#include <sstream>

#include "GuiTestSupport.h"
#include "TestSupport.h"
#include "core/Session.h"
#include "docks/SurfacePanel.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/VolumeIO.h"
#include "views/SliceView.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using namespace test::gui;

TEST_CASE("MainWindow: an isosurface made in the GUI has isolab-cli's triangle count", "[.gui]") {
    test::TempDir dir;
    const auto path = writeSphere(dir);
    Window w(path);
    const double level = 250;
    w.window.addSurface("test", level, {0.2, 0.6, 1.0}, 0.5);
    REQUIRE(test::waitUntil([&] { return !w.window.surfaceJobsRunning() && w.window.document().surfaces().size() == 2; }));
    const auto& layer = w.window.document().surfaces().back();
    REQUIRE(layer.mesh);
    CHECK(layer.level == level);
    const std::string json = test::cliStdout("iso '" + path.string() + "' --level 250");
    std::smatch match;
    REQUIRE(std::regex_search(json, match, std::regex("\"triangles\"\\s*:\\s*([0-9]+)")));
    CHECK(layer.mesh->triangleCount() == std::stoull(match[1].str()));
    CHECK(w.window.surfaceView()->visibleSurfaceCount() == 2);
    // Its contour is drawn on the slices.
    CHECK(w.window.sliceView(0)->contourPolylineCount() >= 2);
    // Add is one undo step.
    const int count = w.window.undoStack()->count();
    w.window.undoStack()->undo();
    CHECK(w.window.document().surfaces().size() == 1);
    w.window.undoStack()->redo();
    CHECK(w.window.document().surfaces().size() == 2);
    CHECK(w.window.undoStack()->count() == count);
}

TEST_CASE("MainWindow: the level slider updates live, the newest request wins, one undo step", "[.gui]") {
    test::TempDir dir;
    Window w(writeSphere(dir));
    const int id = w.window.document().surfaces().front().id;
    const double level0 = w.window.document().surfaces().front().level;
    const auto triangles0 = w.window.document().surfaces().front().mesh->triangleCount();
    QSlider* slider = w.window.surfacePanel()->levelSlider();
    slider->setSliderDown(true);
    const int start = slider->value();
    for (int i = 1; i <= 5; ++i) slider->setValue(start + 40 * i);
    slider->setValue(start + 500);
    slider->setSliderDown(false);
    const double requested = w.window.surfacePanel()->levelBox()->value();
    REQUIRE(test::waitUntil([&] { return !w.window.surfaceJobsRunning(); }));
    const auto* layer = w.window.document().findSurface(id);
    REQUIRE(layer);
    CHECK(layer->level == Approx(requested));
    CHECK(layer->mesh->triangleCount() != triangles0);
    CHECK(w.window.undoStack()->count() == 1);  // merged
    w.window.undoStack()->undo();
    CHECK(w.window.document().findSurface(id)->level == level0);
    CHECK(w.window.document().findSurface(id)->mesh->triangleCount() == triangles0);

    // Cancel: nothing changes.
    w.window.requestSurfaceLevel(id, 600);
    w.window.cancelSurfaceJobs();
    QTest::qWait(300);
    CHECK(w.window.document().findSurface(id)->level == level0);
}

TEST_CASE("MainWindow: a level change during a smoothing job keeps the smoothing and vice versa", "[.gui]") {
    test::TempDir dir;
    Window w(writeSphere(dir));
    const int id = w.window.document().surfaces().front().id;
    const double level0 = w.window.document().surfaces().front().level;
    app::SurfacePostProcessing smooth;
    smooth.smoothIterations = 5;
    // Both requests before either job can finish (the finishes run on this thread's event loop).
    w.window.requestSurfacePostProcessing(id, smooth);
    w.window.requestSurfaceLevel(id, level0 + 100);
    REQUIRE(test::waitUntil([&] { return !w.window.surfaceJobsRunning(); }));
    QTest::qWait(50);
    const auto* layer = w.window.document().findSurface(id);
    REQUIRE(layer);
    CHECK(layer->level == Approx(level0 + 100));
    CHECK(layer->post == smooth);
    // The same triangles as one extraction with both settings (the CLI's code path).
    const auto both = app::extractSurface(w.window.document().volume(), level0 + 100, smooth);
    REQUIRE(both);
    CHECK(layer->mesh->triangleCount() == both->mesh.triangleCount());
    CHECK(layer->mesh->positions == both->mesh.positions);

    app::SurfacePostProcessing none;
    w.window.requestSurfaceLevel(id, level0);
    w.window.requestSurfacePostProcessing(id, none);
    REQUIRE(test::waitUntil([&] { return !w.window.surfaceJobsRunning(); }));
    QTest::qWait(50);
    layer = w.window.document().findSurface(id);
    CHECK(layer->level == Approx(level0));
    CHECK(layer->post == none);
}

TEST_CASE("MainWindow: smoothing and decimation give isolab-cli iso --smooth --decimate's triangles, undoable, in the session", "[.gui]") {
    test::TempDir dir;
    const auto path = writeSphere(dir);
    Window w(path);
    auto& window = w.window;
    auto* panel = window.surfacePanel();
    REQUIRE(window.document().surfaces().size() == 1);
    const auto original = *window.document().surfaces().front().mesh;
    const double level = window.document().surfaces().front().level;

    panel->smoothIterationsBox()->setValue(5);
    panel->smoothBox()->setChecked(true);
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning() && window.document().surfaces().front().post.smoothIterations == 5; }));
    panel->decimateFractionBox()->setValue(0.5);
    panel->decimateBox()->setChecked(true);
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning() && window.document().surfaces().front().post.decimateFraction == 0.5; }));
    const auto& layer = window.document().surfaces().front();
    REQUIRE(layer.mesh);

    std::ostringstream args;
    args.precision(17);
    args << "iso '" << path.string() << "' --level " << level << " --smooth 5 --decimate 0.5";
    const std::string json = test::cliStdout(args.str());
    std::smatch match;
    REQUIRE(std::regex_search(json, match, std::regex("\"triangles\"\\s*:\\s*([0-9]+)")));
    CAPTURE(json);
    CHECK(layer.mesh->triangleCount() == std::stoull(match[1].str()));
    CHECK(layer.mesh->triangleCount() < original.triangleCount() * 6 / 10);

    // In the session, and back.
    const auto session = window.sessionState();
    REQUIRE(session.surfaces.size() == 1);
    CHECK(session.surfaces.front().post == app::SurfacePostProcessing{5, 0.5});
    const auto sessionPath = dir / "post.isolab.json";
    REQUIRE(app::writeSessionFile(session, QString::fromStdString(sessionPath.string())));
    const auto read = app::readSessionFile(QString::fromStdString(sessionPath.string()));
    REQUIRE(read);
    CHECK(read->surfaces.front().post == app::SurfacePostProcessing{5, 0.5});

    // Each change is one undo step; undoing both gives the raw surface back.
    window.undoStack()->undo();
    CHECK(window.document().surfaces().front().post == app::SurfacePostProcessing{5, 1});
    window.undoStack()->undo();
    CHECK_FALSE(window.document().surfaces().front().post.any());
    CHECK(window.document().surfaces().front().mesh->triangleCount() == original.triangleCount());
    CHECK_FALSE(panel->smoothBox()->isChecked());
}

TEST_CASE("MainWindow: Largest component only gives isolab-cli iso --largest's triangles, undoable, in the session", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    // A big sphere and a small one, apart: the surface has two components, --largest keeps the big one.
    auto allocated = volume::Volume::allocate({64, 40, 24}, volume::ScalarType::Int16);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.spacingMm = {1, 1, 2};
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) {
        return std::max(test::smoothSphere(p, {20, 20, 24}, 14, 1.5), test::smoothSphere(p, {52, 20, 24}, 6, 1.5));
    });
    const auto path = dir / "two.nrrd";
    REQUIRE(volume::writeVolume(v, path));
    Window w(path);
    auto& window = w.window;
    auto* panel = window.surfacePanel();
    REQUIRE(window.document().surfaces().size() == 1);
    const auto original = *window.document().surfaces().front().mesh;
    CHECK(geom::analyseTopology(original).components == 2);
    const double level = window.document().surfaces().front().level;

    panel->largestBox()->setChecked(true);
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning() && window.document().surfaces().front().post.largest; }));
    const auto& layer = window.document().surfaces().front();
    REQUIRE(layer.mesh);
    CHECK(geom::analyseTopology(*layer.mesh).components == 1);
    const auto cliMesh = dir / "largest.ply";
    std::ostringstream args;
    args.precision(17);
    args << "iso '" << path.string() << "' --level " << level << " --largest -o '" << cliMesh.string() << "'";
    CAPTURE(test::cliStdout(args.str()));
    auto cli = geom::readMesh(cliMesh);
    REQUIRE(cli);
    CHECK(layer.mesh->triangleCount() == cli->triangleCount());
    CHECK(layer.mesh->positions == cli->positions);  // the same pipeline: the same vertices, in order
    CHECK(layer.mesh->triangles == cli->triangles);

    const auto session = window.sessionState();
    REQUIRE(session.surfaces.size() == 1);
    CHECK(session.surfaces.front().post.largest);
    const auto sessionPath = dir / "largest.isolab.json";
    REQUIRE(app::writeSessionFile(session, QString::fromStdString(sessionPath.string())));
    const auto read = app::readSessionFile(QString::fromStdString(sessionPath.string()));
    REQUIRE(read);
    CHECK(read->surfaces.front().post == session.surfaces.front().post);

    window.undoStack()->undo();
    CHECK_FALSE(window.document().surfaces().front().post.largest);
    CHECK(window.document().surfaces().front().mesh->triangleCount() == original.triangleCount());
    CHECK_FALSE(panel->largestBox()->isChecked());
}
