#pragma once
/// @file DicomObject.h
/// @brief Internal: what the header pass learns about one file in a DICOM folder: what kind of
/// object it is, whether (and why not) it can become (part of) a volume, how its pixel data is
/// encoded and where each of its frames lies in the patient.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Math.h"

namespace isolab::volume::dicom {

using geom::Vec3d;

/// The place and the pixel-value mapping of one frame.
struct FrameGeometry {
    bool hasPosition = false, hasOrientation = false;
    Vec3d position;                         ///< ImagePositionPatient: centre of the first pixel, LPS mm
    Vec3d rowDirection, columnDirection;    ///< unit vectors (ImageOrientationPatient)
    bool hasPixelSpacing = false;
    std::array<double, 2> pixelSpacing{1, 1};  ///< as stored: between rows, between columns (mm)
    double slope = 1, intercept = 0;
    std::optional<double> sliceThickness;
    /// What tells the phases of a 4-D series apart where several frames share a slice position,
    /// in the order they are tried: the temporal position (TemporalPositionIdentifier, or the
    /// Frame Content's TemporalPositionIndex), the trigger time (TriggerTime, or the Cardiac
    /// Synchronization's NominalCardiacTriggerDelayTime), the AcquisitionNumber.
    std::array<std::optional<double>, 3> phaseKeys;
};

/// What kind of object a file holds (for the series picker).
enum class ObjectKind { Image, MultiFrameImage, RtDose, RtStructureSet, RtPlan, StructuredReport, Waveform,
                        PresentationState, OtherObject, NotDicom, Unreadable };

const char* objectKindName(ObjectKind kind);  ///< "image", "RT dose", "structured report"...

/// The names of FrameGeometry::phaseKeys, for messages ("TemporalPositionIdentifier"...).
const char* phaseKeyName(std::size_t key);

/// A palette colour image's lookup tables (PS3.3 C.7.6.3.1.5), reduced to 8 bits an entry.
struct PaletteLut {
    int64_t entries = 0;      ///< 1..65536
    int64_t firstMapped = 0;  ///< the stored value of entry 0
    int bits = 16;            ///< bits an entry in the file
    std::array<std::vector<uint8_t>, 3> rgb;  ///< red, green, blue, `entries` values each
};

struct DicomObject {
    std::filesystem::path path;
    ObjectKind kind = ObjectKind::NotDicom;
    /// Why this object cannot become a volume (empty when it can, as far as the header tells).
    std::string unusable;
    std::vector<std::string> warnings;  ///< about this file's encoding (non-standard VRs, inferred syntax...)

    std::string sopClassUid, sopClassName, sopInstanceUid;
    std::string seriesUid, seriesDescription, modality, photometric;
    std::string transferSyntax;
    bool bigEndian = false;    ///< explicit VR big endian
    bool encapsulated = false; ///< compressed pixel data (fragments)
    bool deflated = false;     ///< deflated data set: positions in the file are not those of the data
    bool noMetaHeader = false;

    int64_t rows = 0, columns = 0;
    int64_t bitsAllocated = 0, bitsStored = 0, highBit = -1, pixelRepresentation = 0, samplesPerPixel = 1;
    int64_t planarConfiguration = 0;
    int64_t frames = 1;
    /// Native pixel data: the value's byte offset in the file and its length (VL).
    uint64_t pixelDataOffset = 0, pixelDataLength = 0;
    bool hasPixelData = false;

    std::vector<FrameGeometry> frameGeometry;  ///< one per frame
    std::optional<double> gantryTilt;
    std::string doseUnits;       ///< RT dose: GY or RELATIVE
    std::shared_ptr<const PaletteLut> palette;  ///< PALETTE COLOR images whose tables read
    std::string paletteProblem;                 ///< why the tables did not read
    std::map<std::string, std::string> metadata;

    bool isImage() const { return kind == ObjectKind::Image || kind == ObjectKind::MultiFrameImage || kind == ObjectKind::RtDose; }
    bool placed() const;  ///< every frame has a position and an orientation
    /// Native YBR_FULL_422 stores two samples a pixel (Y1 Y2 Cb Cr for each pair, PS3.5 8.2.1 note).
    bool subsampled422() const { return !encapsulated && !deflated && samplesPerPixel == 3 && photometric == "YBR_FULL_422"; }
    int64_t frameBytes() const { return rows * columns * (subsampled422() ? 2 : samplesPerPixel) * (bitsAllocated / 8); }
};

/// Reads the header of one file (never its pixel data). Never throws and never aborts: a file GDCM
/// cannot parse is ObjectKind::Unreadable with the reason in `unusable`.
DicomObject readDicomObject(const std::filesystem::path& path);

/// GDCM's dictionaries are a singleton built on first use: build them before any thread parses,
/// and silence GDCM's own messages on stderr (every problem becomes a Result here).
void initialiseGdcm();

}  // namespace isolab::volume::dicom
