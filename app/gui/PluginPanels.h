#pragma once
/// @file PluginPanels.h
/// @brief The plugins' dock panels in the main window and the PanelHost behind them: the panels
/// of the process's plugin host (sharedPluginHost(), the one the CLI uses) as tabbed docks, hidden
/// until picked in View > Plugin panels. A run goes to a worker thread (progress and Cancel in the
/// status bar; the GUI keeps repainting); a result's mesh is shown in the 3-D view as a model, as
/// one undo step on the window's QUndoStack. A panel's Preview replaces its previous preview; Run
/// writes the file and its mesh stays shown. Errors go to a dialog; a failed or cancelled run
/// changes nothing.

#include <QObject>
#include <QString>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "isolab/plugin/Scene.h"
#include "isolab/plugin/ui/PanelFactory.h"

class QDockWidget;
class QLabel;
class QMainWindow;
class QMenu;
class QProgressBar;
class QPushButton;
class QUndoStack;

namespace isolab::app {

class SurfaceView;

class PluginPanels : public QObject, public plugin::PanelHost {
    Q_OBJECT
public:
    /// Loads the default plugins and their ui modules (once per process) and docks one panel per
    /// factory in @p window, tabbed with @p tabWith when given. @p statusText (may be null) shows
    /// the last run's outcome.
    PluginPanels(QMainWindow* window, SurfaceView* view, QUndoStack* undo, QLabel* statusText, QDockWidget* tabWith = nullptr);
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

signals:
    /// A run ended (ok: it succeeded).
    void runFinished(bool ok);

private:
    class ModelCommand;
    friend class ModelCommand;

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
    /// The plugins' document: the nodes the panels' runs added (models in the 3-D view).
    plugin::Scene m_scene;
    std::map<std::string, plugin::NodeId> m_previews;  ///< algorithm id -> its preview's node
    std::map<plugin::NodeId, const geom::TriangleMesh*> m_shown;
    ErrorReporter m_reportError;
    bool m_running = false;
    std::shared_ptr<plugin::Context> m_context;  ///< of the run in progress
};

}  // namespace isolab::app
