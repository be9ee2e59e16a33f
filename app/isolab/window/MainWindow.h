#pragma once
/// @file MainWindow.h
/// @brief The Isolab main window: axial, coronal and sagittal slice views and the 3-D view in a
/// 2×2, 1×1 or 1×3 layout, the surface, measurement and geometry report docks, a warning banner,
/// undo/redo, sessions, and loading / isosurface extraction on worker threads with progress and
/// cancel in the status bar.

#include <QElapsedTimer>
#include <QImage>
#include <QMainWindow>

#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "core/BackgroundJob.h"
#include "core/Document.h"
#include "core/Session.h"
#include "core/SceneDocument.h"

class QActionGroup;
class QGridLayout;
class QLabel;
class QMenu;
class QProgressBar;
class QPushButton;
class QTimer;
class QUndoStack;

namespace isolab::app {

class AnimationExport;
class DicomInfoPanel;
class GeometryReportPanel;
class MeasurementPanel;
class PluginPanels;
class RenderDock;
class SliceView;
class SurfacePanel;
class SurfaceView;
class VolumeRenderingDock;
class SegmentEditor;
enum class SliceTool;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// The memory budget for the volumes opened from now on (--max-memory, Edit > Memory Budget; by
    /// default the remembered setting, else the available physical memory, as isolab-cli's). A file
    /// over it opens as a downsampled preview when it can be streamed (its surfaces are extracted
    /// from the file at full resolution), else it is refused naming the sizes.
    void setMemoryBudget(const volume::MemoryBudget& budget) { m_memoryBudget = budget; }
    const volume::MemoryBudget& memoryBudget() const { return m_memoryBudget; }
    /// Whether the open volume is a downsampled preview of a file over the budget.
    bool showingPreview() const { return m_document.hasVolume() && m_document.volume().report.preview.has_value(); }
    /// Isosurface level for the next loads instead of the volume's default.
    void setLevelOverride(std::optional<double> level) { m_levelOverride = level; }
    /// Screenshot mode: once the data is loaded and the isosurfaces are done, saves the window to
    /// path and exits the event loop with 0 (3 when the data cannot be read, 1 when a view stays
    /// black). Errors go to stderr instead of message boxes.
    void setScreenshotPath(const QString& path);
    /// Screenshot mode without data: takes the screenshot once the window is on screen.
    void scheduleScreenshot();
    /// Render mode (--render): once the data is loaded and the isosurfaces are done, ray traces the
    /// 3-D view's scene from its camera (kRenderImageWidth × kRenderImageHeight) with the first scene
    /// renderer, saves it to path as PNG (atomically) and exits the event loop with 0 (3 when the
    /// data cannot be read, 1 when no renderer is loaded, the render fails, the file cannot be
    /// written or the image shows nothing). The window need not be shown. Errors go to stderr.
    void setRenderPath(const QString& path);

    /// Loads a volume file or DICOM folder in the background; on failure the previous data stays.
    /// A folder with several series and no seriesUid asks which to read (the series chooser;
    /// cancelling it changes nothing); screenshot mode reads the reader's default (the largest).
    /// volumeIndex: the 3-D volume of a 4-D file to show (0: the first).
    void openPath(const QString& path, const QString& seriesUid = {}, int volumeIndex = 0);
    /// 4-D files: shows volume (phase) `index`, keeping the surfaces, window/level, crosshair and
    /// measurements; the number of volumes, and the one shown.
    void showVolumeIndex(int index);
    int volumeCount() const;
    int volumeIndex() const;
    /// Plays the volumes of a 4-D file as a movie (one step every `intervalMs`), or stops.
    void setPlayingVolumes(bool play, int intervalMs = 400);
    bool playingVolumes() const;
    /// A 2-D multi-frame image without position (ultrasound, XA cine): Play steps through its frames.
    bool isCine() const;
    /// The folder's RT dose is being loaded for the overlay.
    bool doseOverlayLoading() const { return m_overlayJob.isRunning(); }
    /// File ▸ Open RT Dose: the first RT dose of a DICOM folder (or of a file's folder) elsewhere
    /// washed over the open volume's slices, after the same Frame of Reference check.
    void openDoseOverlay(const std::filesystem::path& folderOrFile);
    /// Replaces the error dialogs (tests, scripts): title and text of each error reported.
    using ErrorReporter = std::function<void(const QString& title, const QString& text)>;
    void setErrorReporter(ErrorReporter reporter) { m_errorReporter = std::move(reporter); }

    /// Picks one of a folder's series: its UID, or nullopt to cancel. The default is a dialog
    /// listing description, modality, slices and dims; tests replace it.
    using SeriesChooser = std::function<std::optional<std::string>(const std::vector<volume::DicomSeriesInfo>&)>;
    void setSeriesChooser(SeriesChooser chooser) { m_seriesChooser = std::move(chooser); }

    /// The "hide patient details" switch (remembered in QSettings): when on, the title, the view
    /// overlays, the DICOM info panel, saved sessions and screenshots show no patient name, ID or
    /// birth date.
    void setPatientDetailsHidden(bool hide);
    bool patientDetailsHidden() const { return m_hidePatient; }
    /// Reads a session and opens its data; the rest is applied once the data is loaded.
    bool openSession(const QString& path);
    /// The current state as a session (without a volume: the scene, the 3-D camera and the layout).
    SessionState sessionState() const;
    /// Writes the session atomically; false (and a dialog) on failure.
    bool saveSession(const QString& path);

    /// Writes a surface's mesh (STL, PLY or OBJ by extension) atomically.
    Status exportSurface(int id, const QString& path);
    /// Saves one view (0 axial, 1 coronal, 2 sagittal, 3 3-D) as PNG, atomically.
    Status saveViewScreenshot(int view, const QString& path);

    /// The whole window with every OpenGL view's framebuffer composed in. problem is set when a
    /// view came out black.
    QImage captureWindow(QString* problem = nullptr);

    void setLayoutMode(ViewLayout layout, int focusView);
    ViewLayout layoutMode() const { return m_layout; }
    int focusView() const { return m_focusView; }
    void applyWindowLevelPreset(const WindowLevel& wl, const QString& name);
    void setTool(SliceTool tool);
    /// View > Oblique: the sagittal view shows the oblique plane through the crosshair (Alt-drag turns it).
    void setObliqueView(bool on);
    bool obliqueView() const;

    // For tests and scripts.
    Document& document() { return m_document; }
    QUndoStack* undoStack() const { return m_undoStack; }
    SliceView* sliceView(int i) const { return m_sliceViews[static_cast<std::size_t>(i)]; }
    SurfaceView* surfaceView() const { return m_surfaceView; }
    SurfacePanel* surfacePanel() const { return m_surfacePanel; }
    MeasurementPanel* measurementPanel() const { return m_measurementPanel; }
    DicomInfoPanel* dicomInfoPanel() const { return m_infoPanel; }
    PluginPanels* pluginPanels() const { return m_pluginPanels; }
    RenderDock* renderDock() const { return m_renderDock; }
    /// View > Volume rendering: the 3-D view's direct volume rendering, per dataset, undoable.
    VolumeRenderingDock* volumeRenderingDock() const { return m_volumeRenderingDock; }
    SegmentEditor* segmentEditor() const { return m_segmentEditor; }
    /// File > Export Animation: the 3-D view at the Timeline's times as a video and/or PNG frames.
    AnimationExport* animationExport() const { return m_animationExport; }
    /// Render > Compare: the 3-D view alone (1×1) with the render dock beside it, as wide, and a
    /// ray-traced render of the same scene from the same camera at the view's pixel size.
    void compareRender();
    /// Render > Add Camera from View: the 3-D view's camera as a scene camera node (one undo step),
    /// so a saved scene or session renders from it (isolab-cli render, the ray tracer).
    Status addCameraFromView();
    /// Render > Look Through Scene Camera: the 3-D view takes the first visible camera node's view;
    /// fails with a message when the scene has none.
    Status lookThroughSceneCamera();
    bool surfaceJobsRunning() const;
    bool loading() const;
    /// Adds a surface at a level (extracted in the background; committed as one undo step on success).
    void addSurface(const QString& name, double level, std::array<double, 3> colour, double opacity);
    /// Asks for a new level of a surface (the newest request supersedes older ones).
    void requestSurfaceLevel(int id, double level);
    /// Asks for a surface's smoothing/decimation (re-extracted off the GUI thread; one undo step).
    void requestSurfacePostProcessing(int id, const SurfacePostProcessing& post);
    void cancelSurfaceJobs();
    /// Shows the shortcut list (Help > Keyboard shortcuts) as text.
    QString shortcutsText() const;

signals:
    /// The loaded volume is shown (after a session's state was applied).
    void volumeShown();
    /// No isosurface extraction is running any more.
    void surfaceJobsIdle();

protected:
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    void buildMenus();
    void openFileDialog();
    void openDicomDialog();
    void openSessionDialog();
    void saveSessionDialog();
    void exportDialog(int id);
    void viewScreenshotDialog();
    void memoryBudgetDialog();
    void showShortcuts();
    void updateRecentMenu();
    void onLoaded(const std::filesystem::path& path, const Result<LoadedData>& result);
    void showVolume();
    /// Loads the folder's RT dose (if it holds one beside the opened series) as the slices' overlay.
    void loadDoseOverlay(const std::filesystem::path& folder);
    /// Reads RT dose series `uid` of `folder` (the first RT dose it holds when empty) in the
    /// background and makes it the volume node's overlay node (one undo step when `undoable`: File
    /// > Open RT Dose), or says in the status bar why not.
    void readDoseOverlay(const std::filesystem::path& folder, const std::string& uid, bool undoable);
    /// The read dose as the overlay: its voxels given to an overlay node that names it (a scene or
    /// session opened with the CT), else a new overlay node replacing any other.
    void addDoseOverlay(volume::Volume dose, const std::filesystem::path& folder, const std::string& uid, bool undoable);
    /// An opened scene's or session's overlay node without voxels: read them.
    void loadSceneOverlay();
    /// The slices follow the document's overlay node (Document::overlayChanged).
    void onOverlayChanged();
    /// A version 1 session: the view state, and the layers extracted at their levels.
    void applySession(const SessionState& session);
    /// Scene files (PluginPanels' document hooks): the open volume and its layers as nodes of the
    /// file saved; a file's volume node opened (through openPath, unless it is the open volume)
    /// with its layers' saved meshes.
    /// Patient details out of the names of a scene's nodes when they are hidden (saved copies).
    Status redactScene(plugin::Scene& file) const;
    /// A scene file's or version 2 session's scene becomes the document's (SceneDocument.h). Without
    /// a volume node, the open volume and its layers are kept in it; when it names the open volume it
    /// replaces the scene at once (one undo step); another volume is loaded first, and the scene
    /// replaces the document's once it is (the undo stack starts again). A missing volume file
    /// fails, naming it, and nothing changes. @p view: a session's view state, applied with it.
    Status openSceneFile(plugin::Scene file, const std::string& path, std::optional<SessionState> view);
    /// The view state of a session: window/level, crosshair, measurements, layout, oblique, camera.
    void applyView(const SessionState& session);
    /// Extracts the layers that have no mesh (sessions written without meshes) at their levels.
    void extractMissingLayers();
    /// Extracts layer.level off the GUI thread; on success the layer is added (isNew) or updated.
    /// order >= 0: a session's layer, inserted so that the session's order is kept whatever order
    /// the extractions finish in.
    void startSurfaceJob(SurfaceLayer layer, bool isNew, bool undoable, int order = -1, bool postOnly = false);
    void onSurfacesChanged();
    void onWindowLevelChanged();
    void onCrosshairChanged();
    void onSliceChanged(int view, int index);
    void updateBanner();
    void updateProgress();
    void updateTitle();
    /// Title, overlays and info panel after a load or a change of the patient details switch.
    void updatePatientDisplay();
    void chooseSeries(const QString& path, const std::vector<volume::DicomSeriesInfo>& series);
    void reportError(const QString& title, const QString& text);
    void finishScreenshot(int attempt);
    void finishRenderOutput();
    void maybeFinishScreenshot();
    QWidget* viewWidget(int i) const;

    Document m_document;
    QUndoStack* m_undoStack = nullptr;
    std::array<SliceView*, 3> m_sliceViews{};
    SurfaceView* m_surfaceView = nullptr;
    QGridLayout* m_grid = nullptr;
    GeometryReportPanel* m_reportPanel = nullptr;
    DicomInfoPanel* m_infoPanel = nullptr;
    PluginPanels* m_pluginPanels = nullptr;
    RenderDock* m_renderDock = nullptr;
    VolumeRenderingDock* m_volumeRenderingDock = nullptr;
    SegmentEditor* m_segmentEditor = nullptr;
    AnimationExport* m_animationExport = nullptr;
    QAction* m_hidePatientAction = nullptr;
    QAction* m_obliqueAction = nullptr;
    bool m_hidePatient = false;
    SeriesChooser m_seriesChooser;
    SurfacePanel* m_surfacePanel = nullptr;
    MeasurementPanel* m_measurementPanel = nullptr;
    QLabel* m_banner = nullptr;
    QLabel* m_statusText = nullptr;
    QLabel* m_probeText = nullptr;
    QProgressBar* m_progress = nullptr;
    QPushButton* m_cancelButton = nullptr;
    QMenu* m_recentMenu = nullptr;
    QActionGroup* m_layoutGroup = nullptr;
    QActionGroup* m_toolGroup = nullptr;

    ViewLayout m_layout = ViewLayout::Grid2x2;
    int m_focusView = 0;
    ViewLayout m_layoutBeforeMaximise = ViewLayout::Grid2x2;
    bool m_maximised = false;
    int m_currentView = 0;

    std::optional<double> m_levelOverride;
    volume::MemoryBudget m_memoryBudget;
    std::optional<SessionState> m_pendingSession;
    /// A scene file's or session's scene, waiting for the volume it names to be loaded.
    struct PendingScene {
        std::string dataPath;
        plugin::Scene::State state;
        std::optional<SessionState> view;
    };
    std::optional<PendingScene> m_pendingScene;
    ErrorReporter m_errorReporter;
    QString m_screenshotPath;
    QString m_renderPath;  ///< --render's output (screenshot mode's error handling applies)
    bool m_screenshotPending = false;
    bool m_loadFinished = false;
    bool m_showingVolume = false;  ///< views are being given a new volume: no cross-updates yet
    bool m_followingCrosshair = false;  ///< views are moving to the document's crosshair
    QElapsedTimer m_openTimer;
    std::map<int, int> m_sessionOrder;  ///< layer id -> index in the restored session

    // Declared last: destroyed (threads joined) before the document and views they report to.
    BackgroundJob m_loadJob;
    /// An RT dose of the opened CT's folder, loaded after it and washed over the slices.
    BackgroundJob m_overlayJob;
    QAction* m_doseOverlayAction = nullptr;
    QAction* m_nextVolumeAction = nullptr;
    QAction* m_previousVolumeAction = nullptr;
    QAction* m_playVolumesAction = nullptr;
    QTimer* m_volumeTimer = nullptr;
    std::map<int, std::unique_ptr<BackgroundJob>> m_surfaceJobs;
    /// Per layer, the level and post-processing of its newest extraction request while it runs: a
    /// level request made during a smoothing job keeps that smoothing, and the other way round.
    std::map<int, std::pair<double, SurfacePostProcessing>> m_requestedSurfaces;
};

}  // namespace isolab::app
