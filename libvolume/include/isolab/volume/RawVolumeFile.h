#pragma once
/// @file RawVolumeFile.h
/// @brief Uncompressed volume files read a run of slices at a time (out-of-core access):
/// NIfTI-1 and NIfTI-2 (.nii, .hdr/.img pairs, Analyze 7.5), NRRD with raw encoding (.nrrd, .nhdr) and
/// MetaImage raw (.mha with ElementDataFile = LOCAL, .mhd + data file). The NRRD and MetaImage headers
/// are parsed here (data offset, dims, type, byte order, spacing, origin, direction); NIfTI uses
/// Isolab's NIfTI header reader (sform, else qform, else method 1), the same as readVolume. One 3-D
/// volume of a 4-D file is read when its index is given. Anything that cannot be read by seeking
/// (compression, ASCII encodings, file lists) is refused with a message.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::volume {

/// How samples are stored in the file (before conversion to the Volume's ScalarType).
enum class RawSampleType { UInt8, Int8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::size_t bytesPerSample(RawSampleType type);

/// Where and how a file keeps its voxels: enough to read any run of slices with pread.
struct RawVolumeLayout {
    std::filesystem::path headerFile;   ///< the file that was probed
    std::filesystem::path dataFile;     ///< the file holding the voxels (headerFile for .nii, .nrrd, .mha)
    uint64_t dataOffset = 0;            ///< byte offset of voxel (0, 0, 0) in dataFile
    VolumeFormat format = VolumeFormat::Nifti;
    Dims dims{0, 0, 0};
    RawSampleType sampleType = RawSampleType::UInt8;
    bool bigEndian = false;             ///< byte order of multi-byte samples in the file
    bool scaled = false;                ///< NIfTI scl_slope/scl_inter apply: value = stored·slope + intercept
    double slope = 1, intercept = 0;
    ScalarType volumeType = ScalarType::UInt8;  ///< the type readVolume would give (and slabs have)
    VolumeGeometry geometry;            ///< LPS mm, affine
    int64_t volumeCount = 1;            ///< 3-D volumes in the file (4-D files: more than 1)
    int64_t volumeIndex = 0;            ///< the one dataOffset points at
    std::string orientationSource;      ///< as GeometryReport::orientationSource
    std::vector<std::string> warnings;  ///< as readVolume's report gives them (orientation unknown, shear...)

    uint64_t sliceVoxels() const { return static_cast<uint64_t>(dims[0]) * static_cast<uint64_t>(dims[1]); }
    /// Bytes of one slice in the file.
    uint64_t sliceFileBytes() const { return sliceVoxels() * bytesPerSample(sampleType); }
    /// Bytes of one slice in memory (volumeType).
    uint64_t sliceMemoryBytes() const { return sliceVoxels() * bytesPerVoxel(volumeType); }
    /// Bytes of the whole volume in memory, as readVolume would hold it.
    uint64_t volumeMemoryBytes() const { return sliceMemoryBytes() * static_cast<uint64_t>(dims[2]); }
    /// True when samples need byte swapping or conversion after reading.
    bool needsConversion() const;
};

/// Reads and checks the header only (no voxels): format by extension, then dims, type, byte order,
/// geometry and the data offset; checks that the data file holds every voxel. Fails, naming the file,
/// on bad headers (random bytes, dims ≤ 0 or too large, unknown types) and on anything that cannot be
/// streamed (compressed NIfTI/NRRD/MetaImage, ASCII or hex NRRD, MetaImage file lists). A 4-D file
/// needs volumeIndex (0-based; ReadOptions::volumeIndex): without one it fails naming the count.
Result<RawVolumeLayout> readRawVolumeLayout(const std::filesystem::path& path, int volumeIndex = -1);

/// Reads slices [firstSlice, firstSlice + sliceCount) into `into`, which must be dims[0]×dims[1]×
/// sliceCount voxels of layout.volumeType. `fileBuffer` is scratch space for conversion (resized as
/// needed: one slice of file bytes). Fails as "truncated" when the file ends early (it may have been
/// cut after the header was checked) and on I/O errors, naming the slice.
Status readRawSlices(const RawVolumeLayout& layout, int64_t firstSlice, int64_t sliceCount, void* into,
                     std::vector<unsigned char>& fileBuffer);

/// Reads slices [firstSlice, firstSlice + sliceCount) as a Volume (allocated within budget) whose
/// geometry places them where they are in the whole volume (origin at slice firstSlice).
Result<Volume> readRawSlab(const RawVolumeLayout& layout, int64_t firstSlice, int64_t sliceCount, const MemoryBudget& budget = {});

}  // namespace isolab::volume
