#pragma once
/// @file Exchange.h
/// @brief STEP (ISO 10303-21, AP214) and IGES (5.3) exchange of NURBS curves and surfaces, through
/// Open CASCADE (OCCT 7.6). The one spline form is libgeom's (geom/Nurbs.h); OCCT stays inside the
/// library's .cpp files. Millimetres throughout: files in other units are converted on reading.

#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"

namespace isolab::splines {

/// One named curve or surface of a file. Names are the STEP product names and the IGES entity
/// names (IGES keeps at most 8 characters in the directory entry's label; OCCT writes the full
/// name as well, as a name property).
struct SplineShape {
    std::string name;
    std::variant<geom::NurbsCurve, geom::NurbsSurface> geometry;

    bool isCurve() const { return std::holds_alternative<geom::NurbsCurve>(geometry); }
    bool isSurface() const { return std::holds_alternative<geom::NurbsSurface>(geometry); }
    const geom::NurbsCurve& curve() const { return std::get<geom::NurbsCurve>(geometry); }
    const geom::NurbsSurface& surface() const { return std::get<geom::NurbsSurface>(geometry); }
};

/// How a file is read.
struct ReadOptions {
    /// Run OCCT's reader in a child process (fork), so that a damaged file that crashes it (OCCT
    /// 7.6 dereferences null handles on broken entity references: SIGSEGV) or hangs it becomes a
    /// failure instead of taking the application down. Off: read in this process (faster by the
    /// cost of a fork; for files this program wrote itself).
    bool isolate = true;
    /// An isolated read still running after this many seconds is stopped and fails.
    double timeoutSeconds = 600;
};

/// Writes @p shapes to a STEP file (AP214, millimetres, reals with 13 significant digits): each curve as an edge on a
/// B_SPLINE_CURVE_WITH_KNOTS (rational ones as the complex rational entity), each surface as a face
/// on a B_SPLINE_SURFACE_WITH_KNOTS bounded by its natural (knot) domain, each in a product of its
/// name. Every shape is checked first (checkNurbsCurve/checkNurbsSurface, located by its index and
/// name); nothing is written when one fails. The file is written under a temporary name in the
/// same folder and renamed into place, so a failure leaves an existing file as it was.
/// @return a failure naming the file (or the shape) and the reason.
Status writeStep(const std::vector<SplineShape>& shapes, const std::filesystem::path& path);

/// The same as an IGES 5.3 file in millimetres: curves as rational B-spline curve entities (126),
/// surfaces as trimmed surfaces (144) on rational B-spline surface entities (128). Reals keep 13
/// significant digits, as in STEP (OCCT's IGES default is 10).
Status writeIges(const std::vector<SplineShape>& shapes, const std::filesystem::path& path);

/// Reads every curve and surface of a STEP file as NURBS, in millimetres:
/// - the surface of every face: B-spline and Bezier surfaces whole (their basis surface, trimming
///   curves dropped); every other surface OCCT converts exactly (plane, cylinder, cone, sphere,
///   torus, surface of revolution or of extrusion, rectangular trimmed surfaces), over the face's
///   parameter bounds;
/// - every edge that is not part of a face (free curves, wires, curve sets), over the edge's
///   parameter range: B-spline and Bezier curves, and lines, circles, ellipses, parabolas,
///   hyperbolas converted exactly.
/// Periodic splines come back unperiodised (a plain NURBS with clamped or unclamped knots); every
/// result passes checkNurbsCurve/checkNurbsSurface. Geometry OCCT cannot convert exactly (offset
/// curves and surfaces) is skipped with a warning naming it.
/// Readers are serialised (OCCT's exchange settings are process-wide): one file at a time.
/// @return the shapes, with warnings for what was skipped, or a failure naming the file and the
/// reason: it does not exist, is empty, is not a STEP file, is truncated or damaged (OCCT's parser
/// or transfer failed or crashed, isolated), or holds no curve or surface.
Result<std::vector<SplineShape>> readStep(const std::filesystem::path& path, const ReadOptions& options = {});

/// The same for an IGES file.
Result<std::vector<SplineShape>> readIges(const std::filesystem::path& path, const ReadOptions& options = {});

}  // namespace isolab::splines
