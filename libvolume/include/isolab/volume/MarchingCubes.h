#pragma once
/// @file MarchingCubes.h
/// @brief Isosurface extraction: the reference marching cubes (Lorensen & Cline 1987; course notes
/// 8.3.2), correct before fast, and the production engine: Marching Cubes 33 topology (Chernyaev
/// 1995, corrected by Custodio et al. 2013) in edge-based passes after Flying Edges (Schroeder,
/// Maynard & Geveci 2015).
///
/// Both place vertices in patient LPS mm through the volume's exact geometry (anisotropic spacing,
/// direction, tilt, per-slice positions), take normals from the volume gradient (central
/// differences through the true voxel-to-patient Jacobian) and wind triangles counter-clockwise
/// seen from outside (outside = values below the level). Samples equal to the level count as
/// inside and never produce degenerate triangles.
///
/// Ties (integer CT at an integer level puts many samples exactly on it): every decision is that of
/// the surface at level − ε in the limit ε → 0+, as if each sample at the level lay an
/// infinitesimal amount inside. Corner classes: value >= level. MC33 face tests: a saddle exactly at
/// the level joins the inside corners (at level − ε it lies above). MC33 interior tests: the inside
/// region is the closed set {interpolant >= level}, the outside the open set {interpolant < level}
/// (the limits of both sides at level − ε), so a body saddle or several corners exactly at the
/// level are decided alike. The mesh at the level thus has the topology, and on the same grid edges
/// the same triangles, as the mesh at level − ε for any ε too small to pass a sample or a critical
/// value; on every path (in memory with any thread count, streamed, pieces, and the sparse path,
/// which runs the same cells over an OpenVDB grid's leaves: Sparse.h). A vertex on an edge from a
/// sample at the level sits a thousandth of the edge from that sample, so no two vertices coincide.
///
/// The reference table is derived from face rules
/// so that neighbouring cubes always agree (watertight wherever the surface is closed); MC33
/// additionally resolves face and interior ambiguities as the trilinear interpolant does, so each
/// connected component has the interpolant's topology.

#include <atomic>
#include <cstdint>
#include <functional>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume {

/// Which cell topology extractIsosurface uses.
enum class IsoMethod {
    MarchingCubes,  ///< the reference Lorensen & Cline table (marchingCubes())
    MC33,           ///< Marching Cubes 33, consistent with the trilinear interpolant (default)
};

/// What the MC33 engine met (filled when IsoOptions::statistics is set).
struct IsoStatistics {
    uint64_t ambiguousCells = 0;     ///< cells with an ambiguous face or an interior test
    uint64_t interiorTests = 0;      ///< cells whose interior connectivity was traced
    uint64_t tunnels = 0;            ///< tubes built through a cell (MC33 cases 4.1.2, 6.1.2, ...)
    uint64_t interiorVertices = 0;   ///< vertices inside cells (MC33 centre and tube vertices)
};

struct IsoOptions {
    double level = 0;                 ///< iso value in the volume's units (HU for CT)
    IsoMethod method = IsoMethod::MC33;  ///< extractIsosurface only; marchingCubes is always the reference
    int threads = 0;                  ///< 0: all cores
    bool normals = true;              ///< gradient normals
    MemoryBudget budget;              ///< checked before output buffers grow
    std::function<bool(double)> progress;  ///< fraction done; return false to cancel
    IsoStatistics* statistics = nullptr;   ///< MC33 engine counters, optional
};

/// The reference marching cubes (Lorensen & Cline table, slab-parallel); options.method is ignored.
/// Fails on NaN-only volumes, a cancel, or a level outside the data range.
Result<geom::TriangleMesh> marchingCubes(const Volume& volume, const IsoOptions& options);

/// Extracts the isosurface with options.method (default MC33).
///
/// MC33 runs three passes over rows of x-edges (Schroeder, Maynard & Geveci 2015): classify each
/// row's x-edges and trim it to its first and last cut; count each row's cut y/z edges, triangles
/// and interior vertices; prefix-sum the counts; generate into the preallocated mesh. Rows are
/// spread over options.threads threads; the output is identical for every thread count. Apart from
/// the mesh it allocates about 50 bytes per row of the volume. Watertight and 2-manifold wherever
/// the surface is closed (it is open only where it leaves the volume), vertices shared.
/// Fails like marchingCubes.
Result<geom::TriangleMesh> extractIsosurface(const Volume& volume, const IsoOptions& options);

}  // namespace isolab::volume
