// File ▸ Export Animation ([.gui], run by "SliceView: widget tests pass under Xvfb"): a sphere keyed
// from x = -25 to x = +25 mm over 0.9 s, seen by the 3-D view from anterior with S up (patient L, +x
// in LPS, on the image's right), exported as 10 frames at 10 fps into an .mp4 (read back by FFmpeg's
// own decoder) and into numbered PNGs (a scaled grab): every frame there, at the size asked, with the
// sphere's bright pixels where the camera projects its keyed centre, moving left to right. Cancel
// after 3 frames and bad settings leave no file, each with its message; the time is put back.
#include <catch2/catch.hpp>

#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QMenuBar>
#include <QProgressDialog>
#include <QSpinBox>
#include <QTimer>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>

#include "GuiTestSupport.h"
#include "PngImage.h"
#include "TempDir.h"
#include "VideoDecoder.h"
#include "docks/AnimationExport.h"
#include "docks/PluginPanels.h"
#include "docks/TimelineDock.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneKeys.h"
#include "isolab/plugin/SceneQuery.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {

constexpr double kCameraDistanceMm = 400;

/// The centre (x, y pixels) of the pixels brighter than the view's gradient background can be, the
/// orientation marker's corner (bottom left, 30% × 30%) left out; nullopt when there are few.
std::optional<std::pair<double, double>> brightCentre(const std::uint8_t* rgba, int width, int height) {
    double sumX = 0, sumY = 0;
    int count = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            if (x < 0.3 * width && y > 0.7 * height) continue;
            const std::uint8_t* p = rgba + (static_cast<std::size_t>(y) * width + x) * 4;
            if (std::max({p[0], p[1], p[2]}) <= 150) continue;  // the background's lightest is 0.38 × 255
            sumX += x;
            sumY += y;
            ++count;
        }
    if (count < 30) return std::nullopt;
    return std::pair{sumX / count, sumY / count};
}

/// Where the camera (anterior, 400 mm away, 30° vertical view angle) draws a point at x mm, in a
/// frame of @p frame pixels made from a view of @p view pixels by cover-scaling.
double expectedX(double xMm, QSize frame, QSize view) {
    const double scale = std::max(double(frame.width()) / view.width(), double(frame.height()) / view.height());
    const double pixelsPerMm = scale * view.height() / 2 / std::tan(15 * std::numbers::pi / 180) / kCameraDistanceMm;
    return frame.width() / 2.0 + xMm * pixelsPerMm;
}

/// Frame k's keyed sphere centre: -25 mm at 0 s to +25 mm at 0.9 s, linear between two keys.
double keyedX(int k) { return -25 + 50 * (k / 10.0) / 0.9; }

std::size_t filesIn(const std::filesystem::path& folder) {
    std::size_t n = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) n += entry.is_regular_file() ? 1 : 0;
    return n;
}

}  // namespace

TEST_CASE("Export animation: the 3-D view's frames of a keyed sphere as a video and PNGs, cancel and bad settings leave nothing", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);  // the build's plugins: the animation plugin's video exporter
    test::guiApplication();                                // before the window is made
    test::PanelsWindow w(1600, 1000);
    app::PluginPanels& panels = *w.panels;
    app::TimelineDock* timeline = panels.timeline();
    REQUIRE(timeline);
    app::AnimationExport* exporter = w.window.animationExport();
    REQUIRE(exporter);
    // The action is in the File menu.
    QAction* inMenu = nullptr;
    for (QAction* menu : w.window.menuBar()->actions())
        if (menu->menu() && menu->text().remove('&') == "File")
            for (QAction* a : menu->menu()->actions())
                if (a == exporter->action()) inMenu = a;
    CHECK(inMenu);

    // A sphere of radius 10 keyed at x = -25 mm at 0 s and x = +25 mm at 0.9 s (through the scene's
    // key commands, as the Timeline's Set key makes them).
    REQUIRE(panels.push(std::make_unique<plugin::AddNodeCommand>(
        plugin::singleNode("primitive", "slider", {{"shape", plugin::Value(std::string("sphere"))}, {"radius", plugin::Value(10.0)}}))));
    const plugin::NodeId ball = panels.scene()->findByType("primitive").front();
    for (const auto& [time, x] : {std::pair{0.0, -25.0}, std::pair{0.9, 25.0}}) {
        auto key = plugin::setKeyCommand(*panels.scene(), ball, "transform", time, plugin::transformValue(geom::Transform::translate({x, 0, 0})));
        REQUIRE(key);
        REQUIRE(panels.push(std::move(*key)));
    }
    test::settle();
    timeline->setNode(ball);
    REQUIRE(timeline->keys() == std::vector<double>{0, 0.9});
    REQUIRE(timeline->endTime() == 0.9);
    // The 3-D view from anterior, S up, 400 mm from the sphere's path.
    app::SurfaceView& view = *w.window.surfaceView();
    app::CameraState camera;
    camera.position = {0, -kCameraDistanceMm, 0};
    camera.focalPoint = {0, 0, 0};
    camera.viewUp = {0, 0, 1};
    camera.viewAngleDegrees = 30;
    camera.valid = true;
    view.setCamera(camera);
    timeline->setTime(0.4);
    test::settle();
    const QSize viewSize = view.renderWidget()->size() * view.renderWidget()->devicePixelRatio();

    // The defaults: the Timeline's range, the view's size rounded down to even.
    app::AnimationExportSettings settings = exporter->defaults();
    CHECK(settings.startS == 0);
    CHECK(settings.endS == 0.9);
    CHECK(settings.size.width() == viewSize.width() - viewSize.width() % 2);
    CHECK(settings.size.height() == viewSize.height() - viewSize.height() % 2);
    settings.framesPerSecond = 10;
    CHECK(app::animationFrameCount(settings) == 10);

    test::TempDir dir;
    int framesSeen = 0;
    exporter->setFrameObserver([&](int index) {
        CHECK(index == framesSeen);
        CHECK(exporter->progressDialog());
        CHECK_THAT(panels.time(), WithinAbs(index / 10.0, 1e-12));  // the scene is shown at the frame's time
        ++framesSeen;
    });

    SECTION("a video, read back by FFmpeg: 10 frames at the view's size, the sphere moving left to right") {
        settings.videoPath = QString::fromStdString((dir / "slide.mp4").string());
        const Status done = exporter->run(settings);
        INFO(done.errorText());
        REQUIRE(done);
        CHECK(framesSeen == 10);
        CHECK(panels.time() == 0.4);  // put back
        CHECK(exporter->progressDialog() == nullptr);
        const test::Decoded video = test::decode(dir / "slide.mp4");
        CHECK(video.width == settings.size.width());
        CHECK(video.height == settings.size.height());
        CHECK(video.fps == Approx(10).epsilon(0.01));
        REQUIRE(video.frames.size() == 10);
        double previous = -1;
        for (int k = 0; k < 10; ++k) {
            CAPTURE(k);
            const auto centre = brightCentre(video.frames[static_cast<std::size_t>(k)].data(), video.width, video.height);
            REQUIRE(centre);
            CHECK_THAT(centre->first, WithinAbs(expectedX(keyedX(k), settings.size, viewSize), 4));
            CHECK_THAT(centre->second, WithinAbs(video.height / 2.0, 4));  // z = 0: the middle row
            CHECK(centre->first > previous + 5);
            previous = centre->first;
        }
        CHECK(filesIn(dir.path()) == 1);  // nothing else (no temporary file) is left
    }

    SECTION("numbered PNGs at another size (a scaled grab): the same motion, scaled") {
        settings.size = QSize(320, 240);
        const auto folder = dir / "frames";
        settings.sequenceFolder = QString::fromStdString(folder.string());
        const Status done = exporter->run(settings);
        INFO(done.errorText());
        REQUIRE(done);
        CHECK(filesIn(dir.path()) == 10);
        double previous = -1;
        for (int k = 0; k < 10; ++k) {
            CAPTURE(k);
            char name[32];
            std::snprintf(name, sizeof name, "frame_%04d.png", k);
            test::PngImage png;
            std::string error;
            REQUIRE(test::readPngImage(folder / name, png, error));
            CHECK(png.width == 320);
            CHECK(png.height == 240);
            CHECK(png.at(5, 5)[3] == 255);  // opaque
            const auto centre = brightCentre(png.rgba.data(), png.width, png.height);
            REQUIRE(centre);
            CHECK_THAT(centre->first, WithinAbs(expectedX(keyedX(k), settings.size, viewSize), 4));
            CHECK(centre->first > previous + 2);
            previous = centre->first;
        }
        CHECK_FALSE(std::filesystem::exists(folder / "frame_0010.png"));
    }

    SECTION("Cancel after 3 frames leaves neither the video nor any PNG, and puts the time back") {
        settings.videoPath = QString::fromStdString((dir / "slide.mp4").string());
        settings.sequenceFolder = QString::fromStdString((dir / "frames").string());
        exporter->setFrameObserver([&](int index) {
            ++framesSeen;
            if (index == 2) exporter->progressDialog()->cancel();  // what its Cancel button does
        });
        const Status done = exporter->run(settings);
        REQUIRE_FALSE(done);
        CHECK_THAT(done.errorText(), Contains("cancelled"));
        CHECK(framesSeen == 3);
        CHECK(panels.time() == 0.4);
        CHECK(std::filesystem::is_empty(dir.path()));
    }

    SECTION("File > Export Animation opens its dialog with the defaults; Cancel there exports nothing") {
        QString shown;
        std::vector<double> values;
        QTimer::singleShot(0, [&] {
            auto* dialog = qobject_cast<QDialog*>(QApplication::activeModalWidget());
            if (!dialog) return;
            shown = dialog->objectName();
            for (const char* name : {"exportStart", "exportEnd", "exportFps"}) values.push_back(dialog->findChild<QDoubleSpinBox*>(name)->value());
            for (const char* name : {"exportWidth", "exportHeight"}) values.push_back(dialog->findChild<QSpinBox*>(name)->value());
            dialog->reject();
        });
        exporter->action()->trigger();
        CHECK(shown == "animationExportDialog");
        CHECK(values == std::vector<double>{0, 0.9, 24, double(settings.size.width()), double(settings.size.height())});
        CHECK(framesSeen == 0);
        CHECK(std::filesystem::is_empty(dir.path()));
        CHECK(w.errors.isEmpty());
    }

    SECTION("bad settings each say what is wrong and write nothing") {
        const auto refused = [&](app::AnimationExportSettings bad, const std::string& message) {
            CAPTURE(message);
            const Status done = exporter->run(bad);
            REQUIRE_FALSE(done);
            CHECK_THAT(done.errorText(), Contains(message));
            CHECK(framesSeen == 0);
            CHECK(std::filesystem::is_empty(dir.path()));
            CHECK(panels.time() == 0.4);
        };
        app::AnimationExportSettings video = settings;
        video.videoPath = QString::fromStdString((dir / "slide.mp4").string());
        auto backwards = video;
        backwards.startS = 0.5;
        backwards.endS = 0.5;
        refused(backwards, "the end (0.5 s) must come after the start (0.5 s)");
        auto still = video;
        still.framesPerSecond = 0;
        refused(still, "the frame rate must be above 0 frames per second");
        auto odd = video;
        odd.size = QSize(321, 240);
        refused(odd, "a video needs an even width and height (4:2:0 colour), not 321 x 240");
        auto gif = video;
        gif.videoPath = QString::fromStdString((dir / "slide.gif").string());
        refused(gif, "no loaded video exporter writes '.gif' files (.mp4, .mkv, .mov, .avi, .webm)");
        auto nowhere = settings;
        refused(nowhere, "choose a video file or a folder for the PNG frames");
        auto late = video;
        late.endS = 2;
        refused(late, "0 to 2 s lies outside the Timeline's range (0 to 0.9 s)");
        // A file where a folder must be: neither the video nor the PNG folder can be made there.
        test::TempDir other;
        std::ofstream(other / "file") << "in the way";
        auto blockedVideo = video;
        blockedVideo.videoPath = QString::fromStdString((other / "file" / "slide.mp4").string());
        const Status video2 = exporter->run(blockedVideo);
        REQUIRE_FALSE(video2);
        CHECK_THAT(video2.errorText(), Contains("slide.mp4"));
        auto blockedFolder = settings;
        blockedFolder.sequenceFolder = QString::fromStdString((other / "file" / "frames").string());
        const Status folder2 = exporter->run(blockedFolder);
        REQUIRE_FALSE(folder2);
        CHECK_THAT(folder2.errorText(), Contains("cannot make a folder for the files"));
        CHECK(filesIn(other.path()) == 1);
        CHECK(framesSeen == 0);

        // Without a video exporter loaded (a registry without the animation plugin).
        const plugin::Registry none;
        const Status noExporter = app::checkAnimationExport(video, none, 0, 0.9);
        REQUIRE_FALSE(noExporter);
        CHECK_THAT(noExporter.errorText(), Contains("no video exporter is loaded"));
        CHECK(app::checkAnimationExport(video, panels.registry(), 0, 0.9));
    }
}
