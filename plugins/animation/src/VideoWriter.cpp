// Video files through FFmpeg's libraries (VideoWriter.h).
#include "VideoWriter.h"

#include <algorithm>
#include <random>
#include <system_error>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace isolab::animation {

struct VideoWriter::State {
    std::filesystem::path target, temporary;
    AVFormatContext* format = nullptr;
    AVCodecContext* codec = nullptr;
    AVStream* stream = nullptr;
    SwsContext* scale = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    int width = 0, height = 0;
    std::int64_t frames = 0;
    bool headerWritten = false, finished = false;

    ~State() {
        if (headerWritten && !finished) av_write_trailer(format);
        if (format && !(format->oformat->flags & AVFMT_NOFILE) && format->pb) avio_closep(&format->pb);
        if (format) avformat_free_context(format);
        avcodec_free_context(&codec);
        sws_freeContext(scale);
        av_frame_free(&frame);
        av_packet_free(&packet);
        if (!finished && !temporary.empty()) {
            std::error_code ec;
            std::filesystem::remove(temporary, ec);
        }
    }

    std::string error(int code) const {
        char text[AV_ERROR_MAX_STRING_SIZE] = {};
        av_strerror(code, text, sizeof text);
        return text;
    }

    /// Sends @p input (nullptr: flush) and writes every packet the encoder gives back.
    Status encode(AVFrame* input) {
        if (int r = avcodec_send_frame(codec, input); r < 0) return Status::failure("the encoder refused a frame: " + error(r), target.string());
        for (;;) {
            const int r = avcodec_receive_packet(codec, packet);
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return Ok{};
            if (r < 0) return Status::failure("encoding failed: " + error(r), target.string());
            if (packet->duration == 0) packet->duration = 1;  // one frame, in the codec's time base
            av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
            packet->stream_index = stream->index;
            if (int w = av_interleaved_write_frame(format, packet); w < 0) return Status::failure("cannot write the video: " + error(w), target.string());
        }
    }
};

VideoWriter::VideoWriter(std::unique_ptr<State> state) : m_state(std::move(state)) {}
VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&&) noexcept = default;
VideoWriter::~VideoWriter() = default;

Result<VideoWriter> VideoWriter::open(const std::filesystem::path& path, const VideoOptions& options) {
    using R = Result<VideoWriter>;
    const std::string where = path.string();
    av_log_set_level(AV_LOG_ERROR);  // the encoders' statistics are not the user's business
    if (options.width <= 0 || options.height <= 0 || options.width % 2 || options.height % 2)
        return R::failure("video frames must have an even, positive width and height (4:2:0 colour), not " + std::to_string(options.width) + " x " +
                              std::to_string(options.height),
                          where);
    if (!(options.framesPerSecond > 0) || options.framesPerSecond > 1000) return R::failure("the frame rate must lie in (0, 1000] frames per second", where);
    const AVOutputFormat* container = av_guess_format(nullptr, path.filename().c_str(), nullptr);
    if (!container) return R::failure("unknown video format '" + path.extension().string() + "' (.mp4, .mkv, .mov, .avi or .webm)", where);
    auto state = std::make_unique<State>();
    state->target = path;
    state->width = options.width;
    state->height = options.height;
    std::random_device random;
    std::string name = ".";
    name += path.stem().string();
    name += ".partial-";
    name += std::to_string(random() % 1000000);
    name += path.extension().string();
    state->temporary = path.parent_path() / name;
    if (avformat_alloc_output_context2(&state->format, container, nullptr, state->temporary.c_str()) < 0 || !state->format)
        return R::failure("FFmpeg cannot write this container", where);
    // The codec: H.264 where the container takes it, else what it takes natively.
    const AVCodec* encoder = nullptr;
    const bool webm = path.extension() == ".webm";
    static constexpr AVCodecID kWebm[] = {AV_CODEC_ID_VP9, AV_CODEC_ID_VP8}, kOthers[] = {AV_CODEC_ID_H264, AV_CODEC_ID_MPEG4};
    for (AVCodecID id : webm ? std::span<const AVCodecID>(kWebm) : std::span<const AVCodecID>(kOthers)) {
        if (avformat_query_codec(container, id, FF_COMPLIANCE_NORMAL) != 1) continue;
        if ((encoder = avcodec_find_encoder(id))) break;
    }
    if (!encoder) return R::failure("no video encoder for '" + path.extension().string() + "' in this FFmpeg", where);
    state->stream = avformat_new_stream(state->format, nullptr);
    state->codec = avcodec_alloc_context3(encoder);
    state->frame = av_frame_alloc();
    state->packet = av_packet_alloc();
    if (!state->stream || !state->codec || !state->frame || !state->packet) return R::failure("out of memory opening the video", where);
    AVCodecContext* c = state->codec;
    c->width = options.width;
    c->height = options.height;
    const AVRational rate = av_d2q(options.framesPerSecond, 100000);
    c->time_base = av_inv_q(rate);
    c->framerate = rate;
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->gop_size = 12;
    // No B-frames: every frame's presentation time equals its decoding time, so MP4's edit list
    // never hides the first frames from a reader and a frame-exact sequence stays frame-exact.
    c->max_b_frames = 0;
    if (encoder->id == AV_CODEC_ID_H264) {
        av_opt_set(c->priv_data, "crf", std::to_string(options.quality).c_str(), 0);
        av_opt_set(c->priv_data, "preset", "medium", 0);
    } else if (encoder->id == AV_CODEC_ID_VP9 || encoder->id == AV_CODEC_ID_VP8) {
        av_opt_set(c->priv_data, "crf", std::to_string(std::min(63, options.quality + 12)).c_str(), 0);
        c->bit_rate = 0;
    } else {
        c->flags |= AV_CODEC_FLAG_QSCALE;
        c->global_quality = FF_QP2LAMBDA * std::max(1, std::min(31, options.quality / 6 + 1));
    }
    if (state->format->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (int r = avcodec_open2(c, encoder, nullptr); r < 0) return R::failure("cannot open the " + std::string(encoder->name) + " encoder: " + state->error(r), where);
    if (avcodec_parameters_from_context(state->stream->codecpar, c) < 0) return R::failure("cannot set up the video stream", where);
    state->stream->time_base = c->time_base;
    state->frame->format = c->pix_fmt;
    state->frame->width = c->width;
    state->frame->height = c->height;
    if (av_frame_get_buffer(state->frame, 0) < 0) return R::failure("out of memory for a video frame", where);
    state->scale = sws_getContext(c->width, c->height, AV_PIX_FMT_RGBA, c->width, c->height, c->pix_fmt, SWS_BICUBIC, nullptr, nullptr, nullptr);
    if (!state->scale) return R::failure("cannot convert RGBA frames to YUV", where);
    if (!(state->format->oformat->flags & AVFMT_NOFILE))
        if (int r = avio_open(&state->format->pb, state->temporary.c_str(), AVIO_FLAG_WRITE); r < 0)
            return R::failure("cannot write: " + state->error(r), where);
    if (int r = avformat_write_header(state->format, nullptr); r < 0) return R::failure("cannot write the video header: " + state->error(r), where);
    state->headerWritten = true;
    return VideoWriter(std::move(state));
}

Status VideoWriter::addFrame(std::span<const std::uint8_t> rgba) {
    State& s = *m_state;
    const std::string where = s.target.string();
    if (s.finished) return Status::failure("the video is finished already", where);
    if (rgba.size() != static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height) * 4)
        return Status::failure("a frame of " + std::to_string(rgba.size()) + " bytes for a " + std::to_string(s.width) + " x " + std::to_string(s.height) + " video",
                               where);
    if (av_frame_make_writable(s.frame) < 0) return Status::failure("out of memory for a video frame", where);
    const std::uint8_t* source[1] = {rgba.data()};
    const int stride[1] = {4 * s.width};
    sws_scale(s.scale, source, stride, 0, s.height, s.frame->data, s.frame->linesize);
    s.frame->pts = s.frames++;
    return s.encode(s.frame);
}

Status VideoWriter::finish() {
    State& s = *m_state;
    const std::string where = s.target.string();
    if (s.finished) return Ok{};
    if (s.frames == 0) return Status::failure("a video needs at least one frame", where);
    if (auto ok = s.encode(nullptr); !ok) return ok;
    if (int r = av_write_trailer(s.format); r < 0) return Status::failure("cannot finish the video: " + s.error(r), where);
    s.headerWritten = false;
    if (!(s.format->oformat->flags & AVFMT_NOFILE)) avio_closep(&s.format->pb);
    std::error_code ec;
    std::filesystem::rename(s.temporary, s.target, ec);
    if (ec) return Status::failure("cannot move the finished video into place: " + ec.message(), where);
    s.finished = true;
    return Ok{};
}

std::string VideoWriter::codecName() const { return m_state->codec && m_state->codec->codec ? m_state->codec->codec->name : ""; }
std::int64_t VideoWriter::frames() const { return m_state->frames; }

}  // namespace isolab::animation
