#pragma once
/// @file FigureScene.h
/// @brief A skeleton and its motion as scene nodes that every consumer already reads: one
/// "group" per joint, nested as the joints are, whose "transform" (parentFromJoint, mm) is keyed
/// by an "animation" child at the chosen key rate; bones as "primitive" cylinders from each joint
/// to each child joint and spheres at the joints, under the joints so they move with them, all
/// with one shared material. The app's 3-D view, isolab-view and the ray tracer show the figure at
/// any time t through sceneAtTime (SceneTime.h), and scene files and sessions keep it.
///
/// Units and axes: BVH has no unit; `mmPerUnit` scales offsets and root translations (the
/// transforms stay rigid). BVH is Y-up; with `zUp` the figure's group turns +90° about x so that
/// the figure stands along +z (superior in patient LPS, the views' up for volumes).

#include <string>

#include "Bvh.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

namespace isolab::animation {

struct FigureOptions {
    std::string name = "figure";
    double mmPerUnit = 1;
    bool zUp = true;
    /// Keys per second (0: one per frame of the motion). Keys between frames are the slerped pose.
    double keysPerSecond = 30;
    /// The part of the motion to key, seconds from its first frame (end 0 or beyond: to its last).
    double startSeconds = 0;
    double endSeconds = 0;
    /// "linear" (slerp between keys) or a cubic kind of SceneTime.h ("catmull-rom": squad).
    std::string interpolation = "linear";
    /// Bone cylinders and joint spheres; their radius in mm (0: 1/60 of the figure's rest height).
    bool bones = true;
    double boneRadiusMm = 0;
    /// The most keys (joints × keys) the tree may hold: a guard against huge scenes.
    std::size_t maxKeys = 2'000'000;
};

/// What figureTree made, for reports.
struct FigureSummary {
    std::size_t joints = 0, keyedJoints = 0, keys = 0, bones = 0;
    double startSeconds = 0, endSeconds = 0, heightMm = 0;
};

/// The figure's subtree (nodes[0] its root group, id 0; the ids inside are its own, renumbered when
/// it is added to a scene). Fails for a skeleton that fails checkHierarchy, no frames, bad options
/// (a non-positive scale, a negative key rate, an empty or reversed time span) or more keys than
/// maxKeys.
Result<plugin::NodeTree> figureTree(const Motion& motion, const FigureOptions& options, FigureSummary* summary = nullptr);

}  // namespace isolab::animation
