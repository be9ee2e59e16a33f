#pragma once
/// @file SceneFile.h
/// @brief Scenes saved and loaded as versioned JSON: the application's one session format. Writes
/// are atomic (a failure keeps the old file and its mesh files). A file of a newer format version
/// than this build reads is refused with a message, never guessed at; nodes of types no loaded
/// plugin knows are kept as they are (with a warning) so that saving again does not lose them.
///
/// Format (version 1):
/// { "format": "isolab-scene", "version": 1, "generator": "...", "root": 1, "next_id": 9,
///   "nodes": [ { "id": 1, "type": "group", "name": "Scene", "children": [2, 3],
///                "properties": { "visible": true, ... },
///                "mesh": { "positions": [x,y,z,...], "normals": [...], "triangles": [a,b,c,...] } } ] }
/// ("colours": [r,g,b,...] in the mesh: version 3, below).
/// Property values: booleans, integers, reals, strings, arrays of reals (Vec3, lists) and
/// {"node": id} for node references. Reals are written with enough digits to read back exactly.
///
/// Versions 2 and 3 add features; the "version" written is the lowest that reads the file: 1 when
/// it has none of them (byte for byte what version 1 wrote), 2 when it has mesh files or a
/// workspace, 3 when a mesh has vertex colours. Each version reads every earlier one.
///
/// Version 2:
/// - Mesh sidecar files: a node's "mesh" may be
///   {"file": "<file name>.payload/mesh-<16 hex>.ply", "triangles": M, "vertices": N}: the mesh in
///   a binary little-endian PLY file (geom::writeMesh; float32 positions and normals, so they read
///   back bit for bit) in the folder "<scene file name>.payload" beside the scene file. The hex is
///   FNV-1a 64 of the mesh: vertex count, triangle count (uint64 each), then the positions,
///   normals (when it has them), colours (when it has them, version 3) and triangles as
///   little-endian float32 / uint32. Identical meshes share one file, and a file already there
///   with the expected size is not written again.
///   A mesh without triangles, or with a triangle that repeats a corner (PLY readers drop those),
///   stays inline. Corner normals are not saved (nor in version 1).
/// - "workspace": any JSON object, the application's own block (views, window/level, ...), kept as
///   its text. isolab-view, isolab-cli and the plugins ignore it.
///
/// Version 3: vertex colours (geom::TriangleMesh::colours, linear RGB), read back bit for bit.
/// - Inline: "colours": [r,g,b,...] beside "positions", one triple per position (written only for a
///   mesh that has colours). A file of version 1 or 2 with "colours" is refused.
/// - Mesh files: `property float red/green/blue` after the normals, the linear float32 values
///   (geom::PlyColours::LinearFloat, not the usual 8-bit sRGB, which would quantise them). A mesh
///   with a colour component outside [0, 1] (or NaN) stays inline, as the PLY reader clamps.
/// An older Isolab refuses a version 3 file rather than drop its colours on the next save.
///
/// A mesh file reference is read only when it is relative, two names joined by '/': a folder whose
/// name ends in ".payload" directly beside the scene file (any such folder, so a scene file renamed
/// without its folder still opens) and a file name "mesh-*.ply"; no "." or "..", no control
/// characters. Its size must fit its counts (refused before reading when not, and above 4 GiB), and
/// the PLY's vertex and triangle counts must be the scene's. Errors are located at
/// "<scene file>: /nodes/<i>/mesh/file" and name the mesh file ("the mesh file
/// 'a.json.payload/mesh-….ply' is missing").
///
/// A save writes the mesh files it needs first, then the scene file (atomically), then deletes the
/// files "mesh-*.ply" of its own payload folder that the new scene file does not name (older
/// versions). When any step before the rename fails it deletes the mesh files it created: the old
/// scene file and its mesh files stay as they were. Copy a session with its payload folder: a copy
/// of the scene file alone names the original's folder, whose old files the original's next save
/// deletes.

#include <filesystem>
#include <string>
#include <string_view>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

class NodeTypes;

inline constexpr int kSceneFormatVersion = 3;  ///< the newest version read
inline constexpr const char* kSceneFormatName = "isolab-scene";

/// A scene file's contents: the scene, and the application's workspace block (the text of a JSON
/// object: views, window/level, ...; empty when the file has none). isolab-view and the CLI ignore it.
struct SceneFileContents {
    Scene scene;
    std::string workspace = {};  // "= {}": no -Wmissing-field-initializers for {.meshSidecars = true}
};

struct SceneWriteOptions {
    /// Meshes go to sidecar files (binary little-endian PLY) in the folder "<file name>.payload"
    /// beside the file, referenced by relative path; false: inline as in version 1.
    bool meshSidecars = false;
    /// The text of a JSON object written as the file's "workspace" (empty: none). Must parse as a
    /// JSON object, else saveScene fails.
    std::string workspace = {};  // "= {}": no -Wmissing-field-initializers for {.meshSidecars = true}
};

/// The scene as JSON text with inline meshes and no workspace: version 1 (3 when a mesh has vertex
/// colours), stable (same scene, same bytes).
std::string sceneToJson(const Scene& scene);

/// Parses a scene. @p location names the source in diagnostics (a file name); errors carry the
/// JSON path ("scene.json: /nodes/2/children/0: no node with id 7"). With @p types, properties of
/// known types are validated and typed by their specs; unknown types give a warning. Mesh file
/// references are an error (there is no folder to read them from); a workspace is dropped.
Result<Scene> sceneFromJson(std::string_view text, const std::string& location = "scene", const NodeTypes* types = nullptr);

/// Parses a scene file's text: as sceneFromJson, with the workspace, and with mesh file references
/// read relative to @p baseDir (the scene file's folder; empty: references are an error).
Result<SceneFileContents> sceneFileFromJson(std::string_view text, const std::string& location, const NodeTypes* types,
                                            const std::filesystem::path& baseDir);

/// Writes the scene (and its mesh files, with @p options.meshSidecars) as described above; fails
/// with a message naming the file, leaving the old file and its mesh files as they were.
/// Warnings (on success): old mesh files that could not be deleted.
Status saveScene(const Scene& scene, const std::filesystem::path& path, const SceneWriteOptions& options = {});

/// Reads a scene file of version 1 to 3 (its workspace dropped).
Result<Scene> loadScene(const std::filesystem::path& path, const NodeTypes* types = nullptr);
/// Reads a scene file of version 1 to 3 with its workspace; mesh files relative to its folder.
Result<SceneFileContents> loadSceneFile(const std::filesystem::path& path, const NodeTypes* types = nullptr);

}  // namespace isolab::plugin
