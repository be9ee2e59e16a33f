// PluginPanels: the run machinery — a panel's algorithm on a worker thread, its result as an undo step, re-editing nodes.
#include "PluginPanels.h"

#include <QDockWidget>
#include <QEventLoop>
#include <QLabel>
#include <QProgressBar>
#include <QUndoCommand>
#include <QUndoStack>

#include <algorithm>
#include <optional>
#include <thread>

#include "CsgEditor.h"
#include "PluginPanelsDetail.h"
#include "core/SceneDocument.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Json.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/ui/ParameterForm.h"

namespace isolab::app {

using namespace plugin;

namespace {

bool hasParameter(const Algorithm& algorithm, const std::string& name) {
    const auto table = algorithm.parameters();
    return std::any_of(table.begin(), table.end(), [&](const ParameterSpec& p) { return p.name == name; });
}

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

}  // namespace

/// One run's document change on the window's undo stack: the plugin command (and the removal of
/// the panel's previous preview) applied to the document's scene, the 3-D view following it.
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
    shared->scene = m_scene.detachedCopy();  // without the document's and the panels' observers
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
        // A report with nested objects (the built-ins') is shown flat, as the CLI prints its keys.
        if (auto& r = *shared->result; r && r->report.empty() && !context->reportJson().empty()) r->report = reportFromJson(context->reportJson());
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

Result<ParameterValues> PluginPanels::recordedValues(NodeId id) const {
    const Node* node = m_scene.find(id);
    if (!node) return Result<ParameterValues>::failure("no node " + std::to_string(id));
    const std::string algorithmId = textProperty(*node, kAlgorithmProperty);
    const Algorithm* algorithm = registry().algorithm(algorithmId);
    if (!algorithm || !node->property(kParametersProperty))
        return Result<ParameterValues>::failure("'" + node->name + "' records no parameters of a loaded algorithm");
    return parseRecordedParameters(*algorithm, textProperty(*node, kParametersProperty), node->name);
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

void PluginPanels::updateEditors() {
    for (auto& [algorithmId, editor] : m_editors) {
        const Node* node = editor.node == kNoNode ? nullptr : m_scene.find(editor.node);
        editor.header->setVisible(node != nullptr);
        if (node) editor.label->setText(tr("Editing %1").arg(QString::fromStdString(node->name.empty() ? node->type : node->name)));
    }
}

}  // namespace isolab::app
