#include "Session.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>

#include "LabelMapDocument.h"
#include "SceneDocument.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

#include <algorithm>
#include <filesystem>
#include <cmath>

namespace isolab::app {

namespace {

QJsonArray toArray(const Vec3d& v) { return QJsonArray{v.x, v.y, v.z}; }

bool fromArray(const QJsonValue& value, Vec3d& v) {
    const QJsonArray a = value.toArray();
    if (a.size() != 3) return false;
    for (int i = 0; i < 3; ++i)
        if (!a[i].isDouble()) return false;
    v = {a[0].toDouble(), a[1].toDouble(), a[2].toDouble()};
    return true;
}

/// The view state: what v1 sessions hold at their top level and v2 sessions in "workspace".
QJsonObject viewToJson(const SessionState& s) {
    QJsonObject root;
    root["windowLevel"] = QJsonObject{{"window", s.windowLevel.window}, {"level", s.windowLevel.level}};
    root["crosshairMm"] = toArray(s.crosshairMm);
    root["layout"] = viewLayoutName(s.layout);
    root["focusView"] = s.focusView;
    root["oblique"] = QJsonObject{{"on", s.oblique},
                                  {"anglesDegrees", QJsonArray{s.obliqueAnglesDegrees[0], s.obliqueAnglesDegrees[1]}}};
    if (s.camera.valid)
        root["camera"] = QJsonObject{{"position", toArray(s.camera.position)},
                                     {"focalPoint", toArray(s.camera.focalPoint)},
                                     {"viewUp", toArray(s.camera.viewUp)},
                                     {"viewAngleDegrees", s.camera.viewAngleDegrees},
                                     {"parallelScale", s.camera.parallelScale}};
    QJsonArray measurements;
    for (const auto& m : s.measurements) {
        QJsonArray points;
        for (const auto& p : m.pointsMm) points.append(toArray(p));
        measurements.append(QJsonObject{{"kind", m.kind == Measurement::Kind::Distance ? "distance" : "angle"}, {"pointsMm", points}});
    }
    root["measurements"] = measurements;
    if (s.timeSeconds != 0) root["time"] = s.timeSeconds;  // only where something is animated (version 1 files never have it)
    if (!s.volumeRendering.empty()) {
        QJsonObject rendering;
        for (const auto& [key, settings] : s.volumeRendering) rendering[QString::fromStdString(key)] = volumeRenderingToJson(settings);
        root["volumeRendering"] = rendering;
    }
    return root;
}

Status viewFromJson(const QJsonObject& root, SessionState& s) {
    using R = Status;
    const QJsonObject wl = root["windowLevel"].toObject();
    s.windowLevel = {wl["window"].toDouble(1), wl["level"].toDouble(0)};
    if (!(s.windowLevel.window > 0)) return R::failure("windowLevel.window must be positive");
    if (!fromArray(root["crosshairMm"], s.crosshairMm)) return R::failure("crosshairMm must be three numbers");
    const auto layout = viewLayoutFromName(root["layout"].toString("2x2").toStdString());
    if (!layout) return R::failure("unknown layout '" + root["layout"].toString().toStdString() + "'");
    s.layout = *layout;
    s.focusView = std::clamp(root["focusView"].toInt(0), 0, 3);
    if (root.contains("oblique")) {
        const QJsonObject o = root["oblique"].toObject();
        const QJsonArray a = o["anglesDegrees"].toArray();
        if (!o["on"].isBool() || a.size() != 2 || !a[0].isDouble() || !a[1].isDouble())
            return R::failure("oblique needs on (true/false) and anglesDegrees (two numbers)");
        s.oblique = o["on"].toBool();
        s.obliqueAnglesDegrees = {a[0].toDouble(), a[1].toDouble()};
    }
    if (root.contains("camera")) {
        const QJsonObject c = root["camera"].toObject();
        s.camera.valid = fromArray(c["position"], s.camera.position) && fromArray(c["focalPoint"], s.camera.focalPoint) &&
                         fromArray(c["viewUp"], s.camera.viewUp);
        if (!s.camera.valid) return R::failure("camera needs position, focalPoint and viewUp");
        s.camera.viewAngleDegrees = c["viewAngleDegrees"].toDouble(30);
        s.camera.parallelScale = c["parallelScale"].toDouble(1);
    }
    if (root.contains("time")) {
        if (!root["time"].isDouble()) return R::failure("time must be a number of seconds");
        s.timeSeconds = root["time"].toDouble();
    }
    const QJsonObject rendering = root["volumeRendering"].toObject();
    for (auto it = rendering.begin(); it != rendering.end(); ++it) {
        auto settings = volumeRenderingFromJson(it.value().toObject());
        if (!settings) return R::failure(settings.errorText() + " (dataset " + it.key().toStdString() + ")");
        s.volumeRendering[it.key().toStdString()] = std::move(*settings);
    }
    for (const auto& value : root["measurements"].toArray()) {
        const QJsonObject o = value.toObject();
        Measurement m;
        const QString kind = o["kind"].toString();
        if (kind == "distance") m.kind = Measurement::Kind::Distance;
        else if (kind == "angle") m.kind = Measurement::Kind::Angle;
        else return R::failure("unknown measurement kind '" + kind.toStdString() + "'");
        for (const auto& p : o["pointsMm"].toArray()) {
            Vec3d v;
            if (!fromArray(p, v)) return R::failure("a measurement point must be three numbers");
            m.pointsMm.push_back(v);
        }
        if (!m.complete()) return R::failure("a measurement has the wrong number of points");
        s.measurements.push_back(m);
    }
    return Ok{};
}

}  // namespace

std::string sessionV1ToJson(const SessionState& s) {
    QJsonObject root = viewToJson(s);
    root["format"] = "isolab-session";
    root["version"] = 1;
    root["dataPath"] = QString::fromStdString(s.dataPath);
    root["seriesUid"] = QString::fromStdString(s.seriesUid);
    if (s.volumeIndex > 0) root["volumeIndex"] = s.volumeIndex;
    QJsonArray surfaces;
    for (const auto& layer : s.surfaces)
        surfaces.append(QJsonObject{{"name", QString::fromStdString(layer.name)},
                                    {"level", layer.level},
                                    {"colour", QJsonArray{layer.colour[0], layer.colour[1], layer.colour[2]}},
                                    {"opacity", layer.opacity},
                                    {"visible", layer.visible},
                                    {"smoothIterations", layer.post.smoothIterations},
                                    {"decimateFraction", layer.post.decimateFraction},
                                    {"largestComponent", layer.post.largest}});
    root["surfaces"] = surfaces;
    return QJsonDocument(root).toJson(QJsonDocument::Indented).toStdString();
}

Result<SessionState> sessionV1FromJson(const std::string& json) {
    using R = Result<SessionState>;
    QJsonParseError error{};
    const auto doc = QJsonDocument::fromJson(QByteArray::fromStdString(json), &error);
    if (doc.isNull()) return R::failure("not a session file: " + error.errorString().toStdString());
    const QJsonObject root = doc.object();
    if (root["format"].toString() != "isolab-session") return R::failure("not an Isolab session (format field)");
    const int version = root["version"].toInt(-1);
    if (version != 1)
        return R::failure("session version " + std::to_string(version) + " is not supported (this Isolab reads versions 1 and " +
                          std::to_string(kSessionVersion) + "; version 2 sessions are \"isolab-scene\" files)");
    SessionState s;
    s.dataPath = root["dataPath"].toString().toStdString();
    if (s.dataPath.empty()) return R::failure("the session names no data (dataPath)");
    s.seriesUid = root["seriesUid"].toString().toStdString();
    s.volumeIndex = std::max(0, root["volumeIndex"].toInt(0));  // absent in sessions before 4-D support
    if (auto ok = viewFromJson(root, s); !ok) return R::failureFrom(ok);
    for (const auto& value : root["surfaces"].toArray()) {
        const QJsonObject o = value.toObject();
        SurfaceLayer layer;
        if (!o["level"].isDouble()) return R::failure("a surface has no level");
        layer.level = o["level"].toDouble();
        layer.name = o["name"].toString().toStdString();
        const QJsonArray c = o["colour"].toArray();
        if (c.size() == 3)
            for (int i = 0; i < 3; ++i) layer.colour[static_cast<std::size_t>(i)] = std::clamp(c[i].toDouble(), 0.0, 1.0);
        layer.opacity = std::clamp(o["opacity"].toDouble(1), 0.0, 1.0);
        layer.visible = o["visible"].toBool(true);
        const double smooth = o["smoothIterations"].toDouble(0);
        if (!(smooth >= 0 && smooth <= 10000 && smooth == std::floor(smooth)))
            return R::failure("a surface's smoothIterations is not a whole number from 0 to 10000");
        layer.post.smoothIterations = static_cast<int>(smooth);
        layer.post.decimateFraction = o["decimateFraction"].toDouble(1);
        if (o.contains("largestComponent") && !o["largestComponent"].isBool()) return R::failure("a surface's largestComponent is not true or false");
        layer.post.largest = o["largestComponent"].toBool(false);
        if (!(layer.post.decimateFraction > 0 && layer.post.decimateFraction <= 1))
            return R::failure("a surface's decimateFraction is not in (0, 1]");
        s.surfaces.push_back(layer);
    }
    return s;
}

plugin::Scene sessionScene(const SessionState& s) {
    plugin::Scene scene;
    if (s.dataPath.empty()) return scene;
    plugin::NodeTree volume =
        volumeNodeTree(std::filesystem::path(s.dataPath).filename().string(), s.dataPath, s.seriesUid, s.volumeIndex);
    scene.assignIds(volume);
    const plugin::NodeId volumeId = volume.nodes[0].id;
    ISOLAB_CHECK(scene.insertTree(std::move(volume), scene.rootId()).ok());
    for (SurfaceLayer layer : s.surfaces) {
        layer.id = static_cast<int>(reserveNodeId(scene));
        ISOLAB_CHECK(scene.insertTree(layerTree(layer, reserveNodeId(scene)), volumeId).ok());
    }
    return scene;
}

namespace {

/// Writes each label map's voxels to its sidecar beside the session (named by their hash, so a file
/// the old session names is never overwritten) and names it in the node's "path".
Status writeLabelMapSidecars(plugin::Scene& scene, const std::filesystem::path& session, std::vector<std::string>& written) {
    for (plugin::NodeId id : scene.nodeIds()) {
        const plugin::Node& node = scene.node(id);
        if (node.type != "labelmap" || !node.volume) continue;
        const std::string name = labelMapSidecarName(session, *node.volume);
        const std::filesystem::path file = session.parent_path() / name;
        std::error_code ec;
        if (!std::filesystem::exists(file, ec))
            if (auto ok = volume::writeLabelMap(*node.volume, file); !ok) return ok;
        written.push_back(name);
        (void)scene.setProperty(id, "path", plugin::Value(name));
    }
    return Ok{};
}

/// Deletes the session's label map sidecars that it no longer names.
void removeStaleLabelMaps(const std::filesystem::path& session, const std::vector<std::string>& keep) {
    std::error_code ec;
    const std::string prefix = session.filename().string() + ".labels-";
    const std::filesystem::path folder = session.has_parent_path() ? session.parent_path() : std::filesystem::path(".");
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(prefix, 0) != 0 || name.size() < 5 || name.substr(name.size() - 5) != ".nrrd") continue;
        if (std::find(keep.begin(), keep.end(), name) == keep.end()) std::filesystem::remove(entry.path(), ec);
    }
}

}  // namespace

Status writeSessionFile(const SessionState& session, const QString& path) {
    plugin::Scene scene = session.scene ? session.scene->detachedCopy() : sessionScene(session);
    std::vector<std::string> labelFiles;
    if (auto ok = writeLabelMapSidecars(scene, path.toStdString(), labelFiles); !ok) return ok;
    QJsonObject workspace = viewToJson(session);
    workspace["session_version"] = kSessionVersion;
    plugin::SceneWriteOptions options;
    options.meshSidecars = true;
    options.workspace = QJsonDocument(workspace).toJson(QJsonDocument::Compact).toStdString();
    auto saved = plugin::saveScene(scene, path.toStdString(), options);
    if (saved) removeStaleLabelMaps(path.toStdString(), labelFiles);
    return saved;
}

Status writeSessionV1File(const SessionState& session, const QString& path) {
    QSaveFile file(path);
    const std::string text = sessionV1ToJson(session);
    if (!file.open(QIODevice::WriteOnly) || file.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size()) ||
        !file.commit())
        return Status::failure(file.errorString().toStdString(), path.toStdString());
    return Ok{};
}

namespace {

/// A version 2 session: the scene file's workspace is the view state; the data and the layers are
/// the scene's volume node's.
Result<SessionState> sessionFromScene(plugin::SceneFileContents contents, const std::filesystem::path& file) {
    using R = Result<SessionState>;
    const std::string where = file.string();
    if (contents.workspace.empty())
        return R::failure("a scene file without a workspace, not a session: open it with File > Open Scene", where);
    const auto doc = QJsonDocument::fromJson(QByteArray::fromStdString(contents.workspace));
    const QJsonObject workspace = doc.object();
    const int version = workspace["session_version"].toInt(-1);
    if (version != kSessionVersion)
        return R::failure("session version " + std::to_string(version) + " is not supported (this Isolab reads versions 1 and " +
                              std::to_string(kSessionVersion) + ")",
                          where + ": /workspace/session_version");
    SessionState s;
    if (auto ok = viewFromJson(workspace, s); !ok) return R::failure(ok.errorText(), where + ": /workspace");
    plugin::Scene& scene = contents.scene;
    const auto volumes = documentVolumeNodes(scene);
    if (!volumes.empty()) {
        // A relative path is the session file's folder's (a session travelling with its data).
        auto volume = volumeNodeData(scene, volumes.front(), file.parent_path());
        if (!volume) return R::failure(volume.errorText(), where);
        s.dataPath = volume->path.string();
        s.seriesUid = volume->series;
        s.volumeIndex = volume->volumeIndex;
        (void)scene.setProperty(volumes.front(), "path", plugin::Value(s.dataPath));
        for (plugin::NodeId child : scene.node(volumes.front()).children) {
            // A label map's sidecar is the session folder's.
            if (const plugin::Node& n = scene.node(child); n.type == "labelmap") {
                if (const auto* p = n.property("path"); p && std::holds_alternative<std::string>(*p)) {
                    const std::filesystem::path sidecar(std::get<std::string>(*p));
                    if (sidecar.is_relative()) (void)scene.setProperty(child, "path", plugin::Value((file.parent_path() / sidecar).string()));
                }
            }
            if (!isLayerNode(scene, child)) continue;
            auto layer = layerFromNode(scene, child);
            if (!layer) return R::failure(layer.errorText(), where);
            s.surfaces.push_back(std::move(*layer));
        }
    }
    s.scene = std::make_shared<const plugin::Scene>(scene.detachedCopy());
    return s;
}

}  // namespace

Result<SessionState> readSessionFile(const QString& path, const plugin::NodeTypes* types) {
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) return Result<SessionState>::failure(file.errorString().toStdString(), path.toStdString());
    const QByteArray bytes = file.readAll();
    const std::filesystem::path location(path.toStdString());
    const std::filesystem::path folder = location.has_parent_path() ? location.parent_path() : std::filesystem::path(".");
    // The format decides the reader (version 2 keeps its meshes in sidecars, so the JSON is small).
    const QString format = QJsonDocument::fromJson(bytes).object()["format"].toString();
    if (format == QLatin1String(plugin::kSceneFormatName)) {
        auto contents = plugin::sceneFileFromJson(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())),
                                                  location.string(), types, folder);
        if (!contents) return Result<SessionState>::failureFrom(contents);
        if (auto ok = plugin::checkScene(contents->scene); !ok)
            return Result<SessionState>::failure(location.string() + ": " + ok.errorText());
        return sessionFromScene(std::move(*contents), folder / location.filename());
    }
    auto session = sessionV1FromJson(bytes.toStdString());
    if (!session) {
        auto diagnostics = session.diagnostics();
        for (auto& d : diagnostics) d.location = path.toStdString();
        return Result<SessionState>::failure(std::move(diagnostics));
    }
    // A relative dataPath is relative to the session file's folder (sessions written by the app hold
    // absolute paths; relative ones let a session travel with its data, as tests/data's does).
    if (const std::filesystem::path data(session->dataPath); data.is_relative())
        session->dataPath = (folder / data).lexically_normal().string();
    return session;
}
}  // namespace isolab::app
