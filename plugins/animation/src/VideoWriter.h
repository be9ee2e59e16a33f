#pragma once
/// @file VideoWriter.h
/// @brief Video files from rendered frames through FFmpeg's libraries (libavformat, libavcodec,
/// libswscale from Debian): the container from the file's extension (.mp4, .mkv, .mov, .avi,
/// .webm), H.264 (libx264) where the container takes it and the encoder is present, else MPEG-4
/// part 2 (FFmpeg's own), VP9 or VP8 for .webm; 4:2:0 YUV, so width and height must be even.
/// Written under a temporary name beside the target and renamed on finish(): a failed or
/// abandoned video leaves no file and an older one as it was. Qt- and VTK-free.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "isolab/geom/Result.h"

namespace isolab::animation {

struct VideoOptions {
    int width = 640, height = 480;  ///< pixels, even
    double framesPerSecond = 24;    ///< > 0
    /// Constant quality: H.264's CRF (0 lossless .. 51; 18 looks lossless), else the quantiser
    /// scale the other encoders take from it.
    int quality = 18;
};

class VideoWriter {
public:
    /// Opens @p path for writing (its temporary name); fails for an unknown extension, odd or
    /// non-positive sizes, a bad frame rate, or when FFmpeg cannot open the encoder or the file.
    static Result<VideoWriter> open(const std::filesystem::path& path, const VideoOptions& options);

    VideoWriter(VideoWriter&&) noexcept;
    VideoWriter& operator=(VideoWriter&&) noexcept;
    ~VideoWriter();  ///< an unfinished video's temporary file is removed

    /// Appends one frame: @p rgba holds width × height × 4 bytes, 8-bit sRGB, row 0 at the top.
    Status addFrame(std::span<const std::uint8_t> rgba);
    /// Flushes the encoder, writes the trailer and renames the file into place.
    Status finish();

    /// The codec chosen ("h264", "mpeg4", ...), and the frames written so far.
    std::string codecName() const;
    std::int64_t frames() const;

private:
    struct State;
    explicit VideoWriter(std::unique_ptr<State> state);
    std::unique_ptr<State> m_state;
};

}  // namespace isolab::animation
