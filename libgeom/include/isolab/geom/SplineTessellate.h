#pragma once
/// @file SplineTessellate.h
/// @brief Tessellation of NURBS curves and surfaces with a guaranteed chordal error (course notes
/// 6.5: "NURBS are generally rendered by converting them to lots of small polygons").
///
/// Curves: the Bezier decomposition (A5.6, homogeneous) is subdivided at t = 1/2 until each piece's
/// projected control points lie within the tolerance of its chord. With positive weights a piece
/// lies in the convex hull of its projected control points and the distance to a segment is
/// convex, so every curve point is within the tolerance of the chord; the projection of the piece
/// onto the chord covers it, so every chord point is within the tolerance of the curve: the
/// two-sided (Hausdorff) distance between the polyline and the curve is below the bound.
///
/// Surfaces: per Bezier patch of the decomposition, bounds on |Suu|, |Suv|, |Svv| over the patch
/// are computed from its control net (for rational patches through S = A / w with A = Σ B w (P − c):
/// |S_uu| <= (|A_uu| + 2 |w_u| |S_u| + |w_uu| |S − c|) / min w, each factor bounded by the
/// differences of the net); linear interpolation over a triangle whose parameter box is h × k then
/// deviates by at most (Muu h² + 2 Muv h k + Mvv k²) / 8. Each knot span gets the number of grid
/// steps its worst patch needs, so the grid is adaptive per span, crack-free by construction (one
/// tensor grid with non-uniform steps), and a flat bilinear patch gives 2 triangles. Cells are
/// split along the shorter diagonal. The bound is a guarantee, usually pessimistic by a small
/// factor for rational patches.
///
/// Closed surfaces come out watertight: a direction whose first and last rows of control points
/// coincide (within 1e-10 of the surface's size) is closed and its seam welded; a boundary row
/// whose control points all coincide is a pole, collapsed to one vertex (its degenerate triangles
/// dropped). Vertex normals are the exact surface normals (SurfaceEvaluator::normal).

#include <vector>

#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

struct CurvePolyline {
    std::vector<double> parameters;  ///< increasing, uMin first, uMax last
    std::vector<Point3> points;      ///< C(parameters[k]), mm
};

/// A polyline within @p chordalToleranceMm (> 0) of @p curve (both ways).
Result<CurvePolyline> tessellateCurve(const NurbsCurve& curve, double chordalToleranceMm);

struct SurfaceTessellationOptions {
    double chordalToleranceMm = 1e-3;  ///< > 0
    std::size_t maxTriangles = 20'000'000;  ///< the grid needed beyond this fails
    int threads = 1;                    ///< vertex evaluation (Parallel.h; <= 0 every core)
};

struct SurfaceTessellation {
    TriangleMesh mesh;
    double errorBoundMm = 0;     ///< the proven bound of this grid (<= the tolerance)
    int gridU = 0, gridV = 0;    ///< grid steps in u and v
    bool closedU = false, closedV = false;
    int poles = 0;               ///< collapsed boundary rows
};

/// The triangle mesh of @p surface, every triangle within the tolerance of the surface (and every
/// surface point within it of the mesh), oriented so that Su × Sv is outward.
Result<SurfaceTessellation> tessellateSurface(const NurbsSurface& surface, const SurfaceTessellationOptions& options = {});

}  // namespace isolab::geom
