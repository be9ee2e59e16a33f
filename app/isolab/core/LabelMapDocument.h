#pragma once
/// @file LabelMapDocument.h
/// @brief How a volume's segmentation lives in the one scene: a core "labelmap" child of the volume
/// node, its uint16 label map (Segmentation.h, the volume's geometry) as the node's volume payload,
/// the segments' names, colours and visibility in its "segments" property (JSON text), the fill
/// opacity in "opacity". Every edit replaces the payload through SetLabelsCommand (one undo step,
/// the old map kept: label maps are shared, never changed in place). Sessions save the voxels in a
/// sidecar file named by the node's "path" (volume::writeLabelMap: NRRD, on a unit grid for a gapped
/// image). Qt-free.

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Scene.h"
#include "isolab/volume/Segmentation.h"

namespace isolab::app {

struct SegmentInfo {
    volume::Label label = 1;
    std::string name;
    std::array<double, 3> colour{1, 0, 0};  ///< display sRGB in [0, 1]
    bool visible = true;
    bool operator==(const SegmentInfo&) const = default;
};

/// A distinct colour for a new segment (a palette of twelve, then golden-angle hues).
std::array<double, 3> defaultSegmentColour(volume::Label label);
/// "Segment N" with a default colour.
SegmentInfo defaultSegment(volume::Label label);

/// The "segments" text of a label map node and back. Reading fails, with the reason, on text that
/// is not an array of segments (label 1..65535, unique).
std::string segmentsToText(const std::vector<SegmentInfo>& segments);
Result<std::vector<SegmentInfo>> segmentsFromText(const std::string& text);

/// The label map of volume node @p volume: its first "labelmap" child (kNoNode: none).
plugin::NodeId labelMapNode(const plugin::Scene& scene, plugin::NodeId volume);
/// The segments of label map node @p id (none when its text is bad).
std::vector<SegmentInfo> segmentsOf(const plugin::Scene& scene, plugin::NodeId id);

/// The one-node tree of a label map node (id 0) with @p voxels and @p segments.
plugin::NodeTree labelMapNodeTree(std::shared_ptr<const volume::Volume> voxels, const std::vector<SegmentInfo>& segments,
                                  double opacity = 0.5);

/// Replaces a label map node's voxels (the old ones kept for undo), and optionally its segments.
class SetLabelsCommand : public plugin::Command {
public:
    SetLabelsCommand(plugin::NodeId id, std::shared_ptr<const volume::Volume> voxels, std::string text);
    SetLabelsCommand(plugin::NodeId id, std::shared_ptr<const volume::Volume> voxels, std::vector<SegmentInfo> segments, std::string text);
    std::string text() const override { return m_text; }
    Status redo(plugin::Scene& scene) override;
    void undo(plugin::Scene& scene) override;

private:
    plugin::NodeId m_id;
    std::shared_ptr<const volume::Volume> m_voxels, m_old;
    std::optional<std::string> m_segments, m_oldSegments;
    std::string m_text;
};

/// Gives the label map child of @p volumeNode its voxels from its "path" (relative paths are
/// @p folder's) when it has none; nothing to do without one. Fails naming the file (the scene
/// unchanged).
Status attachLabelMapFile(plugin::Scene& scene, plugin::NodeId volumeNode, const volume::Volume& image, const std::filesystem::path& folder = {});

/// The sidecar name of a session's label map: "<session file name>.labels-<16 hex>.nrrd" (the hex:
/// FNV-1a 64 of the voxels, so a failed save never overwrites the file the old session names).
std::string labelMapSidecarName(const std::filesystem::path& sessionFile, const volume::Volume& labels);

}  // namespace isolab::app
