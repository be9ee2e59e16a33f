#pragma once
// The geometry report of a volume read from a file with an affine grid (readVolume, readVolumePreview).
#include "isolab/volume/Volume.h"

namespace isolab::volume::detail {

/// The report from the volume's slice positions, with the reader's findings (orientation source,
/// volume count and index, preview, warnings first) from @p fromReader, and a warning counting
/// NaN or infinite voxels.
GeometryReport affineReadReport(const Volume& volume, GeometryReport fromReader);

}  // namespace isolab::volume::detail
