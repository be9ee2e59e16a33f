// A colour DICOM image (a secondary capture in RGB) opens as a 2-D image in colour: the slice view
// shows its quadrants red, green, blue and white, and the probe reports the colour of the voxel.
#include <catch2/catch.hpp>

#include <QMouseEvent>
#include <QTest>

#include <string>

#include "DicomTestFiles.h"
#include "GuiTestSupport.h"
#include "TestSupport.h"
#include "window/MainWindow.h"
#include "views/SliceView.h"

using namespace isolab;

TEST_CASE("MainWindow: a colour DICOM image is shown in colour and probed as RGB", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    constexpr int n = 64;
    // Quadrants: top left red, top right green, bottom left blue, bottom right white.
    std::string pixels;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const bool right = i >= n / 2, bottom = j >= n / 2;
            const char r = (!right && !bottom) || (right && bottom) ? '\xff' : '\0';
            const char g = (right && !bottom) || (right && bottom) ? '\xff' : '\0';
            const char b = (!right && bottom) || (right && bottom) ? '\xff' : '\0';
            pixels += {r, g, b};
        }
    test::writeBytes(dir / "pixels.raw", pixels);
    std::filesystem::create_directories(dir / "photo");
    test::dump2dcm(dir / "photo", "photo.dcm",
                   "(0008,0016) UI =SecondaryCaptureImageStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.70.1]\n"
                   "(0020,000e) UI [1.2.826.0.1.3680043.9.7.71]\n(0028,0002) US 3\n(0028,0004) CS [RGB]\n(0028,0006) US 0\n"
                   "(0028,0010) US 64\n(0028,0011) US 64\n(0028,0100) US 8\n(0028,0101) US 8\n(0028,0102) US 7\n(0028,0103) US 0\n",
                   dir / "pixels.raw", "OB");

    app::MainWindow window;
    test::showWindow(window);
    test::openVolume(window, dir / "photo");
    REQUIRE(window.document().volume().isColour());
    auto* axial = window.sliceView(0);
    QTest::qWait(50);
    REQUIRE(axial->slice());
    REQUIRE(axial->slice()->rgb.size() == 3u * n * n);

    // Count the quadrant colours on the screen.
    const QImage image = axial->grabImage();
    int red = 0, green = 0, blue = 0, white = 0;
    for (int y = 0; y < image.height(); y += 2)
        for (int x = 0; x < image.width(); x += 2) {
            const QColor c = image.pixelColor(x, y);
            const bool hr = c.red() > 200, hg = c.green() > 200, hb = c.blue() > 200;
            const bool lr = c.red() < 50, lg = c.green() < 50, lb = c.blue() < 50;
            red += hr && lg && lb;
            green += lr && hg && lb;
            blue += lr && lg && hb;
            white += hr && hg && hb;
        }
    CAPTURE(red, green, blue, white);
    CHECK(red > 500);
    CHECK(green > 500);
    CHECK(blue > 500);
    CHECK(white > 500);
    // The same area each (within the overlays' share).
    CHECK(std::abs(red - blue) < red / 5);
    CHECK(std::abs(green - white) < green / 5);

    // The screen's top left is the image's top left (radiological: screen right = +i for a 2-D image).
    const auto& s = *axial->slice();
    const auto topLeft = s.patientAt(n / 4, n / 4);
    const QPointF at = axial->widgetAtPatient(topLeft);
    QMouseEvent move(QEvent::MouseMove, at, axial->renderWidget()->mapToGlobal(at.toPoint()), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(axial->renderWidget(), &move);
    CAPTURE(axial->probeText());
    CHECK(axial->probeText().contains(QStringLiteral("RGB 255 0 0")));
}
