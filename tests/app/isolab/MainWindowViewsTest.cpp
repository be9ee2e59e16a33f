// The slice views in the main window ([.gui], run by "SliceView: widget tests pass
// under Xvfb"): the wheel and clicks move the crosshair,
// window/level drags and presets, zoom, pan, layouts, measurements in mm and the shortcuts list; real
// windows and rendering, driven by synthetic mouse and key events.
#include <catch2/catch.hpp>

#include <QMouseEvent>
#include <QUndoStack>

#include <cmath>

#include "GuiTestSupport.h"
#include "TestSupport.h"
#include "docks/MeasurementPanel.h"
#include "views/SliceView.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using namespace test::gui;
using app::MainWindow;
using app::SliceView;

namespace {

int differingPixels(const QImage& a, const QImage& b) {
    if (a.size() != b.size()) return a.width() * a.height();
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) n += a.pixel(x, y) != b.pixel(x, y);
    return n;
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

TEST_CASE("MainWindow: Help lists the keyboard and mouse shortcuts", "[.gui]") {
    test::guiApplication();
    MainWindow window;
    const QString shortcuts = window.shortcutsText();
    CHECK(shortcuts.contains("Ctrl+Z"));
    CHECK(shortcuts.contains("F4"));  // CT lung preset
    CHECK(shortcuts.contains("Double click"));
    CHECK(shortcuts.contains("Measure distance"));
}
