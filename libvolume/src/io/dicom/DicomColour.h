#pragma once
/// @file DicomColour.h
/// @brief Internal: colour DICOM images (PS3.3 C.7.6.3.1.2): RGB, YBR_FULL, YBR_FULL_422, the
/// JPEG 2000 component transforms YBR_RCT/YBR_ICT and PALETTE COLOR become 8-bit red, green and
/// blue planes plus their luminance (ITU-R BT.601), which the scalar volume holds.
///
/// Rules taken (the geometry report names the stored interpretation):
///  - YBR_FULL and YBR_FULL_422 use the full-range transform of PS3.3 C.7.6.3.1.2
///    (R = Y + 1.402 (Cr - 128), G = Y - 0.344136 (Cb - 128) - 0.714136 (Cr - 128),
///    B = Y + 1.772 (Cb - 128)); native YBR_FULL_422 holds Y1 Y2 Cb Cr for each pair of pixels.
///  - YBR_RCT and YBR_ICT arrive as RGB: the JPEG 2000 decoder undoes the component transform.
///  - Samples of more than 8 bits are shown by their top 8 bits (of BitsStored).
///  - Palette entries of 16 bits are shown by their top 8 bits; indices below the first mapped
///    value take the first entry, those above the table the last (PS3.3 C.7.6.3.1.5).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "io/dicom/DicomObject.h"

namespace isolab::volume::dicom {

struct ColourPlanes {
    uint8_t* red = nullptr;
    uint8_t* green = nullptr;
    uint8_t* blue = nullptr;
    uint8_t* luminance = nullptr;
};

/// Whether the object's pixels are colour (three samples, or a palette).
bool isColourObject(const DicomObject& o);

/// Why this colour object cannot be shown (empty when it can), from its header.
std::string colourProblem(const DicomObject& o);

/// Converts one decoded frame (stored values as decodeStoredFrames leaves them, frameBytes() long)
/// to the four planes of `pixels` (rows x columns) values each.
Status colourFrame(const DicomObject& o, const char* frame, const ColourPlanes& out, std::size_t pixels);

/// Decodes every frame of a colour object and writes frame f to slice sliceOfFrame[f] of the
/// planes (each `pixels` values a slice). `notes` receives the decoder's warnings.
Status readColourObject(const DicomObject& o, const std::vector<std::size_t>& sliceOfFrame, const ColourPlanes& planes, std::size_t pixels,
                        std::vector<std::string>& notes);

}  // namespace isolab::volume::dicom
