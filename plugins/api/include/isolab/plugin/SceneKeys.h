#pragma once
/// @file SceneKeys.h
/// @brief Editing animation keys (SceneTime.h) as commands: set a key of any numeric property of
/// a node at a time t from the property's stored value, delete one, list them, step between them.
/// The timeline of the app and isolab-cli use these same functions. Qt-free.
///
/// A node's keys of one property live in its animation child whose "property" names it (the first
/// such child; a new one, named "<property> keys", is made for the first key). Setting a key at a
/// time that already has one (within kKeyTimeTolerance) replaces its value; deleting a track's
/// last key removes the animation node. New tracks interpolate by Catmull-Rom (squad for
/// transforms): smooth through every key; the track's "interpolation" can be changed after.

#include <memory>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

/// Two key times closer than this (seconds) are the same key.
inline constexpr double kKeyTimeTolerance = 1e-6;

/// The node's animation child that animates @p property, or kNoNode.
NodeId trackOf(const Scene& scene, NodeId node, const std::string& property);

/// The properties of @p node that can be keyed: "transform" and "visible" first, then its
/// numbers, whole numbers, true/false values, 3-vectors and lists of numbers, by name.
std::vector<std::string> keyableProperties(const Scene& scene, NodeId node);

/// The key times of @p node's @p property (empty: not animated).
std::vector<double> keyTimes(const Scene& scene, NodeId node, const std::string& property);

/// A command that keys @p property of @p node at @p time with the property's stored value
/// (transform: the identity when the node has none; visible: true; true/false as 1 or 0). Fails, naming the node, for a missing node,
/// a property that cannot be animated or a non-finite time; the command itself changes nothing
/// when its redo fails.
Result<std::unique_ptr<Command>> setKeyCommand(const Scene& scene, NodeId node, const std::string& property, double time);
/// The same with the key's value given (as many finite numbers as the property holds: 16 for a
/// transform), for tools that compute poses (inverse kinematics).
Result<std::unique_ptr<Command>> setKeyCommand(const Scene& scene, NodeId node, const std::string& property, double time,
                                               const std::vector<double>& value);

/// A command that moves the key of @p property of @p node at @p from to @p to seconds, with its
/// value replaced by @p value when that is not empty (as many finite numbers as the key holds).
/// The key keeps its own Kochanek-Bartels parameters and Bezier handles when it passes other keys:
/// every per-key list of the track is reordered with it. Fails, changing nothing, when there is no
/// key at @p from, @p to is not finite or another key already sits at @p to.
Result<std::unique_ptr<Command>> moveKeyCommand(const Scene& scene, NodeId node, const std::string& property, double from, double to,
                                                const std::vector<double>& value = {});

/// A command that deletes the key of @p property of @p node at @p time (fails when there is none).
Result<std::unique_ptr<Command>> deleteKeyCommand(const Scene& scene, NodeId node, const std::string& property, double time);

}  // namespace isolab::plugin
