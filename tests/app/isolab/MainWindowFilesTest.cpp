// The files the main window writes ([.gui], run by "SliceView: widget tests pass
// under Xvfb"): exported meshes, view screenshots and a
// session that restores the state exactly.
#include <catch2/catch.hpp>

#include <QUndoStack>

#include "GuiTestSupport.h"
#include "TestSupport.h"
#include "core/Session.h"
#include "isolab/geom/MeshIO.h"
#include "views/SliceView.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using namespace test::gui;
using app::MainWindow;
using app::SliceView;

TEST_CASE("MainWindow: mesh export and view screenshots round trip", "[.gui]") {
    test::TempDir dir;
    Window w(writeSphere(dir));
    const auto& layer = w.window.document().surfaces().front();
    for (const char* ext : {"ply", "stl", "obj"}) {
        CAPTURE(ext);
        const auto out = dir / (std::string("mesh.") + ext);
        REQUIRE(w.window.exportSurface(layer.id, QString::fromStdString(out.string())));
        const auto mesh = geom::readMesh(out);
        REQUIRE(mesh);
        CHECK(mesh->triangleCount() == layer.mesh->triangleCount());
    }
    const auto report = app::meshReport(*layer.mesh);
    CHECK(report.topology.watertight());
    CHECK(report.volumeMm3 == Approx(4.0 / 3.0 * 3.14159265 * 15 * 15 * 15).epsilon(0.05));
    for (int view = 0; view < 4; ++view) {
        const auto png = dir / ("view" + std::to_string(view) + ".png");
        REQUIRE(w.window.saveViewScreenshot(view, QString::fromStdString(png.string())));
        const QImage image(QString::fromStdString(png.string()));
        REQUIRE_FALSE(image.isNull());
        CHECK(centreGrey(image) > 20);
    }
    CHECK_FALSE(w.window.exportSurface(layer.id, QString::fromStdString((dir / "no-such-dir" / "x.stl").string())));
}

TEST_CASE("MainWindow: a session round trip restores the state exactly", "[.gui]") {
    test::TempDir dir;
    const auto path = writeSphere(dir);
    const auto sessionPath = QString::fromStdString((dir / "s.isolab.json").string());
    app::SessionState saved;
    std::vector<std::size_t> triangles;
    {
        Window w(path);
        w.window.applyWindowLevelPreset({700, 300}, "test");
        w.window.document().setCrosshairMm({4, -3, 8.75});
        w.window.addSurface("Second", 600, {0.1, 0.8, 0.3}, 0.4);
        REQUIRE(test::waitUntil([&] { return !w.window.surfaceJobsRunning() && w.window.document().surfaces().size() == 2; }));
        w.window.setTool(app::SliceTool::Distance);
        SliceView* axial = w.window.sliceView(0);
        click(axial->renderWidget(), {60, 60});
        click(axial->renderWidget(), {160, 120});
        REQUIRE(w.window.document().measurements().size() == 1);
        w.window.setLayoutMode(app::ViewLayout::OneByThree, 3);
        w.window.setObliqueView(true);
        w.window.sliceView(2)->setObliqueAngles(12.5, -7.25);
        app::CameraState camera = w.window.surfaceView()->camera();
        camera.position = camera.position + geom::Vec3d{30, 0, 40};
        w.window.surfaceView()->setCamera(camera);
        REQUIRE(w.window.saveSession(sessionPath));
        saved = w.window.sessionState();
        for (const auto& l : w.window.document().surfaces()) triangles.push_back(l.mesh->triangleCount());
    }
    MainWindow restored;
    test::showWindow(restored);
    REQUIRE(restored.openSession(sessionPath));
    REQUIRE(test::waitUntil([&] { return restored.document().hasVolume() && !restored.loading(); }));
    REQUIRE(test::waitUntil([&] { return !restored.surfaceJobsRunning() && restored.document().surfaces().size() == 2; }));
    const auto again = restored.sessionState();
    CHECK(again.windowLevel == saved.windowLevel);
    CHECK(again.crosshairMm == saved.crosshairMm);
    CHECK(again.layout == app::ViewLayout::OneByThree);
    CHECK(again.focusView == 3);
    CHECK(again.oblique);
    CHECK(again.obliqueAnglesDegrees[0] == Approx(12.5));
    CHECK(again.obliqueAnglesDegrees[1] == Approx(-7.25));
    CHECK(geom::norm(again.camera.position - saved.camera.position) < 1e-9);
    CHECK(geom::norm(again.camera.focalPoint - saved.camera.focalPoint) < 1e-9);
    REQUIRE(again.surfaces.size() == saved.surfaces.size());
    for (std::size_t i = 0; i < saved.surfaces.size(); ++i) {
        CHECK(again.surfaces[i].level == saved.surfaces[i].level);
        CHECK(again.surfaces[i].colour == saved.surfaces[i].colour);
        CHECK(again.surfaces[i].opacity == saved.surfaces[i].opacity);
        CHECK(restored.document().surfaces()[i].mesh->triangleCount() == triangles[i]);
    }
    REQUIRE(again.measurements.size() == 1);
    CHECK(again.measurements[0].pointsMm == saved.measurements[0].pointsMm);
    CHECK(restored.sliceView(0)->windowLevel() == saved.windowLevel);
    CHECK(restored.undoStack()->count() == 0);
}
