#pragma once
/// @file VtkVolumeAdaptor.h
/// @brief A Volume as vtkImageData for VTK's volume mappers, with the matrix that puts it on its
/// patient geometry. VTK 9.1's vtkImageData has no direction matrix that volume mappers honour, so
/// the image lies on its grid axes (origin 0, spacing spacingMm) and patientFromImage, the prop's
/// user matrix (vtkVolume::SetUserMatrix), maps it to LPS mm: columns d0, d1, d2 (the unit row,
/// column and slice-step directions, d2 sheared for a gantry tilt) and the origin. That is exact for
/// every affine grid. A gapped series (per-slice positions) is resampled explicitly onto a regular
/// grid first (volume::resampleOntoRegularGrid), and gridDescription says so.

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkSmartPointer.h>

#include <memory>
#include <string>

#include "isolab/geom/Result.h"
#include "isolab/volume/Volume.h"

namespace isolab::app {

struct VtkVolumeImage {
    vtkSmartPointer<vtkImageData> image;              ///< one scalar component, the voxels as stored
    vtkSmartPointer<vtkMatrix4x4> patientFromImage;   ///< image coordinates (mm along the grid) to LPS mm
    /// The voxels the image points to (no copy): the volume given, or its regular resampling. Keep
    /// this alive as long as the image.
    std::shared_ptr<const volume::Volume> voxels;
    bool resampled = false;
    std::string gridDescription;  ///< regularGridPlan's line for the geometry report
};

/// Fails on an empty volume, or when the resampling of a gapped series fails (the message says why).
Result<VtkVolumeImage> vtkImageFromVolume(std::shared_ptr<const volume::Volume> volume);

}  // namespace isolab::app
