// The FFmpeg video exporter (VideoExport.h).
#include "VideoExport.h"

#include <string>

#include "VideoWriter.h"

namespace isolab::animation {

namespace {

class FfmpegSink final : public plugin::VideoSink {
public:
    FfmpegSink(VideoWriter writer, std::filesystem::path path, int width, int height)
        : m_writer(std::move(writer)), m_path(std::move(path)), m_width(width), m_height(height) {}

    Status addFrame(const plugin::RenderedImage& frame) override {
        // VideoWriter checks the byte count only; a transposed size would pass it and shear the video.
        if (frame.width != m_width || frame.height != m_height)
            return Status::failure("a frame of " + std::to_string(frame.width) + " x " + std::to_string(frame.height) + " for a " +
                                   std::to_string(m_width) + " x " + std::to_string(m_height) + " video",
                                   m_path.string());
        return m_writer.addFrame(frame.rgba);
    }
    Status finish() override { return m_writer.finish(); }
    std::string codec() const override { return m_writer.codecName(); }

private:
    VideoWriter m_writer;  // its destructor removes an unfinished video's temporary file
    std::filesystem::path m_path;
    int m_width, m_height;
};

}  // namespace

plugin::VideoExporter makeVideoExporter() {
    plugin::VideoExporter exporter;
    exporter.id = "animation.ffmpeg";
    exporter.label = "Video (FFmpeg: H.264, MPEG-4, VP9)";
    exporter.extensions = {".mp4", ".mkv", ".mov", ".avi", ".webm"};
    exporter.open = [](const std::filesystem::path& path, const plugin::VideoFormat& format,
                       plugin::Context&) -> Result<std::unique_ptr<plugin::VideoSink>> {
        using R = Result<std::unique_ptr<plugin::VideoSink>>;
        auto writer = VideoWriter::open(path, {.width = format.width, .height = format.height, .framesPerSecond = format.framesPerSecond, .quality = format.quality});
        if (!writer) return R::failureFrom(writer);
        return R(std::make_unique<FfmpegSink>(std::move(*writer), path, format.width, format.height));
    };
    return exporter;
}

}  // namespace isolab::animation
