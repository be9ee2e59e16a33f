#include "core/LabelMapDocument.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include "isolab/volume/VolumeIO.h"

namespace isolab::app {

using nlohmann::json;
using plugin::kNoNode;
using plugin::NodeId;

std::array<double, 3> defaultSegmentColour(volume::Label label) {
    // Distinct, not too dark or light over grey anatomy (the first twelve as ITK-SNAP/Slicer users expect:
    // red, green, blue, yellow, cyan, magenta...).
    static constexpr std::array<std::array<double, 3>, 12> kPalette{{{0.90, 0.20, 0.20}, {0.25, 0.80, 0.30}, {0.25, 0.45, 0.95},
                                                                     {0.95, 0.85, 0.20}, {0.20, 0.85, 0.90}, {0.85, 0.30, 0.85},
                                                                     {0.95, 0.55, 0.15}, {0.60, 0.40, 0.85}, {0.55, 0.85, 0.55},
                                                                     {0.95, 0.60, 0.70}, {0.60, 0.75, 0.95}, {0.80, 0.70, 0.45}}};
    if (label >= 1 && label <= kPalette.size()) return kPalette[label - 1u];
    // Golden-angle hues at full saturation, value 0.9.
    const double h = std::fmod(static_cast<double>(label) * 137.508, 360.0) / 60.0;
    const double x = 0.9 * (1 - std::abs(std::fmod(h, 2.0) - 1));
    const int sector = static_cast<int>(h) % 6;
    static constexpr int kOrder[6][3] = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}, {2, 1, 0}, {1, 2, 0}, {0, 2, 1}};
    std::array<double, 3> c{};
    c[static_cast<std::size_t>(kOrder[sector][0])] = 0.9;
    c[static_cast<std::size_t>(kOrder[sector][1])] = x;
    c[static_cast<std::size_t>(kOrder[sector][2])] = 0.1;
    return c;
}

SegmentInfo defaultSegment(volume::Label label) { return {label, "Segment " + std::to_string(label), defaultSegmentColour(label), true}; }

std::string segmentsToText(const std::vector<SegmentInfo>& segments) {
    json a = json::array();
    for (const auto& s : segments)
        a.push_back({{"label", s.label}, {"name", s.name}, {"colour", s.colour}, {"visible", s.visible}});
    return a.dump();
}

Result<std::vector<SegmentInfo>> segmentsFromText(const std::string& text) {
    using R = Result<std::vector<SegmentInfo>>;
    const json a = json::parse(text, nullptr, false);
    if (!a.is_array()) return R::failure("the segments are not a JSON array");
    std::vector<SegmentInfo> out;
    std::set<int> seen;
    for (const auto& s : a) {
        if (!s.is_object() || !s.contains("label") || !s["label"].is_number_integer()) return R::failure("a segment without an integer label");
        const auto label = s["label"].get<int64_t>();
        if (label < 1 || label > 65535) return R::failure("segment label " + std::to_string(label) + " is not 1 to 65535");
        if (!seen.insert(static_cast<int>(label)).second) return R::failure("segment label " + std::to_string(label) + " is listed twice");
        SegmentInfo info = defaultSegment(static_cast<volume::Label>(label));
        if (s.contains("name") && s["name"].is_string()) info.name = s["name"].get<std::string>();
        if (s.contains("colour") && s["colour"].is_array() && s["colour"].size() == 3) {
            for (std::size_t c = 0; c < 3; ++c)
                if (s["colour"][c].is_number()) info.colour[c] = std::clamp(s["colour"][c].get<double>(), 0.0, 1.0);
        }
        if (s.contains("visible") && s["visible"].is_boolean()) info.visible = s["visible"].get<bool>();
        out.push_back(info);
    }
    return out;
}

NodeId labelMapNode(const plugin::Scene& scene, NodeId volume) {
    if (volume == kNoNode || !scene.contains(volume)) return kNoNode;
    for (NodeId child : scene.node(volume).children)
        if (scene.node(child).type == "labelmap") return child;
    return kNoNode;
}

std::vector<SegmentInfo> segmentsOf(const plugin::Scene& scene, NodeId id) {
    if (id == kNoNode || !scene.contains(id)) return {};
    const auto* text = scene.node(id).property("segments");
    if (!text || !std::holds_alternative<std::string>(*text)) return {};
    auto segments = segmentsFromText(std::get<std::string>(*text));
    return segments ? *segments : std::vector<SegmentInfo>{};
}

plugin::NodeTree labelMapNodeTree(std::shared_ptr<const volume::Volume> voxels, const std::vector<SegmentInfo>& segments, double opacity) {
    plugin::NodeTree tree = plugin::singleNode("labelmap", "Segmentation", {{"segments", segmentsToText(segments)}, {"opacity", opacity}});
    tree.nodes[0].volume = std::move(voxels);
    return tree;
}

SetLabelsCommand::SetLabelsCommand(NodeId id, std::shared_ptr<const volume::Volume> voxels, std::string text)
    : m_id(id), m_voxels(std::move(voxels)), m_text(std::move(text)) {}

SetLabelsCommand::SetLabelsCommand(NodeId id, std::shared_ptr<const volume::Volume> voxels, std::vector<SegmentInfo> segments, std::string text)
    : m_id(id), m_voxels(std::move(voxels)), m_segments(segmentsToText(segments)), m_text(std::move(text)) {}

Status SetLabelsCommand::redo(plugin::Scene& scene) {
    if (!scene.contains(m_id) || scene.node(m_id).type != "labelmap") return Status::failure("the label map node is gone");
    if (m_segments) {
        auto old = scene.setProperty(m_id, "segments", plugin::Value(*m_segments));
        if (!old) return Status::failureFrom(old);
        if (*old && std::holds_alternative<std::string>(**old)) m_oldSegments = std::get<std::string>(**old);
    }
    auto old = scene.setVolume(m_id, m_voxels);
    if (!old) return Status::failureFrom(old);
    m_old = *old;
    return Ok{};
}

void SetLabelsCommand::undo(plugin::Scene& scene) {
    ISOLAB_CHECK(scene.setVolume(m_id, m_old).ok());
    if (m_segments) (void)scene.setProperty(m_id, "segments", m_oldSegments ? std::optional<plugin::Value>(*m_oldSegments) : std::nullopt);
}

Status attachLabelMapFile(plugin::Scene& scene, NodeId volumeNode, const volume::Volume& image, const std::filesystem::path& folder) {
    const NodeId node = labelMapNode(scene, volumeNode);
    if (node == kNoNode || scene.node(node).volume) return Ok{};
    const auto* path = scene.node(node).property("path");
    if (!path || !std::holds_alternative<std::string>(*path)) return Ok{};
    std::filesystem::path file(std::get<std::string>(*path));
    if (file.is_relative() && !folder.empty()) file = folder / file;
    auto labels = volume::readLabelMap(file, image);
    if (!labels) return Status::failureFrom(labels);
    (void)scene.setVolume(node, std::make_shared<const volume::Volume>(std::move(*labels)));
    return Ok{};
}

std::string labelMapSidecarName(const std::filesystem::path& sessionFile, const volume::Volume& labels) {
    uint64_t h = 1469598103934665603ull;
    const auto* bytes = static_cast<const unsigned char*>(labels.data());
    for (std::size_t i = 0, n = labels.sizeBytes(); i < n; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
    for (auto d : labels.dims())
        for (int b = 0; b < 8; ++b) h = (h ^ ((static_cast<uint64_t>(d) >> (8 * b)) & 0xff)) * 1099511628211ull;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    return sessionFile.filename().string() + ".labels-" + hex + ".nrrd";
}

}  // namespace isolab::app
