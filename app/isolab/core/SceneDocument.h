#pragma once
/// @file SceneDocument.h
/// @brief How the document's clinical content lives in the one scene (Document::scene()): the open
/// volume is a core "volume" node under the root (properties "path", "series", "volume_index"),
/// and each isosurface layer is one "mesh" child of it: the layer's mesh as payload, properties
/// source "isosurface", algorithm "isolab.isosurface", parameters {"level": L, "smooth": N,
/// "decimate": F, "largest": B}, visible, and a "material" reference to its own material child
/// (the layer's colour as linear RGB diffuse, transparency 1 − opacity, the 3-D view's specular
/// term). Renderers draw the meshes as the volume node's children; scene files and sessions save
/// them as they are (meshes as saved, no re-extraction). Qt-free.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ViewerState.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

namespace isolab::app {

/// The "algorithm" recorded on isosurface mesh nodes.
inline constexpr const char* kIsosurfaceAlgorithm = "isolab.isosurface";

/// The root's "volume" children, in order (the document shows the first).
std::vector<plugin::NodeId> documentVolumeNodes(const plugin::Scene& scene);

/// A fresh node id of @p scene for a node still to be inserted (layers being extracted, a layer's
/// material); ids handed out this way are never reused.
plugin::NodeId reserveNodeId(plugin::Scene& scene);

/// What a volume node names: its file or DICOM folder, series and 4-D index.
struct VolumeNodeData {
    std::filesystem::path path;  ///< relative paths resolved against the folder given, normalised
    std::string series;
    int volumeIndex = 0;
};
/// Reads volume node @p id; a relative "path" is @p folder's (the scene or session file's). Fails,
/// naming the node, for properties of the wrong kind or no path.
Result<VolumeNodeData> volumeNodeData(const plugin::Scene& scene, plugin::NodeId id, const std::filesystem::path& folder);

/// The one-node tree of a volume node (id 0) for a file or DICOM folder, series and 4-D index.
plugin::NodeTree volumeNodeTree(const std::string& name, const std::string& path, const std::string& series, int volumeIndex);

/// The overlay of volume node @p volume (an RT dose on its CT): its first "overlay" child
/// (properties "path", "series", "volume_index" as a volume node's; its voxels as payload once
/// read). kNoNode: none.
plugin::NodeId overlayNode(const plugin::Scene& scene, plugin::NodeId volume);

/// The one-node tree of an overlay node (id 0) for series @p series of a DICOM folder (or a file),
/// with @p voxels as its payload.
plugin::NodeTree overlayNodeTree(const std::string& name, const std::string& path, const std::string& series,
                                 std::shared_ptr<const volume::Volume> voxels);

/// A layer's subtree: the mesh node (id layer.id, which must be unused) and its material child
/// (id @p materialId). Layers without a mesh get a mesh node without payload.
plugin::NodeTree layerTree(const SurfaceLayer& layer, plugin::NodeId materialId);

/// Whether @p id is an isosurface layer: a "mesh" child of one of the root's volume nodes.
bool isLayerNode(const plugin::Scene& scene, plugin::NodeId id);

/// Reads a layer back from its mesh node: name, mesh, visibility, baked lighting, level, smoothing,
/// decimation and largest-component from "parameters", colour and opacity from its material (its
/// own reference, wherever the material node is). The id is the node's. A bad "parameters" text fails, naming the
/// node; a node that records no level gets level 0 with a warning.
Result<SurfaceLayer> layerFromNode(const plugin::Scene& scene, plugin::NodeId id);

/// The properties layerTree() writes for @p layer: what changes when a layer is edited.
struct LayerProperties {
    std::string parameters;  ///< the "parameters" JSON text
    plugin::Vec3 diffuse{};  ///< linear RGB
    double transparency = 0;
};
LayerProperties layerProperties(const SurfaceLayer& layer);

/// sRGB display colour component <-> linear RGB (the 3-D view draws display colours, renderers
/// take linear ones).
double linearFromDisplay(double c);
double displayFromLinear(double c);

}  // namespace isolab::app
