#pragma once
/// @file OcctPeer.h
/// @brief OCCT's B-spline evaluation (Geom_BSplineCurve, Geom_BSplineSurface) as a peer: tests
/// cross-check libgeom's evaluator against it, bench/splines times it (one thread). Each call builds
/// the OCCT object once and evaluates every parameter on it. No OCCT type appears here.
///
/// The inputs must pass checkNurbsCurve/checkNurbsSurface (a contract: ISOLAB_CHECK aborts
/// otherwise), and OCCT's own rule that an interior knot occurs at most degree times; parameters
/// outside the domain are evaluated as OCCT extends the end spans.

#include <cstddef>
#include <vector>

#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Vector3.h"

namespace isolab::splines {

/// C(u[k]) for every k (mm).
std::vector<geom::Point3> occtCurvePoints(const geom::NurbsCurve& curve, const std::vector<double>& u);

/// C(u[k]) and C'(u[k]) for every k (mm, mm per unit of u).
void occtCurveD1(const geom::NurbsCurve& curve, const std::vector<double>& u, std::vector<geom::Point3>& p,
                 std::vector<geom::Vector3>& du);

/// S(u[k], v[k]) for every k: the parameters are pairs, u.size() == v.size().
std::vector<geom::Point3> occtSurfacePoints(const geom::NurbsSurface& surface, const std::vector<double>& u,
                                            const std::vector<double>& v);

/// S, dS/du and dS/dv at each pair (u[k], v[k]) (Geom_BSplineSurface::D1); the outputs are resized
/// to u.size().
void occtSurfaceD1(const geom::NurbsSurface& surface, const std::vector<double>& u, const std::vector<double>& v,
                   std::vector<geom::Point3>& p, std::vector<geom::Vector3>& du, std::vector<geom::Vector3>& dv);

/// OCCT's tessellation of the surface as a face on its natural bounds (BRepMesh_IncrementalMesh
/// with linear deflection @p deflectionMm and angular deflection @p angularRadians): its triangle
/// count (0 when OCCT makes none). For bench/splines' tessellation row.
std::size_t occtMeshTriangles(const geom::NurbsSurface& surface, double deflectionMm, double angularRadians = 0.5);

}  // namespace isolab::splines
