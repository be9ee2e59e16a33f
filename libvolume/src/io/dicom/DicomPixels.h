#pragma once
/// @file DicomPixels.h
/// @brief Internal: decoding one DICOM object's pixel data into stored values, with DICOM's rules.
///
/// Native data is read straight from the file at the offset the header pass found (byte order
/// swapped for explicit big endian); deflated and compressed data (RLE, JPEG baseline/extended/
/// lossless, JPEG-LS, JPEG 2000) go through GDCM's codecs on an image this code describes itself,
/// so GDCM's header interpretation (and its assertions) never runs. Then, for every syntax, the
/// bits above HighBit and below HighBit-BitsStored+1 are removed and, for PixelRepresentation 1,
/// the value is sign-extended from BitsStored bits (PS3.5 8.1.1).

#include <cstddef>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "io/dicom/DicomObject.h"

namespace isolab::volume::dicom {

/// Decodes every frame of `object` into `destination`, which holds frames x rows x columns stored
/// values of bitsAllocated bits (signed when PixelRepresentation is 1), in the machine's byte order.
/// @param bytes the size of destination: must be object.frames * object.frameBytes().
/// @param warnings receives notes about corrections (e.g. a JPEG 2000 codestream's signedness).
/// @return a failure naming what is wrong (truncated, undecodable) and the number of bytes missing.
Status decodeStoredFrames(const DicomObject& object, char* destination, std::size_t bytes, std::vector<std::string>& warnings);

}  // namespace isolab::volume::dicom
