#pragma once
/// @file DicomSeriesPlan.h
/// @brief Internal: which frames of a series' files make the volume, in which order: the checks
/// that the files agree (size, bits, orientation, spacing, colour, placement), the order along the
/// slice normal (never file name or InstanceNumber), and the phases of a 4-D series.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "isolab/geom/Math.h"
#include "isolab/geom/Result.h"
#include "io/dicom/DicomObject.h"

namespace isolab::volume::dicom {

/// One frame of a series: which file, which frame in it, and where it lies.
struct Frame {
    std::size_t object = 0;  ///< index into the series' objects
    int64_t index = 0;       ///< frame number in its file
    FrameGeometry geometry;
};

/// A frame of a file that belongs to no slice of the volume (another phase of a 4-D series).
constexpr std::size_t kNoSlice = static_cast<std::size_t>(-1);

/// A series ready to read: its objects, its frames in slice order and what they make.
struct SeriesPlan {
    std::vector<const DicomObject*> objects;
    std::vector<Frame> frames;  ///< sorted along the normal (placed), else in file/frame order; one phase of a 4-D series
    bool placed = true;
    Vec3d normal;
    std::vector<std::string> warnings;
    int64_t phases = 1;     ///< 4-D series: how many phases share the slice positions
    int64_t phase = 0;      ///< the one in `frames`
};

/// Checks that the objects of one series make one volume (or one stack of 2-D images) and orders
/// its frames; for a 4-D series, the frames of phase `volumeIndex` (a negative index refuses a
/// 4-D series, naming its phase count). The failure names the offending file.
Result<SeriesPlan> planSeries(std::vector<const DicomObject*> objects, int volumeIndex = 0);

inline std::string fileName(const DicomObject& o) { return o.path.filename().string(); }

}  // namespace isolab::volume::dicom
