#include "Session.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>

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

}  // namespace

std::string sessionToJson(const SessionState& s) {
    QJsonObject root;
    root["format"] = "isolab-session";
    root["version"] = kSessionVersion;
    root["dataPath"] = QString::fromStdString(s.dataPath);
    root["seriesUid"] = QString::fromStdString(s.seriesUid);
    if (s.volumeIndex > 0) root["volumeIndex"] = s.volumeIndex;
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
    QJsonArray measurements;
    for (const auto& m : s.measurements) {
        QJsonArray points;
        for (const auto& p : m.pointsMm) points.append(toArray(p));
        measurements.append(QJsonObject{{"kind", m.kind == Measurement::Kind::Distance ? "distance" : "angle"}, {"pointsMm", points}});
    }
    root["measurements"] = measurements;
    return QJsonDocument(root).toJson(QJsonDocument::Indented).toStdString();
}

Result<SessionState> sessionFromJson(const std::string& json) {
    using R = Result<SessionState>;
    QJsonParseError error{};
    const auto doc = QJsonDocument::fromJson(QByteArray::fromStdString(json), &error);
    if (doc.isNull()) return R::failure("not a session file: " + error.errorString().toStdString());
    const QJsonObject root = doc.object();
    if (root["format"].toString() != "isolab-session") return R::failure("not an Isolab session (format field)");
    const int version = root["version"].toInt(-1);
    if (version < 1 || version > kSessionVersion)
        return R::failure("session version " + std::to_string(version) + " is not supported (this Isolab reads 1.." +
                          std::to_string(kSessionVersion) + ")");
    SessionState s;
    s.dataPath = root["dataPath"].toString().toStdString();
    if (s.dataPath.empty()) return R::failure("the session names no data (dataPath)");
    s.seriesUid = root["seriesUid"].toString().toStdString();
    s.volumeIndex = std::max(0, root["volumeIndex"].toInt(0));  // absent in sessions before 4-D support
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
    return s;
}

Status writeSessionFile(const SessionState& session, const QString& path) {
    QSaveFile file(path);
    const std::string text = sessionToJson(session);
    if (!file.open(QIODevice::WriteOnly) || file.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size()) ||
        !file.commit())
        return Status::failure(file.errorString().toStdString(), path.toStdString());
    return Ok{};
}

Result<SessionState> readSessionFile(const QString& path) {
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) return Result<SessionState>::failure(file.errorString().toStdString(), path.toStdString());
    auto session = sessionFromJson(file.readAll().toStdString());
    if (!session) {
        auto diagnostics = session.diagnostics();
        for (auto& d : diagnostics) d.location = path.toStdString();
        return Result<SessionState>::failure(std::move(diagnostics));
    }
    // A relative dataPath is relative to the session file's folder (sessions written by the app hold
    // absolute paths; relative ones let a session travel with its data, as tests/data's does).
    if (const std::filesystem::path data(session->dataPath); data.is_relative())
        session->dataPath = (std::filesystem::path(path.toStdString()).parent_path() / data).lexically_normal().string();
    return session;
}

}  // namespace isolab::app
