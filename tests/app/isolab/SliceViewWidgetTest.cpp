// SliceView as a widget: the wheel and the keys step one voxel along the axis. The [.gui] cases
// need a display; the visible case runs them in a second test_app process under xvfb-run.
#include <catch2/catch.hpp>

#include <QApplication>
#include <QSurfaceFormat>
#include <QTest>
#include <QWheelEvent>

#include <QVTKOpenGLNativeWidget.h>

#include <string>

#include "GuiSuiteRun.h"
#include "GuiTestSupport.h"
#include "TestSupport.h"
#include "views/SliceView.h"

using namespace isolab;

namespace {

using test::guiApplication;

void wheel(QWidget* widget, int delta) {
    const QPointF pos(widget->width() / 2.0, widget->height() / 2.0);
    QWheelEvent event(pos, QPointF(widget->mapToGlobal(pos.toPoint())), QPoint(), QPoint(0, delta), Qt::NoButton, Qt::NoModifier,
                      Qt::NoScrollPhase, false);
    QApplication::sendEvent(widget, &event);
}

}  // namespace

TEST_CASE("SliceView: wheel and keys step one voxel along the axis", "[.gui]") {
    guiApplication();
    auto allocated = volume::Volume::allocate({32, 24, 10}, volume::ScalarType::Int16);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.spacingMm = {0.5, 0.5, 3};
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) { return p.x + 10 * p.z; });

    app::SliceView view(volume::SliceAxis::Axial);
    test::showWindow(view, 300, 300);
    view.setVolume(&v, 100, 50);
    CHECK(view.sliceCount() == 10);
    CHECK(view.sliceIndex() == 5);
    CHECK(view.caption() == "axial 6/10  z = 15.0 mm");

    auto* target = view.renderWidget();
    wheel(target, 120);
    CHECK(view.sliceIndex() == 6);
    wheel(target, -120);
    wheel(target, -120);
    CHECK(view.sliceIndex() == 4);
    QTest::keyClick(target, Qt::Key_PageUp);
    CHECK(view.sliceIndex() == 5);
    QTest::keyClick(target, Qt::Key_Down);
    QTest::keyClick(target, Qt::Key_PageDown);
    CHECK(view.sliceIndex() == 3);
    CHECK(view.caption() == "axial 4/10  z = 9.0 mm");
    for (int i = 0; i < 20; ++i) QTest::keyClick(target, Qt::Key_Up);
    CHECK(view.sliceIndex() == 9);  // clamped to the last slice

    const QImage pixels = view.grabImage();
    CHECK(pixels.width() == target->width());
    CHECK_FALSE(pixels.isNull());
}

TEST_CASE("SliceView: widget tests pass under Xvfb", "[app][xvfb]") {
    if (std::string(ISOLAB_XVFB_RUN).empty()) {
        WARN("xvfb-run not installed: skipped");
        return;
    }
    test::TempDir dir;
    const test::GuiSuiteResult first = test::runGuiCases(ISOLAB_XVFB_RUN, ISOLAB_TEST_APP, "[.gui]", dir.path().string());
    if (first.passed()) {
        CHECK(first.casesRun > 0);
        return;
    }
    // A case that failed once runs again, alone, once (window-system timing under a loaded CI
    // machine); it must pass then, and the first failure stays in the log. A run that ended
    // early (a crash) runs whole again.
    std::string spec = "[.gui]";
    if (first.complete && !first.failures.empty()) {
        spec.clear();
        for (const auto& f : first.failures) {
            if (!spec.empty()) spec += ',';
            spec += test::exactCaseSpec(f.name);
        }
    }
    const test::GuiSuiteResult again = test::runGuiCases(ISOLAB_XVFB_RUN, ISOLAB_TEST_APP, spec, dir.path().string());
    const std::string firstFailures = test::describe(first.failures), againFailures = test::describe(again.failures);
    const std::string firstTail = first.logTail, againTail = again.logTail;
    CAPTURE(firstFailures, againFailures, againTail, firstTail);
    CHECK(again.passed());
    if (again.passed()) WARN("failed once, passed when run again:\n" << firstFailures);
}
