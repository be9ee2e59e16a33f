#include "PluginPanels.h"

#include <QDockWidget>
#include <QEventLoop>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QStatusBar>
#include <QUndoCommand>
#include <QUndoStack>

#include <algorithm>
#include <array>
#include <optional>
#include <thread>

#include "../views/SurfaceView.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/PluginHost.h"

namespace isolab::app {

using namespace plugin;

namespace {

/// The panel factories of sharedPluginHost()'s plugins, loaded once per process (after the host,
/// so destroyed before it unloads the plugins).
PanelRegistry& panelRegistry() {
    static PanelRegistry* registry = [] {
        PluginHost& host = sharedPluginHost();
        host.loadDefaultPlugins();
        static PanelRegistry panels;
        panels.load(host);
        return &panels;
    }();
    return *registry;
}

std::array<double, 3> modelColour(NodeId id) {
    static constexpr std::array<std::array<double, 3>, 6> palette{{
        {0.55, 0.75, 0.95}, {0.95, 0.65, 0.35}, {0.60, 0.90, 0.55}, {0.90, 0.55, 0.80}, {0.95, 0.90, 0.45}, {0.55, 0.90, 0.90}}};
    return palette[static_cast<std::size_t>(id % palette.size())];
}

QString diagnosticsText(const std::vector<Diagnostic>& diagnostics) {
    QString text;
    for (const auto& d : diagnostics) text += QString::fromStdString(d.text()) + "\n";
    return text.trimmed();
}

bool hasParameter(const Algorithm& algorithm, const std::string& name) {
    const auto table = algorithm.parameters();
    return std::any_of(table.begin(), table.end(), [&](const ParameterSpec& p) { return p.name == name; });
}

}  // namespace

/// One run's document change on the window's undo stack: the plugin command (and the removal of
/// the panel's previous preview) applied to the plugins' scene, the 3-D view following it.
class PluginPanels::ModelCommand : public QUndoCommand {
public:
    ModelCommand(PluginPanels& owner, std::unique_ptr<MacroCommand> command, std::string algorithmId, NodeId before, NodeId after)
        : QUndoCommand(QString::fromStdString(command->text())), m_owner(owner), m_command(std::move(command)),
          m_algorithmId(std::move(algorithmId)), m_previewBefore(before), m_previewAfter(after) {}

    // The command was applied before the push (so that a failure pushes nothing).
    void redo() override {
        if (m_applied) {
            m_applied = false;
        } else if (!m_command->redo(m_owner.m_scene)) {
            return;  // cannot happen: it succeeded on this very scene state before
        }
        m_owner.m_previews[m_algorithmId] = m_previewAfter;
        m_owner.syncModels();
    }
    void undo() override {
        m_command->undo(m_owner.m_scene);
        m_owner.m_previews[m_algorithmId] = m_previewBefore;
        m_owner.syncModels();
    }

private:
    PluginPanels& m_owner;
    std::unique_ptr<MacroCommand> m_command;
    std::string m_algorithmId;
    NodeId m_previewBefore;
    NodeId m_previewAfter;
    bool m_applied = true;
};

PluginPanels::PluginPanels(QMainWindow* window, SurfaceView* view, QUndoStack* undo, QLabel* statusText, QDockWidget* tabWith)
    : QObject(window), m_window(window), m_view(view), m_undo(undo), m_statusText(statusText) {
    PanelRegistry& panels = panelRegistry();
    m_scene.setNodeTypes(&registry().nodeTypes());
    m_reportError = [this](const QString& title, const QString& text) { QMessageBox::warning(m_window, title, text); };

    m_menu = new QMenu(tr("Plugin &panels"), window);
    QDockWidget* first = nullptr;
    for (const auto& factory : panels.factories()) {
        auto* dock = new QDockWidget(factory->title(), window);
        dock->setObjectName(QString::fromStdString("plugin:" + factory->algorithmId()));
        QWidget* panel = factory->createPanel(*this, dock);
        if (!panel) {  // the compute module did not load
            delete dock;
            continue;
        }
        auto* scroll = new QScrollArea(dock);
        scroll->setWidgetResizable(true);
        scroll->setFrameShape(QFrame::NoFrame);
        scroll->setWidget(panel);
        dock->setWidget(scroll);
        window->addDockWidget(Qt::RightDockWidgetArea, dock);
        if (QDockWidget* other = first ? first : tabWith) window->tabifyDockWidget(other, dock);
        if (!first) first = dock;
        dock->hide();
        m_menu->addAction(dock->toggleViewAction());
        m_docks.push_back(dock);
        m_dockOf[factory->algorithmId()] = dock;
    }
    m_menu->setEnabled(!m_docks.empty());
    if (m_docks.empty()) m_menu->setToolTip(tr("No loaded plugin has a panel (Help > Plugins lists them)"));

    m_progress = new QProgressBar(window);
    m_progress->setRange(0, 1000);
    m_progress->setMaximumWidth(200);
    m_progress->hide();
    m_cancelButton = new QPushButton(tr("Cancel plugin"), window);
    m_cancelButton->setObjectName("cancelPluginRun");
    m_cancelButton->hide();
    connect(m_cancelButton, &QPushButton::clicked, this, &PluginPanels::cancel);
    window->statusBar()->addPermanentWidget(m_progress);
    window->statusBar()->addPermanentWidget(m_cancelButton);
}

PluginPanels::~PluginPanels() { cancel(); }

const Registry& PluginPanels::registry() const { return sharedPluginHost().registry(); }

QDockWidget* PluginPanels::dockFor(const std::string& algorithmId) const {
    auto it = m_dockOf.find(algorithmId);
    return it == m_dockOf.end() ? nullptr : it->second;
}

NodeId PluginPanels::previewOf(const std::string& algorithmId) const {
    auto it = m_previews.find(algorithmId);
    return it == m_previews.end() ? kNoNode : it->second;
}

void PluginPanels::cancel() {
    if (m_context) m_context->cancel();
}

void PluginPanels::setBusy(bool busy) {
    m_running = busy;
    m_progress->setValue(0);
    m_progress->setVisible(busy);
    m_cancelButton->setVisible(busy);
    // No second run and no edits of the panels while one runs (the panel waits in run()).
    for (QDockWidget* dock : m_docks) dock->widget()->setEnabled(!busy);
}

void PluginPanels::fail(const QString& title, const QString& text) {
    if (m_statusText) m_statusText->setText(title);
    if (m_reportError) m_reportError(title, text);
}

Result<std::map<std::string, Value>> PluginPanels::run(const std::string& algorithmId, const ParameterValues& values) {
    using R = Result<std::map<std::string, Value>>;
    if (m_running) return R::failure("another plugin run is in progress");
    const Algorithm* algorithm = registry().algorithm(algorithmId);
    if (!algorithm) return R::failure("no algorithm '" + algorithmId + "' is loaded");
    const QString name = QString::fromStdString(algorithm->info().id);

    // Every run shows its result: Preview (no output file) replaces the panel's previous preview,
    // Run writes the file and its mesh stays.
    ParameterValues given = values;
    if (hasParameter(*algorithm, "add-to-scene")) given.set("add-to-scene", true);
    const bool preview = !given.has("output");

    // The worker reads a copy of the scene (the GUI thread keeps the original) and reports
    // progress through queued calls; this function waits in a local event loop, so the window
    // repaints and Cancel works. Undo meanwhile is safe: it edits the original, and the preview to
    // replace is looked up once the run is over.
    struct Shared {
        Scene scene;
        std::optional<Result<RunOutput>> result;
    };
    auto shared = std::make_shared<Shared>();
    shared->scene = m_scene;
    auto context = std::make_shared<Context>(
        [this](double fraction, std::string_view) {
            QMetaObject::invokeMethod(this, [this, fraction] { m_progress->setValue(static_cast<int>(fraction * 1000)); }, Qt::QueuedConnection);
            return true;
        },
        &shared->scene, &registry());
    m_context = context;
    setBusy(true);
    if (m_statusText) m_statusText->setText(tr("Running %1…").arg(name));
    QEventLoop loop;
    std::thread worker([shared, context, algorithm, given, &loop] {
        shared->result = runAlgorithm(*algorithm, given, *context);
        QMetaObject::invokeMethod(&loop, "quit", Qt::QueuedConnection);
    });
    loop.exec();
    worker.join();
    m_context.reset();
    setBusy(false);

    Result<RunOutput>& result = *shared->result;
    if (!result) {
        if (context->cancelled()) {
            if (m_statusText) m_statusText->setText(tr("%1 cancelled").arg(name));
        } else {
            fail(tr("%1 failed").arg(name), diagnosticsText(result.diagnostics()));
        }
        emit runFinished(false);
        return R::failureFrom(result);
    }

    if (result->command) {
        const NodeId previous = previewOf(algorithmId);
        auto macro = std::make_unique<MacroCommand>(result->command->text());
        if (previous != kNoNode && m_scene.contains(previous)) macro->add(std::make_unique<RemoveNodeCommand>(previous));
        macro->add(std::move(result->command));
        const NodeId firstNew = m_scene.nextId();
        if (auto ok = macro->redo(m_scene); !ok) {
            fail(tr("%1 failed").arg(name), diagnosticsText(ok.diagnostics()));
            emit runFinished(false);
            return R::failureFrom(ok);
        }
        NodeId added = kNoNode;
        for (NodeId id : m_scene.nodeIds())
            if (id >= firstNew && m_scene.node(id).mesh) {
                added = id;
                break;
            }
        // A preview is replaced by the next one; a run's result stays (and ends the preview).
        auto* command = new ModelCommand(*this, std::move(macro), algorithmId, previous, preview ? added : kNoNode);
        if (m_undo) m_undo->push(command);
        else {
            command->redo();
            delete command;
        }
    }
    if (m_statusText) m_statusText->setText(preview ? tr("%1: preview shown").arg(name) : tr("%1 done").arg(name));
    emit runFinished(true);
    return R(std::move(result->report), result.diagnostics());
}

void PluginPanels::syncModels() {
    std::map<NodeId, const geom::TriangleMesh*> next;
    for (NodeId id : m_scene.nodeIds()) {
        const Node& node = m_scene.node(id);
        if (!node.mesh) continue;
        next[id] = node.mesh.get();
        auto it = m_shown.find(id);
        if (it == m_shown.end() || it->second != node.mesh.get()) m_view->setModelMesh(static_cast<int>(id), *node.mesh, modelColour(id));
    }
    for (const auto& [id, mesh] : m_shown)
        if (!next.count(id)) m_view->removeModelMesh(static_cast<int>(id));
    m_shown = std::move(next);
}

}  // namespace isolab::app
