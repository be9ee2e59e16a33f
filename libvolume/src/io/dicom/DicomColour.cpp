#include "io/dicom/DicomColour.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/dicom/DicomPixels.h"
#include "io/dicom/DicomSeriesPlan.h"

namespace isolab::volume::dicom {
namespace {

uint8_t clampByte(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

/// ITU-R BT.601 luma of 8-bit R, G, B.
uint8_t luma(uint8_t r, uint8_t g, uint8_t b) { return clampByte(0.299 * r + 0.587 * g + 0.114 * b); }

void put(const ColourPlanes& out, std::size_t n, uint8_t r, uint8_t g, uint8_t b) {
    out.red[n] = r;
    out.green[n] = g;
    out.blue[n] = b;
    out.luminance[n] = luma(r, g, b);
}

/// Full-range YCbCr (PS3.3 C.7.6.3.1.2) to RGB.
void putYbr(const ColourPlanes& out, std::size_t n, double y, double cb, double cr) {
    put(out, n, clampByte(y + 1.402 * (cr - 128)), clampByte(y - 0.344136 * (cb - 128) - 0.714136 * (cr - 128)),
        clampByte(y + 1.772 * (cb - 128)));
}

/// Sample s (0..2) of pixel n as an 8-bit value.
struct Samples {
    const char* data;
    std::size_t pixels;
    bool planar;
    int bytes;      // 1 or 2
    int shift;      // right shift to 8 bits
    unsigned at(std::size_t n, int s) const {
        const std::size_t index = planar ? static_cast<std::size_t>(s) * pixels + n : 3 * n + static_cast<std::size_t>(s);
        if (bytes == 1) return static_cast<unsigned char>(data[index]);
        uint16_t v;
        std::memcpy(&v, data + 2 * index, 2);
        return static_cast<unsigned>(v >> shift) & 0xffu;
    }
};

bool isYbrFull(const std::string& pi) { return pi == "YBR_FULL" || pi == "YBR_FULL_422"; }

/// The layout of the decoded buffer: native data as stored; GDCM's codecs give interleaved
/// samples for JPEG, JPEG-LS and JPEG 2000 and the stored planar configuration for RLE.
bool decodedPlanar(const DicomObject& o) {
    if (!o.encapsulated) return o.planarConfiguration == 1;
    return o.transferSyntax == "1.2.840.10008.1.2.5" && o.planarConfiguration == 1;
}

}  // namespace

bool isColourObject(const DicomObject& o) { return o.samplesPerPixel != 1 || o.photometric == "PALETTE COLOR"; }

std::string colourProblem(const DicomObject& o) {
    if (o.photometric == "PALETTE COLOR") {
        if (o.samplesPerPixel != 1) return "palette colour image with " + std::to_string(o.samplesPerPixel) + " samples per pixel (must be 1)";
        if (o.bitsAllocated != 8 && o.bitsAllocated != 16) return "palette colour image with BitsAllocated " + std::to_string(o.bitsAllocated);
        if (o.bitsStored < 1 || o.bitsStored > o.bitsAllocated || o.highBit < o.bitsStored - 1 || o.highBit >= o.bitsAllocated)
            return "BitsStored " + std::to_string(o.bitsStored) + " and HighBit " + std::to_string(o.highBit) + " do not fit BitsAllocated " +
                   std::to_string(o.bitsAllocated);
        if (o.pixelRepresentation != 0 && o.pixelRepresentation != 1)
            return "PixelRepresentation " + std::to_string(o.pixelRepresentation) + " is neither 0 nor 1";
        if (!o.palette) return "palette colour image without a usable palette (" + o.paletteProblem + ")";
        return {};
    }
    if (o.samplesPerPixel != 3)
        return "colour image with " + std::to_string(o.samplesPerPixel) + " samples per pixel (" + o.photometric + "): only 1 or 3 are read";
    if (o.bitsAllocated != 8 && o.bitsAllocated != 16)
        return "colour image with BitsAllocated " + std::to_string(o.bitsAllocated) + " (8 or 16 are read)";
    if (o.planarConfiguration != 0 && o.planarConfiguration != 1)
        return "PlanarConfiguration " + std::to_string(o.planarConfiguration) + " is neither 0 nor 1";
    if (o.bitsStored < 1 || o.bitsStored > o.bitsAllocated || o.highBit < o.bitsStored - 1 || o.highBit >= o.bitsAllocated)
        return "BitsStored " + std::to_string(o.bitsStored) + " and HighBit " + std::to_string(o.highBit) + " do not fit BitsAllocated " +
               std::to_string(o.bitsAllocated);
    if (o.pixelRepresentation != 0 && o.pixelRepresentation != 1)
        return "PixelRepresentation " + std::to_string(o.pixelRepresentation) + " is neither 0 nor 1";
    if (o.photometric == "RGB" || isYbrFull(o.photometric)) {
        if (o.photometric == "YBR_FULL_422" && !o.encapsulated && (o.bitsAllocated != 8 || o.columns % 2 != 0))
            return "native YBR_FULL_422 needs 8-bit samples and an even number of columns";
        return {};
    }
    if (o.photometric == "YBR_RCT" || o.photometric == "YBR_ICT") {
        if (o.transferSyntax.rfind("1.2.840.10008.1.2.4.9", 0) != 0) return o.photometric + " outside JPEG 2000";
        return {};
    }
    return "colour image in " + (o.photometric.empty() ? std::string("no PhotometricInterpretation") : o.photometric) +
           ": only RGB, YBR_FULL, YBR_FULL_422, YBR_RCT, YBR_ICT and PALETTE COLOR are read";
}

Status colourFrame(const DicomObject& o, const char* frame, const ColourPlanes& out, std::size_t pixels) {
    const int bytes = static_cast<int>(o.bitsAllocated / 8);
    const int shift = std::max(0, static_cast<int>(o.bitsStored) - 8);
    if (o.photometric == "PALETTE COLOR") {
        const PaletteLut& lut = *o.palette;
        for (std::size_t n = 0; n < pixels; ++n) {
            int64_t index;
            if (bytes == 1) {
                index = o.pixelRepresentation == 1 ? static_cast<int64_t>(static_cast<int8_t>(frame[n])) : static_cast<unsigned char>(frame[n]);
            } else {
                uint16_t v;
                std::memcpy(&v, frame + 2 * n, 2);
                index = o.pixelRepresentation == 1 ? static_cast<int64_t>(static_cast<int16_t>(v)) : v;
            }
            const auto entry = static_cast<std::size_t>(std::clamp<int64_t>(index - lut.firstMapped, 0, lut.entries - 1));
            put(out, n, lut.rgb[0][entry], lut.rgb[1][entry], lut.rgb[2][entry]);
        }
        return Ok{};
    }
    if (o.photometric == "YBR_FULL_422" && !o.encapsulated) {
        // PS3.3 C.7.6.3.1.2: Y1 Y2 Cb Cr for two neighbouring pixels of a row.
        const auto* p = reinterpret_cast<const unsigned char*>(frame);
        for (std::size_t n = 0; n < pixels; n += 2, p += 4) {
            putYbr(out, n, p[0], p[2], p[3]);
            if (n + 1 < pixels) putYbr(out, n + 1, p[1], p[2], p[3]);
        }
        return Ok{};
    }
    const Samples s{frame, pixels, decodedPlanar(o), bytes, bytes == 1 ? 0 : shift};
    if (isYbrFull(o.photometric)) {
        for (std::size_t n = 0; n < pixels; ++n) putYbr(out, n, s.at(n, 0), s.at(n, 1), s.at(n, 2));
        return Ok{};
    }
    for (std::size_t n = 0; n < pixels; ++n)
        put(out, n, static_cast<uint8_t>(s.at(n, 0)), static_cast<uint8_t>(s.at(n, 1)), static_cast<uint8_t>(s.at(n, 2)));
    return Ok{};
}

Status readColourObject(const DicomObject& o, const std::vector<std::size_t>& sliceOfFrame, const ColourPlanes& planes, std::size_t pixels,
                        std::vector<std::string>& notes) {
    if (static_cast<std::size_t>(o.rows * o.columns) != pixels || sliceOfFrame.size() != static_cast<std::size_t>(o.frames))
        return Status::failure("internal: colour frames do not match the volume", o.path.string());
    const auto frameBytes = static_cast<std::size_t>(o.frameBytes());
    std::vector<char> stored(frameBytes * static_cast<std::size_t>(o.frames));
    if (auto ok = decodeStoredFrames(o, stored.data(), stored.size(), notes); !ok) return ok;
    for (std::size_t f = 0; f < sliceOfFrame.size(); ++f) {
        if (sliceOfFrame[f] == kNoSlice) continue;  // another phase's frame
        const std::size_t at = sliceOfFrame[f] * pixels;
        const ColourPlanes slice{planes.red + at, planes.green + at, planes.blue + at, planes.luminance + at};
        if (auto ok = colourFrame(o, stored.data() + f * frameBytes, slice, pixels); !ok) return ok;
    }
    return Ok{};
}

}  // namespace isolab::volume::dicom
