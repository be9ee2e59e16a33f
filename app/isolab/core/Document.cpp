#include "Document.h"

#include "BackgroundJob.h"
#include "SceneDocument.h"
#include "SurfaceSource.h"
#include "isolab/geom/MeshPostProcess.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/VolumePreview.h"

#include <algorithm>

#include "isolab/plugin/SceneQuery.h"

namespace isolab::app {

namespace {

using plugin::kNoNode;
using plugin::NodeId;

bool sameLayer(const SurfaceLayer& a, const SurfaceLayer& b) {
    return a.id == b.id && a.name == b.name && a.level == b.level && a.colour == b.colour && a.opacity == b.opacity &&
           a.visible == b.visible && a.post == b.post && a.mesh == b.mesh && a.bakedLighting == b.bakedLighting;
}

}  // namespace

std::string absolutePath(const std::filesystem::path& path) {
    std::error_code ec;
    const auto absolute = std::filesystem::absolute(path, ec);
    return (ec ? path : absolute).lexically_normal().string();
}

Result<LoadedData> loadVolumeData(const std::filesystem::path& path, JobContext* job, const std::string& seriesUid, int volumeIndex,
                                  const volume::MemoryBudget& budget) {
    volume::ReadOptions options;
    options.budget = budget;
    options.seriesUid = seriesUid;
    options.volumeIndex = std::max(volumeIndex, 0);  // a 4-D file opens at its first volume
    if (job) options.progress = [job](double fraction, const char* stage) { return job->progress(fraction, stage); };
    auto loaded = volume::readVolumeWithinBudget(path, options);  // a preview when over the budget
    if (!loaded) {
        // The reader names the file; make sure of it, since the user sees only this line.
        auto diagnostics = loaded.diagnostics();
        const std::string text = loaded.errorText();
        if (text.find(path.filename().string()) == std::string::npos) {
            for (auto& d : diagnostics)
                if (d.location.empty()) d.location = path.string();
        }
        if (diagnostics.empty()) diagnostics.push_back({Severity::Error, "cannot be read", path.string()});
        return Result<LoadedData>::failure(std::move(diagnostics));
    }
    if (job && job->cancelled()) return Result<LoadedData>::failure("cancelled", path.string());

    LoadedData data;
    data.path = path;
    data.loaded = std::move(*loaded);
    if (job) job->progress(1.0, "intensity statistics");
    data.defaults = displayDefaults(data.loaded.volume);
    std::vector<Diagnostic> warnings;
    for (const auto& d : loaded.diagnostics()) {
        if (d.severity != Severity::Warning) continue;
        warnings.push_back(d);
        data.readerWarnings.push_back(d.text());
    }
    return Result<LoadedData>(std::move(data), std::move(warnings));
}

Result<Surface> extractSurface(const volume::Volume& volume, double level, const SurfacePostProcessing& post, JobContext* job) {
    auto done = volume::isosurfacePipeline(volume, surfacePipelineOptions(level, post, job));
    if (!done) return Result<Surface>::failureFrom(done);
    return Surface{std::move(done->mesh), level};
}

std::string datasetKey(const LoadedData& data) {
    const auto& metadata = data.loaded.volume.metadata;
    if (const auto it = metadata.find("SeriesInstanceUID"); it != metadata.end() && !it->second.empty()) return "uid:" + it->second;
    if (!data.loaded.selectedSeries.empty()) return "uid:" + data.loaded.selectedSeries;
    return "path:" + absolutePath(data.path);
}


Document::Document(QObject* parent) : QObject(parent) {
    // Every change of the scene, from any editor or an undo, is reflected in surfaces().
    m_observer = m_scene.addObserver([this](NodeId) {
        if (m_batch == 0) syncLayers();
    });
}

Document::~Document() { m_scene.removeObserver(m_observer); }

QString Document::displayName() const {
    if (!m_data) return {};
    return QString::fromStdString(m_data->path.filename().string());
}

NodeId Document::freshNodeId() { return reserveNodeId(m_scene); }

NodeId Document::volumeNode() const {
    const auto volumes = documentVolumeNodes(m_scene);
    return volumes.empty() ? kNoNode : volumes.front();
}

bool Document::volumeNodeMatches(const plugin::Node& node) const {
    if (!m_data || node.type != "volume" || !m_scene.contains(node.id)) return false;
    auto named = volumeNodeData(m_scene, node.id, {});
    return named && absolutePath(named->path) == absolutePath(m_data->path) &&
           (named->series.empty() || named->series == m_data->loaded.selectedSeries) &&
           named->volumeIndex == static_cast<int>(m_data->loaded.volume.report.volumeIndex);
}

void Document::setVolume(LoadedData data) {
    {
        Batch batch(*this);
        m_data = std::move(data);
        m_volumePayload = std::make_shared<const volume::Volume>(m_data->loaded.volume);  // shares the voxels
        for (NodeId old : documentVolumeNodes(m_scene)) (void)m_scene.extractTree(old);
        plugin::NodeTree node = volumeNodeTree(displayName().toStdString(), absolutePath(m_data->path), m_data->loaded.selectedSeries,
                                               static_cast<int>(m_data->loaded.volume.report.volumeIndex));
        node.nodes[0].volume = m_volumePayload;
        m_scene.assignIds(node);
        ISOLAB_CHECK(m_scene.insertTree(std::move(node), m_scene.rootId(), 0).ok());
    }
    m_measurements.clear();
    const auto& v = m_data->loaded.volume;
    const auto& d = v.dims();
    m_crosshairMm = v.geometry.patientFromVoxel(0.5 * double(d[0] - 1), 0.5 * double(d[1] - 1), 0.5 * double(d[2] - 1));
    m_windowLevel = {m_data->defaults.window, m_data->defaults.level};
    emit volumeChanged();
    emit surfacesChanged();
    emit measurementsChanged();
    emit windowLevelChanged();
    emit crosshairChanged();
}

void Document::attachVolumePayload() {
    const NodeId volume = volumeNode();
    if (volume == kNoNode || m_scene.node(volume).volume || !volumeNodeMatches(m_scene.node(volume))) return;
    (void)m_scene.setVolume(volume, m_volumePayload);
}

Status Document::attachLabelMapPayload() {
    if (!hasVolume()) return Ok{};
    return attachLabelMapFile(m_scene, volumeNode(), volume());
}

void Document::syncLayers() {
    std::vector<SurfaceLayer> layers;
    if (const NodeId volume = volumeNode(); volume != kNoNode)
        for (NodeId child : m_scene.node(volume).children) {
            if (m_scene.node(child).type != "mesh") continue;
            auto layer = layerFromNode(m_scene, child);
            if (layer) layers.push_back(std::move(*layer));  // scenes are checked as they come in (SceneDocument.h)
        }
    const bool same = layers.size() == m_surfaces.size() &&
                      std::equal(layers.begin(), layers.end(), m_surfaces.begin(), [](const auto& a, const auto& b) { return sameLayer(a, b); });
    if (!same) {
        m_surfaces = std::move(layers);
        emit surfacesChanged();
    }
    syncOverlay();
    syncLabelMap();
}

NodeId Document::overlayNode() const {
    const NodeId volume = volumeNode();
    return volume == kNoNode ? kNoNode : app::overlayNode(m_scene, volume);
}

bool Document::overlayNodeNames(const std::filesystem::path& folder, const std::string& series) const {
    const NodeId node = overlayNode();
    if (node == kNoNode) return false;
    auto named = volumeNodeData(m_scene, node, {});
    return named && absolutePath(named->path) == absolutePath(folder) && (named->series.empty() || named->series == series);
}

void Document::syncOverlay() {
    const NodeId node = overlayNode();
    std::shared_ptr<const volume::Volume> voxels = node == kNoNode ? nullptr : m_scene.node(node).volume;
    const bool visible = node == kNoNode || plugin::shownInScene(m_scene, node);
    if (voxels == m_overlay && visible == m_overlayVisible) return;
    m_overlay = std::move(voxels);
    m_overlayVisible = visible;
    emit overlayChanged();
}

NodeId Document::labelMapNode() const { return app::labelMapNode(m_scene, volumeNode()); }

void Document::syncLabelMap() {
    const NodeId node = labelMapNode();
    std::shared_ptr<const volume::Volume> voxels = node == kNoNode ? nullptr : m_scene.node(node).volume;
    // A map that is not the volume's (dims) is not shown: opening a session over other data.
    if (voxels && hasVolume() && voxels->dims() != volume().dims()) voxels = nullptr;
    const bool visible = node == kNoNode || plugin::shownInScene(m_scene, node);
    std::vector<SegmentInfo> segments = segmentsOf(m_scene, node);
    double opacity = 0.5;
    if (node != kNoNode)
        if (const auto* o = m_scene.node(node).property("opacity"); o && std::holds_alternative<double>(*o)) opacity = std::get<double>(*o);
    if (voxels == m_labelMap && visible == m_labelMapVisible && segments == m_segments && opacity == m_labelOpacity) return;
    m_labelMap = std::move(voxels);
    m_labelMapVisible = visible;
    m_segments = std::move(segments);
    m_labelOpacity = opacity;
    emit labelMapChanged();
}

const SurfaceLayer* Document::findSurface(int id) const {
    for (const auto& s : m_surfaces)
        if (s.id == id) return &s;
    return nullptr;
}

int Document::addSurface(SurfaceLayer layer, int index) {
    const NodeId volume = volumeNode();
    if (volume == kNoNode) return 0;
    Batch batch(*this);
    if (layer.id <= 0 || m_scene.contains(static_cast<NodeId>(layer.id))) layer.id = static_cast<int>(freshNodeId());
    const int id = layer.id;
    // The index among the layers is the index among the volume node's children (only layers there).
    const auto& children = m_scene.node(volume).children;
    const std::size_t at = index < 0 || static_cast<std::size_t>(index) > children.size() ? plugin::Scene::npos : static_cast<std::size_t>(index);
    ISOLAB_CHECK(m_scene.insertTree(layerTree(layer, freshNodeId()), volume, at).ok());
    return id;
}

std::optional<std::pair<SurfaceLayer, int>> Document::removeSurface(int id) {
    for (std::size_t i = 0; i < m_surfaces.size(); ++i) {
        if (m_surfaces[i].id != id) continue;
        auto layer = m_surfaces[i];
        const NodeId node = static_cast<NodeId>(id);
        const auto& siblings = m_scene.node(m_scene.node(node).parent).children;
        const auto index = static_cast<int>(std::find(siblings.begin(), siblings.end(), node) - siblings.begin());
        {
            Batch batch(*this);
            if (!m_scene.extractTree(node)) return std::nullopt;
        }
        return std::make_pair(std::move(layer), index);
    }
    return std::nullopt;
}

bool Document::replaceSurface(const SurfaceLayer& layer) {
    if (!findSurface(layer.id)) return false;
    const NodeId id = static_cast<NodeId>(layer.id);
    Batch batch(*this);
    const LayerProperties p = layerProperties(layer);
    const plugin::Node& node = m_scene.node(id);
    if (node.name != layer.name) (void)m_scene.rename(id, layer.name);
    (void)m_scene.setProperty(id, "parameters", plugin::Value(p.parameters));
    (void)m_scene.setProperty(id, "visible", plugin::Value(layer.visible));
    if (node.mesh != layer.mesh) (void)m_scene.setMesh(id, layer.mesh);
    auto material = plugin::ownMaterial(m_scene, m_scene.node(id));
    NodeId materialId = material && *material ? (*material)->id : kNoNode;
    if (materialId == kNoNode) {  // a layer of an older scene file without one: it gets its own
        plugin::NodeTree tree = plugin::singleNode("material", layer.name + " material");
        materialId = freshNodeId();
        tree.nodes[0].id = materialId;
        ISOLAB_CHECK(m_scene.insertTree(std::move(tree), id).ok());
        (void)m_scene.setProperty(id, "material", plugin::Value(plugin::NodeRef{materialId}));
    }
    (void)m_scene.setProperty(materialId, "diffuse", plugin::Value(p.diffuse));
    (void)m_scene.setProperty(materialId, "transparency", plugin::Value(p.transparency));
    return true;
}

void Document::setWindowLevel(const WindowLevel& wl) {
    if (wl == m_windowLevel) return;
    m_windowLevel = wl;
    emit windowLevelChanged();
}

int Document::addMeasurement(Measurement m, int index) {
    if (m.id <= 0) m.id = m_nextMeasurementId;
    m_nextMeasurementId = std::max(m_nextMeasurementId, m.id + 1);
    const int id = m.id;
    const auto size = static_cast<int>(m_measurements.size());
    const int at = index < 0 || index > size ? size : index;
    m_measurements.insert(m_measurements.begin() + at, std::move(m));
    emit measurementsChanged();
    return id;
}

std::optional<std::pair<Measurement, int>> Document::removeMeasurement(int id) {
    for (std::size_t i = 0; i < m_measurements.size(); ++i) {
        if (m_measurements[i].id != id) continue;
        auto m = std::move(m_measurements[i]);
        m_measurements.erase(m_measurements.begin() + static_cast<std::ptrdiff_t>(i));
        emit measurementsChanged();
        return std::make_pair(std::move(m), static_cast<int>(i));
    }
    return std::nullopt;
}

void Document::setCrosshairMm(const Vec3d& p) {
    if (p == m_crosshairMm) return;
    m_crosshairMm = p;
    emit crosshairChanged();
}

}  // namespace isolab::app
