#pragma once
// Internal: our own reading of NIfTI-1 headers and voxels (.nii and .nii.gz). ITK supplies the
// orientation (qform/sform to LPS); this code validates what ITK would silently "repair" (NaN or
// zero spacings become 1 mm there), detects truncated files (compressed or not) instead of
// zero-filling them, and applies scl_slope/scl_inter without quantising.
#include <array>
#include <cstdint>
#include <functional>
#include <filesystem>

#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"

namespace isolab::volume::detail {

struct NiftiHeader {
    bool swapped = false;        ///< file byte order differs from ours
    std::array<int16_t, 8> dim{};
    int16_t datatype = 0;
    int16_t bitpix = 0;
    std::array<float, 8> pixdim{};
    float voxOffset = 0;
    float sclSlope = 0, sclInter = 0;
    int16_t qformCode = 0, sformCode = 0;
    bool singleFile = true;      ///< "n+1" (voxels in the same file)

    /// Voxels along the first three axes (1 for missing axes).
    Dims dims3() const;
    /// True when scl_slope/scl_inter change the values (slope 0 means "no scaling" in NIfTI).
    bool scaled() const { return sclSlope != 0 && (sclSlope != 1 || sclInter != 0); }
};

/// Reads and validates the 348-byte header (plain or gzip). Fails naming the file.
Result<NiftiHeader> readNiftiHeader(const std::filesystem::path& path);

/// The type the voxels are kept in: the stored type, or float32/float64 when scaled (int8 → int16,
/// uint32 → float64). Fails for types Isolab does not hold (RGB, complex, 64-bit integers).
Result<ScalarType> niftiVolumeType(const NiftiHeader& header);

/// Reads exactly the voxels the header promises into volume (allocated with niftiVolumeType and
/// dims3); a short file fails as truncated. Progress in [0,1]; returning false cancels.
Status readNiftiVoxels(const std::filesystem::path& path, const NiftiHeader& header, Volume& volume,
                       const std::function<bool(double)>& progress = {});

}  // namespace isolab::volume::detail
