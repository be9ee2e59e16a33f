#include "PluginPanels.h"

#include <QAction>
#include <QDockWidget>
#include <QEventLoop>
#include <QFileDialog>
#include <QHBoxLayout>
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
#include <QVBoxLayout>

#include <algorithm>
#include <array>
#include <optional>
#include <thread>

#include "../views/SurfaceView.h"
#include "CsgEditor.h"
#include "SceneDock.h"
#include "SceneDocument.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Json.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/ui/ParameterForm.h"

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


QString diagnosticsText(const std::vector<Diagnostic>& diagnostics) {
    QString text;
    for (const auto& d : diagnostics) text += QString::fromStdString(d.text()) + "\n";
    return text.trimmed();
}

bool hasParameter(const Algorithm& algorithm, const std::string& name) {
    const auto table = algorithm.parameters();
    return std::any_of(table.begin(), table.end(), [&](const ParameterSpec& p) { return p.name == name; });
}

// How a panel run made a node (docs/plugin-guide.md, "Re-editing scene nodes").
constexpr const char* kAlgorithmProperty = "algorithm";
constexpr const char* kParametersProperty = "parameters";

/// The run's values as recorded on its node: a JSON object of the parameters, without the output
/// file and add-to-scene (they describe the run, not the shape).
std::string recordedParameters(const ParameterValues& values) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [name, value] : values.all())
        if (name != "output" && name != "add-to-scene") object[name] = valueToJson(value);
    return object.dump();
}

/// The values recorded on a node, typed by the algorithm's table (names it no longer has skipped).
Result<ParameterValues> parseRecordedParameters(const Algorithm& algorithm, const std::string& text, const std::string& node) {
    const auto json = nlohmann::json::parse(text, nullptr, false);
    if (json.is_discarded() || !json.is_object())
        return Result<ParameterValues>::failure(node + ": the recorded parameters are not a JSON object");
    const auto table = algorithm.parameters();
    ParameterValues values;
    for (const auto& [name, item] : json.items()) {
        const ParameterSpec* spec = findParameter(table, name);
        if (!spec) continue;
        auto value = valueFromJson(item, spec, node + ": parameter '" + name + "'");
        if (!value) return Result<ParameterValues>::failureFrom(value);
        values.set(name, std::move(*value));
    }
    return values;
}

std::string textProperty(const Node& node, const char* key) {
    const Value* v = node.property(key);
    return v && std::holds_alternative<std::string>(*v) ? std::get<std::string>(*v) : std::string();
}

}  // namespace

/// A scene command on the window's undo stack (applied before the push, so a failure pushes
/// nothing); the 3-D view follows it.
class PluginPanels::SceneCommand : public QUndoCommand {
public:
    SceneCommand(PluginPanels& owner, std::unique_ptr<Command> command)
        : QUndoCommand(QString::fromStdString(command->text())), m_owner(owner), m_command(std::move(command)) {}
    void redo() override {
        if (m_applied) m_applied = false;
        else if (!m_command->redo(m_owner.m_scene)) return;  // cannot happen: it succeeded on this state before
        m_owner.syncModels();
    }
    void undo() override {
        m_command->undo(m_owner.m_scene);
        m_owner.syncModels();
    }

private:
    PluginPanels& m_owner;
    std::unique_ptr<Command> m_command;
    bool m_applied = true;
};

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
    // The registry's node types, each able to record the panel run that made a node.
    for (const std::string& name : registry().nodeTypes().names()) {
        NodeTypeSpec spec = *registry().nodeTypes().find(name);
        const auto known = allProperties(spec);  // (no-ops once the API declares them for every node)
        if (!findParameter(known, kAlgorithmProperty))
            spec.properties.push_back(param::text(kAlgorithmProperty).makeOptional().withHelp("the algorithm id of the panel run that made the node"));
        if (!findParameter(known, kParametersProperty))
            spec.properties.push_back(param::text(kParametersProperty).makeOptional().withHelp("that run's parameter values, a JSON object"));
        ISOLAB_CHECK(m_types.add(std::move(spec)).ok());
    }
    m_scene.setNodeTypes(&m_types);
    // Observers are told synchronously, often in the middle of a command: views refresh once the
    // event loop runs again.
    m_observer = m_scene.addObserver([this](NodeId) {
        if (m_notifyPending) return;
        m_notifyPending = true;
        QMetaObject::invokeMethod(this, [this] { onSceneChanged(); }, Qt::QueuedConnection);
    });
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
        // Above the panel: "Editing <name>", Apply and New, shown while the panel edits a node.
        const std::string algorithmId = factory->algorithmId();
        auto* container = new QWidget(dock);
        auto* layout = new QVBoxLayout(container);
        layout->setContentsMargins(0, 0, 0, 0);
        Editor editor;
        editor.header = new QWidget(container);
        editor.header->setObjectName("editHeader");
        auto* headerLayout = new QHBoxLayout(editor.header);
        editor.label = new QLabel(editor.header);
        editor.label->setObjectName("editing");
        auto* applyButton = new QPushButton(tr("Apply"), editor.header);
        applyButton->setObjectName("apply");
        applyButton->setToolTip(tr("Replace the edited node's mesh and parameters (one undo step)"));
        auto* newButton = new QPushButton(tr("New"), editor.header);
        newButton->setObjectName("new");
        newButton->setToolTip(tr("Stop editing: Preview and Run add new nodes again"));
        headerLayout->addWidget(editor.label, 1);
        headerLayout->addWidget(applyButton);
        headerLayout->addWidget(newButton);
        editor.header->hide();
        connect(applyButton, &QPushButton::clicked, this, [this, algorithmId] { (void)apply(algorithmId); });  // run() reports errors
        connect(newButton, &QPushButton::clicked, this, [this, algorithmId] { stopEditing(algorithmId); });
        m_editors[algorithmId] = editor;
        auto* scroll = new QScrollArea(container);
        scroll->setWidgetResizable(true);
        scroll->setFrameShape(QFrame::NoFrame);
        scroll->setWidget(panel);
        layout->addWidget(editor.header);
        layout->addWidget(scroll, 1);
        dock->setWidget(container);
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

    m_csgEditor = new CsgEditor(*this, window);
    window->addDockWidget(Qt::LeftDockWidgetArea, m_csgEditor);
    m_csgEditor->hide();
    m_sceneDock = new SceneDock(*this, window);
    window->addDockWidget(Qt::LeftDockWidgetArea, m_sceneDock);
    m_sceneDock->hide();
    m_openSceneAction = new QAction(tr("Open Sc&ene…"), this);
    m_openSceneAction->setObjectName("openScene");
    m_openSceneAction->setToolTip(tr("Replace the plugins' scene by a scene file (undoable)"));
    connect(m_openSceneAction, &QAction::triggered, this, [this] { openSceneDialog(); });
    m_saveSceneAction = new QAction(tr("Save Scene &As…"), this);
    m_saveSceneAction->setObjectName("saveScene");
    m_saveSceneAction->setToolTip(tr("Write the plugins' scene, with the open volume and its isosurfaces, as a scene file (isolab-scene JSON)"));
    connect(m_saveSceneAction, &QAction::triggered, this, [this] { saveSceneDialog(); });
}

PluginPanels::~PluginPanels() {
    cancel();
    m_scene.removeObserver(m_observer);
}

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

std::optional<Result<RunOutput>> PluginPanels::execute(const Algorithm& algorithm, const ParameterValues& values, Scene& scratch,
                                                       bool& cancelled) {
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
    shared->scene.removeObserver(m_observer);  // the copy's changes are not the document's
    auto context = std::make_shared<Context>(
        [this](double fraction, std::string_view) {
            QMetaObject::invokeMethod(this, [this, fraction] { m_progress->setValue(static_cast<int>(fraction * 1000)); }, Qt::QueuedConnection);
            return true;
        },
        &shared->scene, &registry());
    m_context = context;
    setBusy(true);
    if (m_statusText) m_statusText->setText(tr("Running %1…").arg(QString::fromStdString(algorithm.info().id)));
    QEventLoop loop;
    std::thread worker([shared, context, &algorithm, values, &loop] {
        shared->result = runAlgorithm(algorithm, values, *context);
        QMetaObject::invokeMethod(&loop, "quit", Qt::QueuedConnection);
    });
    loop.exec();
    worker.join();
    m_context.reset();
    setBusy(false);
    cancelled = context->cancelled();
    scratch = std::move(shared->scene);
    return std::move(shared->result);
}

Result<std::map<std::string, Value>> PluginPanels::run(const std::string& algorithmId, const ParameterValues& values) {
    using R = Result<std::map<std::string, Value>>;
    if (m_running) return R::failure("another plugin run is in progress");
    const Algorithm* algorithm = registry().algorithm(algorithmId);
    if (!algorithm) return R::failure("no algorithm '" + algorithmId + "' is loaded");
    const QString name = QString::fromStdString(algorithm->info().id);

    // Every run shows its result: Preview (no output file) replaces the panel's previous preview,
    // Run writes the file and its mesh stays. While the panel edits a node, Preview shows the new
    // mesh on that node and Run (or Apply) replaces it.
    ParameterValues given = values;
    if (hasParameter(*algorithm, "add-to-scene")) given.set("add-to-scene", true);
    const bool preview = !given.has("output");
    const NodeId edited = editedNode(algorithmId);

    Scene scratch;
    bool cancelled = false;
    Result<RunOutput> result = *execute(*algorithm, given, scratch, cancelled);
    if (!result) {
        if (cancelled) {
            if (m_statusText) m_statusText->setText(tr("%1 cancelled").arg(name));
        } else {
            fail(tr("%1 failed").arg(name), diagnosticsText(result.diagnostics()));
        }
        emit runFinished(false);
        return R::failureFrom(result);
    }

    if (edited != kNoNode && m_scene.contains(edited)) {
        const bool apply = !preview || m_applyNext;
        if (auto ok = finishEdit(edited, algorithmId, given, *result, scratch, apply); !ok) {
            fail(tr("%1 failed").arg(name), diagnosticsText(ok.diagnostics()));
            emit runFinished(false);
            return R::failureFrom(ok);
        }
        if (m_statusText) m_statusText->setText(apply ? tr("%1: node updated").arg(name) : tr("%1: edit previewed").arg(name));
        emit runFinished(true);
        return R(std::move(result->report), result.diagnostics());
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
        // The new node records how it was made, so that it can be re-edited (same undo step).
        if (added != kNoNode) {
            std::vector<std::unique_ptr<Command>> record;
            record.push_back(std::make_unique<SetPropertyCommand>(added, kAlgorithmProperty, Value(algorithmId)));
            record.push_back(std::make_unique<SetPropertyCommand>(added, kParametersProperty, Value(recordedParameters(given))));
            for (auto& command : record)
                if (command->redo(m_scene)) macro->add(std::move(command));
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

Status PluginPanels::finishEdit(NodeId id, const std::string& algorithmId, const ParameterValues& values, RunOutput& output,
                                Scene& scratch, bool apply) {
    // The run's node, made in the worker's copy of the scene: its mesh and properties are the edit.
    if (!output.command) return Status::failure("the run added no node to edit with");
    const NodeId firstNew = scratch.nextId();
    if (auto ok = output.command->redo(scratch); !ok) return ok;
    const Node* made = nullptr;
    for (NodeId n : scratch.nodeIds())
        if (n >= firstNew && scratch.node(n).mesh) {
            made = &scratch.node(n);
            break;
        }
    if (!made) return Status::failure("the run made no mesh");
    const Node& node = m_scene.node(id);
    if (made->type != node.type)
        return Status::failure("the run made a '" + made->type + "' node, not a '" + node.type + "' like '" + node.name + "'");

    if (!apply) {
        LivePreview& live = m_livePreview[id];
        live.node = *made;
        live.mesh = made->mesh;
        syncModels();
        return Ok{};
    }
    // One undo step: the new mesh, the run's properties (the node's own visibility kept) and the
    // recorded parameters; undo puts the old mesh (the same object) and properties back.
    std::map<std::string, Value> next = made->properties;
    next[kAlgorithmProperty] = algorithmId;
    next[kParametersProperty] = recordedParameters(values);
    if (const Value* visible = node.property("visible")) next["visible"] = *visible;
    else next.erase("visible");
    auto macro = std::make_unique<MacroCommand>("Edit " + node.type + " '" + node.name + "'");
    macro->add(std::make_unique<SetMeshCommand>(id, made->mesh));
    for (const auto& [key, value] : node.properties)
        if (!next.count(key)) macro->add(std::make_unique<SetPropertyCommand>(id, key, std::nullopt));
    for (const auto& [key, value] : next)
        if (const Value* old = node.property(key); !old || !(*old == value)) macro->add(std::make_unique<SetPropertyCommand>(id, key, value));
    m_livePreview.erase(id);
    // An operand of csg nodes: their meshes are recomputed with the edit (the same undo step).
    if (m_csgEditor && CsgEditor::hasCsgAncestor(m_scene, id)) {
        Scene after = csg::detachedCopy(m_scene);
        if (auto ok = macro->redo(after); !ok) {
            syncModels();
            return ok;
        }
        const std::uint64_t revision = m_scene.revision();
        if (auto ok = m_csgEditor->appendAncestorUpdates(after, id, *macro); !ok) {
            syncModels();
            return ok;
        }
        if (m_scene.revision() != revision) return Status::failure("the scene changed while the CSG nodes were recomputed; nothing was applied");
    }
    m_livePreview.erase(id);
    if (auto ok = push(std::move(macro)); !ok) {
        syncModels();
        return ok;
    }
    return Ok{};
}

Status PluginPanels::push(std::unique_ptr<Command> command) {
    if (!command) return Status::failure("no command");
    if (auto ok = command->redo(m_scene); !ok) return ok;
    // Every edit leaves a scene every consumer reads the same way (SceneQuery.h), or none happens.
    if (auto ok = checkScene(m_scene); !ok) {
        command->undo(m_scene);
        return ok;
    }
    auto* step = new SceneCommand(*this, std::move(command));
    if (m_undo) m_undo->push(step);
    else {
        step->redo();
        delete step;
    }
    return Ok{};
}

std::string PluginPanels::editorOf(NodeId id) const {
    const Node* node = m_scene.find(id);
    if (!node) return {};
    const std::string algorithmId = textProperty(*node, kAlgorithmProperty);
    return m_editors.count(algorithmId) && node->property(kParametersProperty) ? algorithmId : std::string();
}

ParameterForm* PluginPanels::formFor(const std::string& algorithmId) const {
    QDockWidget* dock = dockFor(algorithmId);
    return dock ? dock->findChild<ParameterForm*>() : nullptr;
}

Status PluginPanels::editNode(NodeId id) {
    const Node* node = m_scene.find(id);
    if (!node) return Status::failure("no node " + std::to_string(id));
    const std::string algorithmId = editorOf(id);
    if (algorithmId.empty())
        return Status::failure("'" + node->name + "' was not made by a plugin panel here, so there are no parameters to edit");
    const Algorithm* algorithm = registry().algorithm(algorithmId);
    ParameterForm* form = formFor(algorithmId);
    if (!algorithm || !form) return Status::failure("no panel for '" + algorithmId + "'");
    auto values = parseRecordedParameters(*algorithm, textProperty(*node, kParametersProperty), node->name);
    if (!values) return Status::failureFrom(values);
    if (hasParameter(*algorithm, "output")) values->set("output", std::string());
    if (m_running) return Status::failure("a plugin run is in progress");

    Editor& editor = m_editors[algorithmId];
    if (editor.node != id) {
        m_livePreview.erase(editor.node);
        editor.node = id;
    }
    // An edited preview is the user's node now: the panel's next Preview does not replace it.
    for (auto& [alg, preview] : m_previews)
        if (preview == id) preview = kNoNode;
    form->setValues(*values);
    updateEditors();
    syncModels();
    QDockWidget* dock = dockFor(algorithmId);
    dock->show();
    dock->raise();
    return Ok{};
}

NodeId PluginPanels::editedNode(const std::string& algorithmId) const {
    auto it = m_editors.find(algorithmId);
    return it == m_editors.end() ? kNoNode : it->second.node;
}

void PluginPanels::stopEditing(const std::string& algorithmId) {
    auto it = m_editors.find(algorithmId);
    if (it == m_editors.end() || it->second.node == kNoNode) return;
    m_livePreview.erase(it->second.node);
    it->second.node = kNoNode;
    updateEditors();
    syncModels();
}

Status PluginPanels::apply(const std::string& algorithmId) {
    if (editedNode(algorithmId) == kNoNode) return Status::failure("the panel edits no node");
    ParameterForm* form = formFor(algorithmId);
    if (!form) return Status::failure("no panel for '" + algorithmId + "'");
    ParameterValues values = form->values();
    values.erase("output");
    m_applyNext = true;
    auto result = run(algorithmId, values);
    m_applyNext = false;
    return result ? Status(Ok{}) : Status::failureFrom(result);
}

void PluginPanels::setLivePreview(NodeId id, std::shared_ptr<const geom::TriangleMesh> mesh) {
    const Node* node = m_scene.find(id);
    if (!mesh || !node) {
        if (m_livePreview.erase(id)) syncModels();
        return;
    }
    m_livePreview[id] = LivePreview{std::move(mesh), *node};
    syncModels();
}

const geom::TriangleMesh* PluginPanels::livePreviewOf(NodeId id) const {
    auto it = m_livePreview.find(id);
    return it == m_livePreview.end() ? nullptr : it->second.mesh.get();
}

void PluginPanels::updateEditors() {
    for (auto& [algorithmId, editor] : m_editors) {
        const Node* node = editor.node == kNoNode ? nullptr : m_scene.find(editor.node);
        editor.header->setVisible(node != nullptr);
        if (node) editor.label->setText(tr("Editing %1").arg(QString::fromStdString(node->name.empty() ? node->type : node->name)));
    }
}

void PluginPanels::onSceneChanged() {
    m_notifyPending = false;
    // An edited node that is gone (undo of its creation, delete, open) or that another run no
    // longer records ends its edit.
    for (auto& [algorithmId, editor] : m_editors) {
        if (editor.node == kNoNode) continue;
        const Node* node = m_scene.find(editor.node);
        if (!node || textProperty(*node, kAlgorithmProperty) != algorithmId) {
            m_livePreview.erase(editor.node);
            editor.node = kNoNode;
        }
    }
    updateEditors();
    syncModels();
    emit sceneChanged();
}

void PluginPanels::setHighlightedNode(NodeId id) {
    if (id == m_highlighted) return;
    m_shown.erase(m_highlighted);  // redrawn in their colours by syncModels
    m_shown.erase(id);
    m_highlighted = id;
    syncModels();
}

Status PluginPanels::saveScene(const std::string& path) {
    if (!m_documentHooks.save) return plugin::saveScene(m_scene, path);
    // The file gets the document's nodes too; they are added to a copy without the panels'
    // observers, the plugins' scene stays as it is.
    Scene file = m_scene.detachedCopy();
    if (auto ok = m_documentHooks.save(file); !ok) return ok;
    return plugin::saveScene(file, path);
}

Status PluginPanels::openScene(const std::string& path) {
    if (m_running) return Status::failure("a plugin run is in progress; open the scene when it is over");
    auto loaded = loadScene(path, &m_types);
    if (!loaded) return Status::failureFrom(loaded);
    if (auto ok = checkScene(*loaded); !ok) {  // refused as every consumer refuses it (SceneQuery.h)
        std::vector<Diagnostic> errors = ok.diagnostics();
        for (auto& d : errors) d.location = d.location.empty() ? path : path + ": " + d.location;
        return Status::failure(std::move(errors));
    }
    std::vector<Diagnostic> warnings = loaded.diagnostics();
    // The volume nodes are the document's (the app opens them), not the plugins' models.
    const std::vector<NodeId> volumes = m_documentHooks.open ? documentVolumeNodes(*loaded) : std::vector<NodeId>{};
    Scene::State next = loaded->state();
    if (!volumes.empty()) next.nodes = nodesWithout(*loaded, volumes);
    const std::string file = std::filesystem::path(path).filename().string();
    auto command = std::make_unique<ReplaceSceneCommand>(std::move(next), "Open scene '" + file + "'");
    if (auto ok = command->redo(m_scene); !ok) return ok;
    // The previews and edits of the old scene's ids do not carry over to the new one's.
    for (auto& [algorithmId, editor] : m_editors) editor.node = kNoNode;
    m_livePreview.clear();
    m_previews.clear();
    // One undo step: the plugins' scene and what the document hook changes.
    const bool macro = m_undo && !volumes.empty();
    if (macro) m_undo->beginMacro(QString::fromStdString("Open scene '" + file + "'"));
    auto* step = new SceneCommand(*this, std::move(command));
    if (m_undo) m_undo->push(step);
    else {
        step->redo();
        delete step;
    }
    if (!volumes.empty()) m_documentHooks.open(*loaded, volumes, path);
    if (macro) m_undo->endMacro();
    updateEditors();
    return Status(Ok{}, std::move(warnings));
}

void PluginPanels::saveSceneDialog(const QString& chosen) {
    const QString path = !chosen.isEmpty() ? chosen : QFileDialog::getSaveFileName(m_window, tr("Save Scene As"), QString(), tr("Isolab scenes (*.json)"));
    if (path.isEmpty()) return;
    if (auto ok = saveScene(path.toStdString()); !ok) fail(tr("Cannot save the scene"), diagnosticsText(ok.diagnostics()));
    else if (m_statusText) m_statusText->setText(tr("Scene saved to %1").arg(path));
}

void PluginPanels::openSceneDialog(const QString& chosen) {
    const QString path = !chosen.isEmpty() ? chosen : QFileDialog::getOpenFileName(m_window, tr("Open Scene"), QString(), tr("Isolab scenes (*.json)"));
    if (path.isEmpty()) return;
    auto ok = openScene(path.toStdString());
    if (!ok) {
        fail(tr("Cannot open the scene"), diagnosticsText(ok.diagnostics()));
        return;
    }
    if (m_statusText) {
        const QString warnings = diagnosticsText(ok.diagnostics());
        m_statusText->setText(warnings.isEmpty() ? tr("Scene opened from %1").arg(path) : warnings);
    }
}

const geom::TriangleMesh* PluginPanels::shownMesh(NodeId id) const {
    auto it = m_shown.find(id);
    return it == m_shown.end() ? nullptr : it->second;
}

void PluginPanels::syncModels() {
    std::map<NodeId, const geom::TriangleMesh*> next;
    std::map<NodeId, Placed> placed;
    for (NodeId id : m_scene.nodeIds()) {
        const Node& node = m_scene.node(id);
        if (!node.mesh || !shownInScene(m_scene, id)) continue;
        auto live = m_livePreview.find(id);
        const bool previewed = live != m_livePreview.end();
        const geom::TriangleMesh* mesh = previewed ? live->second.mesh.get() : node.mesh.get();
        // Meshes are in their nodes' own coordinates: the view shows them where the transforms of
        // the node (the previewed one's while an edit is previewed) and its ancestors put them.
        // (SceneQuery's rule; the scene was checked when it came in, so a bad transform is not
        // drawn rather than drawn somewhere else.)
        auto parentWorld = worldTransform(m_scene, node.parent);
        auto local = localTransform(previewed ? live->second.node : node);
        if (!parentWorld || !local) continue;
        const geom::Transform transform = *parentWorld * *local;
        const geom::Matrix4& world = transform.matrix();
        if (!(world == geom::Matrix4::identity())) {
            auto known = m_placed.find(id);
            if (known != m_placed.end() && known->second.source == mesh && known->second.world == world.a) {
                placed[id] = known->second;
            } else {
                Placed p{mesh, world.a, std::make_shared<geom::TriangleMesh>(*mesh)};
                geom::transformMesh(*p.mesh, transform);
                placed[id] = p;
            }
            mesh = placed[id].mesh.get();
        }
        next[id] = mesh;
        auto it = m_shown.find(id);
        if (it == m_shown.end() || it->second != mesh) {
            // The node selected in the Scene dock is drawn in a lighter shade of its colour.
            std::array<double, 3> colour = modelColour(id);
            if (id == m_highlighted)
                for (double& c : colour) c += (1.0 - c) * 0.6;
            m_view->setModelMesh(static_cast<int>(id), *mesh, colour);
        }
    }
    for (const auto& [id, mesh] : m_shown)
        if (!next.count(id)) m_view->removeModelMesh(static_cast<int>(id));
    m_shown = std::move(next);
    m_placed = std::move(placed);
}

std::array<double, 3> modelColour(NodeId id) {
    static constexpr std::array<std::array<double, 3>, 6> palette{{
        {0.55, 0.75, 0.95}, {0.95, 0.65, 0.35}, {0.60, 0.90, 0.55}, {0.90, 0.55, 0.80}, {0.95, 0.90, 0.45}, {0.55, 0.90, 0.90}}};
    return palette[static_cast<std::size_t>(id % palette.size())];
}

}  // namespace isolab::app
