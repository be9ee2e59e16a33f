// The header pass over one DICOM file (DESIGN.md, "Coordinates and geometry"): GDCM parses up to
// the pixel data, and every element this reader uses is read through DicomElements.h (checked VR,
// the file's byte order), never through gdcm::Attribute or gdcm::ImageReader, whose assertions end
// the process on non-standard encodings.

#include "io/dicom/DicomObject.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <set>
#include <system_error>

#include <gdcmDataSet.h>
#include <gdcmFileMetaInformation.h>
#include <gdcmGlobal.h>
#include <gdcmReader.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>
#include <gdcmUIDs.h>

#include "io/dicom/DicomColour.h"
#include "io/dicom/DicomElements.h"
#include "io/dicom/DicomStructure.h"
#include "io/dicom/DicomText.h"

namespace isolab::volume::dicom {
namespace {

namespace fs = std::filesystem;
using geom::cross;
using geom::norm;

const gdcm::Tag kPixelData(0x7fe0, 0x0010);

// The metadata reported for a series (the geometry never comes from these).
struct MetadataTag {
    const char* name;
    uint16_t group, element;
};
constexpr std::array<MetadataTag, 14> kMetadataTags{{
    {"PatientName", 0x0010, 0x0010},
    {"PatientID", 0x0010, 0x0020},
    {"PatientBirthDate", 0x0010, 0x0030},
    {"PatientSex", 0x0010, 0x0040},
    {"StudyDescription", 0x0008, 0x1030},
    {"StudyDate", 0x0008, 0x0020},
    {"StudyInstanceUID", 0x0020, 0x000d},
    {"SeriesDescription", 0x0008, 0x103e},
    {"SeriesInstanceUID", 0x0020, 0x000e},
    {"Modality", 0x0008, 0x0060},
    {"Manufacturer", 0x0008, 0x0070},
    {"SliceThickness", 0x0018, 0x0050},
    {"GantryDetectorTilt", 0x0018, 0x1120},
    {"FrameOfReferenceUID", 0x0020, 0x0052},
}};

struct Head {
    bool preamble = false;  ///< "DICM" at byte 128
    bool plausible = false;
};

/// Cheap test before GDCM sees a file: "DICM" at 128, or a preamble-less data set that starts with
/// group 0002 or 0008 in either byte order. Random bytes never reach GDCM's parser.
Head inspectHead(const fs::path& path, uint64_t fileSize) {
    Head head;
    std::ifstream in(path, std::ios::binary);
    if (!in) return head;
    std::array<unsigned char, 132> bytes{};
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == bytes.size() && std::memcmp(bytes.data() + 128, "DICM", 4) == 0) {
        head.preamble = head.plausible = true;
        return head;
    }
    if (fileSize < 8 || got < 8) return head;
    const unsigned little = bytes[0] | (bytes[1] << 8), big = (bytes[0] << 8) | bytes[1];
    head.plausible = little == 0x0002 || little == 0x0008 || big == 0x0008;
    return head;
}

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

ObjectKind kindOfNonImage(const std::string& sop, const std::string& modality) {
    if (sop == "1.2.840.10008.5.1.4.1.1.481.3" || modality == "RTSTRUCT") return ObjectKind::RtStructureSet;
    if (startsWith(sop, "1.2.840.10008.5.1.4.1.1.481.5") || startsWith(sop, "1.2.840.10008.5.1.4.1.1.481.8") || modality == "RTPLAN")
        return ObjectKind::RtPlan;
    if (startsWith(sop, "1.2.840.10008.5.1.4.1.1.88.") || modality == "SR") return ObjectKind::StructuredReport;
    if (startsWith(sop, "1.2.840.10008.5.1.4.1.1.9.") || modality == "ECG" || modality == "HD") return ObjectKind::Waveform;
    if (startsWith(sop, "1.2.840.10008.5.1.4.1.1.11.") || modality == "PR") return ObjectKind::PresentationState;
    return ObjectKind::OtherObject;
}

/// Reads a vector element of `count` numbers (DS) into `out`; false when absent or malformed.
bool readVector(const gdcm::DataSet& ds, const gdcm::Tag& tag, std::size_t count, const Encoding& enc, std::vector<double>& out) {
    auto values = numericValues(ds, tag, gdcm::VR::DS, enc);
    if (!values || values->size() != count) return false;
    out = std::move(*values);
    return true;
}

void setOrientation(FrameGeometry& f, const std::vector<double>& iop) {
    f.rowDirection = {iop[0], iop[1], iop[2]};
    f.columnDirection = {iop[3], iop[4], iop[5]};
    const double rowNorm = norm(f.rowDirection), columnNorm = norm(f.columnDirection);
    if (rowNorm > 0.5 && columnNorm > 0.5 && norm(cross(f.rowDirection, f.columnDirection)) > 1e-3 * rowNorm * columnNorm) {
        f.hasOrientation = true;
        f.rowDirection = f.rowDirection / rowNorm;
        f.columnDirection = f.columnDirection / columnNorm;
    }
}

/// The elements of a single-frame image, or of a functional-group item (which holds them inside
/// its macros' sequences; `ds` is then the merged shared + per-frame view, see frameFromGroups).
void readPlacement(const gdcm::DataSet& ds, const Encoding& enc, FrameGeometry& f) {
    std::vector<double> v;
    if (readVector(ds, gdcm::Tag(0x0020, 0x0032), 3, enc, v)) {
        f.hasPosition = true;
        f.position = {v[0], v[1], v[2]};
    }
    if (readVector(ds, gdcm::Tag(0x0020, 0x0037), 6, enc, v)) setOrientation(f, v);
}

void readPixelMeasures(const gdcm::DataSet& ds, const Encoding& enc, FrameGeometry& f, bool imagerFallback) {
    std::vector<double> spacing;
    bool found = readVector(ds, gdcm::Tag(0x0028, 0x0030), 2, enc, spacing);
    if (!found && imagerFallback) found = readVector(ds, gdcm::Tag(0x0018, 0x1164), 2, enc, spacing);  // ImagerPixelSpacing
    if (found && spacing[0] > 0 && spacing[1] > 0) {
        f.hasPixelSpacing = true;
        f.pixelSpacing = {spacing[0], spacing[1]};
    }
    if (const auto t = numericValue(ds, gdcm::Tag(0x0018, 0x0050), gdcm::VR::DS, enc)) f.sliceThickness = *t;
}

void readRescale(const gdcm::DataSet& ds, const Encoding& enc, FrameGeometry& f) {
    if (const auto slope = numericValue(ds, gdcm::Tag(0x0028, 0x1053), gdcm::VR::DS, enc); slope && *slope != 0) f.slope = *slope;
    if (const auto intercept = numericValue(ds, gdcm::Tag(0x0028, 0x1052), gdcm::VR::DS, enc)) f.intercept = *intercept;
}

/// Enhanced multi-frame objects (PS3.3 C.7.6.16): each frame's macros are in its item of the
/// Per-frame Functional Groups Sequence, or, when the same for all, in the Shared one.
void frameFromGroups(const gdcm::DataSet* shared, const gdcm::DataSet* perFrame, const Encoding& enc, FrameGeometry& f) {
    const auto apply = [&](const gdcm::DataSet& group) {
        if (auto item = firstItem(group, gdcm::Tag(0x0020, 0x9113))) readPlacement(*item, enc, f);  // Plane Position
        if (auto item = firstItem(group, gdcm::Tag(0x0020, 0x9116))) {                               // Plane Orientation
            std::vector<double> v;
            if (readVector(*item, gdcm::Tag(0x0020, 0x0037), 6, enc, v)) setOrientation(f, v);
        }
        if (auto item = firstItem(group, gdcm::Tag(0x0028, 0x9110))) readPixelMeasures(*item, enc, f, false);  // Pixel Measures
        if (auto item = firstItem(group, gdcm::Tag(0x0028, 0x9145))) readRescale(*item, enc, f);  // Pixel Value Transformation
        if (auto item = firstItem(group, gdcm::Tag(0x0020, 0x9111))) {                              // Frame Content
            if (const auto t = numericValue(*item, gdcm::Tag(0x0020, 0x9128), gdcm::VR::UL, enc)) f.phaseKeys[0] = *t;
        }
        if (auto item = firstItem(group, gdcm::Tag(0x0018, 0x9118))) {                              // Cardiac Synchronization
            if (const auto t = numericValue(*item, gdcm::Tag(0x0020, 0x9153), gdcm::VR::FD, enc)) f.phaseKeys[1] = *t;
        }
    };
    if (shared) apply(*shared);
    if (perFrame) apply(*perFrame);  // per-frame values override shared ones
}

/// The red, green and blue Palette Color Lookup Tables (PS3.3 C.7.6.3.1.5): descriptor
/// (entries, 0 meaning 65536; first mapped value; 8 or 16 bits an entry) and data. Segmented
/// tables (the Enhanced Palette's) are not read.
void readPalette(const gdcm::DataSet& ds, const Encoding& enc, DicomObject& o) {
    auto lut = std::make_shared<PaletteLut>();
    static const char* const names[3] = {"red", "green", "blue"};
    for (uint16_t c = 0; c < 3; ++c) {
        const std::string name = names[c];
        std::string problem;
        const auto descriptor = numericValues(ds, gdcm::Tag(0x0028, static_cast<uint16_t>(0x1101 + c)), gdcm::VR::US, enc, &problem);
        if (!descriptor || descriptor->size() != 3) {
            if (ds.FindDataElement(gdcm::Tag(0x0028, static_cast<uint16_t>(0x1221 + c))))
                o.paletteProblem = "segmented palette tables are not read";
            else
                o.paletteProblem = "the " + name + " palette descriptor " + (problem.empty() ? "is missing or has not 3 values" : problem);
            return;
        }
        const double count = (*descriptor)[0] == 0 ? 65536 : (*descriptor)[0];
        double first = (*descriptor)[1];
        if (o.pixelRepresentation == 1 && first >= 32768) first -= 65536;  // US read of an SS value
        const int bits = static_cast<int>((*descriptor)[2]);
        if (!(count >= 1 && count <= 65536) || (bits != 8 && bits != 16)) {
            o.paletteProblem = "the " + name + " palette descriptor is invalid";
            return;
        }
        if (c > 0 && (static_cast<int64_t>(count) != lut->entries || static_cast<int64_t>(first) != lut->firstMapped)) {
            o.paletteProblem = "the palette tables differ in size or first mapped value";
            return;
        }
        lut->entries = static_cast<int64_t>(count);
        lut->firstMapped = static_cast<int64_t>(first);
        lut->bits = bits;
        const gdcm::Tag dataTag(0x0028, static_cast<uint16_t>(0x1201 + c));
        const gdcm::ByteValue* bv = ds.FindDataElement(dataTag) ? ds.GetDataElement(dataTag).GetByteValue() : nullptr;
        const auto entries = static_cast<std::size_t>(lut->entries);
        const std::size_t need = bits == 16 ? 2 * entries : entries;
        if (!bv || !bv->GetPointer() || bv->GetLength() < need) {
            o.paletteProblem = "the " + name + " palette data " + (bv ? "is shorter than its descriptor says" : "is missing");
            return;
        }
        // GDCM hands values over in little-endian order; 8-bit entries are packed two a word.
        const auto* p = reinterpret_cast<const unsigned char*>(bv->GetPointer());
        auto& out = lut->rgb[c];
        out.resize(entries);
        for (std::size_t n = 0; n < entries; ++n) out[n] = bits == 16 ? p[2 * n + 1] : p[n];
    }
    o.palette = std::move(lut);
}

/// The phase keys of a single-frame image (FrameGeometry::phaseKeys).
void readPhaseKeys(const gdcm::DataSet& ds, const Encoding& enc, FrameGeometry& f) {
    f.phaseKeys[0] = numericValue(ds, gdcm::Tag(0x0020, 0x0100), gdcm::VR::IS, enc);  // TemporalPositionIdentifier
    f.phaseKeys[1] = numericValue(ds, gdcm::Tag(0x0018, 0x1060), gdcm::VR::DS, enc);  // TriggerTime
    f.phaseKeys[2] = numericValue(ds, gdcm::Tag(0x0020, 0x0012), gdcm::VR::IS, enc);  // AcquisitionNumber
}

int64_t integerOr(const std::optional<double>& v, int64_t fallback) {
    if (!v || !std::isfinite(*v) || *v < 0 || *v > 1e9 || *v != std::floor(*v)) return fallback;
    return static_cast<int64_t>(*v);
}

/// The native pixel data element's value length: the 4 bytes before the value (explicit VR OB/OW
/// and implicit VR both end their element header with a 32-bit length).
std::optional<uint64_t> nativeValueLength(const fs::path& path, uint64_t valueOffset, bool bigEndian) {
    if (valueOffset < 8) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    std::array<unsigned char, 12> b{};
    const uint64_t start = valueOffset >= 12 ? valueOffset - 12 : valueOffset - 8;
    in.seekg(static_cast<std::streamoff>(start));
    const std::size_t n = static_cast<std::size_t>(valueOffset - start);
    in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in.gcount()) != n) return std::nullopt;
    const unsigned char* vl = b.data() + n - 4;
    const uint32_t length = bigEndian ? (uint32_t(vl[0]) << 24 | uint32_t(vl[1]) << 16 | uint32_t(vl[2]) << 8 | vl[3])
                                      : (uint32_t(vl[3]) << 24 | uint32_t(vl[2]) << 16 | uint32_t(vl[1]) << 8 | vl[0]);
    if (length == 0xffffffffu) return std::nullopt;
    return length;
}

std::string sizeText(uint64_t bytes) { return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes"); }

}  // namespace

const char* phaseKeyName(std::size_t key) {
    static const char* const names[3] = {"temporal position", "trigger time", "AcquisitionNumber"};
    return key < 3 ? names[key] : "?";
}

const char* objectKindName(ObjectKind kind) {
    switch (kind) {
    case ObjectKind::Image: return "image";
    case ObjectKind::MultiFrameImage: return "multi-frame image";
    case ObjectKind::RtDose: return "RT dose";
    case ObjectKind::RtStructureSet: return "RT structure set";
    case ObjectKind::RtPlan: return "RT plan";
    case ObjectKind::StructuredReport: return "structured report";
    case ObjectKind::Waveform: return "waveform";
    case ObjectKind::PresentationState: return "presentation state";
    case ObjectKind::OtherObject: return "DICOM object without image";
    case ObjectKind::NotDicom: return "not DICOM";
    case ObjectKind::Unreadable: return "unreadable DICOM";
    }
    return "unknown";
}

bool DicomObject::placed() const {
    if (frameGeometry.empty()) return false;
    return std::all_of(frameGeometry.begin(), frameGeometry.end(), [](const FrameGeometry& f) { return f.hasPosition && f.hasOrientation; });
}

void initialiseGdcm() {
    static const bool initialised = [] {
        (void)gdcm::Global::GetInstance().GetDicts();
        gdcm::Trace::WarningOff();
        gdcm::Trace::ErrorOff();
        gdcm::Trace::DebugOff();
        return true;
    }();
    (void)initialised;
}

DicomObject readDicomObject(const fs::path& path) {
    DicomObject o;
    o.path = path;
    std::error_code ec;
    const uint64_t fileSize = fs::file_size(path, ec);
    if (ec) return o;
    const Head head = inspectHead(path, fileSize);
    if (!head.plausible) return o;

    if (auto whole = checkDicomStructure(path); !whole) {
        o.kind = ObjectKind::Unreadable;
        o.unusable = whole.diagnostics().front().message;
        return o;
    }
    try {
        gdcm::Reader reader;
        reader.SetFileName(path.c_str());
        // Stops right after the PixelData element's header: its value is never read.
        if (!reader.ReadUpToTag(kPixelData, std::set<gdcm::Tag>{kPixelData})) {
            o.kind = ObjectKind::Unreadable;
            o.unusable = "GDCM cannot parse the file (damaged or not DICOM)";
            return o;
        }
        const std::size_t stoppedAt = reader.GetStreamCurrentPosition();
        const gdcm::File& file = reader.GetFile();
        const gdcm::FileMetaInformation& meta = file.GetHeader();
        const gdcm::DataSet& ds = file.GetDataSet();
        const gdcm::TransferSyntax ts = meta.GetDataSetTransferSyntax();

        o.transferSyntax = ts.GetString() ? trimmed(ts.GetString()) : "";
        o.bigEndian = ts.GetSwapCode() == gdcm::SwapCode::BigEndian;
        o.encapsulated = ts.IsEncapsulated();
        o.deflated = ts == gdcm::TransferSyntax::DeflatedExplicitVRLittleEndian;
        o.noMetaHeader = !meta.FindDataElement(gdcm::Tag(0x0002, 0x0010));
        if (o.noMetaHeader)
            o.warnings.push_back(std::string(head.preamble ? "no file meta header" : "no preamble and no file meta header") +
                                 ": read as " + (ts.GetString() ? gdcm::TransferSyntax::GetTSString(ts) : "an inferred transfer syntax") +
                                 " (inferred)");
        else if (!head.preamble)
            o.warnings.push_back("no 128-byte preamble");
        // GDCM's reader hands over element values in little-endian order whatever the syntax (it
        // swaps explicit big endian values while parsing); only the pixel data is read raw here.
        const Encoding enc{false};

        o.sopClassUid = stringValue(ds, gdcm::Tag(0x0008, 0x0016));
        if (o.sopClassUid.empty()) o.sopClassUid = stringValue(meta, gdcm::Tag(0x0002, 0x0002));
        if (!o.sopClassUid.empty()) {
            gdcm::UIDs uid;
            if (uid.SetFromUID(o.sopClassUid.c_str()) && uid.GetName()) o.sopClassName = uid.GetName();
        }
        o.sopInstanceUid = stringValue(ds, gdcm::Tag(0x0008, 0x0018));
        o.seriesUid = stringValue(ds, gdcm::Tag(0x0020, 0x000e));
        o.seriesDescription = stringValue(ds, gdcm::Tag(0x0008, 0x103e));
        o.modality = stringValue(ds, gdcm::Tag(0x0008, 0x0060));
        o.photometric = stringValue(ds, gdcm::Tag(0x0028, 0x0004));
        for (const auto& t : kMetadataTags) {
            std::string value = stringValue(ds, gdcm::Tag(t.group, t.element));
            if (!value.empty()) o.metadata[t.name] = std::move(value);
        }

        // Image pixel module (PS3.3 C.7.6.3), each element checked.
        const auto us = [&](uint16_t element, const char* name) -> std::optional<double> {
            std::string problem;
            auto v = numericValue(ds, gdcm::Tag(0x0028, element), gdcm::VR::US, enc, &problem);
            if (!problem.empty()) o.warnings.push_back(std::string(name) + " " + problem);
            return v;
        };
        o.rows = integerOr(us(0x0010, "Rows"), 0);
        o.columns = integerOr(us(0x0011, "Columns"), 0);
        const bool hasPixelData = stoppedAt < fileSize;
        o.hasPixelData = hasPixelData;
        if (!hasPixelData || o.rows == 0 || o.columns == 0) {
            o.kind = kindOfNonImage(o.sopClassUid, o.modality);
            o.unusable = std::string(objectKindName(o.kind)) + ": holds no image" +
                         (o.sopClassName.empty() ? std::string() : " (" + o.sopClassName + ")");
            return o;
        }
        o.bitsAllocated = integerOr(us(0x0100, "BitsAllocated"), 0);
        o.bitsStored = integerOr(us(0x0101, "BitsStored"), o.bitsAllocated);
        o.highBit = integerOr(us(0x0102, "HighBit"), o.bitsStored - 1);
        o.pixelRepresentation = integerOr(us(0x0103, "PixelRepresentation"), 0);
        o.samplesPerPixel = integerOr(us(0x0002, "SamplesPerPixel"), 1);
        o.planarConfiguration = integerOr(us(0x0006, "PlanarConfiguration"), 0);
        if (o.samplesPerPixel == 1) o.planarConfiguration = 0;  // meaningless for one sample (GDCM asserts on values but 0 and 1)
        o.gantryTilt = numericValue(ds, gdcm::Tag(0x0018, 0x1120), gdcm::VR::DS, enc);

        // Number of Frames (IS): checked against the pixel data below, never trusted blindly.
        std::string framesProblem;
        const auto framesValue = numericValue(ds, gdcm::Tag(0x0028, 0x0008), gdcm::VR::IS, enc, &framesProblem);
        const gdcm::Tag framesTag(0x0028, 0x0008);
        const bool framesPresent = ds.FindDataElement(framesTag) && !ds.GetDataElement(framesTag).IsEmpty();
        if (ds.FindDataElement(framesTag) && !framesPresent) {
            const gdcm::VR::VRType vr = ds.GetDataElement(framesTag).GetVR();
            if (vr != gdcm::VR::IS && vr != gdcm::VR::INVALID && vr != gdcm::VR::UN)
                framesProblem = std::string("is an empty ") + (gdcm::VR::GetVRString(vr) ? gdcm::VR::GetVRString(vr) : "??") + ", not an IS: 1 frame assumed";
        }
        const bool framesValid = !framesPresent || (framesValue && *framesValue >= 1 && *framesValue == std::floor(*framesValue) && *framesValue < 1e8);
        o.frames = framesValid && framesValue ? static_cast<int64_t>(*framesValue) : 1;
        if (framesValid && !framesProblem.empty()) o.warnings.push_back("NumberOfFrames " + framesProblem);

        const std::string text = stringValue(ds, gdcm::Tag(0x0028, 0x0008));
        const std::string framesShown = !text.empty() ? "'" + text + "'" : framesProblem;

        const bool isDose = o.sopClassUid == "1.2.840.10008.5.1.4.1.1.481.2" || o.modality == "RTDOSE";

        // Where the native pixel data lies, and how many whole frames it holds.
        int64_t wholeFrames = -1;
        o.pixelDataOffset = stoppedAt;
        if (!o.encapsulated && !o.deflated) {
            const auto length = nativeValueLength(path, stoppedAt, o.bigEndian);
            if (!length) {
                o.kind = ObjectKind::Unreadable;
                o.unusable = "the pixel data element's length cannot be read";
                return o;
            }
            o.pixelDataOffset = stoppedAt;
            o.pixelDataLength = *length;
            const uint64_t inFile = fileSize - stoppedAt;
            if (*length > inFile) {
                o.kind = isDose ? ObjectKind::RtDose : ObjectKind::Image;
                o.unusable = "pixel data truncated: the header promises " + sizeText(*length) + ", the file holds " + sizeText(inFile) +
                             " (" + sizeText(*length - inFile) + " missing)";
                return o;
            }
            if (o.bitsAllocated % 8 == 0 && o.frameBytes() > 0) wholeFrames = static_cast<int64_t>(*length / static_cast<uint64_t>(o.frameBytes()));
        }
        if (!framesValid) {
            if (wholeFrames >= 1) {
                o.warnings.push_back("NumberOfFrames " + framesShown + " is not a valid frame count; the pixel data holds " +
                                     std::to_string(wholeFrames) + " whole frames, which are used");
                o.frames = wholeFrames;
            } else {
                o.kind = isDose ? ObjectKind::RtDose : ObjectKind::Image;
                o.unusable = "NumberOfFrames " + framesShown + " is not a valid frame count";
                return o;
            }
        } else if (wholeFrames >= 0 && o.frameBytes() > 0) {
            const auto need = static_cast<uint64_t>(o.frames) * static_cast<uint64_t>(o.frameBytes());
            if (o.pixelDataLength < need) {
                o.kind = isDose ? ObjectKind::RtDose : ObjectKind::Image;
                o.unusable = "pixel data truncated: " + std::to_string(o.frames) + (o.frames == 1 ? " frame" : " frames") + " of " +
                             formatDims(o.columns, o.rows) + " x " + std::to_string(o.bitsAllocated) + " bits need " + sizeText(need) +
                             ", the pixel data holds " + sizeText(o.pixelDataLength) + " (" + sizeText(need - o.pixelDataLength) + " missing)";
                return o;
            }
            if (wholeFrames > o.frames) {
                o.warnings.push_back("NumberOfFrames says " + std::to_string(o.frames) + " but the pixel data holds " +
                                     std::to_string(wholeFrames) + " whole frames; all " + std::to_string(wholeFrames) + " are used");
                o.frames = wholeFrames;
            }
        }

        // Where each frame lies.
        const auto perFrame = sequenceItems(ds, gdcm::Tag(0x5200, 0x9230));
        const auto shared = firstItem(ds, gdcm::Tag(0x5200, 0x9229));
        FrameGeometry top;
        readPlacement(ds, enc, top);
        readPixelMeasures(ds, enc, top, true);
        readRescale(ds, enc, top);
        readPhaseKeys(ds, enc, top);
        o.frameGeometry.assign(static_cast<std::size_t>(o.frames), top);

        if (isDose) {
            o.kind = ObjectKind::RtDose;
            o.doseUnits = stringValue(ds, gdcm::Tag(0x3004, 0x0002));
            // Dose Grid Scaling (3004,000E) turns stored values into Gy (PS3.3 C.8.8.3).
            if (const auto scaling = numericValue(ds, gdcm::Tag(0x3004, 0x000e), gdcm::VR::DS, enc); scaling && *scaling > 0)
                for (auto& f : o.frameGeometry) f.slope = *scaling, f.intercept = 0;
            if (o.frames > 1 || ds.FindDataElement(gdcm::Tag(0x3004, 0x000c))) {
                // Grid Frame Offset Vector (PS3.3 C.8.8.3.2): offsets along the normal from the first
                // frame when its first value is 0; else (deprecated, axial only) absolute z.
                auto offsets = numericValues(ds, gdcm::Tag(0x3004, 0x000c), gdcm::VR::DS, enc);
                if (!offsets || static_cast<int64_t>(offsets->size()) != o.frames) {
                    o.unusable = "GridFrameOffsetVector has " + std::to_string(offsets ? offsets->size() : 0) + " values for " +
                                 std::to_string(o.frames) + (o.frames == 1 ? " frame" : " frames");
                    return o;
                }
                if (!top.hasPosition || !top.hasOrientation) {
                    o.unusable = "RT dose without ImagePositionPatient/ImageOrientationPatient cannot be placed";
                    return o;
                }
                const Vec3d normal = geom::normalized(cross(top.rowDirection, top.columnDirection));
                const bool relative = (*offsets)[0] == 0.0;
                const bool axial = std::abs(std::abs(normal.z) - 1.0) < 1e-6;
                if (!relative && !axial) {
                    o.unusable = "GridFrameOffsetVector holds absolute z positions but the dose grid is not axial";
                    return o;
                }
                if (!relative) o.warnings.push_back("GridFrameOffsetVector holds absolute z positions (the deprecated form)");
                for (int64_t k = 0; k < o.frames; ++k) {
                    auto& f = o.frameGeometry[static_cast<std::size_t>(k)];
                    const double offset = (*offsets)[static_cast<std::size_t>(k)];
                    f.position = relative ? top.position + normal * offset : Vec3d{top.position.x, top.position.y, offset};
                }
            }
        } else if (!perFrame.empty() || shared) {
            o.kind = ObjectKind::MultiFrameImage;
            if (static_cast<int64_t>(perFrame.size()) != o.frames && !perFrame.empty()) {
                o.unusable = "the Per-frame Functional Groups Sequence has " + std::to_string(perFrame.size()) + " items for " +
                             std::to_string(o.frames) + " frames";
                return o;
            }
            for (int64_t k = 0; k < o.frames; ++k) {
                auto& f = o.frameGeometry[static_cast<std::size_t>(k)];
                f = FrameGeometry{};
                f.slope = top.slope;
                f.intercept = top.intercept;
                frameFromGroups(shared ? &*shared : nullptr, perFrame.empty() ? nullptr : &perFrame[static_cast<std::size_t>(k)], enc, f);
            }
        } else {
            o.kind = o.frames > 1 ? ObjectKind::MultiFrameImage : ObjectKind::Image;
            if (o.frames > 1 && top.hasPosition) {
                // Classic multi-frame (NM, US, XA cine) with one position: the frames are not placed.
                for (auto& f : o.frameGeometry) f.hasPosition = false;
            }
        }

        // What this reader cannot turn into a volume.
        if (o.photometric == "PALETTE COLOR") readPalette(ds, enc, o);
        if (isColourObject(o))
            o.unusable = colourProblem(o);
        else if (o.bitsAllocated != 8 && o.bitsAllocated != 16 && o.bitsAllocated != 32)
            o.unusable = "BitsAllocated " + std::to_string(o.bitsAllocated) + " is not supported (8, 16 or 32)";
        else if (o.bitsStored < 1 || o.bitsStored > o.bitsAllocated || o.highBit < o.bitsStored - 1 || o.highBit >= o.bitsAllocated)
            o.unusable = "BitsStored " + std::to_string(o.bitsStored) + " and HighBit " + std::to_string(o.highBit) +
                         " do not fit BitsAllocated " + std::to_string(o.bitsAllocated);
        else if (o.pixelRepresentation != 0 && o.pixelRepresentation != 1)
            o.unusable = "PixelRepresentation " + std::to_string(o.pixelRepresentation) + " is neither 0 nor 1";
    } catch (const std::exception& e) {
        o.kind = ObjectKind::Unreadable;
        o.unusable = std::string("GDCM cannot parse the file: ") + e.what();
    } catch (...) {
        o.kind = ObjectKind::Unreadable;
        o.unusable = "GDCM cannot parse the file";
    }
    return o;
}

}  // namespace isolab::volume::dicom
