#pragma once
// Test support: a video file decoded by FFmpeg's own demuxer and decoder (libavformat, libavcodec,
// libswscale), every frame as RGBA, to check what a video writer wrote. Link PkgConfig::ISOLAB_FFMPEG.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

namespace isolab::test {

struct Decoded {
    int width = 0, height = 0;
    double fps = 0;
    std::string codec;
    std::vector<std::vector<std::uint8_t>> frames;  ///< RGBA
};

/// Every frame of the video at @p path, decoded by FFmpeg and converted to RGBA.
inline Decoded decode(const std::filesystem::path& path) {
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
            // swscale's SIMD paths write whole blocks: rows padded to 64 bytes and a spare row, so a
            // width that is not a multiple of 16 (a 3-D view's) never writes past the buffer.
            const std::size_t row = static_cast<std::size_t>(frame->width) * 4, stride = (row + 63) / 64 * 64;
            std::vector<std::uint8_t> padded(stride * static_cast<std::size_t>(frame->height + 1));
            std::uint8_t* dst[1] = {padded.data()};
            const int strides[1] = {static_cast<int>(stride)};
            sws_scale(scale, frame->data, frame->linesize, 0, frame->height, dst, strides);
            std::vector<std::uint8_t> rgba(row * static_cast<std::size_t>(frame->height));
            for (int y = 0; y < frame->height; ++y)
                std::copy_n(padded.begin() + static_cast<std::ptrdiff_t>(stride * y), row, rgba.begin() + static_cast<std::ptrdiff_t>(row * y));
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

}  // namespace isolab::test
