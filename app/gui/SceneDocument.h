#pragma once
/// @file SceneDocument.h
/// @brief The clinical document's part of a scene file (issue 5): the open volume as a core
/// "volume" node (properties "path" and "series") under the root, whose children are one core
/// "mesh" node per isosurface layer: the layer's mesh as payload, properties source "isosurface",
/// algorithm "isolab.isosurface", parameters {"level": L, "smooth": N, "decimate": F}, visible, and
/// a "material" reference to a material node under the root with the layer's colour (linear RGB)
/// and transparency 1 − opacity. Renderers draw the meshes as the volume node's children; the app
/// reads them back as layers (meshes as saved, no re-extraction). Qt-free.

#include <string>
#include <vector>

#include "../core/ViewerState.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

namespace isolab::app {

/// The "algorithm" recorded on isosurface mesh nodes.
inline constexpr const char* kIsosurfaceAlgorithm = "isolab.isosurface";

/// A volume with its isosurface layers, as a scene file holds them.
struct SceneVolume {
    std::string path;    ///< the volume file or DICOM folder
    std::string series;  ///< the DICOM SeriesInstanceUID; empty: none (or the reader's default)
    std::string name;    ///< the volume node's name
    std::vector<SurfaceLayer> layers;  ///< in display order (read back: ids 0)
};

/// Adds @p volume to @p scene: the volume node with its mesh children under the root, then one
/// material node per layer under the root. Layers without a mesh are left out.
Status addVolumeNodes(plugin::Scene& scene, const SceneVolume& volume);

/// The volume nodes of a scene that the app opens as its document: the root's "volume" children.
std::vector<plugin::NodeId> documentVolumeNodes(const plugin::Scene& scene);

/// Reads a volume node back: its path and series, and one layer per "mesh" child with a mesh
/// payload (level, smoothing and decimation from "parameters", colour and opacity from its
/// material, visibility). Other children are skipped with a warning; a bad "parameters" text fails.
Result<SceneVolume> volumeFromNode(const plugin::Scene& scene, plugin::NodeId id);

/// The nodes of @p scene without the document's: the subtrees of @p volumes and the material
/// nodes that only those subtrees refer to (the root's children list updated); parents first.
std::vector<plugin::Node> nodesWithout(const plugin::Scene& scene, const std::vector<plugin::NodeId>& volumes);

/// sRGB display colour component <-> linear RGB (the 3-D view draws display colours, renderers
/// take linear ones).
double linearFromDisplay(double c);
double displayFromLinear(double c);

}  // namespace isolab::app
