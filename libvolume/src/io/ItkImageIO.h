#pragma once
// Internal: NIfTI, NRRD and MetaImage through ITK's ImageIO classes (ITK stays in the .cpp).
#include <filesystem>

#include "isolab/volume/VolumeIO.h"

namespace isolab::volume::detail {

Result<Volume> readItkImage(const std::filesystem::path& path, VolumeFormat format, const ReadOptions& options);
Status writeItkImage(const Volume& volume, const std::filesystem::path& path, VolumeFormat format);

}  // namespace isolab::volume::detail
