#pragma once
/// @file VideoExporter.h
/// @brief Video file writers a plugin registers (API 1.4), chosen by file extension like the mesh
/// and scene exporters (IO.h): a host that has frames (the app's 3-D view, a renderer's images)
/// opens a VideoSink for a file, hands it the frames in order and finishes it. The animation
/// plugin registers one backed by FFmpeg's libraries; hosts never link a plugin's internals.
///
/// A sink writes under a temporary name and moves the file into place on finish(), so a sink
/// destroyed unfinished (a cancelled or failed export) leaves no new file and an older one as it
/// was. A sink's code lives in its plugin: destroy every sink before the plugins are unloaded.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/SceneRenderer.h"

namespace isolab::plugin {

class Context;

/// What a video is made of: every frame width × height pixels at framesPerSecond.
struct VideoFormat {
    int width = 640, height = 480;  ///< pixels; exporters with 4:2:0 colour (most) need them even
    double framesPerSecond = 24;    ///< > 0
    /// Constant quality, 0 (best) .. 51 (H.264's CRF scale; an exporter maps it onto its codec's).
    int quality = 18;
};

/// One video being written.
class VideoSink {
public:
    virtual ~VideoSink() = default;  ///< an unfinished video is discarded (its temporary file removed)
    /// Appends one frame: @p frame is width × height of the VideoFormat, 8-bit sRGB RGBA, row 0 at
    /// the top (alpha ignored). Fails naming the file for a frame of another size or a write error.
    virtual Status addFrame(const RenderedImage& frame) = 0;
    /// Flushes the encoder and moves the file into place; fails for a video without frames.
    virtual Status finish() = 0;
    /// The codec written ("h264", "mpeg4", "vp9", ...).
    virtual std::string codec() const = 0;
};

struct VideoExporter {
    std::string id;                       ///< "animation.ffmpeg"
    std::string label;                    ///< "Video (FFmpeg)"
    std::vector<std::string> extensions;  ///< lower case with the dot: {".mp4", ".mkv"}
    /// Opens @p path for writing; fails with a message naming the file for a format the exporter
    /// cannot write (odd sizes for 4:2:0, a bad frame rate), a missing encoder or an unwritable folder.
    std::function<Result<std::unique_ptr<VideoSink>>(const std::filesystem::path& path, const VideoFormat& format, Context& context)> open;
};

}  // namespace isolab::plugin
