#pragma once
/// @file VideoExport.h
/// @brief The animation plugin's video exporter (plugin API 1.4, VideoExporter.h): VideoWriter
/// behind the registry's interface, so hosts (the app's File ▸ Export Animation) write videos
/// without linking FFmpeg or this plugin's core. Qt- and VTK-free.

#include "isolab/plugin/VideoExporter.h"

namespace isolab::animation {

/// "animation.ffmpeg": .mp4, .mkv, .mov, .avi, .webm (VideoWriter.h: H.264 or MPEG-4, VP9 in .webm).
plugin::VideoExporter makeVideoExporter();

}  // namespace isolab::animation
