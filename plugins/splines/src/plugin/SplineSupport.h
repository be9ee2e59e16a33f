#pragma once
/// @file SplineSupport.h
/// @brief What the splines plugin's algorithms share: control points to and from parameter lists,
/// the scene's "curve" and "surface" node properties of a NURBS, the reports (curve: degree,
/// control points, knots, domain, length, bounds; surface: the tessellation's figures), outputs by
/// extension (mesh or STEP/IGES), and the diagnostics of bad values as parameter errors naming the
/// option. Qt-free.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "isolab/geom/Nurbs.h"
#include "isolab/geom/SplineTessellate.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/splines/Exchange.h"

namespace isolab::splines {

/// What an output path is, by its extension.
enum class OutputKind { None, Mesh, Step, Iges };
OutputKind outputKind(const std::filesystem::path& path);

inline const std::vector<std::string> kExchangeExtensions{".step", ".stp", ".igs", ".iges"};
inline const std::vector<std::string> kMeshExtensions{".ply", ".stl", ".obj", ".off"};

/// x, y, z triples (the list's length is a multiple of 3, checked by the table) as points.
std::vector<geom::Point3> pointsFromList(const std::vector<double>& flat);
std::vector<double> listFromPoints(const std::vector<geom::Point3>& points);

/// A libgeom or scene-query failure ("knots: ...", "weights[2]: ...", "points: ...") as a parameter
/// error of @p algorithmId naming the option its field came from (@p options: field -> option,
/// e.g. "knots_u" -> "knots-u"; unknown fields keep the message at the algorithm). Hosts treat
/// parameter errors as usage errors (isolab-cli exit 2).
std::vector<Diagnostic> asParameterErrors(const std::vector<Diagnostic>& diagnostics, const std::string& algorithmId,
                                          const std::map<std::string, std::string>& options);

/// The core "curve" node's properties holding @p curve exactly: kind nurbs, its points, weights,
/// knots and degree, not closed (a loop's wrapped points are explicit).
std::map<std::string, plugin::Value> curveNodeProperties(const geom::NurbsCurve& curve);
/// The core "surface" node's properties holding @p surface exactly (kind nurbs).
std::map<std::string, plugin::Value> surfaceNodeProperties(const geom::NurbsSurface& surface);

/// The provenance properties of a node a run adds: "algorithm" (@p algorithmId) and "parameters"
/// (the values as a JSON object, without output and add-to-scene), as the application records them
/// (docs/plugin-guide.md, "Re-editing scene nodes").
void recordRun(std::map<std::string, plugin::Value>& properties, const std::string& algorithmId, const plugin::ParameterValues& values);

/// Whether the curve ends where it starts (within 1e-9 of its size).
bool curveIsClosed(const geom::NurbsCurve& curve);

/// Fills the curve report: degree, control_points, knots, domain, length_mm, bounds (min x, y, z,
/// max x, y, z, mm; of a polyline within 1e-7 of the curve's size), closed, rational.
Status reportCurve(const geom::NurbsCurve& curve, plugin::RunOutput& out);

/// Tessellates @p surface within @p toleranceMm (every core) and fills the surface report: the
/// mesh figures (vertices, triangles, area_mm2, watertight, boundary_edges, manifold; volume_mm3
/// only when watertight), error_bound_mm, grid (u, v steps), degree_u, degree_v, control_points_u,
/// control_points_v, rational. A closed surface facing inwards is first turned outward (its u
/// reversed: the same surface, Su x Sv outward, as tessellateSurface's mesh). The mesh is written to @p meshOutput when that is not empty.
Result<geom::SurfaceTessellation> tessellateAndReport(geom::NurbsSurface& surface, double toleranceMm,
                                                      const std::filesystem::path& meshOutput, plugin::Context& context,
                                                      plugin::RunOutput& out);

/// Reads a STEP or IGES file by its extension (isolated: a damaged file fails, never crashes).
Result<std::vector<SplineShape>> readExchange(const std::filesystem::path& path);
/// Writes a STEP or IGES file by its extension (atomically).
Status writeExchange(const std::vector<SplineShape>& shapes, const std::filesystem::path& path);

/// Bounds (min x, y, z, max x, y, z) of @p points.
std::vector<double> boundsOf(const std::vector<geom::Point3>& points);

}  // namespace isolab::splines
