#pragma once
/// @file PluginPanels.h
/// @brief The plugins' dock panels in the main window and the PanelHost behind them: the panels
/// of the process's plugin host (sharedPluginHost(), the one the CLI uses) as tabbed docks, hidden
/// until picked in View > Plugin panels. A run goes to a worker thread (progress and Cancel in the
/// status bar; the GUI keeps repainting); a result's mesh is shown in the 3-D view as a model, as
/// one undo step on the window's QUndoStack. A panel's Preview replaces its previous preview; Run
/// writes the file and its mesh stays shown. Errors go to a dialog; a failed or cancelled run
/// changes nothing.
///
/// The scene is a document: every node a run adds records how it was made (properties "algorithm"
/// and "parameters", docs/plugin-guide.md), so it can be re-edited: editNode() loads its values into
/// its panel ("Editing <name>"), Preview then shows the re-run's mesh on that node's model (the
/// scene unchanged), Apply (or Run) replaces the node's mesh and properties in one undo step, New
/// goes back to adding nodes. The Scene dock (SceneDock.h) lists the nodes; File > Open Scene /
/// Save Scene As read and write SceneFile JSON (opening is one undo step).
///
/// The scene is the document's (Document::scene(): the one scene of the program, with the open
/// volume and its isosurface layers as nodes, SceneDocument.h); the panels draw its other meshes
/// as models in the 3-D view (the layers are drawn by the window as surfaces).

#include <QObject>
#include <QString>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/ui/PanelFactory.h"

class QAction;
class QDockWidget;
class QLabel;
class QMainWindow;
class QMenu;
class QProgressBar;
class QPushButton;
class QUndoStack;

namespace isolab::plugin {
class Command;
class ParameterForm;
}  // namespace isolab::plugin

namespace isolab::app {

class CsgEditor;
class SplineEditor;
class SubdivisionEditor;
class TimelineDock;
class PoseEditor;
class Document;
class SceneDock;
class SurfaceView;

/// The colour the 3-D view draws the model of scene node @p id in (a fixed palette by id; display
/// RGB in [0, 1]). Renders of the scene use it for models without a material.
std::array<double, 3> modelColour(plugin::NodeId id);

class PluginPanels : public QObject, public plugin::PanelHost {
    Q_OBJECT
public:
    /// Loads the default plugins and their ui modules (once per process) and docks one panel per
    /// factory in @p window, tabbed with @p tabWith when given. @p statusText (may be null) shows
    /// the last run's outcome.
    PluginPanels(QMainWindow* window, Document& document, SurfaceView* view, QUndoStack* undo, QLabel* statusText,
                 QDockWidget* tabWith = nullptr);
    ~PluginPanels() override;

    /// "Plugin panels": one checkable entry per dock (disabled when no plugin has a panel).
    QMenu* menu() const { return m_menu; }
    const std::vector<QDockWidget*>& docks() const { return m_docks; }
    /// The dock of the panel driving @p algorithmId, or nullptr.
    QDockWidget* dockFor(const std::string& algorithmId) const;
    /// The model shown as @p algorithmId's current preview, or kNoNode.
    plugin::NodeId previewOf(const std::string& algorithmId) const;
    bool running() const { return m_running; }
    /// Asks the running algorithm to stop (it then fails with "cancelled", changing nothing).
    void cancel();

    /// Replaces the error dialog (tests, scripts): title and text of each failed run.
    using ErrorReporter = std::function<void(const QString& title, const QString& text)>;
    void setErrorReporter(ErrorReporter reporter) { m_reportError = std::move(reporter); }

    // PanelHost
    const plugin::Registry& registry() const override;
    const plugin::Scene* scene() const override { return &m_scene; }
    Result<std::map<std::string, plugin::Value>> run(const std::string& algorithmId, const plugin::ParameterValues& values) override;
    /// run() whose failure goes to the status bar only (live previews).
    Result<std::map<std::string, plugin::Value>> runQuietly(const std::string& algorithmId, const plugin::ParameterValues& values) override;
    bool busy() const override { return m_running; }

    // The document

    /// The node types of the document's scene: the registry's, each with the optional text
    /// properties "algorithm" and "parameters" that record how a panel run made a node.
    const plugin::NodeTypes& nodeTypes() const { return m_types; }
    /// Replaces the whole scene by @p next as one undo step ("Open scene 'name'"); the previews and
    /// edits of the old scene end.
    Status replaceScene(plugin::Scene::State next, const std::string& text);
    /// Applies a scene command and records it on the window's undo stack (one step); on failure,
    /// also when the scene it would leave fails plugin::checkScene, nothing changes and the
    /// diagnostics are returned.
    Status push(std::unique_ptr<plugin::Command> command);
    /// The Scene dock (a tree of the scene's nodes), created hidden; View lists its toggle.
    SceneDock* sceneDock() const { return m_sceneDock; }
    /// The "CSG node" dock (CsgEditor.h): Combine, and the edit of the csg node selected in the
    /// Scene dock; created hidden.
    CsgEditor* csgEditor() const { return m_csgEditor; }
    /// The "Spline" dock (SplineEditor.h): the curve or surface selected in the Scene dock.
    SplineEditor* splineEditor() const { return m_splineEditor; }
    /// The "Subdivision" dock (SubdivisionEditor.h): the cage, creases and corners of a subdivision node.
    SubdivisionEditor* subdivisionEditor() const { return m_subdivisionEditor; }
    /// The "Timeline" dock (TimelineDock.h): the scene time, playback and keys; created hidden.
    TimelineDock* timeline() const { return m_timeline; }
    /// The "Pose" dock (PoseEditor.h): inverse kinematics on a figure picked in the 3-D view.
    PoseEditor* poseEditor() const { return m_poseEditor; }
    /// The time the 3-D view shows the scene at (its animation nodes evaluated there, SceneTime.h).
    double time() const { return m_time; }
    void setTime(double seconds);
    /// Shows @p mesh (in the node's own coordinates) on @p id's model instead of its mesh, the
    /// scene unchanged (a CSG edit's preview); nullptr ends it.
    void setLivePreview(plugin::NodeId id, std::shared_ptr<const geom::TriangleMesh> mesh);
    /// Shows an error through the error reporter (a dialog unless replaced).
    void showError(const QString& title, const QString& text) { fail(title, text); }
    /// File menu actions "Open Scene..." and "Save Scene As...".
    QAction* openSceneAction() const { return m_openSceneAction; }
    QAction* saveSceneAction() const { return m_saveSceneAction; }
    /// What the window does with scene files beyond the scene itself.
    struct DocumentHooks {
        /// Changes the copy of the scene that is saved (the window redacts patient details there
        /// when they are hidden); the scene itself is not changed.
        std::function<Status(plugin::Scene& file)> save;
        /// Opens a checked scene file as the document's scene (the window: at once, or after its
        /// volume is loaded); errors are returned and nothing changed.
        std::function<Status(plugin::Scene file, const std::string& path)> open;
    };
    void setDocumentHooks(DocumentHooks hooks) { m_documentHooks = std::move(hooks); }
    /// Writes the scene as SceneFile JSON (atomically), with the document's nodes when there are
    /// hooks. Errors are returned, not shown.
    Status saveScene(const std::string& path);
    /// Replaces the scene by a SceneFile (through the open hook when there is one, else as one
    /// undo step); a file that cannot be read, fails plugin::checkScene, holds an isosurface layer
    /// that cannot be read, or is of a newer format version is refused with the loader's message
    /// and the scene stays unchanged. Warnings (nodes of unknown types, kept) are returned.
    Status openScene(const std::string& path);
    /// The actions' work: with no @p path, asks for one in a file dialog; errors (a refused file
    /// among them) go to the error reporter's dialog.
    void saveSceneDialog(const QString& path = {});
    void openSceneDialog(const QString& path = {});

    // Re-editing

    /// The panel run that made @p id: its algorithm id (empty when the node records none, or its
    /// algorithm has no panel here).
    std::string editorOf(plugin::NodeId id) const;
    /// Loads the parameters recorded on @p id into its panel, shows the panel ("Editing <name>");
    /// fails with a message for nodes no panel made.
    Status editNode(plugin::NodeId id);
    /// The parameter values recorded on @p id by the panel run that made it (typed by its
    /// algorithm's table); fails for nodes no panel made.
    Result<plugin::ParameterValues> recordedValues(plugin::NodeId id) const;
    /// The node @p algorithmId's panel edits, or kNoNode (it adds new nodes).
    plugin::NodeId editedNode(const std::string& algorithmId) const;
    /// "New": the panel adds new nodes again (a pending preview of the edited node is dropped).
    void stopEditing(const std::string& algorithmId);
    /// Re-runs the edited node's algorithm with the panel's values and replaces its mesh and
    /// recorded parameters as one undo step.
    Status apply(const std::string& algorithmId);
    /// The mesh the 3-D view shows for @p id while its edit is previewed, or nullptr.
    const geom::TriangleMesh* livePreviewOf(plugin::NodeId id) const;
    /// Draws @p id's model (the Scene dock's selection) in a lighter shade; kNoNode: none.
    void setHighlightedNode(plugin::NodeId id);
    plugin::NodeId highlightedNode() const { return m_highlighted; }
    /// The mesh the 3-D view shows for @p id (placed by the node's world transform: the product of
    /// its and its ancestors' "transform"), or nullptr when none is shown.
    const geom::TriangleMesh* shownMesh(plugin::NodeId id) const;
    /// The parameter form of @p algorithmId's panel, or nullptr.
    plugin::ParameterForm* formFor(const std::string& algorithmId) const;

signals:
    /// A run ended (ok: it succeeded).
    void runFinished(bool ok);
    /// The scene changed (any node); views refresh on it.
    void sceneChanged();

private:
    class ModelCommand;
    friend class ModelCommand;
    class SceneCommand;
    friend class SceneCommand;
    struct Editor {
        QWidget* header = nullptr;
        QLabel* label = nullptr;
        plugin::NodeId node = plugin::kNoNode;
    };

    /// Runs @p algorithm on a copy of the scene in the worker; the copy (with the run's command
    /// not applied) is left in @p scratch.
    std::optional<Result<plugin::RunOutput>> execute(const plugin::Algorithm& algorithm, const plugin::ParameterValues& values,
                                                     plugin::Scene& scratch, bool& cancelled);
    /// Applies a finished edit run: a live preview, or (apply) the one-step replacement.
    Status finishEdit(plugin::NodeId id, const std::string& algorithmId, const plugin::ParameterValues& values,
                      plugin::RunOutput& output, plugin::Scene& scratch, bool apply);
    void updateEditors();
    void onSceneChanged();
    /// Fills the built-in panels' "input" with the open volume's file, unless the user typed another.
    void prefillVolumeInputs();

    /// Shows every scene node with a mesh as a model and removes the models of nodes that are gone.
    void syncModels();
    void setBusy(bool busy);
    void fail(const QString& title, const QString& text);

    QMainWindow* m_window;
    SurfaceView* m_view;
    QUndoStack* m_undo;
    QLabel* m_statusText;
    QMenu* m_menu = nullptr;
    QProgressBar* m_progress = nullptr;
    QPushButton* m_cancelButton = nullptr;
    std::vector<QDockWidget*> m_docks;
    std::map<std::string, QDockWidget*> m_dockOf;
    std::vector<std::unique_ptr<plugin::PanelFactory>> m_builtinPanels;  ///< the built-in algorithms' forms
    std::map<std::string, std::string> m_prefilled;                        ///< algorithm id -> the input it was given
    std::map<std::string, Editor> m_editors;  ///< algorithm id -> its panel's edit state
    /// An edit's preview: the re-run's mesh (in the node's own coordinates) and its transform.
    struct LivePreview {
        std::shared_ptr<const geom::TriangleMesh> mesh;
        plugin::Node node;  ///< the re-run's node (its transform places the preview)
    };
    std::map<plugin::NodeId, LivePreview> m_livePreview;
    /// Meshes placed by their nodes' world transforms for the 3-D view (id -> source, matrix, copy).
    struct Placed {
        const geom::TriangleMesh* source = nullptr;
        std::array<double, 16> world{};
        std::shared_ptr<geom::TriangleMesh> mesh;
    };
    std::map<plugin::NodeId, Placed> m_placed;
    /// Display meshes of curve and surface nodes without a payload, with the properties they show.
    struct DisplayMesh {
        std::map<std::string, plugin::Value> properties;
        std::shared_ptr<const geom::TriangleMesh> mesh;
    };
    std::map<plugin::NodeId, DisplayMesh> m_display;
    plugin::NodeTypes m_types;
    /// The document's scene (Document::scene()).
    plugin::Scene& m_scene;
    int m_observer = 0;
    bool m_notifyPending = false;
    bool m_applyNext = false;
    plugin::NodeId m_highlighted = plugin::kNoNode;
    SceneDock* m_sceneDock = nullptr;
    CsgEditor* m_csgEditor = nullptr;
    SplineEditor* m_splineEditor = nullptr;
    SubdivisionEditor* m_subdivisionEditor = nullptr;
    TimelineDock* m_timeline = nullptr;
    PoseEditor* m_poseEditor = nullptr;
    double m_time = 0;
    QAction* m_openSceneAction = nullptr;
    QAction* m_saveSceneAction = nullptr;
    std::map<std::string, plugin::NodeId> m_previews;  ///< algorithm id -> its preview's node
    std::map<plugin::NodeId, const geom::TriangleMesh*> m_shown;
    std::map<plugin::NodeId, bool> m_shownUnlit;  ///< whether each shown model was drawn unlit (baked_lighting)
    std::map<plugin::NodeId, std::array<double, 4>> m_shownColour;  ///< the colour and opacity each shown model was drawn in
    ErrorReporter m_reportError;
    DocumentHooks m_documentHooks;
    bool m_running = false;
    bool m_quiet = false;  ///< the run in progress reports failures in the status bar only
    std::shared_ptr<plugin::Context> m_context;  ///< of the run in progress
};

}  // namespace isolab::app
