#pragma once
/// @file SceneFile.h
/// @brief Scenes saved and loaded as versioned JSON. Writes are atomic (a failure keeps the old
/// file). A file of a newer format version than this build reads is refused with a message, never
/// guessed at; nodes of types no loaded plugin knows are kept as they are (with a warning) so that
/// saving again does not lose them.
///
/// Format (version 1):
/// { "format": "isolab-scene", "version": 1, "generator": "...", "root": 1, "next_id": 9,
///   "nodes": [ { "id": 1, "type": "group", "name": "Scene", "children": [2, 3],
///                "properties": { "visible": true, ... },
///                "mesh": { "positions": [x,y,z,...], "normals": [...], "triangles": [a,b,c,...] } } ] }
/// Property values: booleans, integers, reals, strings, arrays of reals (Vec3, lists) and
/// {"node": id} for node references. Reals are written with enough digits to read back exactly.

#include <filesystem>
#include <string>
#include <string_view>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

class NodeTypes;

inline constexpr int kSceneFormatVersion = 1;
inline constexpr const char* kSceneFormatName = "isolab-scene";

/// The scene as JSON text (stable: same scene, same bytes).
std::string sceneToJson(const Scene& scene);

/// Parses a scene. @p location names the source in diagnostics (a file name); errors carry the
/// JSON path ("scene.json: /nodes/2/children/0: no node with id 7"). With @p types, properties of
/// known types are validated and typed by their specs; unknown types give a warning.
Result<Scene> sceneFromJson(std::string_view text, const std::string& location = "scene", const NodeTypes* types = nullptr);

/// Writes atomically; fails with a message naming the file.
Status saveScene(const Scene& scene, const std::filesystem::path& path);
Result<Scene> loadScene(const std::filesystem::path& path, const NodeTypes* types = nullptr);

}  // namespace isolab::plugin
