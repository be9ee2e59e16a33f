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
/// - "interpolation": "step" (the value of the last key at or before t), "linear" (default),
///   "catmull-rom", "kochanek-bartels" or "bezier". Before the first key the first value holds,
///   after the last the last. The three cubic kinds pass through every key and are cubic Bezier
///   segments (P0 = v_k, P1 = v_k + out_k dt/3, P2 = v_k+1 - in_k+1 dt/3, P3 = v_k+1, evaluated by
///   libgeom's Bernstein basis) whose slopes in and out of a key (value per second) are:
///   - catmull-rom: (v_k+1 - v_k-1) / (t_k+1 - t_k-1), on unevenly spaced keys too; at the ends the
///     key is mirrored (v_-1 = 2 v_0 - v_1 one interval before), which makes the end slope one-sided.
///   - kochanek-bartels (Kochanek & Bartels 1984): with tension T, continuity C and bias B per key
///     (property "tcb": three numbers for every key, or three per key; default 0, 0, 0 which is
///     Catmull-Rom), out = ((1-T)(1-C)(1+B)/2 d_in + (1-T)(1+C)(1-B)/2 d_out) 2 / (dt_in + dt_out)
///     and in = ((1-T)(1+C)(1+B)/2 d_in + (1-T)(1-C)(1-B)/2 d_out) 2 / (dt_in + dt_out), d_in and
///     d_out the changes over the intervals before and after the key (their lengths dt): the paper's
///     adjustment for uneven key spacing. T = 1 stops at every key; C != 0 breaks the slope; B tilts
///     it toward the key before (B > 0) or after.
///   - bezier: the slopes are the key's handles, property "tangents": per key, the in slopes then
///     the out slopes (2 x width numbers per key); without "tangents", Catmull-Rom's slopes.
///   A cubic kind may overshoot the keys (a radius keyed 1, 0.1, 1 dips below 0.1); where that lands
///   outside the property's range the evaluated scene fails (below).
/// - Transforms interpolate by parts, never entry by entry (which would shear a rotation): each key
///   is split by polar decomposition into translation, rotation and stretch (M = T·R·S); the
///   translation and stretch are interpolated linearly and the rotation by quaternion slerp (the
///   shorter arc). Two neighbouring keys of opposite handedness (one mirrors) cannot be blended and
///   are refused unless interpolation is "step". With a cubic kind the translation and stretch
///   follow that kind's curve and the rotation Shoemake's squad (1985): consecutive keys on one
///   hemisphere, inner quaternions s_k = q_k exp(-(log(q_k^-1 q_k+1) + log(q_k^-1 q_k-1)) / 4)
///   (s = q at the ends), squad = slerp(slerp(q_k, q_k+1, u), slerp(s_k, s_k+1, u), 2u(1-u)): a
///   rotation whose angular velocity is continuous through evenly spaced keys (through unevenly
///   spaced ones its direction is, its speed scales with the intervals: squad's parameter is u, not
///   seconds). TCB and tangents do not apply to it; "tangents" are refused for transforms.
/// - A whole-number property stays whole (rounded to nearest). A true/false property ("visible"
///   whether or not the node stores it) switches at its keys: values 0 or 1, always step
///   interpolation (a baked mesh sequence shows one frame's node at a time this way). Text and
///   node references are not animated (refused, naming the node).
/// The evaluated scene must pass checkScene: a key outside a property's range is reported for the
/// node it lands on.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

enum class TrackInterpolation { Step, Linear, CatmullRom, KochanekBartels, Bezier };

/// An animation node read and checked against its parent.
struct AnimationTrack {
    NodeId node = kNoNode;    ///< the animation node
    NodeId target = kNoNode;  ///< its parent, whose property it animates
    std::string property;
    std::vector<double> times;
    std::vector<double> values;  ///< width numbers per key
    std::size_t width = 1;       ///< 1, 3, or 16 for "transform"; other lists their own length
    TrackInterpolation interpolation = TrackInterpolation::Linear;
    std::vector<double> tcb;       ///< kochanek-bartels: tension, continuity, bias of every key (3 per key)
    std::vector<double> tangents;  ///< bezier: per key, width in slopes then width out slopes (empty: automatic)
    bool boolean = false;          ///< a true/false property: keys 0 or 1, step
};

/// The name of an interpolation as the "interpolation" property spells it ("catmull-rom", ...).
const char* interpolationName(TrackInterpolation interpolation);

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
