#pragma once
/// @file DicomStructure.h
/// @brief Internal: a structural check of a DICOM file before GDCM parses it.
///
/// GDCM's reader recovers from a parse error by re-reading the file in other ways, and on a stream
/// that already hit the end of the file (a truncated header) that recovery path asserts, ending the
/// process. This walk follows the element lengths (PS3.5 7.1, 7.5: explicit and implicit VR, either
/// byte order, defined and undefined lengths, nested items) up to the pixel data and refuses a file
/// whose elements do not fit in it, so GDCM only sees files its first attempt can read.

#include <filesystem>
#include <string>

#include "isolab/geom/Result.h"

namespace isolab::volume::dicom {

/// Checks that the file meta group and the data set up to Pixel Data (or to the end) are whole.
/// Deflated data sets are not walked (zlib checks them). The failure says what is cut short.
Status checkDicomStructure(const std::filesystem::path& path);

}  // namespace isolab::volume::dicom
