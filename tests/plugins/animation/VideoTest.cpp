// Video export (VideoWriter.h, isolab-cli animate) read back by FFmpeg's own demuxer and decoder:
// every frame comes back, at the size and rate written, within 30 dB PSNR of what was rendered;
// bad sizes and formats fail with nothing left behind; the animate verb renders a moving sphere
// into a PNG sequence and a video that hold the same frames.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include "PngImage.h"
#include "RunProcess.h"
#include "SceneNodes.h"
#include "TempDir.h"
#include "VideoWriter.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;
using namespace isolab::animation;
using Catch::Matchers::Contains;

namespace {

struct Decoded {
    int width = 0, height = 0;
    double fps = 0;
    std::string codec;
    std::vector<std::vector<std::uint8_t>> frames;  ///< RGBA
};

/// Every frame of the video at @p path, decoded by FFmpeg and converted to RGBA.
Decoded decode(const std::filesystem::path& path) {
    Decoded out;
    AVFormatContext* format = nullptr;
    REQUIRE(avformat_open_input(&format, path.c_str(), nullptr, nullptr) == 0);
    REQUIRE(avformat_find_stream_info(format, nullptr) >= 0);
    const AVCodec* codec = nullptr;
    const int stream = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    REQUIRE(stream >= 0);
    AVCodecContext* context = avcodec_alloc_context3(codec);
    REQUIRE(avcodec_parameters_to_context(context, format->streams[stream]->codecpar) >= 0);
    REQUIRE(avcodec_open2(context, codec, nullptr) == 0);
    out.width = context->width;
    out.height = context->height;
    out.codec = codec->name;
    out.fps = av_q2d(format->streams[stream]->avg_frame_rate);
    AVPacket* packet = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    SwsContext* scale = nullptr;
    const auto drain = [&] {
        while (avcodec_receive_frame(context, frame) == 0) {
            scale = sws_getCachedContext(scale, frame->width, frame->height, static_cast<AVPixelFormat>(frame->format), frame->width, frame->height,
                                         AV_PIX_FMT_RGBA, SWS_BICUBIC, nullptr, nullptr, nullptr);
            std::vector<std::uint8_t> rgba(static_cast<std::size_t>(frame->width) * frame->height * 4);
            std::uint8_t* dst[1] = {rgba.data()};
            const int stride[1] = {4 * frame->width};
            sws_scale(scale, frame->data, frame->linesize, 0, frame->height, dst, stride);
            out.frames.push_back(std::move(rgba));
        }
    };
    while (av_read_frame(format, packet) >= 0) {
        if (packet->stream_index == stream) {
            REQUIRE(avcodec_send_packet(context, packet) == 0);
            drain();
        }
        av_packet_unref(packet);
    }
    avcodec_send_packet(context, nullptr);
    drain();
    sws_freeContext(scale);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&context);
    avformat_close_input(&format);
    return out;
}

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
