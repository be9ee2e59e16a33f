// Video export (VideoWriter.h, isolab-cli animate) read back by FFmpeg's own demuxer and decoder:
// every frame comes back, at the size and rate written, within 30 dB PSNR of what was rendered;
// bad sizes and formats fail with nothing left behind; the animate verb renders a moving sphere
// into a PNG sequence and a video that hold the same frames; the plugin's video exporter (plugin API
// 1.4) writes the same videos for hosts that reach it only through the registry.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "PngImage.h"
#include "RunProcess.h"
#include "SceneNodes.h"
#include "TempDir.h"
#include "VideoDecoder.h"
#include "VideoWriter.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;
using namespace isolab::animation;
using isolab::test::Decoded;
using isolab::test::decode;
using Catch::Matchers::Contains;

namespace {

/// PSNR in dB over the RGB channels.
double psnr(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
    REQUIRE(a.size() == b.size());
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = static_cast<double>(a[i]) - b[i];
        sum += d * d;
        ++n;
    }
    const double mse = sum / static_cast<double>(n);
    return mse == 0 ? 99 : 10 * std::log10(255.0 * 255.0 / mse);
}

/// Frame @p k: a smooth gradient with a bright square moving right.
std::vector<std::uint8_t> testFrame(int w, int h, int k) {
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * h * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * w + x) * 4];
            const bool square = x >= 4 + 4 * k && x < 20 + 4 * k && y >= 16 && y < 32;
            p[0] = square ? 240 : static_cast<std::uint8_t>(40 + 2 * x);
            p[1] = square ? 230 : static_cast<std::uint8_t>(60 + 2 * y);
            p[2] = square ? 40 : 120;
            p[3] = 255;
        }
    return rgba;
}

}  // namespace

TEST_CASE("Video export: every frame comes back through FFmpeg's decoder within 30 dB, at the size and rate written", "[animation][video]") {
    test::TempDir dir;
    for (const char* name : {"moving.mp4", "moving.avi", "moving.mkv"}) {
        const auto path = dir.path() / name;
        auto video = VideoWriter::open(path, {.width = 96, .height = 64, .framesPerSecond = 12, .quality = 18});
        REQUIRE(video);
        for (int k = 0; k < 10; ++k) REQUIRE(video->addFrame(testFrame(96, 64, k)));
        CHECK_FALSE(std::filesystem::exists(path));  // written under a temporary name until finished
        REQUIRE(video->finish());
        CAPTURE(name, video->codecName());
        const Decoded back = decode(path);
        CHECK(back.width == 96);
        CHECK(back.height == 64);
        CHECK(back.fps == Approx(12).epsilon(0.01));  // Matroska keeps milliseconds: 12.08
        REQUIRE(back.frames.size() == 10);
        for (int k = 0; k < 10; ++k) CHECK(psnr(back.frames[static_cast<std::size_t>(k)], testFrame(96, 64, k)) > 30);
        // Nothing else is left in the folder but the finished files.
    }
    std::size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) files += entry.is_regular_file() ? 1 : 0;
    CHECK(files == 3);
}

TEST_CASE("Video export: odd sizes, unknown formats, wrong frame sizes and empty videos fail, leaving no file", "[animation][video]") {
    test::TempDir dir;
    auto odd = VideoWriter::open(dir.path() / "a.mp4", {.width = 95, .height = 64});
    REQUIRE_FALSE(odd);
    CHECK_THAT(odd.diagnostics().front().message, Contains("even, positive width and height"));
    auto unknown = VideoWriter::open(dir.path() / "a.xyz", {.width = 64, .height = 64});
    REQUIRE_FALSE(unknown);
    CHECK_THAT(unknown.diagnostics().front().message, Contains("unknown video format '.xyz'"));
    {
        auto video = VideoWriter::open(dir.path() / "b.mp4", {.width = 64, .height = 64});
        REQUIRE(video);
        CHECK_FALSE(video->addFrame(std::vector<std::uint8_t>(10)));
        CHECK_FALSE(video->finish());  // no frames
    }
    {
        auto abandoned = VideoWriter::open(dir.path() / "c.mp4", {.width = 64, .height = 64});
        REQUIRE(abandoned);
        REQUIRE(abandoned->addFrame(testFrame(64, 64, 0)));
    }  // never finished
    CHECK(std::filesystem::is_empty(dir.path()));
}

TEST_CASE("animate verb: a moving sphere rendered into a PNG sequence and a video holding the same frames", "[animation][video][cli]") {
    test::TempDir dir;
    // A sphere keyed from x = -30 to x = 30 over one second, a camera and a light.
    std::vector<double> keys;
    for (double x : {-30.0, 30.0}) {
        const auto m = plugin::transformValue(geom::Transform::translate({x, 0, 0}));
        keys.insert(keys.end(), m.begin(), m.end());
    }
    plugin::Scene scene;
    REQUIRE(scene.reset({test::sceneNode(1, "group", "Scene", {}, {2, 4, 5}),
                         test::sceneNode(2, "primitive", "ball", {{"shape", std::string("sphere")}, {"radius", 12.0}}, {3}),
                         test::sceneNode(3, "animation", "slide", {{"property", std::string("transform")}, {"times", std::vector<double>{0, 1}}, {"values", keys}}),
                         test::sceneNode(4, "camera", "camera", {{"position", plugin::Vec3{0, -200, 0}}, {"target", plugin::Vec3{0, 0, 0}}, {"up", plugin::Vec3{0, 0, 1}}}),
                         test::sceneNode(5, "light", "lamp", {{"kind", std::string("point")}, {"position", plugin::Vec3{50, -200, 100}}, {"intensity", 0.1}})},
                        1, 10));
    const auto scenePath = dir.path() / "slide.scene.json";
    REQUIRE(plugin::saveScene(scene, scenePath));
    const auto video = dir.path() / "slide.mp4", frames = dir.path() / "frames";
    const auto run = test::runProcess(ISOLAB_CLI, {"animate", scenePath.string(), "--fps", "6", "--width", "64", "--height", "48", "-o", video.string(),
                                                   "--sequence", frames.string()});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(run.out);
    CHECK(report["frames"] == 7);
    CHECK(report["end_s"] == 1.0);
    const Decoded back = decode(video);
    REQUIRE(back.frames.size() == 7);
    std::vector<test::PngImage> pngs(7);
    for (int k = 0; k < 7; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04d.png", k);
        std::string error;
        REQUIRE(test::readPngImage(frames / name, pngs[static_cast<std::size_t>(k)], error));
        CHECK(psnr(back.frames[static_cast<std::size_t>(k)], pngs[static_cast<std::size_t>(k)].rgba) > 30);
    }
    // The sphere moved: the first and last frames differ, and its bright pixels went left to right.
    const auto meanX = [](const test::PngImage& image) {
        double sum = 0, count = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                if (image.at(x, y)[0] > 60) sum += x, ++count;  // the lit sphere, brighter than the dark background
        return count > 0 ? sum / count : -1.0;
    };
    CHECK(meanX(pngs[0]) > 0);
    CHECK(meanX(pngs[6]) > meanX(pngs[0]) + 10);

    // Nothing to write, and a bad renderer: usage errors, nothing written.
    CHECK(test::runProcess(ISOLAB_CLI, {"animate", scenePath.string()}).status == 2);
    const auto bad = test::runProcess(ISOLAB_CLI, {"animate", scenePath.string(), "--renderer", "nope", "-o", (dir.path() / "x.mp4").string()});
    CHECK(bad.status == 2);
    CHECK_THAT(bad.err, Contains("raytracer.whitted"));
    CHECK_FALSE(std::filesystem::exists(dir.path() / "x.mp4"));
}

TEST_CASE("Video exporter: the loaded animation plugin's exporter writes what FFmpeg reads back, and discards what is not finished", "[animation][video]") {
    plugin::PluginHost host;  // declared first: every sink below is gone before the plugin is unloaded
    REQUIRE(host.loadPlugin(ISOLAB_ANIMATION_PLUGIN));
    CHECK(host.loaded().front().contribution.videoExporters == std::vector<std::string>{"animation.ffmpeg"});
    CHECK_THAT(plugin::pluginReport(host), Contains("video exporters: animation.ffmpeg"));
    for (const char* extension : {".mp4", ".mkv", ".mov", ".avi", ".webm"}) CHECK(host.registry().videoExporterFor(std::string("clip") + extension));
    CHECK(host.registry().videoExporterFor("clip.gif") == nullptr);

    test::TempDir dir;
    const plugin::VideoExporter* exporter = host.registry().videoExporterFor(dir.path() / "moving.MP4");
    REQUIRE(exporter);
    plugin::Context context;
    const auto frameOf = [](int k) {
        plugin::RenderedImage image;
        image.width = 96;
        image.height = 64;
        image.rgba = testFrame(96, 64, k);
        return image;
    };
    {
        auto sink = exporter->open(dir.path() / "moving.MP4", {.width = 96, .height = 64, .framesPerSecond = 10, .quality = 18}, context);
        REQUIRE(sink);
        for (int k = 0; k < 6; ++k) REQUIRE((*sink)->addFrame(frameOf(k)));
        plugin::RenderedImage transposed = frameOf(0);
        std::swap(transposed.width, transposed.height);  // the same bytes, the wrong shape
        const auto refused = (*sink)->addFrame(transposed);
        REQUIRE_FALSE(refused);
        CHECK_THAT(refused.errorText(), Contains("a frame of 64 x 96 for a 96 x 64 video"));
        REQUIRE((*sink)->finish());
        CHECK_FALSE((*sink)->codec().empty());  // libx264, or FFmpeg's mpeg4 where x264 is missing
    }
    const Decoded back = decode(dir.path() / "moving.MP4");
    CHECK(back.width == 96);
    CHECK(back.height == 64);
    REQUIRE(back.frames.size() == 6);
    for (int k = 0; k < 6; ++k) CHECK(psnr(back.frames[static_cast<std::size_t>(k)], testFrame(96, 64, k)) > 30);

    // Odd sizes are refused at open; a sink destroyed unfinished leaves nothing.
    const auto odd = exporter->open(dir.path() / "odd.mp4", {.width = 95, .height = 64}, context);
    REQUIRE_FALSE(odd);
    CHECK_THAT(odd.errorText(), Contains("even, positive width and height"));
    {
        auto abandoned = exporter->open(dir.path() / "abandoned.mkv", {.width = 96, .height = 64}, context);
        REQUIRE(abandoned);
        REQUIRE((*abandoned)->addFrame(frameOf(0)));
    }
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) names.push_back(entry.path().filename().string());
    CHECK(names == std::vector<std::string>{"moving.MP4"});

    // isolab-cli plugins lists it under the plugin.
    const auto run = test::runProcess(ISOLAB_CLI, {"plugins"});
    REQUIRE(run.status == 0);
    bool listed = false;
    const auto report = nlohmann::json::parse(run.out);
    for (const auto& p : report["plugins"])
        if (p["name"] == "animation") listed = p["video_exporters"] == std::vector<std::string>{"animation.ffmpeg"};
    CHECK(listed);
}
