// PluginPanels: the document's scene and the 3-D view — scene files, live previews, highlighting, the models drawn where the scene puts them.
#include "PluginPanels.h"

#include <QFileDialog>
#include <QLabel>
#include <QMainWindow>
#include <QUndoStack>

#include <array>
#include <cmath>
#include <filesystem>
#include <optional>

#include "isolab/geom/Srgb.h"
#include "views/SurfaceView.h"
#include "PluginPanelsDetail.h"
#include "TimelineDock.h"
#include "core/SceneDocument.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneDisplay.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"
#include "isolab/plugin/ui/ParameterForm.h"

namespace isolab::app {

using namespace plugin;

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
    prefillVolumeInputs();
    syncModels();
    emit sceneChanged();
}

void PluginPanels::prefillVolumeInputs() {
    std::string path;
    for (NodeId id : m_scene.node(m_scene.rootId()).children) {
        const Node& n = m_scene.node(id);
        if (n.type != "volume") continue;
        auto p = plugin::textProperty(n, "path", "");
        if (p && std::filesystem::path(*p).is_absolute()) path = *p;
        break;
    }
    if (path.empty()) return;
    for (const auto& factory : m_builtinPanels) {
        const std::string& id = factory->algorithmId();
        ParameterForm* form = formFor(id);
        const Algorithm* algorithm = registry().algorithm(id);
        if (!form || !algorithm || !findParameter(algorithm->parameters(), "input")) continue;
        ParameterValues values = form->values();
        const std::string current = values.has("input") ? values.getString("input") : std::string();
        if (!current.empty() && current != m_prefilled[id]) continue;  // the user's own choice
        values.set("input", Value(path));
        form->setValues(values);
        m_prefilled[id] = path;
    }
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
    // The hook changes a copy without the panels' observers; the scene stays as it is.
    Scene file = m_scene.detachedCopy();
    if (auto ok = m_documentHooks.save(file); !ok) return ok;
    return plugin::saveScene(file, path);
}

Status PluginPanels::replaceScene(Scene::State next, const std::string& text) {
    if (m_running) return Status::failure("a plugin run is in progress; open the scene when it is over");
    auto command = std::make_unique<ReplaceSceneCommand>(std::move(next), text);
    if (auto ok = command->redo(m_scene); !ok) return ok;
    // The previews and edits of the old scene's ids do not carry over to the new one's.
    for (auto& [algorithmId, editor] : m_editors) editor.node = kNoNode;
    m_livePreview.clear();
    m_previews.clear();
    auto* step = new SceneCommand(*this, std::move(command));
    if (m_undo) m_undo->push(step);
    else {
        step->redo();
        delete step;
    }
    updateEditors();
    return Ok{};
}

Status PluginPanels::openScene(const std::string& path) {
    if (m_running) return Status::failure("a plugin run is in progress; open the scene when it is over");
    auto loaded = loadScene(path, &m_types);
    if (!loaded) return Status::failureFrom(loaded);
    const auto located = [&path](std::vector<Diagnostic> errors) {
        for (auto& d : errors) d.location = d.location.empty() ? path : path + ": " + d.location;
        return Status::failure(std::move(errors));
    };
    if (auto ok = checkScene(*loaded); !ok) return located(ok.diagnostics());  // refused as every consumer refuses it (SceneQuery.h)
    std::vector<Diagnostic> warnings = loaded.diagnostics();
    // Its isosurface layers must read back, or the document would silently drop them.
    for (NodeId id : loaded->nodeIds()) {
        if (!isLayerNode(*loaded, id)) continue;
        auto layer = layerFromNode(*loaded, id);
        if (!layer) return located(layer.diagnostics());
        for (auto d : layer.diagnostics()) warnings.push_back(std::move(d));
    }
    Status opened = m_documentHooks.open
                        ? m_documentHooks.open(std::move(*loaded), path)
                        : replaceScene(loaded->state(), "Open scene '" + std::filesystem::path(path).filename().string() + "'");
    if (!opened) return opened;
    for (auto d : opened.diagnostics()) warnings.push_back(std::move(d));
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

void PluginPanels::setTime(double seconds) {
    if (seconds == m_time || !std::isfinite(seconds)) return;
    m_time = seconds;
    if (m_timeline && m_timeline->time() != seconds) m_timeline->setTime(seconds);
    if (!m_scene.findByType("animation").empty()) syncModels();
}

void PluginPanels::syncModels() {
    // The view shows the scene at the timeline's time, as the renderers render it (SceneTime.h): a
    // scene with animation nodes is evaluated first (payloads are shared, not copied). One whose
    // tracks fail is drawn as stored: the app refuses such scenes as they come in (checkScene).
    std::optional<Scene> evaluated;
    if (!m_scene.findByType("animation").empty())
        if (auto atTime = sceneAtTime(m_scene, m_time)) evaluated = std::move(*atTime);
    const Scene& scene = evaluated ? *evaluated : m_scene;
    std::map<NodeId, const geom::TriangleMesh*> next;
    std::map<NodeId, bool> nextUnlit;
    std::map<NodeId, std::array<double, 4>> nextColour;
    std::map<NodeId, Placed> placed;
    std::map<NodeId, DisplayMesh> display;
    for (NodeId id : scene.nodeIds()) {
        const Node& node = scene.node(id);
        // Curves and surfaces without a payload are drawn as SceneDisplay.h makes them (kept while
        // their properties stay as they are).
        const geom::TriangleMesh* payload = node.mesh.get();
        if (!payload && hasDisplayMesh(node.type) && shownInViews(scene, id)) {
            auto known = m_display.find(id);
            if (known != m_display.end() && known->second.properties == node.properties) {
                display[id] = known->second;
            } else if (auto made = displayMesh(node)) {
                display[id] = {node.properties, std::make_shared<const geom::TriangleMesh>(std::move(*made))};
            }
            if (display.count(id)) payload = display[id].mesh.get();
        }
        // The isosurface layers are the window's surfaces, drawn with their own colours.
        // A csg union is drawn as its operands (POV-Ray's union: a transparent one shows the
        // inner surfaces; a merge is its one boundary), as the ray tracer renders it.
        if (!payload || isLayerNode(scene, id) || !shownInViews(scene, id)) continue;
        auto live = m_livePreview.find(id);
        const bool previewed = live != m_livePreview.end();
        const geom::TriangleMesh* mesh = previewed ? live->second.mesh.get() : payload;
        // Meshes are in their nodes' own coordinates: the view shows them where the transforms of
        // the node (the previewed one's while an edit is previewed) and its ancestors put them.
        // (SceneQuery's rule; the scene was checked when it came in, so a bad transform is not
        // drawn rather than drawn somewhere else.)
        auto parentWorld = worldTransform(scene, node.parent);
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
        // A mesh whose vertex colours are baked radiosity is drawn unlit (a bad flag: lit, as before).
        const auto baked = plugin::boolProperty(previewed ? live->second.node : node, "baked_lighting", false);
        const bool unlit = baked && *baked;
        next[id] = mesh;
        nextUnlit[id] = unlit;
        // Its material's diffuse colour (its own or an ancestor's, at the time shown, as the
        // renderers take it), else the palette's; the node selected in the Scene dock is drawn in
        // a lighter shade of it.
        // A transparent material is drawn with opacity 1 - transparency (VTK's translucent pass;
        // depth peeling while a volume is rendered with it).
        const std::array<double, 3> base = modelColour(id);
        std::array<double, 4> colour{base[0], base[1], base[2], 1.0};
        if (auto material = effectiveMaterial(scene, id); material && *material) {
            if (const Value* diffuse = (*material)->property("diffuse"); diffuse && std::holds_alternative<Vec3>(*diffuse))
                for (int c = 0; c < 3; ++c) colour[c] = geom::srgbFromLinear(std::get<Vec3>(*diffuse)[c]);
            if (auto desc = materialFromNode(**material)) colour[3] = std::clamp(1.0 - desc->transparency, 0.0, 1.0);
        }
        if (id == m_highlighted)
            for (int c = 0; c < 3; ++c) colour[c] += (1.0 - colour[c]) * 0.6;
        nextColour[id] = colour;
        auto it = m_shown.find(id);
        auto wasUnlit = m_shownUnlit.find(id);
        auto wasColour = m_shownColour.find(id);
        if (it == m_shown.end() || it->second != mesh || wasUnlit == m_shownUnlit.end() || wasUnlit->second != unlit ||
            wasColour == m_shownColour.end() || wasColour->second != colour)
            m_view->setModelMesh(static_cast<int>(id), *mesh, {colour[0], colour[1], colour[2]}, unlit, colour[3]);
    }
    for (const auto& [id, mesh] : m_shown)
        if (!next.count(id)) m_view->removeModelMesh(static_cast<int>(id));
    m_shown = std::move(next);
    m_shownUnlit = std::move(nextUnlit);
    m_shownColour = std::move(nextColour);
    m_placed = std::move(placed);
    m_display = std::move(display);
}

std::array<double, 3> modelColour(NodeId id) {
    static constexpr std::array<std::array<double, 3>, 6> palette{{
        {0.55, 0.75, 0.95}, {0.95, 0.65, 0.35}, {0.60, 0.90, 0.55}, {0.90, 0.55, 0.80}, {0.95, 0.90, 0.45}, {0.55, 0.90, 0.90}}};
    return palette[static_cast<std::size_t>(id % palette.size())];
}

}  // namespace isolab::app
