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
    ProgressFn progress;
};

/// One DICOM series found in a folder.
struct DicomSeriesInfo {
    std::string uid;
    std::string description;
    std::string modality;
    int64_t slices = 0;
    int64_t rows = 0, columns = 0;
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
