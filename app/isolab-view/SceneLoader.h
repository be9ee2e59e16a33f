#pragma once
/// @file SceneLoader.h
/// @brief The document scene (plugin::Scene: an "isolab-scene" JSON file, or a file a plugin's scene
/// importer reads, such as the ray tracer's POV-Ray subset) turned into what isolab-view draws: one
/// mesh per visible drawable node in world coordinates with its material's diffuse colour, the
/// scene's camera and its lights.
///
/// Every visible node is drawn, placed by the product of the "transform" properties from the root
/// down (an invisible node hides its subtree): mesh payloads as they are (a primitive's only where
/// it lies where the exact shape does: the primitives plugin's --centre previews are already
/// translated); primitive nodes otherwise tessellated by libgeom (Primitives.h) at the node's
/// resolution, creases split for shading; csg nodes by libgeom's polygon CSG (CsgTree.h, OpenVDB
/// level sets at the node's voxel_size) of their children in order (the operands are used whatever
/// their own "visible" flag says; a raytracer.plane operand is its half-space as a box round the
/// other operands; the first operand's material colours the result); raytracer.plane as a quad
/// clipped to a cube of three times the radius of everything else (and the camera) about its
/// centre; raytracer.polygon triangulated by ear clipping. Nodes it cannot draw (raytracer.quadric,
/// sweeps without a mesh, curves, volumes, unknown types, CSG that fails) are warnings naming the
/// node. A node's colour is the diffuse colour of the material its "material" property refers to,
/// else its nearest ancestor's (as the ray tracer's DocumentScene reads materials). A mesh payload
/// with vertex colours is drawn in them instead; when its node's "baked_lighting" is true, unlit
/// (NamedMesh::unlit).
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "MeshSet.h"
#include "Renderer.h"
#include "isolab/geom/Result.h"

namespace isolab::plugin {
class PluginHost;
class Scene;
}  // namespace isolab::plugin

namespace isolab::view {

/// A camera node in world coordinates.
struct SceneCamera {
    std::array<float, 3> position{0, 0, 500}, target{0, 0, 0}, up{0, 1, 0};
    float fovYDeg = 30;  ///< vertical field of view
    std::string node;    ///< which node it came from, for messages
};

struct LoadedScene {
    std::vector<NamedMesh> meshes;
    std::optional<SceneCamera> camera;  ///< the first visible camera node
    std::vector<SceneLight> lights;     ///< every visible light (the renderer uses the first kMaxLights)
    std::vector<std::string> warnings;  ///< "FILE: /nodes/3 (name, type): what was not drawn"
    std::size_t objects = 0;            ///< drawable nodes drawn
};

struct SceneOptions {
    /// Replaces every csg node's voxel_size (mm) when set.
    std::optional<double> voxelSize;
    /// The time (s) the scene is shown at: its animation nodes evaluated there (SceneTime.h).
    double time = 0;
};

/// True for a file isolab-view reads as a scene rather than a mesh: a .json file (a document scene;
/// one of another format is refused with the reason), or an extension the loaded plugins' scene
/// importers claim. Mesh extensions (.ply, .stl, .obj, .off) are never scenes.
bool isSceneFile(const std::filesystem::path& path, const plugin::PluginHost& host);

/// Reads a document scene (JSON) or imports one with the registry's scene importer for the file's
/// extension. Fails (one message naming the file, and for JSON the JSON path) on unreadable or
/// invalid files and when no loaded importer reads the extension.
Result<LoadedScene> loadSceneFile(const std::filesystem::path& path, plugin::PluginHost& host, const SceneOptions& options = {});

/// The drawable content of @p scene; @p location names it in messages ("doc.json"). @p nodePointer
/// gives a node's JSON pointer ("/nodes/3") where the scene came from JSON (empty: by id and name).
Result<LoadedScene> drawableScene(const plugin::Scene& scene, const std::string& location,
                                  const std::vector<std::pair<std::uint64_t, std::string>>& nodePointer = {},
                                  const SceneOptions& options = {});

}  // namespace isolab::view
