#pragma once
// Internal: our own reading of NIfTI-1, NIfTI-2 and Analyze 7.5 files (.nii, .nii.gz, .hdr/.img
// pairs), headers, orientation and voxels, as the standards say (nifti1.h, nifti2.h:
// https://nifti.nimh.nih.gov/nifti-1/documentation/nifti1fields): the sform when sform_code > 0
// (as FSL, SPM and nibabel do), else the qform when qform_code > 0, else method 1 (pixdim only).
// NIfTI's world is RAS; the geometry returned is LPS (x and y negated). The in-core read and the
// streamed layout both use this code, so they agree. Invalid headers fail naming the file; nothing
// ITK would silently "repair" (NaN or zero spacings) is repaired; truncated files fail.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::volume::detail {

enum class NiftiKind { Nifti1, Nifti2, Analyze75 };

struct NiftiHeader {
    NiftiKind kind = NiftiKind::Nifti1;
    bool swapped = false;        ///< file byte order differs from ours
    std::array<int64_t, 8> dim{};
    int16_t datatype = 0;
    int16_t bitpix = 0;
    std::array<double, 8> pixdim{};
    int64_t voxOffset = 0;       ///< byte offset of the voxels in dataFile
    double sclSlope = 0, sclInter = 0;
    int qformCode = 0, sformCode = 0;
    std::array<double, 3> quatern{};   ///< quatern_b, c, d
    std::array<double, 3> qoffset{};   ///< qoffset_x, y, z (RAS mm)
    std::array<std::array<double, 4>, 3> srow{};  ///< srow_x, srow_y, srow_z (RAS mm)
    std::filesystem::path headerFile;
    std::filesystem::path dataFile;    ///< headerFile for "n+1"/"n+2", the .img of a pair

    /// Voxels along the first three axes (1 for missing axes).
    Dims dims3() const;
    /// 3-D volumes in the file: the product of dim[4..dim[0]] (1 for 3-D images).
    int64_t volumeCount() const;
    /// True when scl_slope/scl_inter change the values (slope 0 means "no scaling" in NIfTI).
    bool scaled() const { return sclSlope != 0 && (sclSlope != 1 || sclInter != 0); }
    /// Bytes of one stored sample.
    int storedBytes() const;
};

/// Reads and validates the header (plain or gzip): .nii/.nii.gz (n+1, n+2), .hdr or .img of a pair
/// (ni1, ni2, or Analyze 7.5 without magic; the data file is found beside the header). Fails naming the file.
Result<NiftiHeader> readNiftiHeader(const std::filesystem::path& path);

/// The voxel-to-patient geometry (LPS mm) the standard prescribes, which transform gave it
/// ("sform", "qform", "none (NIfTI method 1)", "none (Analyze 7.5)") and the warnings about it
/// (qform and sform disagree, shear kept, orientation unknown). Fails on a singular sform.
struct NiftiOrientation {
    VolumeGeometry geometry;
    std::string source;
    std::vector<std::string> warnings;
};
Result<NiftiOrientation> niftiOrientation(const NiftiHeader& header);

/// Which 3-D volume to read: volumeIndex (0-based) or, when it is negative, the only one. Fails for
/// a 4-D file without an index (naming the count) and for an index out of range.
Result<int64_t> niftiVolumeIndex(const NiftiHeader& header, int volumeIndex);

/// The type the voxels are kept in: the stored type, or float32/float64 when scaled (int8 → int16,
/// uint32 → float64). Fails for types Isolab does not hold (RGB, complex, 64-bit integers).
Result<ScalarType> niftiVolumeType(const NiftiHeader& header);

/// Byte offset of 3-D volume `index` in header.dataFile.
uint64_t niftiVolumeOffset(const NiftiHeader& header, int64_t index);

/// Reads exactly the voxels of volume `index` into volume (allocated with niftiVolumeType and
/// dims3); a short file fails as truncated. Progress in [0,1]; returning false cancels.
Status readNiftiVoxels(const NiftiHeader& header, int64_t index, Volume& volume, const std::function<bool(double)>& progress = {});

/// The whole in-core read: header, orientation, budget, voxels. The report carries the warnings,
/// the orientation source and the volume count.
Result<Volume> readNiftiVolume(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace isolab::volume::detail
