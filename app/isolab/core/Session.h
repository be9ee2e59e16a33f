#pragma once
/// @file Session.h
/// @brief Session files: the whole workspace, restored exactly.
///
/// Version 2 (written): a scene file (plugin/SceneFile.h, format "isolab-scene" version 2) of the
/// document's scene (the volume node, its isosurface layers with their meshes, every plugin node),
/// the meshes in sidecar files in the folder "<session file name>.payload" beside it, and the view
/// state in its "workspace" object: {"session_version": 2, "windowLevel", "crosshairMm", "camera",
/// "layout", "focusView", "oblique", "measurements", "time"}. The JSON and each sidecar are written
/// atomically, the JSON last, so a failed save leaves the old session whole.
///
/// Version 1 ({"format": "isolab-session", "version": 1}, before the one document): the data path,
/// the view state and the layers' levels, no meshes. It still opens: the layers are re-extracted
/// at their levels (deterministic), and saving writes version 2. Other versions are refused with a
/// message naming the version.

#include <QString>

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ViewerState.h"
#include "VolumeRenderingSettings.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {
class NodeTypes;
}

namespace isolab::app {

struct SessionState {
    std::string dataPath;
    std::string seriesUid;
    int volumeIndex = 0;  ///< 4-D files: the 3-D volume (phase) shown
    WindowLevel windowLevel;
    Vec3d crosshairMm;
    CameraState camera;
    ViewLayout layout = ViewLayout::Grid2x2;
    int focusView = 0;  ///< the view a 1×1 / 1×3 layout shows large: 0 axial, 1 coronal, 2 sagittal, 3 3-D
    bool oblique = false;                        ///< the sagittal view shows the oblique plane
    std::array<double, 2> obliqueAnglesDegrees{0, 0};  ///< about the view's vertical, horizontal axis
    std::vector<SurfaceLayer> surfaces;  ///< version 1: levels only (re-extracted); version 2: read from the scene, with meshes
    std::vector<Measurement> measurements;
    /// The scene time the views show (the Timeline dock's), seconds; "time" in the workspace.
    double timeSeconds = 0;
    /// The 3-D view's volume rendering of every dataset seen, by datasetKey (Document.h);
    /// "volumeRendering" in the workspace, absent in older sessions (then the defaults).
    std::map<std::string, VolumeRenderingSettings> volumeRendering;
    /// The document's scene (version 2; MainWindow::sessionState() fills it). Without one, writing
    /// makes it from dataPath, seriesUid, volumeIndex and surfaces (layers without a mesh are
    /// extracted when the session is opened). Reading a version 1 file leaves it null.
    std::shared_ptr<const plugin::Scene> scene;
};

constexpr int kSessionVersion = 2;

/// Version 1 session JSON (UTF-8), what sessions were before version 2: read to migrate them;
/// written only to make such files (tests, golden files).
std::string sessionV1ToJson(const SessionState& session);
/// Parses a version 1 session; fails with a message on bad JSON, another version or missing fields.
Result<SessionState> sessionV1FromJson(const std::string& json);

/// The scene a session without one is written with: the volume node of dataPath, seriesUid and
/// volumeIndex, one layer node per surface (ids from 2; meshes as they are, none for levels only).
plugin::Scene sessionScene(const SessionState& session);

/// Writes version 2 (the JSON and the mesh sidecars atomically; see the file comment); fails with
/// a message naming the file, the old session unchanged.
Status writeSessionFile(const SessionState& session, const QString& path);
/// Reads version 2 or 1 (migrated). A relative volume path is relative to the session file's
/// folder. @p types validates the scene's node properties (null: kept as the JSON has them).
Result<SessionState> readSessionFile(const QString& path, const plugin::NodeTypes* types = nullptr);
/// Writes a version 1 file (tests and golden files; the app writes version 2).
Status writeSessionV1File(const SessionState& session, const QString& path);

}  // namespace isolab::app
