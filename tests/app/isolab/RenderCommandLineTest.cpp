// isolab --render: the command line's ray-traced picture of the isosurface, written without a
// display (the render dock's renderer, loaded from the build's plugin folder), and its options.
#include <catch2/catch.hpp>

#include <QImage>

#include <algorithm>
#include <cmath>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "core/CommandLine.h"

using namespace isolab;

TEST_CASE("parseCommandLine: --render OUT.png needs data and excludes --screenshot", "[app][render]") {
    auto ok = app::parseCommandLine({"scan.nii", "--render", "out.png"});
    REQUIRE(ok);
    CHECK(ok->render == std::optional<std::string>("out.png"));
    CHECK_FALSE(ok->screenshot);
    auto session = app::parseCommandLine({"--session", "s.isolab.json", "--render=out.png"});
    REQUIRE(session);
    CHECK(session->render == std::optional<std::string>("out.png"));
    auto noValue = app::parseCommandLine({"scan.nii", "--render"});
    REQUIRE_FALSE(noValue);
    CHECK_THAT(noValue.errorText(), Catch::Contains("--render needs an output file"));
    auto noData = app::parseCommandLine({"--render", "out.png"});
    REQUIRE_FALSE(noData);
    CHECK_THAT(noData.errorText(), Catch::Contains("PATH"));
    CHECK_FALSE(app::parseCommandLine({"scan.nii", "--render", "a.png", "--screenshot", "b.png"}));
    CHECK_THAT(app::usageText(), Catch::Contains("--render OUT.png"));
}

TEST_CASE("isolab --render: ray traces the isosurface from the default camera without a display", "[app][render]") {
    test::TempDir dir;
    // A sphere of radius 15 mm centred at (5, −4, 6) LPS mm in 0.8 × 0.9 × 2.5 mm voxels.
    const auto volumePath = test::writeSphereVolume(dir.path());
    const std::string out = (dir / "render.png").string();
    const std::vector<std::string> noDisplay{"-u", "DISPLAY", "-u", "WAYLAND_DISPLAY", "-u", "QT_QPA_PLATFORM", ISOLAB_APP};

    auto args = noDisplay;
    args.insert(args.end(), {volumePath.string(), "--render", out});
    const auto run = test::runProcess("env", args, {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
    CAPTURE(run.out, run.err);
    REQUIRE(run.status == 0);
    CHECK_THAT(run.out, Catch::Contains("isolab: wrote " + out + " (800x600)"));
    const QImage image = QImage(QString::fromStdString(out)).convertToFormat(QImage::Format_RGBA8888);
    REQUIRE(image.size() == QSize(800, 600));

    // An opaque disc, transparent around it, centred: the camera looks at the surface's centre.
    double sumX = 0, sumY = 0, area = 0;
    int left = image.width(), right = -1, topRow = image.height(), bottomRow = -1;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const double a = qAlpha(image.pixel(x, y)) / 255.0;
            if (a <= 0) continue;
            sumX += a * (x + 0.5);
            sumY += a * (y + 0.5);
            area += a;
            left = std::min(left, x), right = std::max(right, x), topRow = std::min(topRow, y), bottomRow = std::max(bottomRow, y);
        }
    REQUIRE(area > 0);
    CHECK(qAlpha(image.pixel(0, 0)) == 0);
    CHECK(qAlpha(image.pixel(400, 300)) == 255);
    CHECK(sumX / area == Approx(400).margin(1.5));
    CHECK(sumY / area == Approx(300).margin(1.5));
    CHECK(std::abs((right - left) - (bottomRow - topRow)) <= 2);  // round
    // Filled: the disc's area is that of the circle through its extent.
    const double radius = 0.25 * ((right - left + 1) + (bottomRow - topRow + 1));
    CHECK(area == Approx(3.14159265358979 * radius * radius).epsilon(0.03));

    // Nothing to draw (a level outside the data): exit 1 saying so.
    args = noDisplay;
    args.insert(args.end(), {volumePath.string(), "--render", (dir / "empty.png").string(), "--level", "5000"});
    const auto empty = test::runProcess("env", args, {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
    CHECK(empty.status == 1);
    CHECK_THAT(empty.err, Catch::Contains("shows nothing"));

    // Unreadable data: exit 3 naming the file, nothing written; usage errors exit 2.
    args = noDisplay;
    const std::string missing = (dir / "missing.nii").string();
    args.insert(args.end(), {missing, "--render", (dir / "none.png").string()});
    const auto bad = test::runProcess("env", args);
    CHECK(bad.status == 3);
    CHECK_THAT(bad.err, Catch::Contains("missing.nii"));
    CHECK_FALSE(std::filesystem::exists(dir / "none.png"));
    args = noDisplay;
    args.insert(args.end(), {"--render", out});
    CHECK(test::runProcess("env", args).status == 2);
    args = noDisplay;
    args.insert(args.end(), {volumePath.string(), "--render", out, "--screenshot", out});
    CHECK(test::runProcess("env", args).status == 2);
}
