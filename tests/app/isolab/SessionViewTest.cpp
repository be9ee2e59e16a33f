// A session opens as it was saved: its data found beside the session file (a relative dataPath),
// and its saved 3-D camera showing the surface (the camera is set before the surface is extracted,
// so the view must not keep the clipping range of an empty scene).
#include <catch2/catch.hpp>

#include <QColor>
#include <QImage>

#include "GuiTestSupport.h"
#include "window/MainWindow.h"
#include "views/SurfaceView.h"

using namespace isolab;

TEST_CASE("MainWindow: the golden session opens from anywhere and its saved camera shows the surface", "[.gui]") {
    test::guiApplication();
    app::MainWindow window;
    test::showWindow(window);
    const auto session = std::filesystem::path(ISOLAB_TEST_DATA_DIR) / "session-sphere.isolab.json";
    REQUIRE(window.openSession(QString::fromStdString(session.string())));
    REQUIRE(test::waitUntil([&] { return window.document().hasVolume() && !window.loading(); }));
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning() && !window.document().surfaces().empty() && window.document().surfaces().front().mesh; }));
    CHECK(window.document().data().path == std::filesystem::path(ISOLAB_TEST_DATA_DIR) / "sphere-48.nii.gz");
    QTest::qWait(50);
    const QImage shot = window.surfaceView()->grabImage();
    REQUIRE(!shot.isNull());
    // The surface is red (0.9, 0.3, 0.2) and fills the middle of the view; the background is grey-blue.
    const QColor centre = shot.pixelColor(shot.width() / 2, shot.height() / 2);
    CAPTURE(centre.red(), centre.green(), centre.blue());
    CHECK(centre.red() > centre.green() + 40);
    CHECK(centre.red() > centre.blue() + 40);
}
