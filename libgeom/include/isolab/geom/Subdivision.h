#pragma once
/// @file Subdivision.h
/// @brief Subdivision surfaces (course notes section 7.2): Catmull-Clark on any polygon mesh, Loop
/// on triangle meshes, Doo-Sabin, the interpolating (modified) butterfly and sqrt(3), with
/// boundaries, sharp and semi-sharp creases and corners (Catmull-Clark and Loop, the rules
/// OpenSubdiv documents), feature-adaptive Catmull-Clark, limit positions and normals, and a size
/// estimate checked against the memory budget before anything is allocated. Qt-free, double
/// precision.
///
/// Implementations: src/subdivision/ (CatmullClark.cpp, Loop.cpp and the shared refinement
/// topology; AdaptiveCatmullClark.cpp; DooSabin.cpp, Butterfly.cpp, Sqrt3.cpp; Subdivide.cpp
/// dispatches).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Vector3.h"

namespace isolab::geom {

enum class SubdivisionScheme { CatmullClark, Loop, DooSabin, Butterfly, Sqrt3 };

/// "catmull-clark", "loop", "doo-sabin", "butterfly", "sqrt3" (the CLI's and the scene's names).
const char* schemeName(SubdivisionScheme scheme);
/// The scheme named @p name (as schemeName() writes it); fails listing the names.
Result<SubdivisionScheme> schemeFromName(const std::string& name);

/// A sharp (sharpness >= 10, OpenSubdiv's SHARPNESS_INFINITE) or semi-sharp (0 < s < 10: sharp
/// for floor(s) levels, then blended, then smooth) crease on the edge between vertices a and b.
struct SubdivisionCrease {
    std::uint32_t a = 0, b = 0;
    double sharpness = 10;
};
/// A sharp or semi-sharp corner at a vertex.
struct SubdivisionCorner {
    std::uint32_t vertex = 0;
    double sharpness = 10;
};

/// OpenSubdiv's boundary interpolation: EdgeOnly (Sdc VTX_BOUNDARY_EDGE_ONLY: boundary edges
/// are creases, boundary vertices of valence two stay smooth) or EdgeAndCorner (also those
/// vertices become corners). OpenSubdiv's default and ours: EdgeOnly.
enum class BoundaryInterpolation { EdgeOnly, EdgeAndCorner };

/// Vertices and faces a refinement will make, and the bytes they take (PolygonMesh storage of
/// the result and the peak working set).
struct SubdivisionEstimate {
    std::size_t vertices = 0;
    std::size_t faces = 0;
    std::size_t bytes = 0;
};

struct SubdivisionOptions {
    int levels = 1;  ///< uniform refinement steps, 0 (the cage itself) to 12
    std::vector<SubdivisionCrease> creases;  ///< Catmull-Clark and Loop only
    std::vector<SubdivisionCorner> corners;  ///< Catmull-Clark and Loop only
    BoundaryInterpolation boundary = BoundaryInterpolation::EdgeOnly;
    /// Refuse (before allocating) when the estimate exceeds this many bytes; 0: no limit.
    std::size_t memoryBudgetBytes = 0;
    /// Called after each level with (level done, levels); returning false cancels (the call then
    /// fails with "cancelled" and nothing is returned).
    std::function<bool(int, int)> progress;
};

/// The cage @p scheme refines for @p mesh: for Catmull-Clark and Doo-Sabin an all-triangle mesh
/// (a scene node's mesh, an STL) has its coplanar triangle pairs joined back into quads
/// (joinCoplanarTriangles) when @p joinTriangles; otherwise @p mesh as it is. What the
/// subdivision plugin refines and the app draws as the cage.
PolygonMesh subdivisionCage(PolygonMesh mesh, SubdivisionScheme scheme, bool joinTriangles);

/// What subdivide() of @p mesh with @p scheme to @p levels would make. Fails as subdivide()
/// does for a mesh the scheme cannot refine.
Result<SubdivisionEstimate> estimateSubdivision(const PolygonMesh& mesh, SubdivisionScheme scheme, int levels);

/// Uniform refinement of @p mesh (checked with checkPolygonMesh(); Loop, butterfly and sqrt(3)
/// need triangles) by @p options.levels steps. Vertex order: Catmull-Clark and Loop keep the
/// cage's vertices first (their refined positions), then face points and edge points as
/// OpenSubdiv Far orders them; butterfly and sqrt(3) the cage's vertices first too (butterfly
/// keeps their positions: it interpolates); Doo-Sabin makes one new vertex per face corner, face
/// by face. Faces in parent order. Doo-Sabin, butterfly and sqrt(3) ignore creases and corners
/// (with a warning) and the boundary option (their boundary rules: src/subdivision/*.cpp).
/// Bad input (non-manifold, inconsistently oriented, non-triangles for Loop, creases on edges
/// that do not exist, negative sharpness, an estimate above the budget, which the message gives
/// in MiB) fails with a message; nothing is allocated first.
Result<PolygonMesh> subdivide(const PolygonMesh& mesh, SubdivisionScheme scheme, const SubdivisionOptions& options);

/// Where each vertex of @p mesh goes in the limit surface and the limit normal there (unit,
/// outward for counter-clockwise faces), from the closed-form limit masks (Catmull-Clark: Halstead
/// et al.; Loop: Loop's thesis; boundaries and creases by the curve masks). Catmull-Clark and
/// Loop only. The creases and corners of @p options apply; its levels are ignored.
struct LimitSurface {
    std::vector<Point3> positions;
    std::vector<Vector3> normals;
};
Result<LimitSurface> limitSurface(const PolygonMesh& mesh, SubdivisionScheme scheme, const SubdivisionOptions& options);

/// Refinement where it matters (feature-adaptive Catmull-Clark, after Niessner et al. 2012 and
/// OpenSubdiv's sparse refinement): @p mesh is refined uniformly to @p regularLevels, then, level
/// by level up to @p options.levels, only the irregular faces and the faces sharing a vertex with
/// them. A face is irregular when it is not a quad or one of its vertices is: valence other than
/// 4, on an edge of sharpness > 0 (a crease; boundary edges are infinitely sharp creases), or a
/// corner (vertex sharpness > 0). Semi-sharp features stop being irregular once they decay.
///
/// Positions: each vertex is where uniform refinement puts it at the deepest level that has it
/// (within rounding; every refined vertex is computed from its complete 1-ring), so faces around
/// extraordinary vertices and creases are those of subdivide() to options.levels and far regular
/// regions those of subdivide() to regularLevels; the corners of a coarser face that it shares
/// with finer faces take the finer position.
///
/// Transitions: a face next to finer faces gets their vertices on its shared sides (the edge
/// points), so it is an n-gon (a quad with one to four, rarely more, extra vertices on its sides)
/// and the mesh has no T-junctions: valid for checkPolygonMesh(), closed where the cage is. Such a
/// face starts at an extra vertex, so triangulatePolygonMesh() fans it into the usual transition
/// triangles. Vertex order: the regularLevels mesh's (the cage's first), then new ones level by
/// level; faces coarsest level first.
///
/// Catmull-Clark only; creases, corners and the boundary rule as subdivide(). @p regularLevels in
/// 0..options.levels (equal: subdivide()). Fails as subdivide() does; the memory budget is checked
/// before anything is allocated for the uniform part, and before each adaptive level where
/// uniform refinement to options.levels would not fit it. Progress reports every level of
/// options.levels.
Result<PolygonMesh> subdivideAdaptive(const PolygonMesh& mesh, const SubdivisionOptions& options, int regularLevels);

}  // namespace isolab::geom
