#pragma once
/// @file Truth.h
/// @brief The analytic ground truth of a phantom: per structure and for the whole object (volume,
/// area, centroid, the level that isolates it, the shape's parameters) and the exact sampling
/// geometry. Written as JSON next to the volume (<name>.truth.json).

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "isolab/geom/Math.h"
#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"

namespace isolab::synth {

/// One structure of a phantom: the analytic solid as a whole (parts covered by structures drawn
/// after it are not subtracted; the phantoms keep sibling structures apart, see Phantom.h).
struct StructureTruth {
    std::string name;   ///< "sphere", "left_lung", "vertebra_3", ...
    std::string shape;  ///< shapeKindName(), or "composite" for unions and differences
    double value = 0;   ///< intensity inside, as stored (before noise)
    /// The level whose isosurface is this structure's surface: the mean of its value and the value
    /// around it. NaN when no level separates it (same value as its surroundings).
    double level = std::numeric_limits<double>::quiet_NaN();
    double volumeMm3 = 0;
    double areaMm2 = 0;
    geom::Vec3d centroidLpsMm;
    /// Analytic parameters in LPS mm / radians, in order ("centre_lps_mm", "radius_mm", ...).
    std::vector<std::pair<std::string, std::vector<double>>> parameters;
};

/// The sampling grid, exactly as generated.
struct GeometryTruth {
    volume::Dims dims{0, 0, 0};        ///< stored dims (slices after removing the missing ones)
    volume::Dims fullDims{0, 0, 0};    ///< the grid before slices were removed
    std::array<double, 3> spacingMm{}; ///< row, column, slice spacing along the slice normal (mm)
    double sliceStepMm = 0;            ///< length of the step between slices along the table (mm)
    double tiltDegrees = 0;
    std::vector<int64_t> missingSlices;         ///< removed indices of the full grid
    geom::Vec3d originLpsMm;                    ///< voxel (0,0,0) of the stored volume
    geom::Mat3d direction;                      ///< columns: row, column, slice-step directions
    std::vector<geom::Vec3d> slicePositionsMm;  ///< voxel (0,0,k) of every stored slice
};

struct Truth {
    std::string kind;  ///< "sphere", "ellipsoid", "torus", "shepp-logan", "ct-torso"
    /// The object: the region whose value exceeds suggestedLevel (for a layered phantom the
    /// outer structure minus the enclosed structures below the level).
    double suggestedLevel = 0;
    double volumeMm3 = 0;
    double areaMm2 = 0;
    geom::Vec3d centroidLpsMm;
    std::string objectDescription;     ///< e.g. "body minus lungs"
    double backgroundValue = 0;        ///< value outside every structure
    double edgeHalfWidthMm = 0;        ///< w of the smooth edge (1.5 × the longest voxel edge)
    double noiseSigma = 0;
    uint32_t seed = 1;
    std::string scalarType;            ///< "int16", ...
    std::vector<StructureTruth> structures;
    GeometryTruth geometry;
    std::vector<std::string> notes;    ///< warnings (shape clipped by the grid, ramps overlapping...)
};

/// The truth as pretty-printed JSON (snake_case keys; NaN levels as null).
std::string truthToJson(const Truth& truth);

/// Writes truthToJson atomically; fails with a message naming the file.
Status writeTruth(const Truth& truth, const std::filesystem::path& path);

/// "<folder>/<name>.truth.json" for a volume file (the extension .nii.gz, .nrrd, ... removed) or,
/// for a DICOM folder, a file beside the folder ("<parent>/<folder>.truth.json").
std::filesystem::path truthPathFor(const std::filesystem::path& volumePath);

}  // namespace isolab::synth
