#pragma once
/// @file VolumeIO.h
/// @brief Reading and writing volumes: NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr), MetaImage
/// (.mha, .mhd) through ITK, and DICOM series from a folder through GDCM.
/// Every failure is a Result with one clear message naming the file and the reason.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume {

/// Progress in [0, 1] with a short stage name; returns false to cancel.
using ProgressFn = std::function<bool(double fraction, const char* stage)>;

enum class VolumeFormat { Nifti, Nrrd, MetaImage, DicomSeries };
const char* volumeFormatName(VolumeFormat format);  ///< "nifti", "nrrd", "metaimage", "dicom"

struct ReadOptions {
    MemoryBudget budget;          ///< checked before any voxel buffer is allocated
    std::string seriesUid;        ///< DICOM folder: which series (default: the one with most slices)
    int threads = 0;              ///< DICOM: parallel file parsing (0: all cores)
    /// 4-D NIfTI, NRRD and MetaImage, and 4-D DICOM series (phases sharing the slice positions):
    /// which 3-D volume to read (0-based). -1 (default): the only one; a file with several volumes
    /// is then refused with a message naming the count.
    int volumeIndex = -1;
    ProgressFn progress;
};

/// One DICOM series (or one group of other objects) found in a folder: what it is and whether it
/// opens. Series that cannot open are listed too, with the reason, so a folder never hides what
/// it holds.
struct DicomSeriesInfo {
    std::string uid;              ///< SeriesInstanceUID (empty for files without one)
    std::string description;
    std::string modality;
    int64_t slices = 0;           ///< frames that become slices (all frames of all its files)
    int64_t volumes = 1;          ///< phases of a 4-D series (frames sharing slice positions), else 1
    int64_t rows = 0, columns = 0;
    std::string kind = "image";   ///< "image", "multi-frame image", "RT dose", "RT structure set", "structured report",
                                  ///< "waveform", "presentation state", "DICOM object without image", "unreadable DICOM"
    int64_t files = 0;            ///< files of this group
    bool openable = true;         ///< whether readVolume can read it
    std::string reason;           ///< why not, naming the first offending file
    bool placed = true;           ///< has positions in the patient (else it opens as 2-D images)
};

struct LoadedVolume {
    Volume volume;
    VolumeFormat format = VolumeFormat::Nifti;
    std::vector<DicomSeriesInfo> series;  ///< DICOM folders: every series found
    std::string selectedSeries;           ///< DICOM folders: the UID read
};

/// Reads a file or a DICOM folder (by extension / folder). The geometry report is filled.
Result<LoadedVolume> readVolume(const std::filesystem::path& path, const ReadOptions& options = {});

/// Lists the DICOM series in a folder (headers only, no pixel data).
Result<std::vector<DicomSeriesInfo>> listDicomSeries(const std::filesystem::path& folder, const ReadOptions& options = {});

/// The format named by a file's extension.
Result<VolumeFormat> volumeFormatFromPath(const std::filesystem::path& path);

/// Writes NIfTI, NRRD or MetaImage by extension, atomically. Only affine geometry can be stored
/// in these formats; a volume with per-slice positions is refused with a message.
Status writeVolume(const Volume& volume, const std::filesystem::path& path);

struct DicomWriteOptions {
    std::string patientName = "Isolab^Phantom";
    std::string patientId = "ISOLAB0001";
    std::string studyDescription = "Isolab synthetic phantom";
    std::string seriesDescription = "phantom";
    std::string modality = "CT";
    std::string seriesUid;          ///< generated when empty
    std::string studyUid;           ///< generated when empty
    double rescaleSlope = 1.0;      ///< stored = (value - intercept) / slope
    double rescaleIntercept = 0.0;
    int seriesNumber = 1;
    /// File names are slice-<random>.dcm when true (so tests can't rely on file name order).
    bool shuffleFileNames = false;
    uint32_t shuffleSeed = 1;
};

/// Writes an int16/uint16/uint8 volume as a DICOM series into a folder (created if needed), one file
/// per slice, with ImagePositionPatient from the exact slice positions (tilt and gaps kept).
Status writeDicomSeries(const Volume& volume, const std::filesystem::path& folder, const DicomWriteOptions& options = {});

}  // namespace isolab::volume
