#include "io/dicom/DicomElements.h"

#include <cmath>
#include <cstring>
#include <exception>

#include <gdcmByteValue.h>
#include <gdcmDataElement.h>
#include <gdcmItem.h>
#include <gdcmSequenceOfItems.h>

#include "io/dicom/DicomText.h"

namespace isolab::volume::dicom {
namespace {

bool isText(gdcm::VR::VRType vr) {
    switch (vr) {
    case gdcm::VR::AE: case gdcm::VR::AS: case gdcm::VR::CS: case gdcm::VR::DA: case gdcm::VR::DS: case gdcm::VR::DT:
    case gdcm::VR::IS: case gdcm::VR::LO: case gdcm::VR::LT: case gdcm::VR::PN: case gdcm::VR::SH: case gdcm::VR::ST:
    case gdcm::VR::TM: case gdcm::VR::UI: case gdcm::VR::UT: case gdcm::VR::UC: case gdcm::VR::UR:
        return true;
    default: return false;
    }
}

/// Bytes per value of a binary numeric VR, 0 for others.
int binaryWidth(gdcm::VR::VRType vr) {
    switch (vr) {
    case gdcm::VR::US: case gdcm::VR::SS: return 2;
    case gdcm::VR::UL: case gdcm::VR::SL: case gdcm::VR::FL: return 4;
    case gdcm::VR::FD: return 8;
    default: return 0;
    }
}

uint64_t readUnsigned(const unsigned char* p, int width, bool bigEndian) {
    uint64_t v = 0;
    for (int n = 0; n < width; ++n) {
        const int shift = 8 * (bigEndian ? width - 1 - n : n);
        v |= static_cast<uint64_t>(p[n]) << shift;
    }
    return v;
}

double decodeBinary(const unsigned char* p, gdcm::VR::VRType vr, bool bigEndian) {
    const uint64_t bits = readUnsigned(p, binaryWidth(vr), bigEndian);
    switch (vr) {
    case gdcm::VR::US: return static_cast<double>(static_cast<uint16_t>(bits));
    case gdcm::VR::SS: return static_cast<double>(static_cast<int16_t>(static_cast<uint16_t>(bits)));
    case gdcm::VR::UL: return static_cast<double>(static_cast<uint32_t>(bits));
    case gdcm::VR::SL: return static_cast<double>(static_cast<int32_t>(static_cast<uint32_t>(bits)));
    case gdcm::VR::FL: {
        const auto b = static_cast<uint32_t>(bits);
        float f;
        std::memcpy(&f, &b, 4);
        return f;
    }
    case gdcm::VR::FD: {
        double d;
        std::memcpy(&d, &bits, 8);
        return d;
    }
    default: return 0;
    }
}

const char* vrName(gdcm::VR::VRType vr) { return gdcm::VR::GetVRString(vr) ? gdcm::VR::GetVRString(vr) : "??"; }

}  // namespace

std::string stringValue(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    if (!ds.FindDataElement(tag)) return {};
    const gdcm::DataElement& de = ds.GetDataElement(tag);
    const gdcm::VR::VRType vr = de.GetVR();
    if (vr != gdcm::VR::INVALID && vr != gdcm::VR::UN && !isText(vr)) return {};
    const gdcm::ByteValue* bv = de.GetByteValue();
    if (!bv || !bv->GetPointer() || bv->GetLength() == 0) return {};
    return trimmed(std::string_view(bv->GetPointer(), bv->GetLength()));
}

std::optional<std::vector<double>> numericValues(const gdcm::DataSet& ds, const gdcm::Tag& tag, gdcm::VR::VRType expected,
                                                 const Encoding& encoding, std::string* problem) {
    if (!ds.FindDataElement(tag)) return std::vector<double>{};
    const gdcm::DataElement& de = ds.GetDataElement(tag);
    if (de.IsEmpty()) return std::vector<double>{};
    const gdcm::ByteValue* bv = de.GetByteValue();
    if (!bv || !bv->GetPointer()) {
        if (problem) *problem = std::string("is not a ") + vrName(expected) + " value (a sequence or fragments)";
        return std::nullopt;
    }
    gdcm::VR::VRType vr = de.GetVR();
    // Implicit VR and UN carry no VR of their own: the dictionary's applies.
    const bool own = vr != gdcm::VR::INVALID && vr != gdcm::VR::UN;
    if (!own) vr = expected;
    const auto* bytes = reinterpret_cast<const unsigned char*>(bv->GetPointer());
    const std::size_t length = bv->GetLength();
    // Implicit VR is always little endian; explicit big endian applies to binary values.
    const bool bigEndian = encoding.bigEndian && own;

    std::optional<std::vector<double>> values;
    if (isText(vr)) {
        const std::string text = trimmed(std::string_view(reinterpret_cast<const char*>(bytes), length));
        if (text.empty()) return std::vector<double>{};
        if (vr == gdcm::VR::IS) {
            // IS: integers only (PS3.5 6.2); parse each part strictly.
            std::vector<double> parts;
            std::string_view s = text;
            while (true) {
                const auto cut = s.find('\\');
                const auto value = parseInteger(s.substr(0, cut));
                if (!value) {
                    if (problem) *problem = "'" + text + "' is not an integer string (IS)";
                    return std::nullopt;
                }
                parts.push_back(static_cast<double>(*value));
                if (cut == std::string_view::npos) break;
                s.remove_prefix(cut + 1);
            }
            values = std::move(parts);
        } else {
            auto parts = parseNumbers(text);
            if (parts.empty()) {
                if (problem) *problem = "'" + text + "' is not a decimal string (" + vrName(vr) + ")";
                return std::nullopt;
            }
            values = std::move(parts);
        }
    } else if (const int width = binaryWidth(vr); width > 0) {
        if (length % static_cast<std::size_t>(width) != 0) {
            if (problem) *problem = std::string("has ") + std::to_string(length) + " bytes, not a whole number of " + vrName(vr) + " values";
            return std::nullopt;
        }
        std::vector<double> parts;
        for (std::size_t at = 0; at < length; at += static_cast<std::size_t>(width)) parts.push_back(decodeBinary(bytes + at, vr, bigEndian));
        for (double v : parts)
            if (!std::isfinite(v)) {
                if (problem) *problem = "holds a value that is not finite";
                return std::nullopt;
            }
        values = std::move(parts);
    } else {
        if (problem) *problem = std::string("has VR ") + vrName(vr) + ", which holds no number";
        return std::nullopt;
    }
    if (own && vr != expected && problem) *problem = std::string("is encoded as ") + vrName(vr) + ", not " + vrName(expected);
    return values;
}

std::optional<double> numericValue(const gdcm::DataSet& ds, const gdcm::Tag& tag, gdcm::VR::VRType expected,
                                   const Encoding& encoding, std::string* problem) {
    auto values = numericValues(ds, tag, expected, encoding, problem);
    if (!values || values->empty()) return std::nullopt;
    return values->front();
}

std::vector<gdcm::DataSet> sequenceItems(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    std::vector<gdcm::DataSet> items;
    if (!ds.FindDataElement(tag)) return items;
    try {
        const gdcm::DataElement& de = ds.GetDataElement(tag);
        // A sequence read as such; UN or implicit elements are parsed on demand by GDCM.
        gdcm::SmartPointer<gdcm::SequenceOfItems> sq = de.GetValueAsSQ();
        if (!sq) return items;
        const auto n = sq->GetNumberOfItems();
        items.reserve(n);
        for (gdcm::SequenceOfItems::SizeType i = 1; i <= n; ++i) items.push_back(sq->GetItem(i).GetNestedDataSet());
    } catch (...) {
        items.clear();  // a malformed sequence counts as absent; the caller reports what is missing
    }
    return items;
}

std::optional<gdcm::DataSet> firstItem(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    auto items = sequenceItems(ds, tag);
    if (items.empty()) return std::nullopt;
    return std::move(items.front());
}

}  // namespace isolab::volume::dicom
