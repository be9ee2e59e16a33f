#pragma once
/// @file MeshCsg.h
/// @brief CSG on polygon meshes (course notes 8.2) through narrow-band level sets: each closed mesh
/// becomes a signed distance grid (OpenVDB meshToLevelSet), the grids are combined voxel by voxel
/// (union = min, intersection = max, difference = max(a, −b)), and the result is meshed again
/// (volumeToMesh, quads split into triangles).
///
/// Error: the reconstructed surface lies within about half a voxel diagonal (√3/2 · voxel size) of the
/// exact combination of the input surfaces (reported as errorBoundMm); sharp edges and features
/// thinner than two voxels are rounded off or lost. Memory and time grow with (extent / voxel)².

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

enum class CsgOperation { Union, Intersection, Difference };

struct CsgOptions {
    double voxelSizeMm = 0.5;   ///< grid spacing, mm, > 0
    double halfBandVoxels = 3;  ///< narrow-band half width, voxels, ≥ 2
    double adaptivity = 0;      ///< volumeToMesh adaptivity in [0, 1]: 0 keeps every voxel face
    bool checkInputs = true;    ///< checkSolid on the operands (with the self-intersection test)
    std::size_t maxActiveVoxels = 200'000'000;  ///< refuse grids larger than this (memory guard)
};

struct CsgMesh {
    TriangleMesh mesh;          ///< outward, with vertex normals; LPS mm
    double voxelSizeMm = 0;
    double errorBoundMm = 0;    ///< √3/2 · voxel size
};

/// a ∪ b, a ∩ b or a − b of two closed, consistently oriented, non-self-intersecting meshes.
/// Fails with the operand and face index for open, non-manifold or self-intersecting inputs, and
/// for voxel sizes that are not positive or would need more than maxActiveVoxels.
Result<CsgMesh> meshCsg(const TriangleMesh& a, const TriangleMesh& b, CsgOperation operation, const CsgOptions& options = {});

}  // namespace isolab::geom
