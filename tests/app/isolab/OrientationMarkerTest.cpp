// The 3-D view's orientation marker ([.gui]): seen from each of the six patient directions, the
// cube face turned to the camera carries its letter (LPS: +x L, +y P, +z S), in its axis's colour,
// large enough to read and the right way round.
#include <catch2/catch.hpp>

#include <QImage>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <string>

#include "GuiTestSupport.h"
#include "views/OrientationMarker.h"
#include "views/SurfaceView.h"

using namespace isolab;

namespace {

struct Direction {
    const char* letter;
    int family;  ///< letterFamily of its letter
    app::Vec3d towardsCamera;  ///< LPS, from the focal point
    app::Vec3d viewUp;
};

/// The marker's part of a grab: its lower-left corner (OrientationMarker::update's viewport).
QImage markerRegion(const QImage& image) {
    const double side = std::max<double>(app::OrientationMarker::kMinimumPixels,
                                         app::OrientationMarker::kShare * std::min(image.width(), image.height()));
    const int w = static_cast<int>(std::min(0.5 * image.width(), side)), h = static_cast<int>(std::min(0.5 * image.height(), side));
    return image.copy(0, image.height() - h, w, h);
}

/// The letter colour family of a pixel: 0 the L/R letters (pale red), 1 A/P (pale green), 2 S/I
/// (pale blue), -1 anything else. Channel ratios survive the shading; the brightness threshold keeps
/// out the cube (0.25, 0.35, 0.55) and the axes (pure red, green, blue have no other channel).
int letterFamily(QRgb c) {
    const double r = qRed(c), g = qGreen(c), b = qBlue(c);
    const auto within = [](double v, double top, double lo, double hi) { return v >= lo * top && v <= hi * top; };
    if (r >= 190 && within(g, r, 0.3, 0.7) && within(b, r, 0.3, 0.7)) return 0;
    if (g >= 190 && within(r, g, 0.3, 0.7) && within(b, g, 0.3, 0.7)) return 1;
    if (b >= 190 && within(r, b, 0.35, 0.75) && within(g, b, 0.5, 0.9) && g > r) return 2;
    return -1;
}

struct Letter {
    std::array<int, 3> counts{};  ///< pixels of each family
    int minX = 1 << 20, minY = 1 << 20, maxX = -1, maxY = -1;  ///< the expected family's box
    std::array<int, 4> quadrants{};  ///< its pixels: upper left, upper right, lower left, lower right
    int width() const { return maxX - minX + 1; }
    int height() const { return maxY - minY + 1; }
    double share(int quadrant) const { return double(quadrants[static_cast<std::size_t>(quadrant)]) / std::max(1, counts[0] + counts[1] + counts[2]); }
};

Letter measure(const QImage& marker, int family) {
    Letter l;
    for (int y = 0; y < marker.height(); ++y)
        for (int x = 0; x < marker.width(); ++x) {
            const int f = letterFamily(marker.pixel(x, y));
            if (f < 0) continue;
            ++l.counts[static_cast<std::size_t>(f)];
            if (f != family) continue;
            l.minX = std::min(l.minX, x), l.maxX = std::max(l.maxX, x);
            l.minY = std::min(l.minY, y), l.maxY = std::max(l.maxY, y);
        }
    const double cx = 0.5 * (l.minX + l.maxX), cy = 0.5 * (l.minY + l.maxY);
    for (int y = l.minY; y <= l.maxY; ++y)
        for (int x = l.minX; x <= l.maxX; ++x)
            if (letterFamily(marker.pixel(x, y)) == family) ++l.quadrants[static_cast<std::size_t>((y > cy ? 2 : 0) + (x > cx ? 1 : 0))];
    return l;
}

}  // namespace

TEST_CASE("Orientation marker: every face of the cube shows its letter from its side", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w;
    app::SurfaceView& view = *w.window.surfaceView();
    const std::array<Direction, 6> directions{{{"A", 1, {0, -1, 0}, {0, 0, 1}},
                                               {"P", 1, {0, 1, 0}, {0, 0, 1}},
                                               {"L", 0, {1, 0, 0}, {0, 0, 1}},
                                               {"R", 0, {-1, 0, 0}, {0, 0, 1}},
                                               {"S", 2, {0, 0, 1}, {0, -1, 0}},   // from above, anterior up
                                               {"I", 2, {0, 0, -1}, {0, -1, 0}}}};  // from below, anterior up
    const char* shots = std::getenv("ISOLAB_MARKER_SHOTS");
    for (const Direction& d : directions) {
        CAPTURE(d.letter);
        app::CameraState camera = view.camera();
        camera.focalPoint = {0, 0, 0};
        camera.position = {500 * d.towardsCamera.x, 500 * d.towardsCamera.y, 500 * d.towardsCamera.z};
        camera.viewUp = d.viewUp;
        view.setCamera(camera);
        const QImage image = view.grabImage();
        const QImage marker = markerRegion(image);
        if (shots) {
            image.save(QString::fromStdString(std::string(shots) + "/view-" + d.letter + ".png"));
            marker.scaled(marker.size() * 3).save(QString::fromStdString(std::string(shots) + "/marker-" + d.letter + ".png"));
        }
        const Letter l = measure(marker, d.family);
        CAPTURE(l.counts, l.width(), l.height(), l.quadrants);
        // The facing letter, in its axis's colour, and nothing much of the others' (edge-on faces).
        for (int f = 0; f < 3; ++f)
            if (f != d.family) CHECK(l.counts[static_cast<std::size_t>(d.family)] > 4 * l.counts[static_cast<std::size_t>(f)]);
        // Large enough to read: the letter at least 16 pixels high on screen.
        CHECK(l.height() >= 16);
        // The right letter, upright and not mirrored, told apart from the opposite face's.
        const std::string letter = d.letter;
        if (letter == "A") CHECK(l.share(3) > 0.15);  // a leg at the lower right
        if (letter == "P") {
            CHECK(l.share(3) < 0.06);  // nothing at the lower right: the stem is on the left
            CHECK(l.share(0) + l.share(1) > 0.55);  // the bowl on top
        }
        if (letter == "L") {
            CHECK(l.share(1) < 0.06);  // nothing at the upper right
            CHECK(l.share(3) > 0.1);   // the foot runs to the right
        }
        if (letter == "R") CHECK(l.share(1) > 0.15);  // the bowl at the upper right
        if (letter == "I") CHECK(l.height() >= 3 * l.width());  // upright, not lying on its side
        if (letter == "S") CHECK(l.width() * 3 > l.height() * 2);
    }
}
