// The oblique slice view ([.gui], run by "SliceView: widget tests pass
// under Xvfb"): a SliceView turned by Alt-drag and Alt-arrows, and
// View > Oblique in the main window.
#include <catch2/catch.hpp>

#include <QMouseEvent>

#include <cmath>

#include "GuiTestSupport.h"
#include "TestSupport.h"
#include "views/SliceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using namespace test::gui;
using app::SliceView;

TEST_CASE("SliceView: the oblique plane turns with Alt-drag and Alt-arrows and samples the turned plane", "[.gui]") {
    test::guiApplication();
    auto allocated = volume::Volume::allocate({40, 40, 30}, volume::ScalarType::Float32);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.spacingMm = {1, 1, 2};
    test::fillFromPatient<float>(v, [](const geom::Vec3d& p) { return p.x; });  // value = L mm

    SliceView view(volume::SliceAxis::Sagittal);
    test::showWindow(view, 400, 400);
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

TEST_CASE("MainWindow: View > Oblique replaces the sagittal view, its wheel moves the crosshair along the plane normal", "[.gui]") {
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
