#pragma once
/// @file SceneTime.h
/// @brief The scene at a time t: animation tracks are scene nodes, and every consumer that renders
/// or reads an animated scene asks sceneAtTime for the static scene at t, then reads that through
/// SceneQuery.h like any other. Qt- and VTK-free.
///
/// An "animation" node (a core type) animates one property of its parent:
/// - "property": the key it animates: a number ("radius", "intensity"), a 3-vector ("diffuse",
///   "position") or "transform" (16 numbers, row-major). Any numeric property of any node.
/// - "times": the key times in seconds, finite and strictly increasing (at least one).
/// - "values": the keys' values one after another: one number per key for a number, three for a
///   3-vector, sixteen for a transform (each a valid transform by SceneQuery.h's rule).
/// - "interpolation": "step" (the value of the last key at or before t) or "linear" (default).
///   Before the first key the first value holds, after the last the last.
/// - Transforms interpolate by parts, never entry by entry (which would shear a rotation): each key
///   is split by polar decomposition into translation, rotation and stretch (M = T·R·S); the
///   translation and stretch are interpolated linearly and the rotation by quaternion slerp (the
///   shorter arc). Two neighbouring keys of opposite handedness (one mirrors) cannot be blended and
///   are refused unless interpolation is "step".
/// - A whole-number property stays whole (rounded to nearest); text and true/false are not
///   animated (refused, naming the node).
/// The evaluated scene must pass checkScene: a key outside a property's range is reported for the
/// node it lands on. The animation plugin adds its curves (Catmull-Rom, Kochanek-Bartels, Bezier,
/// squad) to this same node type.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

enum class TrackInterpolation { Step, Linear };

/// An animation node read and checked against its parent.
struct AnimationTrack {
    NodeId node = kNoNode;    ///< the animation node
    NodeId target = kNoNode;  ///< its parent, whose property it animates
    std::string property;
    std::vector<double> times;
    std::vector<double> values;  ///< width numbers per key
    std::size_t width = 1;       ///< 1, 3, or 16 for "transform"; other lists their own length
    TrackInterpolation interpolation = TrackInterpolation::Linear;
};

/// Reads an animation node (fails, naming it, for a bad track or a property that cannot be animated).
Result<AnimationTrack> trackFromNode(const Scene& scene, const Node& animation);
/// The track's value at @p time (the kind of the target's current value: a number, a whole number,
/// a 3-vector or a list).
Result<Value> trackValueAt(const Scene& scene, const AnimationTrack& track, double time);

/// The first and last key times of every animation node (nullopt: nothing is animated).
std::optional<std::pair<double, double>> animationRange(const Scene& scene);

/// The scene at @p time: a detached copy (no observers) in which every animated property holds its
/// value at t; the animation nodes stay (so the copy can be evaluated again). Fails with the first
/// bad track, or the first node the evaluated values make invalid (checkScene). A scene without
/// animation nodes comes back unchanged.
Result<Scene> sceneAtTime(const Scene& scene, double time);

}  // namespace isolab::plugin
