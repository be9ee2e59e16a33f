#pragma once
// Internal: NIfTI, NRRD and MetaImage through ITK's ImageIO classes (ITK stays in the .cpp).
// NIfTI goes to io/NiftiFile; NRRD geometry comes from readNrrdGeometry (RawVolumeNrrd.cpp).
#include <filesystem>

#include "isolab/volume/RawVolumeFile.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::volume::detail {

Result<Volume> readItkImage(const std::filesystem::path& path, VolumeFormat format, const ReadOptions& options);
Status writeItkImage(const Volume& volume, const std::filesystem::path& path, VolumeFormat format);

/// A NRRD header's dims, type and LPS geometry as teem's format description gives them (any
/// encoding; no data checks): space origin + Σ index·space direction, in the named space, then to
/// LPS. 4-D files hold volumes along their last axis; volumeIndex as in readRawVolumeLayout.
Result<RawVolumeLayout> readNrrdGeometry(const std::filesystem::path& path, int volumeIndex);

}  // namespace isolab::volume::detail
