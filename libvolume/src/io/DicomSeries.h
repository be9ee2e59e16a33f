#pragma once
/// @file DicomSeries.h
/// @brief Internal: reading a DICOM series from a folder with GDCM (readVolume() dispatches here for
/// directories). listDicomSeries() and writeDicomSeries() are public, declared in VolumeIO.h.

#include <filesystem>

#include "isolab/geom/Result.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::volume::detail {

/// Reads one series of the DICOM files in a folder (non-recursive; other files are skipped with a
/// warning). The series is options.seriesUid, or the one with most slices. Slices are ordered by
/// ImagePositionPatient along the slice normal; the geometry keeps tilt and gaps exactly (see
/// VolumeGeometry.h) and the report is filled. Rescale slope/intercept is applied: int16 when that is
/// exact, the stored type when there is no rescale, float32 otherwise.
/// @return the volume with format DicomSeries, every series found and the selected UID; or a failure
/// naming the folder or the offending file (inconsistent slices, duplicates, budget, cancel).
Result<LoadedVolume> readDicomSeries(const std::filesystem::path& folder, const ReadOptions& options);

}  // namespace isolab::volume::detail
