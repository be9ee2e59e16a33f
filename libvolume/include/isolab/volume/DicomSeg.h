#pragma once
/// @file DicomSeg.h
/// @brief A label map written as a DICOM Segmentation (binary SEG, DCMTK's dcmseg): one segment per
/// label, one frame per segment and slice that holds it, each frame placed by its exact
/// ImagePositionPatient (so tilted and gapped series keep their geometry, which NIfTI cannot), the
/// image's patient, study and frame of reference (or anonymised ones). Written atomically.

#include <filesystem>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/volume/Segmentation.h"

namespace isolab::volume {

struct DicomSegSegment {
    Label label = 1;
    std::string name;  ///< SegmentLabel (default "Segment N")
    std::array<double, 3> colour{1, 0, 0};  ///< display sRGB: RecommendedDisplayCIELabValue
};

struct DicomSegOptions {
    std::vector<DicomSegSegment> segments;  ///< names and colours by label (labels not listed get defaults)
    std::string seriesDescription = "Segmentation";
    int seriesNumber = 300;
    /// Anonymised export: patient name, ID and birth date replaced ("Anonymous", a new ID), new
    /// study and series UIDs, no study or series description of the source; the geometry and the
    /// frame of reference kept (the segmentation still lies on the same patient coordinates).
    bool anonymise = false;
};

/// Writes the segments of @p labels (the label map of @p image, checkLabelMap) as a DICOM SEG file.
/// Fails with the reason (no segment, the image's slices not rectangular in-plane, DCMTK's error).
Status writeDicomSeg(const Volume& labels, const Volume& image, const std::filesystem::path& file, const DicomSegOptions& options = {});

}  // namespace isolab::volume
