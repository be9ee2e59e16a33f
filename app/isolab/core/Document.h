#pragma once
/// @file Document.h
/// @brief What the application has open: the one scene (plugin::Scene) that every panel, view and
/// renderer reads, the loaded volume (with its geometry report and display defaults) and the view
/// state (window/level, crosshair, measurements). Qt signals, no VTK; views observe it.
///
/// The open volume and its isosurfaces are nodes of the scene (SceneDocument.h): the volume node
/// under the root, each isosurface layer a mesh child of it. surfaces() is the layers as read from
/// those nodes, so an edit made anywhere (a layer panel, the Scene dock, an undo, an opened scene
/// file or session) shows everywhere. The window's one undo stack records every change.
///
/// The document changes only on success: a failed load or extraction leaves it as it was.

#include <QObject>
#include <QString>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "DisplayDefaults.h"
#include "LabelMapDocument.h"
#include "ViewerState.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/plugin/Scene.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::app {

class JobContext;

/// A volume read from disk, ready to be shown.
struct LoadedData {
    volume::LoadedVolume loaded;
    DisplayDefaults defaults;
    std::filesystem::path path;
    std::vector<std::string> readerWarnings;  ///< warnings of the read besides the geometry report's
};

/// An isosurface of the document's volume.
struct Surface {
    geom::TriangleMesh mesh;
    double level = 0;  ///< volume units
};

/// An absolute, normalised form of @p path (as it is when it cannot be made absolute): how volume
/// and overlay nodes name their files, so two spellings of one file compare equal.
std::string absolutePath(const std::filesystem::path& path);

/// Reads a volume file or DICOM folder and computes its display defaults (worker thread safe).
/// The error text is the reader's diagnostic (what isolab-cli prints), always naming the path.
/// seriesUid picks a DICOM series of a folder (empty: the reader's default, the largest).
/// volumeIndex: which 3-D volume of a 4-D file (fMRI, diffusion, 4-D CT phases); 0 for 3-D files.
/// budget: a file over it opens as a downsampled preview when it can be streamed, else fails naming
/// the sizes (volume::readVolumeWithinBudget; surfaces then come from the file, SurfaceSource.h).
Result<LoadedData> loadVolumeData(const std::filesystem::path& path, JobContext* job = nullptr, const std::string& seriesUid = {},
                                  int volumeIndex = 0, const volume::MemoryBudget& budget = {});

/// The key under which per-dataset settings (window/level) are remembered: the DICOM
/// SeriesInstanceUID when there is one, else the absolute data path.
std::string datasetKey(const LoadedData& data);

/// The GUI's isosurface method: isolab-cli iso's default, so both give the same triangles.
inline constexpr volume::IsoMethod kSurfaceMethod = volume::IsoMethod::MC33;

/// Extracts the isosurface at a level with isolab-cli's default method (MC33, as `isolab-cli iso`),
/// then smooths and decimates it as post asks, with the same library calls and order as the CLI
/// (worker thread safe).
Result<Surface> extractSurface(const volume::Volume& volume, double level, const SurfacePostProcessing& post = {},
                               JobContext* job = nullptr);

class Document : public QObject {
    Q_OBJECT
public:
    explicit Document(QObject* parent = nullptr);
    ~Document() override;

    bool hasVolume() const { return m_data.has_value(); }
    /// The caller checks hasVolume().
    const LoadedData& data() const { return *m_data; }
    const volume::Volume& volume() const { return m_data->loaded.volume; }
    QString displayName() const;

    /// Replaces the volume: its node replaces the old volume node (and its layers) in the scene, the
    /// other nodes stay; measurements are dropped, the crosshair goes to the volume's centre and the
    /// window/level to the data's defaults.
    void setVolume(LoadedData data);

    /// The one scene. Edit it through commands on the window's undo stack (PluginPanels::push) or
    /// through the layer functions below (UndoCommands.h records those).
    plugin::Scene& scene() { return m_scene; }
    const plugin::Scene& scene() const { return m_scene; }
    /// The open volume's node: the root's first "volume" child (kNoNode: none).
    plugin::NodeId volumeNode() const;
    /// Whether the volume node names the loaded data (same file or folder, series and 4-D index).
    bool volumeNodeMatches(const plugin::Node& node) const;
    /// The loaded volume as the volume node's payload (sharing the voxels), for the plugins that
    /// read it from the scene (an implicit surface blended with the CT); null without a volume.
    std::shared_ptr<const volume::Volume> volumePayload() const { return m_volumePayload; }
    /// Gives the volume node the payload when it names the loaded data and has none (a scene or
    /// session opened after the volume was loaded).
    void attachVolumePayload();
    /// Reads the label map node's voxels from its "path" (a session's sidecar) when it has none.
    /// The error names the file; nothing changes then.
    Status attachLabelMapPayload();

    // Isosurfaces (the volume node's mesh children), in display order; a layer's id is its node's.
    const std::vector<SurfaceLayer>& surfaces() const { return m_surfaces; }
    const SurfaceLayer* findSurface(int id) const;
    /// Inserts a layer (a new id when layer.id is 0) at index (clamped; -1: the end) under the
    /// volume node; returns its id (0 when there is no volume node).
    int addSurface(SurfaceLayer layer, int index = -1);
    /// Removes and returns the layer (nullopt when there is no such id), with its former index.
    std::optional<std::pair<SurfaceLayer, int>> removeSurface(int id);
    /// Replaces the layer with the same id; false when there is none.
    bool replaceSurface(const SurfaceLayer& layer);
    /// A fresh id for a layer that is still being extracted (added later with addSurface).
    int reserveSurfaceId() { return static_cast<int>(freshNodeId()); }

    // The overlay (an RT dose): an "overlay" child of the volume node (SceneDocument.h), washed
    // over the slices in colour while it is visible. Added, hidden or removed like any node (undoable).
    plugin::NodeId overlayNode() const;
    /// The overlay's voxels (null: no overlay node, or its voxels are not read yet).
    std::shared_ptr<const volume::Volume> overlayVolume() const { return m_overlay; }
    /// Whether the overlay is shown: it has voxels and its node is visible.
    bool overlayShown() const { return m_overlay && m_overlayVisible; }
    /// Whether the overlay node names series @p series of @p folder (a node without a series names any).
    bool overlayNodeNames(const std::filesystem::path& folder, const std::string& series) const;

    // The segmentation (LabelMapDocument.h): a "labelmap" child of the volume node, its voxels as
    // payload. Edited through SetLabelsCommand on the undo stack.
    plugin::NodeId labelMapNode() const;
    /// The label map's voxels (null: no label map node, or no voxels yet).
    std::shared_ptr<const volume::Volume> labelMap() const { return m_labelMap; }
    /// The label map node's segments, opacity and visibility.
    const std::vector<SegmentInfo>& segments() const { return m_segments; }
    double labelOpacity() const { return m_labelOpacity; }
    bool labelMapShown() const { return m_labelMap && m_labelMapVisible; }

    const WindowLevel& windowLevel() const { return m_windowLevel; }
    void setWindowLevel(const WindowLevel& wl);

    const std::vector<Measurement>& measurements() const { return m_measurements; }
    int addMeasurement(Measurement m, int index = -1);
    std::optional<std::pair<Measurement, int>> removeMeasurement(int id);

    const Vec3d& crosshairMm() const { return m_crosshairMm; }
    void setCrosshairMm(const Vec3d& p);

signals:
    void volumeChanged();
    void surfacesChanged();
    void windowLevelChanged();
    void measurementsChanged();
    void crosshairChanged();
    /// The overlay node, its voxels or its visibility changed.
    void overlayChanged();
    /// The label map's voxels, segments, opacity or visibility changed.
    void labelMapChanged();

private:
    plugin::NodeId freshNodeId();
    /// Re-reads the layers from the scene; emits surfacesChanged when they differ. Then the overlay
    /// (overlayChanged when its voxels or visibility differ).
    void syncLayers();
    void syncOverlay();
    void syncLabelMap();
    /// Scene edits made inside one Document call: the layers are read once, at the end.
    struct Batch {
        explicit Batch(Document& d) : document(d) { ++document.m_batch; }
        ~Batch() {
            if (--document.m_batch == 0) document.syncLayers();
        }
        Document& document;
    };

    plugin::Scene m_scene;
    int m_observer = 0;
    int m_batch = 0;
    std::optional<LoadedData> m_data;
    std::shared_ptr<const volume::Volume> m_volumePayload;
    std::vector<SurfaceLayer> m_surfaces;
    std::shared_ptr<const volume::Volume> m_overlay;
    bool m_overlayVisible = true;
    std::shared_ptr<const volume::Volume> m_labelMap;
    std::vector<SegmentInfo> m_segments;
    double m_labelOpacity = 0.5;
    bool m_labelMapVisible = true;
    std::vector<Measurement> m_measurements;
    WindowLevel m_windowLevel;
    Vec3d m_crosshairMm;
    int m_nextMeasurementId = 1;
};

}  // namespace isolab::app
