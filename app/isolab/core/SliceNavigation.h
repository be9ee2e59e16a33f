#pragma once
/// @file SliceNavigation.h
/// @brief Slice positions along a patient axis: one step is one voxel step of the volume along that
/// axis (the voxel direction most parallel to the axis normal, projected on it).

#include <string>

#include "isolab/geom/Math.h"
#include "isolab/volume/SliceImage.h"
#include "isolab/volume/Volume.h"

namespace isolab::app {

using geom::Vec3d;

struct SliceRange {
    double minMm = 0, maxMm = 0;  ///< voxel-centre extent along the axis normal, LPS mm
    double stepMm = 1;            ///< one voxel step along the normal
    int count = 1;                ///< number of steps + 1

    /// Position of slice index (0-based, clamped to [0, count)).
    double positionMm(int index) const;
    /// Nearest slice index of a position (clamped).
    int indexOf(double positionMm) const;
    int centreIndex() const { return count / 2; }
};

SliceRange sliceRange(const volume::Volume& volume, volume::SliceAxis axis);

/// Name of the LPS coordinate along an axis: "z" (axial), "y" (coronal), "x" (sagittal).
const char* sliceAxisCoordinate(volume::SliceAxis axis);

/// The corner text of a slice view: "axial 57/120  z = 12.5 mm" (1-based index).
std::string sliceCaption(volume::SliceAxis axis, const SliceRange& range, int index);

/// An oblique plane: a patient plane rotated about its screen axes.
struct ObliquePlane {
    Vec3d rightMm, downMm, normalMm;  ///< unit LPS directions of +x, +y pixels and the plane normal
};

/// The base axis's plane (sliceAxisScreen, sliceAxisNormal) turned by aboutVerticalDegrees about
/// the screen's vertical axis (the right direction tips towards the normal), then by
/// aboutHorizontalDegrees about the new horizontal axis (the down direction tips towards the
/// normal). Both 0: the patient plane itself. The result is orthonormal.
ObliquePlane obliquePlane(volume::SliceAxis base, double aboutVerticalDegrees, double aboutHorizontalDegrees);

/// The corner text of the oblique view: "oblique 30.0° / −15.0°  centre L 1.0 P 2.0 S 3.0 mm".
std::string obliqueCaption(double aboutVerticalDegrees, double aboutHorizontalDegrees, const Vec3d& centreMm);

}  // namespace isolab::app
