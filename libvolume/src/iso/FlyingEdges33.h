#pragma once
// Internal: the MC33 engine run on one slab of a larger volume (StreamedIso.cpp). The slab is a
// Volume of slices c0..c1 placed in the patient frame; the halo slices c0 - 1 and c1 + 1, when the
// whole volume has them, give its border slices the gradients they have in memory, and the
// vertices on its first and last slice are listed by grid edge so slabs can be welded.
#include <cstdint>
#include <utility>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/MarchingCubes.h"

namespace isolab::volume::detail {

struct Mc33Slab {
    const void* below = nullptr;  ///< slice -1 of the slab (the volume's scalar type, nx·ny samples), or null
    const void* above = nullptr;  ///< slice nz of the slab, or null
    /// Filled: (slab-local edge id (i + nx·(j + ny·k))·3 + axis, vertex) for the x and y edge
    /// vertices of slice 0 and of slice nz - 1.
    std::vector<std::pair<uint64_t, uint32_t>> firstPlane, lastPlane;
    /// Optional: the whole volume's geometry, the slab's first slice in it and its slice count.
    /// Positions and gradient Jacobians then come from the whole volume at slice firstSlice + k,
    /// bit for bit the in-memory ones (a gapped volume's seam slices keep their central
    /// differences across the seam). Null: the slab's own geometry.
    const VolumeGeometry* whole = nullptr;
    int64_t firstSlice = 0, wholeSlices = 0;
};

/// extractIsosurface with MC33 on a slab (see above); fails like extractIsosurface.
Result<geom::TriangleMesh> mc33Slab(const Volume& slab, const IsoOptions& options, Mc33Slab& seams);

}  // namespace isolab::volume::detail
