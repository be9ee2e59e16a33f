#pragma once
/// @file ViewerState.h
/// @brief The viewer's document state besides the volume, Qt- and VTK-free values: isosurface
/// layers, window/level (with the clinical presets), measurements in LPS mm, the crosshair, the 3-D
/// camera and the view layout. Sessions (Session.h) store exactly these.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "DisplayDefaults.h"
#include "isolab/geom/Math.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/IsoPipeline.h"

namespace isolab::app {

using geom::Vec3d;

/// Clean-up of an extracted surface, in the order isolab-cli applies it (`iso --smooth N
/// --decimate F`): Taubin smoothing, then quadric decimation (geom/MeshPostProcess.h).
/// A surface's largest-component, smoothing and decimation steps: the one pipeline's options
/// (volume/IsoPipeline.h), so the app and isolab-cli iso give the same triangles.
using SurfacePostProcessing = volume::MeshPostOptions;

/// One isosurface of the volume. The mesh is derived from the level (shared, never modified).
struct SurfaceLayer {
    int id = 0;
    std::string name;                      ///< "Bone", "Skin", "Surface 3"
    double level = 0;                      ///< volume units (HU for CT)
    std::array<double, 3> colour{0.93, 0.87, 0.76};  ///< RGB in [0, 1]
    double opacity = 1;                    ///< [0, 1]
    bool visible = true;
    SurfacePostProcessing post;            ///< smoothing and decimation after extraction
    std::shared_ptr<const geom::TriangleMesh> mesh;  ///< null until extracted
    /// Its mesh node's baked_lighting: the mesh's vertex colours (a radiosity solution) drawn unlit.
    bool bakedLighting = false;
};

/// CT isosurface presets (issue 3): skin −500 HU (translucent), bone 300 HU.
struct SurfacePreset {
    const char* name;
    double levelHu;
    std::array<double, 3> colour;
    double opacity;
};
const std::vector<SurfacePreset>& ctSurfacePresets();

struct WindowLevel {
    double window = 1;  ///< width of the displayed range (> 0)
    double level = 0;   ///< its centre
    bool operator==(const WindowLevel&) const = default;
};

struct WindowLevelPreset {
    const char* name;
    WindowLevel value;
};
/// CT brain 80/40, soft tissue 400/40, lung 1500/−600, bone 1800/400.
const std::vector<WindowLevelPreset>& ctWindowLevelPresets();
/// MR (and any non-CT data): the 1st–99th percentile range.
WindowLevel percentileWindowLevel(const IntensityStats& stats);
/// Window/level after a mouse drag of (dx, dy) pixels from start: right widens the window, down
/// raises the level, scaled so that a drag across `viewPixels` spans `range` (the data range).
WindowLevel dragWindowLevel(const WindowLevel& start, double dx, double dy, double viewPixels, double range);

/// A measurement on the slices, points in LPS mm (exact under anisotropic spacing: the slice
/// pixel → patient map is applied before measuring).
struct Measurement {
    enum class Kind { Distance, Angle };
    int id = 0;
    Kind kind = Kind::Distance;
    std::vector<Vec3d> pointsMm;  ///< distance: 2 points; angle: 3 (vertex in the middle)

    static int pointsNeeded(Kind kind) { return kind == Kind::Distance ? 2 : 3; }
    bool complete() const { return static_cast<int>(pointsMm.size()) == pointsNeeded(kind); }
    /// mm for a distance, degrees for an angle (NaN when incomplete or degenerate).
    double value() const;
    /// "23.41 mm" or "87.3°".
    std::string text() const;
};

/// 3-D view camera (VTK's terms: position, focal point, view up; LPS mm).
struct CameraState {
    Vec3d position, focalPoint, viewUp{0, 0, 1};
    double viewAngleDegrees = 30;
    double parallelScale = 1;
    bool valid = false;
};

enum class ViewLayout { Grid2x2, Single, OneByThree };
const char* viewLayoutName(ViewLayout layout);  ///< "2x2", "1x1", "1x3"
std::optional<ViewLayout> viewLayoutFromName(const std::string& name);

/// Mesh report shown before an export.
struct MeshReport {
    std::size_t triangles = 0, vertices = 0;
    geom::MeshTopology topology;
    double areaMm2 = 0, volumeMm3 = 0;
};
MeshReport meshReport(const geom::TriangleMesh& mesh);

}  // namespace isolab::app
