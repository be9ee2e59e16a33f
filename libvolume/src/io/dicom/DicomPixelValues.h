#pragma once
// DICOM pixel values (DicomSeries.cpp): the stored type of BitsAllocated/PixelRepresentation, the
// volume's output type for the frames' rescales (nothing quantised), and the conversion of stored
// values with a frame's rescale.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "io/dicom/DicomSeriesPlan.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume::dicom_pixels {

enum class StoredType { UInt8, Int8, UInt16, Int16, UInt32, Int32 };

inline std::optional<StoredType> storedTypeOf(int64_t bitsAllocated, int64_t pixelRepresentation) {
    const bool isSigned = pixelRepresentation == 1;
    switch (bitsAllocated) {
    case 8: return isSigned ? StoredType::Int8 : StoredType::UInt8;
    case 16: return isSigned ? StoredType::Int16 : StoredType::UInt16;
    case 32: return isSigned ? StoredType::Int32 : StoredType::UInt32;
    default: return std::nullopt;
    }
}

inline std::size_t storedBytes(StoredType t) {
    switch (t) {
    case StoredType::UInt8:
    case StoredType::Int8: return 1;
    case StoredType::UInt16:
    case StoredType::Int16: return 2;
    case StoredType::UInt32:
    case StoredType::Int32: return 4;
    }
    return 1;
}

inline bool isIntegerType(ScalarType t) { return t != ScalarType::Float32 && t != ScalarType::Float64; }

/// Converts stored values (possibly in place) into output values with a frame's rescale. Integer
/// outputs take integer slope 1 rescales only and report values that do not fit.
template <class S, class O>
bool convertFrame(const void* source, O* destination, std::size_t count, double slope, double intercept) {
    const auto* in = static_cast<const S*>(source);
    if constexpr (std::is_integral_v<O>) {
        const auto offset = static_cast<int64_t>(intercept);
        constexpr auto lo = static_cast<int64_t>(std::numeric_limits<O>::min());
        constexpr auto hi = static_cast<int64_t>(std::numeric_limits<O>::max());
        bool fits = true;
        for (std::size_t n = 0; n < count; ++n) {
            const int64_t v = static_cast<int64_t>(in[n]) + offset;
            fits &= (v >= lo) & (v <= hi);
            destination[n] = static_cast<O>(v);
        }
        return fits;
    } else {
        for (std::size_t n = 0; n < count; ++n) destination[n] = static_cast<O>(static_cast<double>(in[n]) * slope + intercept);
        return true;
    }
}

template <class O>
bool convertStored(StoredType stored, const void* source, O* destination, std::size_t count, double slope, double intercept) {
    switch (stored) {
    case StoredType::UInt8: return convertFrame<uint8_t>(source, destination, count, slope, intercept);
    case StoredType::Int8: return convertFrame<int8_t>(source, destination, count, slope, intercept);
    case StoredType::UInt16: return convertFrame<uint16_t>(source, destination, count, slope, intercept);
    case StoredType::Int16: return convertFrame<int16_t>(source, destination, count, slope, intercept);
    case StoredType::UInt32: return convertFrame<uint32_t>(source, destination, count, slope, intercept);
    case StoredType::Int32: return convertFrame<int32_t>(source, destination, count, slope, intercept);
    }
    return false;
}

/// The volume type for the stored type and the frames' rescales (DESIGN.md: nothing quantised).
inline ScalarType outputTypeFor(StoredType stored, const std::vector<dicom::Frame>& frames) {
    bool anyRescale = false, integerRescale = true;
    for (const auto& f : frames) {
        const double slope = f.geometry.slope, intercept = f.geometry.intercept;
        anyRescale |= slope != 1.0 || intercept != 0.0;
        integerRescale &= slope == 1.0 && intercept == std::round(intercept) && std::abs(intercept) < 1e9;
    }
    const bool wide = stored == StoredType::UInt32 || stored == StoredType::Int32;
    if (!anyRescale) {
        switch (stored) {
        case StoredType::UInt8: return ScalarType::UInt8;
        case StoredType::Int8: return ScalarType::Int16;
        case StoredType::UInt16: return ScalarType::UInt16;
        case StoredType::Int16: return ScalarType::Int16;
        case StoredType::Int32: return ScalarType::Int32;
        case StoredType::UInt32: return ScalarType::Float64;
        }
    }
    if (integerRescale) return wide ? ScalarType::Int32 : ScalarType::Int16;  // checked per value, else float
    return wide ? ScalarType::Float64 : ScalarType::Float32;
}

inline ScalarType fallbackTypeFor(StoredType stored) {
    return (stored == StoredType::UInt32 || stored == StoredType::Int32) ? ScalarType::Float64 : ScalarType::Float32;
}

}  // namespace isolab::volume::dicom_pixels
