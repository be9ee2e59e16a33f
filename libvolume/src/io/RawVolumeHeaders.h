#pragma once
/// @file RawVolumeHeaders.h
/// @brief Internal to the RawVolume*.cpp files: the text-header helpers and layout checks that the
/// NRRD, MetaImage and NIfTI layout readers share, and the readers themselves (one file each).

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "isolab/volume/RawVolumeFile.h"

namespace isolab::volume::detail {

// Shared (RawVolumeFile.cpp).
Status chooseVolume(RawVolumeLayout& layout, int64_t volumeIndex);
std::string lower(std::string s);
std::string trimmed(std::string s);
std::optional<std::vector<double>> parseNumbers(const std::string& text);
std::optional<std::vector<int64_t>> parseIntegers(const std::string& text);
Status checkDims(const std::vector<int64_t>& dims);
Status finishGeometry(RawVolumeLayout& layout, const std::array<Vec3d, 3>& axes, const Vec3d& origin);
ScalarType scalarTypeOf(RawSampleType t);

/// A text header's lines, read up to maxBytes; stops at the first NUL (binary data).
struct HeaderText {
    std::vector<std::string> lines;
    std::vector<uint64_t> lineEnds;  ///< byte offset just past each line's newline
    bool sawBinary = false;
};
HeaderText readHeaderLines(const std::filesystem::path& path, uint64_t maxBytes, bool stopAtBlankLine);
uint64_t fileSize(const std::filesystem::path& p);
Status checkDataSize(const RawVolumeLayout& layout);

// One per format: RawVolumeNrrd.cpp, RawVolumeMetaImage.cpp, RawVolumeNifti.cpp.
Result<RawVolumeLayout> parseNrrd(const std::filesystem::path& path, int volumeIndex);
Result<RawVolumeLayout> parseMetaImage(const std::filesystem::path& path, int volumeIndex);
Result<RawVolumeLayout> parseNifti(const std::filesystem::path& path, int volumeIndex);

}  // namespace isolab::volume::detail
