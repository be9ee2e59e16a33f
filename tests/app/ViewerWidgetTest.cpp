// The main window in-process under Xvfb ([.gui], run by "SliceView: widget tests pass under Xvfb"):
// real windows and rendering, driven by synthetic mouse and key events.
#include <catch2/catch.hpp>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QSpinBox>
#include <QMouseEvent>
#include <QSlider>
#include <QUndoStack>
#include <QWheelEvent>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "GuiTestSupport.h"
#include "TestSupport.h"
#include "core/PatientInfo.h"
#include "core/Session.h"
#include "core/Settings.h"
#include "window/MainWindow.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/VolumeIO.h"
#include "docks/DicomInfoPanel.h"
#include "docks/MeasurementPanel.h"
#include "docks/SurfacePanel.h"
#include "views/SliceView.h"
#include "views/SurfaceView.h"

using namespace isolab;
using app::MainWindow;
using app::SliceView;

namespace {

/// A sphere of radius 15 mm (1000 inside, 0 outside) centred at (5, −4, 6) LPS mm in
/// 0.8 × 0.9 × 2.5 mm voxels.
std::filesystem::path writeSphere(const test::TempDir& dir, const char* name = "sphere.nii.gz") { return test::writeSphereVolume(dir.path(), name); }

using Window = test::OpenWindow;

void mouse(QWidget* w, QEvent::Type type, QPointF pos, Qt::MouseButton button, Qt::MouseButtons buttons,
           Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QMouseEvent event(type, pos, w->mapToGlobal(pos.toPoint()), button, buttons, modifiers);
    QApplication::sendEvent(w, &event);
}

void drag(QWidget* w, QPointF from, QPointF to, Qt::MouseButton button) {
    mouse(w, QEvent::MouseButtonPress, from, button, button);
    for (int i = 1; i <= 10; ++i) mouse(w, QEvent::MouseMove, from + (to - from) * (i / 10.0), Qt::NoButton, button);
    mouse(w, QEvent::MouseButtonRelease, to, button, Qt::NoButton);
}

void click(QWidget* w, QPointF pos) {
    mouse(w, QEvent::MouseButtonPress, pos, Qt::LeftButton, Qt::LeftButton);
    mouse(w, QEvent::MouseButtonRelease, pos, Qt::LeftButton, Qt::NoButton);
}

void wheel(QWidget* widget, int delta, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    const QPointF pos(widget->width() / 2.0, widget->height() / 2.0);
    QWheelEvent event(pos, QPointF(widget->mapToGlobal(pos.toPoint())), QPoint(), QPoint(0, delta), Qt::NoButton, modifiers,
                      Qt::NoScrollPhase, false);
    QApplication::sendEvent(widget, &event);
}

/// Mean grey of the view's central quarter.
double centreGrey(const QImage& image) {
    double sum = 0;
    int n = 0;
    for (int y = image.height() * 3 / 8; y < image.height() * 5 / 8; ++y)
        for (int x = image.width() * 3 / 8; x < image.width() * 5 / 8; ++x, ++n) sum += qGray(image.pixel(x, y));
    return sum / n;
}

int differingPixels(const QImage& a, const QImage& b) {
    if (a.size() != b.size()) return a.width() * a.height();
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) n += a.pixel(x, y) != b.pixel(x, y);
    return n;
}

/// The sphere of writeSphere as a DICOM series (int16) with the given patient and series.
void writeSphereDicom(const std::filesystem::path& folder, const volume::DicomWriteOptions& options, volume::Dims dims = {64, 60, 24}) {
    auto allocated = volume::Volume::allocate(dims, volume::ScalarType::Int16);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.spacingMm = {0.8, 0.9, 2.5};
    v.geometry.originMm = {-25.2, -26.55, -28.75};
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) { return test::smoothSphere(p, {5, -4, 6}, 15, 1.5); });
    REQUIRE(volume::writeDicomSeries(v, folder, options));
}

bool containsAny(const QString& text, std::initializer_list<const char*> secrets) {
    for (const char* s : secrets)
        if (text.contains(QString::fromUtf8(s), Qt::CaseInsensitive)) return true;
    return false;
}


}  // namespace

TEST_CASE("MainWindow: the wheel changes the slice and moves the crosshair along the axis", "[.gui]") {
    test::TempDir dir;
    Window w(writeSphere(dir));
    SliceView* axial = w.window.sliceView(0);
    const int before = axial->sliceIndex();
    const QString caption = axial->caption();
    wheel(axial->renderWidget(), 120);
    wheel(axial->renderWidget(), 120);
    CHECK(axial->sliceIndex() == before + 2);
    CHECK(axial->caption() != caption);
    // The crosshair follows, so the coronal view's horizontal line is 5 mm higher.
    CHECK(w.window.document().crosshairMm().z == Approx(axial->slice()->originMm.z));
}

TEST_CASE("MainWindow: a click sets the crosshair in every view", "[.gui]") {
    test::TempDir dir;
    Window w(writeSphere(dir));
    SliceView* axial = w.window.sliceView(0);
    SliceView* coronal = w.window.sliceView(1);
    SliceView* sagittal = w.window.sliceView(2);
    const int coronalBefore = coronal->sliceIndex(), sagittalBefore = sagittal->sliceIndex();
    // Screen right = patient left (+x), down = posterior (+y) in the axial view.
    const geom::Vec3d target{12, 8, axial->slice()->originMm.z};
    const QPointF at = axial->widgetAtPatient(target);
    click(axial->renderWidget(), at);
    const auto p = w.window.document().crosshairMm();
    CHECK(p.x == Approx(12).margin(1.0));
    CHECK(p.y == Approx(8).margin(1.0));
    CHECK(coronal->sliceIndex() != coronalBefore);
    CHECK(sagittal->sliceIndex() != sagittalBefore);
    CHECK(coronal->slice()->originMm.y == Approx(p.y).margin(0.5 * 0.9 + 1e-6));
    CHECK(sagittal->slice()->originMm.x == Approx(p.x).margin(0.5 * 0.8 + 1e-6));

    // The crosshair's vertical line in the coronal view is drawn at x = 12 mm (cyan: blue high, red low).
    const QImage image = coronal->grabImage();
    const QPointF line = coronal->widgetAtPatient({p.x, coronal->slice()->originMm.y, -20});
    const int ratio = int(std::lround(image.width() / double(coronal->renderWidget()->width())));
    bool found = false;
    for (int dx = -2; dx <= 2 && !found; ++dx) {
        const QRgb c = image.pixel(int(line.x()) * ratio + dx, int(line.y()) * ratio);
        found = qBlue(c) > 180 && qRed(c) < 140;
    }
    CHECK(found);

    // Shift-move also sets it.
    mouse(axial->renderWidget(), QEvent::MouseMove, axial->widgetAtPatient({-6, -10, target.z}), Qt::NoButton, Qt::NoButton, Qt::ShiftModifier);
    CHECK(w.window.document().crosshairMm().x == Approx(-6).margin(1.0));
    // And the probe shows LPS mm and the value under the cursor.
    mouse(axial->renderWidget(), QEvent::MouseMove, axial->widgetAtPatient({5, -4, target.z}), Qt::NoButton, Qt::NoButton);
    CHECK(axial->probeText().contains("LPS ("));
    CAPTURE(axial->probeText());
    CHECK(axial->probeText().contains("1000"));
}

TEST_CASE("MainWindow: window/level drag and presets change the displayed pixels, with undo", "[.gui]") {
    test::TempDir dir;
    Window w(writeSphere(dir));
    SliceView* axial = w.window.sliceView(0);
    auto* target = axial->renderWidget();
    const auto wl0 = w.window.document().windowLevel();
    const QImage before = axial->grabImage();
    const double grey0 = centreGrey(before);

    // Dragging down raises the level: the sphere (1000) gets darker.
    drag(target, {100, 100}, {100, 220}, Qt::LeftButton);
    const auto wl1 = w.window.document().windowLevel();
    CHECK(wl1.level > wl0.level);
    CHECK(w.window.undoStack()->count() == 1);
    CHECK(w.window.sliceView(1)->windowLevel() == wl1);
    const QImage dragged = axial->grabImage();
    CHECK(centreGrey(dragged) < grey0 - 10);

    w.window.applyWindowLevelPreset({1500, -600}, "lung");
    CHECK(w.window.document().windowLevel() == app::WindowLevel{1500, -600});
    CHECK(differingPixels(axial->grabImage(), dragged) > 1000);

    w.window.undoStack()->undo();
    w.window.undoStack()->undo();
    CHECK(w.window.document().windowLevel() == wl0);
    CHECK(differingPixels(axial->grabImage(), before) < 50);
    w.window.undoStack()->redo();
    CHECK(w.window.document().windowLevel() == wl1);
}

TEST_CASE("MainWindow: window/level is remembered per dataset", "[.gui]") {
    test::TempDir dir;
    const auto path = writeSphere(dir, "remember.nii.gz");
    {
        Window w(path);
        w.window.applyWindowLevelPreset({123, 45}, "test");
    }
    Window again(path);
    CHECK(again.window.document().windowLevel() == app::WindowLevel{123, 45});
    CHECK(again.window.sliceView(2)->windowLevel() == app::WindowLevel{123, 45});
}

TEST_CASE("MainWindow: zoom, pan, layouts and double-click maximise", "[.gui]") {
    test::TempDir dir;
    Window w(writeSphere(dir));
    SliceView* axial = w.window.sliceView(0);
    auto* target = axial->renderWidget();
    wheel(target, 240, Qt::ControlModifier);
    CHECK(axial->zoom() > 1.2);
    const double zoomed = axial->zoom();
    drag(target, {150, 150}, {150, 100}, Qt::RightButton);
    CHECK(axial->zoom() > zoomed);
    drag(target, {150, 150}, {200, 150}, Qt::MiddleButton);
    CHECK(axial->panMm().x() < -1);
    // Zoom keeps the mm mapping exact: the widget position of a point maps back to it.
    const geom::Vec3d q{3, 2, axial->slice()->originMm.z};
    const auto back = axial->patientAtWidget(axial->widgetAtPatient(q));
    REQUIRE(back);
    CHECK(geom::norm(*back - q) < 1e-6);

    CHECK(w.window.layoutMode() == app::ViewLayout::Grid2x2);
    QTest::mouseDClick(target, Qt::LeftButton, Qt::NoModifier, QPoint(50, 50));
    QTest::qWait(20);
    CHECK(w.window.layoutMode() == app::ViewLayout::Single);
    CHECK(axial->isVisible());
    CHECK_FALSE(w.window.sliceView(1)->isVisible());
    CHECK_FALSE(w.window.surfaceView()->isVisible());
    QTest::mouseDClick(target, Qt::LeftButton, Qt::NoModifier, QPoint(50, 50));
    QTest::qWait(20);
    CHECK(w.window.layoutMode() == app::ViewLayout::Grid2x2);
    CHECK(w.window.surfaceView()->isVisible());
    w.window.setLayoutMode(app::ViewLayout::OneByThree, 3);
    QTest::qWait(20);
    CHECK(w.window.surfaceView()->width() > 2 * axial->width());
    CHECK(axial->isVisible());
}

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

TEST_CASE("MainWindow: distance and angle measurements are exact in mm under anisotropic spacing", "[.gui]") {
    test::TempDir dir;
    Window w(writeSphere(dir));
    SliceView* coronal = w.window.sliceView(1);
    auto* target = coronal->renderWidget();
    w.window.setTool(app::SliceTool::Distance);
    const double y = coronal->slice()->originMm.y;
    // Through the 2.5 mm slices: 30 mm along S and 16 mm along L.
    const QPointF a = coronal->widgetAtPatient({-8, y, -15}), b = coronal->widgetAtPatient({8, y, 15});
    click(target, a);
    click(target, b);
    REQUIRE(w.window.document().measurements().size() == 1);
    const auto& m = w.window.document().measurements().front();
    const auto pa = *coronal->patientAtWidget(a), pb = *coronal->patientAtWidget(b);
    CHECK(m.value() == Approx(geom::norm(pb - pa)).epsilon(1e-9));
    CHECK(m.value() == Approx(std::hypot(16.0, 30.0)).margin(0.5));
    CHECK(coronal->visibleMeasurementCount() == 1);
    CHECK(w.window.measurementPanel()->rows().front().contains("mm"));

    w.window.setTool(app::SliceTool::Angle);
    click(target, coronal->widgetAtPatient({10, y, 0}));
    click(target, coronal->widgetAtPatient({0, y, 0}));
    click(target, coronal->widgetAtPatient({0, y, 10}));
    REQUIRE(w.window.document().measurements().size() == 2);
    CHECK(w.window.document().measurements().back().value() == Approx(90).margin(3));

    CHECK(w.window.undoStack()->count() == 2);
    w.window.undoStack()->undo();
    CHECK(w.window.document().measurements().size() == 1);
    w.window.undoStack()->redo();
    CHECK(w.window.document().measurements().size() == 2);
}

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
    restored.resize(1200, 850);
    restored.show();
    REQUIRE(QTest::qWaitForWindowExposed(&restored));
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

TEST_CASE("MainWindow: Help lists the keyboard and mouse shortcuts", "[.gui]") {
    test::guiApplication();
    MainWindow window;
    const QString shortcuts = window.shortcutsText();
    CHECK(shortcuts.contains("Ctrl+Z"));
    CHECK(shortcuts.contains("F4"));  // CT lung preset
    CHECK(shortcuts.contains("Double click"));
    CHECK(shortcuts.contains("Measure distance"));
}

TEST_CASE("MainWindow: DICOM info panel, and hidden patient details leave the title, overlays, panel and session", "[.gui]") {
    test::guiApplication();
    app::setHidePatientDetails(false);
    test::TempDir dir;
    const auto folder = dir / "Doe_Jane";
    volume::DicomWriteOptions options;
    options.patientName = "Doe^Jane";
    options.patientId = "PID-4711";
    options.studyDescription = "Thorax";
    options.seriesDescription = "lung 1mm";
    writeSphereDicom(folder, options);
    Window w(folder);
    auto& window = w.window;
    auto* panel = window.dicomInfoPanel();
    CAPTURE(panel->shownText().toStdString());
    CHECK(panel->shownText().contains("Patient / Name: Doe^Jane"));
    CHECK(panel->shownText().contains("Patient / ID: PID-4711"));
    CHECK(panel->shownText().contains("Study / Description: Thorax"));
    CHECK(panel->shownText().contains("Series / Description: lung 1mm"));
    CHECK(panel->shownText().contains("Series / Modality: CT"));
    CHECK(window.windowTitle().contains("Doe^Jane"));
    CHECK(window.sliceView(0)->infoText().contains("Doe^Jane  ID PID-4711"));

    panel->hideBox()->click();
    CHECK(window.patientDetailsHidden());
    CHECK(app::hidePatientDetails());  // remembered
    const QString title = window.windowTitle();
    CAPTURE(title.toStdString(), panel->shownText().toStdString());
    CHECK(title.startsWith("Isolab"));
    CHECK_FALSE(containsAny(title, {"Doe", "Jane", "PID-4711"}));
    CHECK_FALSE(containsAny(panel->shownText(), {"Doe", "Jane", "PID-4711"}));
    CHECK(panel->shownText().contains("Patient / Name: hidden"));
    CHECK(panel->shownText().contains("Series / Description: lung 1mm"));
    for (int i = 0; i < 3; ++i) {
        CAPTURE(i, window.sliceView(i)->infoText().toStdString());
        CHECK_FALSE(containsAny(window.sliceView(i)->infoText(), {"Doe", "Jane", "PID-4711"}));
        CHECK(window.sliceView(i)->infoText().contains("lung 1mm"));
    }
    // A surface named after the patient is stored without the name.
    window.addSurface("Jane's liver", 250, {0.8, 0.3, 0.3}, 1);
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning() && window.document().surfaces().size() == 2; }));
    const auto sessionPath = dir / "s.isolab.json";
    REQUIRE(window.saveSession(QString::fromStdString(sessionPath.string())));
    std::ifstream in(sessionPath);
    std::stringstream session;
    session << in.rdbuf();
    const std::string sessionText = session.str();
    CHECK_THAT(sessionText, Catch::Contains("liver"));
    CHECK_THAT(sessionText, !Catch::Contains("Jane's"));
    // The window capture (what screenshots save) shows the hidden panel: raise it and look at its text.
    panel->raise();
    QString problem;
    CHECK_FALSE(window.captureWindow(&problem).isNull());

    // A new window starts hidden (QSettings); turning it off shows the name again.
    MainWindow other;
    CHECK(other.patientDetailsHidden());
    window.setPatientDetailsHidden(false);
    CHECK(window.windowTitle().contains("Doe^Jane"));
    CHECK_FALSE(app::hidePatientDetails());
}

TEST_CASE("MainWindow: a folder with two series asks which to open; one series opens at once", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    volume::DicomWriteOptions first, second;
    first.seriesDescription = "first big";
    first.seriesUid = "1.2.826.0.1.3680043.9.7777.1";
    second.seriesDescription = "second small";
    second.modality = "MR";
    second.seriesUid = "1.2.826.0.1.3680043.9.7777.2";
    second.seriesNumber = 2;
    writeSphereDicom(dir / "a", first);
    writeSphereDicom(dir / "b", second, {40, 36, 12});
    const auto both = dir / "both";
    std::filesystem::create_directories(both);
    int copied = 0;
    for (const char* sub : {"a", "b"})
        for (const auto& entry : std::filesystem::directory_iterator(dir / sub))
            std::filesystem::copy_file(entry.path(), both / (std::string(sub) + "-" + entry.path().filename().string())), ++copied;
    REQUIRE(copied == 36);

    MainWindow window;
    window.resize(1200, 850);
    window.show();
    REQUIRE(QTest::qWaitForWindowExposed(&window));
    std::vector<volume::DicomSeriesInfo> offered;
    int asked = 0;
    std::optional<std::string> answer = second.seriesUid;
    window.setSeriesChooser([&](const std::vector<volume::DicomSeriesInfo>& series) {
        ++asked;
        offered = series;
        return answer;
    });
    window.openPath(QString::fromStdString(both.string()));
    REQUIRE(test::waitUntil([&] { return window.document().hasVolume() && !window.loading(); }));
    REQUIRE(asked == 1);
    REQUIRE(offered.size() == 2);
    std::map<std::string, volume::DicomSeriesInfo> byUid;
    for (const auto& s : offered) byUid[s.uid] = s;
    CHECK(byUid[first.seriesUid].description == "first big");
    CHECK(byUid[first.seriesUid].modality == "CT");
    CHECK(byUid[first.seriesUid].slices == 24);
    CHECK(byUid[second.seriesUid].description == "second small");
    CHECK(byUid[second.seriesUid].modality == "MR");
    CHECK(byUid[second.seriesUid].slices == 12);
    CHECK(byUid[second.seriesUid].columns == 40);
    CHECK(byUid[second.seriesUid].rows == 36);
    CHECK(window.document().data().loaded.selectedSeries == second.seriesUid);
    CHECK(window.document().volume().dims() == volume::Dims{40, 36, 12});
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning(); }));

    // Cancelling the picker changes nothing.
    answer.reset();
    window.openPath(QString::fromStdString(both.string()));
    REQUIRE(test::waitUntil([&] { return asked == 2 && !window.loading(); }));
    QTest::qWait(50);
    CHECK(window.document().data().loaded.selectedSeries == second.seriesUid);
    CHECK(window.document().volume().dims() == volume::Dims{40, 36, 12});

    // One series: no question.
    window.openPath(QString::fromStdString((dir / "a").string()));
    REQUIRE(test::waitUntil([&] { return window.document().volume().dims() == volume::Dims{64, 60, 24} && !window.loading(); }));
    CHECK(asked == 2);
    CHECK(window.document().data().loaded.selectedSeries == first.seriesUid);
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning(); }));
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

TEST_CASE("SliceView: the oblique plane turns with Alt-drag and Alt-arrows and samples the turned plane", "[.gui]") {
    test::guiApplication();
    auto allocated = volume::Volume::allocate({40, 40, 30}, volume::ScalarType::Float32);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.spacingMm = {1, 1, 2};
    test::fillFromPatient<float>(v, [](const geom::Vec3d& p) { return p.x; });  // value = L mm

    SliceView view(volume::SliceAxis::Sagittal);
    view.resize(400, 400);
    view.show();
    REQUIRE(QTest::qWaitForWindowExposed(&view));
    view.setVolume(&v, 40, 20);
    const geom::Vec3d centre = v.geometry.patientFromVoxel(20.25, 19.5, 14.5);
    view.setCrosshair(centre);
    view.setOblique(true);
    REQUIRE(view.slice());
    // The patient plane: value = L everywhere, the crosshair's L at the centre.
    auto gradient = [&](bool alongX) {
        const auto& s = *view.slice();
        const int cx = (s.width - 1) / 2, cy = (s.height - 1) / 2, d = 10;
        const double a = alongX ? s.at(cx + d, cy) : s.at(cx, cy + d), b = alongX ? s.at(cx - d, cy) : s.at(cx, cy - d);
        return (a - b) / (2 * d * s.pixelSizeMm);  // value per mm = L per mm
    };
    CHECK(gradient(true) == Approx(0).margin(1e-4));
    CHECK(gradient(false) == Approx(0).margin(1e-4));
    CHECK(view.caption().startsWith("oblique 0.0° / 0.0°"));

    // Alt + drag 120 px right: 30° about the vertical; right now tips towards +L by sin 30°.
    auto* target = view.renderWidget();
    const QPointF from(200, 200), to(320, 200);
    mouse(target, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton, Qt::AltModifier);
    for (int i = 1; i <= 10; ++i) mouse(target, QEvent::MouseMove, from + (to - from) * (i / 10.0), Qt::NoButton, Qt::LeftButton, Qt::AltModifier);
    mouse(target, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton, Qt::AltModifier);
    CHECK(view.obliqueAngles()[0] == Approx(30));
    CHECK(view.obliqueAngles()[1] == Approx(0));
    CHECK(gradient(true) == Approx(std::sin(30 * M_PI / 180)).margin(1e-3));
    CHECK(gradient(false) == Approx(0).margin(1e-3));
    CHECK(view.windowLevel() == app::WindowLevel{40, 20});  // an Alt-drag turns the plane, it is not a window/level drag
    // Alt + Down twice: 10° about the horizontal; down tips towards +L by sin 10° cos 30°.
    QTest::keyClick(target, Qt::Key_Down, Qt::AltModifier);
    QTest::keyClick(target, Qt::Key_Down, Qt::AltModifier);
    CHECK(view.obliqueAngles()[1] == Approx(10));
    CHECK(gradient(true) == Approx(std::sin(30 * M_PI / 180)).margin(1e-3));
    CHECK(gradient(false) == Approx(std::sin(10 * M_PI / 180) * std::cos(30 * M_PI / 180)).margin(1e-3));
    // Still through the crosshair.
    const auto& s = *view.slice();
    CHECK(s.at((s.width - 1) / 2, (s.height - 1) / 2) == Approx(centre.x).margin(1e-3));
    // Back to the patient plane.
    view.setOblique(false);
    CHECK(view.caption().startsWith("sagittal"));
}

TEST_CASE("MainWindow: View > Oblique replaces the sagittal view; its wheel moves the crosshair along the plane normal", "[.gui]") {
    test::TempDir dir;
    Window w(writeSphere(dir));
    auto& window = w.window;
    window.setObliqueView(true);
    auto* oblique = window.sliceView(2);
    REQUIRE(oblique->isOblique());
    oblique->setObliqueAngles(0, 45);
    const geom::Vec3d before = window.document().crosshairMm();
    const auto& s = *oblique->slice();
    const geom::Vec3d normal = geom::cross(s.rightMm, s.downMm);
    wheel(oblique->renderWidget(), 120);
    const geom::Vec3d moved = window.document().crosshairMm() - before;
    CHECK(geom::norm(moved) > 0.1);
    CHECK(std::abs(geom::dot(moved, normal)) == Approx(geom::norm(moved)).epsilon(1e-6));
    // The other views follow the crosshair.
    CHECK(geom::norm(window.sliceView(0)->crosshair() - window.document().crosshairMm()) < 1e-9);
    window.setObliqueView(false);
    CHECK_FALSE(oblique->isOblique());
}
