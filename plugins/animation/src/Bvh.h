#pragma once
/// @file Bvh.h
/// @brief Biovision Hierarchy (BVH) motion capture: reader, writer and playback at a time t.
///
/// The format: a HIERARCHY of ROOT / JOINT blocks with OFFSET (in the parent's frame, length
/// units of the file), CHANNELS (3 or 6 of Xposition Yposition Zposition Xrotation Yrotation
/// Zrotation, in any order; rotations in degrees, composed in the listed order, so "Zrotation
/// Xrotation Yrotation" is R = Rz · Rx · Ry) and End Site blocks (an OFFSET only); then MOTION,
/// "Frames: N", "Frame Time: seconds" and one line of values per frame, in the depth-first order of
/// the joints' channels. See Skeleton.h for the frames (parentFromJoint = T(offset) · R).
///
/// Reader decisions (all failures carry "file:line" as the diagnostic's location):
/// - Joint indices follow the file's depth-first order; an End Site becomes a joint with no
///   channels and endSite = true, named "<parent>_End" (made unique with a numeric suffix).
/// - Every ROOT/JOINT needs CHANNELS 3 (three distinct rotations) or 6 (three distinct positions
///   and three distinct rotations); an End Site has none (or CHANNELS 0). Anything else, and an
///   unknown channel name, is refused.
/// - Duplicate ROOT/JOINT names are refused: retargeting and IK chains go by name.
/// - Only one ROOT is read; text after the motion data (a second hierarchy) is an error.
/// - Position channels of the root set Pose::rootTranslation component-wise (axes without a
///   channel keep the root's OFFSET); on other joints they fill Pose::offsets.
/// - Frames count vs motion lines: fewer complete lines than "Frames:" declares is an error
///   ("truncated"). More complete lines than declared are all read, with a warning saying how many
///   were declared and how many were read (Debian's assimp Boxing_Toes.bvh declares 3069 frames and
///   holds 3070 lines: it reads 3070 frames and one warning). Every motion line must hold exactly
///   one value per channel; blank lines are skipped.
/// - A UTF-8 byte order mark at the start is skipped; lines may end in CR LF.
/// - Values must be finite; "Frame Time" must be positive; "Frames" a non-negative integer.
/// - Limits (BvhReadOptions): nesting depth, and the memory the frames will take, checked from
///   the "Frames:" count before anything is allocated; the reserve is also capped by what the
///   rest of the file could hold, so a lying header allocates nothing large.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "Skeleton.h"
#include "isolab/geom/Result.h"

namespace isolab::animation {

/// A skeleton and its motion sampled at a fixed frame rate.
struct Motion {
    Skeleton skeleton;
    /// Seconds between frames (> 0).
    double frameTimeSeconds = 1.0 / 30;
    /// One pose per frame; each holds one rotation per joint of skeleton.
    std::vector<Pose> frames;

    double frameRateHz() const { return 1.0 / frameTimeSeconds; }
    /// Time of the last frame, seconds: (frames − 1) · frameTime, 0 with fewer than two frames.
    double durationSeconds() const { return frames.size() < 2 ? 0.0 : static_cast<double>(frames.size() - 1) * frameTimeSeconds; }
};

struct BvhReadOptions {
    /// Refuse files whose frames would take more than this many bytes (the estimate counts the
    /// poses as stored: rotations, and offsets where joints other than the root move).
    std::size_t maxFrameBytes = std::size_t{1} << 30;
    /// Refuse hierarchies nested deeper than this (ROOT is depth 1).
    int maxDepth = 256;
};

/// Reads a BVH file. A failure names the file and line ("walk.bvh:12: CHANNELS 4: expected 3 or 6").
Result<Motion> readBvh(const std::filesystem::path& path, const BvhReadOptions& options = {});
/// Reads BVH text; @p sourceName stands in for the file name in the diagnostics' locations.
Result<Motion> parseBvh(std::string_view text, const BvhReadOptions& options = {}, std::string_view sourceName = "bvh");

/// BVH text of @p motion. Each joint writes its own channels; a non-end-site joint without
/// rotation channels gets "Zrotation Xrotation Yrotation", and the root gets position channels
/// when it has none. Angles are Euler angles (degrees) of the pose's rotations in each joint's
/// order; every number is written in the shortest form that reads back to the same double. Fails when the skeleton is invalid, a frame does not
/// match it, the frame time is not positive, or a name cannot be read back (empty, with spaces or
/// braces, or used twice).
Result<std::string> writeBvhText(const Motion& motion);
/// writeBvhText to @p path, atomically (temporary file renamed into place).
Status writeBvh(const Motion& motion, const std::filesystem::path& path);

/// The index of the frame at or before time @p tSeconds at the motion's frame rate, clamped to
/// [0, frames − 1] (0 for a motion without frames or a non-finite t).
std::size_t frameIndexAt(const Motion& motion, double tSeconds);
/// The pose at time @p tSeconds (t = 0 is the first frame): slerp of the rotations and lerp of
/// the translations between the two frames around t; clamped to the first and last frame outside
/// the motion; the rest pose for a motion without frames.
Pose poseAt(const Motion& motion, double tSeconds);

}  // namespace isolab::animation
