#pragma once
/// @file Session.h
/// @brief Session files (versioned JSON): what is open and how it is shown, restored exactly.
/// Meshes are not stored: they are re-extracted at the stored levels (deterministic).

#include <QString>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ViewerState.h"
#include "isolab/geom/Result.h"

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
    std::vector<SurfaceLayer> surfaces;  ///< meshes not stored
    std::vector<Measurement> measurements;
};

constexpr int kSessionVersion = 1;

/// JSON text of a session (UTF-8).
std::string sessionToJson(const SessionState& session);
/// Parses a session; fails with a message on bad JSON, a newer version or missing fields.
Result<SessionState> sessionFromJson(const std::string& json);

/// Writes atomically (QSaveFile: a temporary file renamed on success); the old file stays on failure.
Status writeSessionFile(const SessionState& session, const QString& path);
Result<SessionState> readSessionFile(const QString& path);

}  // namespace isolab::app
