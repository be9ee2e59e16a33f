#include "isolab/volume/VolumeIO.h"

#include <system_error>

#include "io/DicomSeries.h"
#include "io/ItkImageIO.h"
#include "io/ReadReport.h"

namespace isolab::volume {
namespace fs = std::filesystem;

const char* volumeFormatName(VolumeFormat format) {
    switch (format) {
    case VolumeFormat::Nifti: return "nifti";
    case VolumeFormat::Nrrd: return "nrrd";
    case VolumeFormat::MetaImage: return "metaimage";
    case VolumeFormat::DicomSeries: return "dicom";
    }
    return "unknown";
}

Result<VolumeFormat> volumeFormatFromPath(const fs::path& path) {
    std::string name = path.filename().string();
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    auto ends = [&](const char* s) {
        const std::string suffix(s);
        return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (ends(".nii") || ends(".nii.gz") || ends(".hdr") || ends(".img") || ends(".hdr.gz") || ends(".img.gz")) return VolumeFormat::Nifti;
    if (ends(".nrrd") || ends(".nhdr")) return VolumeFormat::Nrrd;
    if (ends(".mha") || ends(".mhd")) return VolumeFormat::MetaImage;
    if (ends(".dcm")) return VolumeFormat::DicomSeries;
    return Result<VolumeFormat>::failure("unknown volume format (expected .nii, .nii.gz, .hdr/.img, .nrrd, .nhdr, .mha, .mhd or a DICOM folder)", path.string());
}

namespace {
/// The report of an affine grid, from the positions of its slices.
GeometryReport affineReport(const Volume& v) {
    std::vector<Vec3d> positions;
    const int64_t nz = v.dims()[2];
    positions.reserve(static_cast<std::size_t>(nz));
    for (int64_t k = 0; k < nz; ++k) positions.push_back(v.geometry.slicePosition(k, nz));
    GeometryReport r = analyseSlicePositions(positions, v.geometry.sliceNormal());
    if (nz == 1) r.nominalSliceSpacingMm = v.geometry.spacingMm[2];
    return r;
}
}  // namespace

namespace detail {
GeometryReport affineReadReport(const Volume& v, GeometryReport fromReader) {
    // The reader's findings (orientation source, volume count, warnings) come first in the report.
    GeometryReport report = affineReport(v);
    report.orientationSource = fromReader.orientationSource;
    report.volumeCount = fromReader.volumeCount;
    report.volumeIndex = fromReader.volumeIndex;
    report.preview = fromReader.preview;
    report.warnings.insert(report.warnings.begin(), fromReader.warnings.begin(), fromReader.warnings.end());
    if (const auto bad = v.nonFiniteCount(); bad > 0) report.warnings.push_back(std::to_string(bad) + " voxels are NaN or infinite");
    return report;
}
}  // namespace detail

Result<LoadedVolume> readVolume(const fs::path& path, const ReadOptions& options) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return Result<LoadedVolume>::failure("no such file or folder", path.string());
    if (fs::is_directory(path, ec)) return detail::readDicomSeries(path, options);
    auto format = volumeFormatFromPath(path);
    if (!format) return Result<LoadedVolume>::failureFrom(format);
    if (*format == VolumeFormat::DicomSeries) {
        // A single .dcm file: read the series it belongs to from its folder.
        ReadOptions folderOptions = options;
        return detail::readDicomSeries(path.parent_path().empty() ? fs::path(".") : path.parent_path(), folderOptions);
    }
    auto volume = detail::readItkImage(path, *format, options);
    if (!volume) return Result<LoadedVolume>::failureFrom(volume);
    LoadedVolume loaded;
    loaded.volume = std::move(*volume);
    loaded.format = *format;
    GeometryReport fromReader = std::move(loaded.volume.report);
    loaded.volume.report = detail::affineReadReport(loaded.volume, std::move(fromReader));
    if (options.progress) options.progress(1.0, "done");
    return loaded;
}

Status writeVolume(const Volume& volume, const fs::path& path) {
    auto format = volumeFormatFromPath(path);
    if (!format) return Status::failureFrom(format);
    if (*format == VolumeFormat::DicomSeries)
        return Status::failure("write a DICOM series to a folder with writeDicomSeries", path.string());
    return detail::writeItkImage(volume, path, *format);
}

}  // namespace isolab::volume
