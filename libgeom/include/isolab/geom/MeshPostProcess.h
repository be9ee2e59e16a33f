#pragma once
/// @file MeshPostProcess.h
/// @brief Clean-up of extracted surfaces: volume-preserving smoothing, quadric-error decimation and
/// largest connected component. Each keeps a watertight 2-manifold mesh watertight and manifold
/// (smoothing moves vertices only; decimation collapses only edges that pass OpenMesh's link
/// condition and then checks the result; component selection keeps whole components).
///
/// Vertex colours stay with their vertices: smoothing moves vertices without changing which is
/// which, decimation's half-edge collapses keep a subset of the input vertices (each with its own
/// colour; no colour is averaged), and the largest component keeps its vertices' colours.

#include <cstddef>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

/// Taubin's λ|μ smoothing (G. Taubin, "A signal processing approach to fair surface design",
/// SIGGRAPH 1995): a low-pass filter that, unlike plain Laplacian smoothing, does not shrink the
/// surface. Each iteration is a shrinking step x += λ L(x) and an inflating step x += μ L(x), with
/// μ = 1 / (passBand - 1/λ) < -λ and L the umbrella operator (mean of the one-ring minus x).
struct TaubinOptions {
    int iterations = 10;    ///< λ|μ pairs
    double lambda = 0.5;    ///< 0 < λ < 1
    double passBand = 0.1;  ///< k_PB, 0 < k_PB < 1/λ: frequencies below it pass (Taubin suggests 0.01 to 0.1)
};

/// Smooths the vertex positions; connectivity is unchanged. Boundary vertices (of open meshes) stay
/// where they are. Normals, when present, are recomputed (area-weighted). Fails on bad options.
Result<TriangleMesh> smoothTaubin(const TriangleMesh& mesh, const TaubinOptions& options = {});

/// Quadric-error decimation (M. Garland & P. Heckbert, "Surface simplification using quadric error
/// metrics", SIGGRAPH 1997) with OpenMesh's Decimater and ModQuadric, plus ModNormalFlipping so no
/// triangle folds over.
struct DecimateOptions {
    double targetFraction = 0.1;     ///< triangles kept, (0, 1]
    double maxNormalFlipDegrees = 60;  ///< largest allowed change of a face normal in one collapse
};

/// Decimates to about targetFraction of the triangles (fewer collapses when the link condition or
/// the normal check forbid more). Fails when the input is not an edge- and vertex-manifold mesh
/// OpenMesh can hold, and when the result of a watertight input would not be watertight and
/// manifold (it never is in practice: the check guards the promise). Normals, when present, are
/// recomputed.
Result<TriangleMesh> decimateQuadric(const TriangleMesh& mesh, const DecimateOptions& options = {});

/// The connected component (triangles sharing vertices) with the largest surface area, its vertices
/// renumbered in their original order; an empty mesh stays empty.
TriangleMesh largestComponent(const TriangleMesh& mesh);

}  // namespace isolab::geom
