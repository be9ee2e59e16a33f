// Raw volume layouts: NIfTI-1/-2 and Analyze, from our own header reader (io/NiftiFile), with readVolume's geometry.
#include "io/NiftiFile.h"
#include "io/RawVolumeHeaders.h"

#include <bit>
#include <fstream>
#include <optional>

namespace isolab::volume::detail {
namespace fs = std::filesystem;

namespace {

using R = Result<RawVolumeLayout>;

std::optional<RawSampleType> niftiSampleType(int16_t datatype) {
    switch (datatype) {
    case 2: return RawSampleType::UInt8;
    case 4: return RawSampleType::Int16;
    case 8: return RawSampleType::Int32;
    case 16: return RawSampleType::Float32;
    case 64: return RawSampleType::Float64;
    case 256: return RawSampleType::Int8;
    case 512: return RawSampleType::UInt16;
    case 768: return RawSampleType::UInt32;
    default: return std::nullopt;
    }
}

}  // namespace

R parseNifti(const fs::path& path, int volumeIndex) {
    const std::string where = path.string();
    auto header = readNiftiHeader(path);
    if (!header) return R::failureFrom(header);
    {
        std::ifstream in(header->dataFile, std::ios::binary);
        unsigned char magic[2] = {0, 0};
        in.read(reinterpret_cast<char*>(magic), 2);
        if (magic[0] == 0x1f && magic[1] == 0x8b)
            return R::failure("compressed NIfTI (.nii.gz, .img.gz) cannot be streamed from disk; decompress it first", header->dataFile.string());
    }
    auto index = niftiVolumeIndex(*header, volumeIndex);
    if (!index) return R::failureFrom(index);
    auto volumeType = niftiVolumeType(*header);
    if (!volumeType) return R::failure(volumeType.errorText(), where);
    const auto sample = niftiSampleType(header->datatype);
    if (!sample) return R::failure("unsupported NIfTI datatype " + std::to_string(header->datatype), where);
    // The orientation exactly as readVolume gives it (io/NiftiFile: sform, qform or method 1 → LPS).
    auto orientation = niftiOrientation(*header);
    if (!orientation) return R::failureFrom(orientation);
    RawVolumeLayout layout;
    layout.headerFile = path;
    layout.dataFile = header->dataFile;
    layout.format = VolumeFormat::Nifti;
    layout.dims = header->dims3();
    layout.sampleType = *sample;
    layout.volumeType = *volumeType;
    layout.bigEndian = header->swapped != (std::endian::native == std::endian::big);
    layout.scaled = header->scaled();
    layout.slope = header->sclSlope;
    layout.intercept = header->sclInter;
    layout.dataOffset = niftiVolumeOffset(*header, *index);
    layout.geometry = orientation->geometry;
    layout.warnings = orientation->warnings;
    layout.orientationSource = orientation->source;
    layout.volumeCount = header->volumeCount();
    layout.volumeIndex = *index;
    if (auto ok = checkDataSize(layout); !ok) return R::failure(ok.errorText(), where);
    return layout;
}

}  // namespace isolab::volume::detail
