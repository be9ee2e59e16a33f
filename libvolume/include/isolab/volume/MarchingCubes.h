#pragma once
/// @file MarchingCubes.h
/// @brief Reference marching cubes (Lorensen & Cline 1987; course notes 8.3.2): correct before fast.
///
/// Vertices are placed in patient LPS mm through the volume's exact geometry (anisotropic spacing,
/// direction, tilt, per-slice positions), normals come from the volume gradient (central
/// differences through the true voxel-to-patient Jacobian), triangles wind counter-clockwise seen
/// from outside (outside = values below the level). The case table is derived from face rules so
/// that neighbouring cubes always agree (watertight wherever the surface is closed); samples equal
/// to the level count as inside and never produce degenerate triangles.

#include <atomic>
#include <functional>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume {

struct IsoOptions {
    double level = 0;                 ///< iso value in the volume's units (HU for CT)
    int threads = 0;                  ///< 0: all cores
    bool normals = true;              ///< gradient normals
    MemoryBudget budget;              ///< checked before output buffers grow
    std::function<bool(double)> progress;  ///< fraction done; return false to cancel
};

/// Extracts the isosurface; fails on NaN-only volumes, a cancel, or a level outside the data range.
Result<geom::TriangleMesh> marchingCubes(const Volume& volume, const IsoOptions& options);

}  // namespace isolab::volume
