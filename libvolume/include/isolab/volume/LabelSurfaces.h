#pragma once
/// @file LabelSurfaces.h
/// @brief The surfaces of a label map's segments, where neighbouring segments share their boundary
/// exactly: no gap and no overlap between them.
///
/// Multi-label surface nets, the dual of marching cubes: every face between two face-adjacent
/// voxels of different labels (the volume's outside counts as background) is one quad, used by the
/// segment on each side with opposite orientations. The quad's corners are the voxel corners around
/// it; one position per corner is shared by every segment that touches the corner, so the boundary
/// between two segments is the same triangles in both meshes. Unsmoothed, each segment's surface is
/// the boundary of its voxels and encloses exactly their volume (SegmentStatistics::volumeMm3, on
/// tilted and gapped grids too). Smoothing (Taubin's lambda|mu, which does not shrink) relaxes each
/// corner toward its neighbours along the boundaries, kept within the corner's cell (half a voxel), so no segment's surface moves by more
/// than half a voxel and the sharing stays exact.
///
/// A segment's vertices are split where its voxels touch only along an edge or at a corner (face
/// connectivity, as the segmentation tools use), so its mesh is closed and oriented outward.

#include <functional>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/Segmentation.h"

namespace isolab::volume {

struct LabelSurfaceOptions {
    std::vector<Label> labels;    ///< the segments to mesh (empty: every label present)
    int smoothingIterations = 10; ///< 0: the exact voxel boundaries
    double relaxation = 0.5;      ///< Taubin's lambda (0 < lambda < 1); mu follows for a pass band of 0.1
    bool normals = true;
    std::function<bool(double fraction)> progress;  ///< returns false to cancel
};

struct LabelSurface {
    Label label = 0;
    geom::TriangleMesh mesh;  ///< patient LPS mm, outward
};

/// One mesh per requested label that has voxels, in label order. Fails when cancelled or when the
/// boundary is larger than the budget allows.
Result<std::vector<LabelSurface>> labelSurfaces(const Volume& labels, const LabelSurfaceOptions& options = {},
                                                const MemoryBudget& budget = {});

}  // namespace isolab::volume
