#pragma once
/// @file FigureRig.h
/// @brief A skeleton placed in a scene frame for skinning: its world transforms in that frame, and
/// its bones as segments (each joint to each child, in the rest pose) with the joint each moves
/// with. The frame is sceneFromSkeleton: the figure's up turn and its scale (mm per file unit),
/// as `mocap` places figures. Qt- and VTK-free.

#include <vector>

#include "Skeleton.h"
#include "Skinning.h"

namespace isolab::animation {

/// worldFromJoint of every joint for @p pose, in the frame @p sceneFromSkeleton.
std::vector<geom::Transform> sceneJointTransforms(const Skeleton& skeleton, const Pose& pose, const geom::Transform& sceneFromSkeleton);

struct FigureRig {
    std::vector<BoneSegment> segments;  ///< in the scene frame, rest pose
    std::vector<int> joints;            ///< the joint each segment moves with (its start)
};

/// Every segment from a joint (not an end site) to each of its children longer than 1e-6.
FigureRig figureRig(const Skeleton& skeleton, const geom::Transform& sceneFromSkeleton);

/// sceneFromSkeleton for `mocap`'s options: the turn of +y onto +z when @p zUp, after the scale.
geom::Transform sceneFromSkeleton(double mmPerUnit, bool zUp);

/// mm per file unit from --scale and --height as `mocap` reads them: scale when positive, else
/// height over the rest height, else 1.
double figureScale(double scale, double heightMm, const Skeleton& skeleton);

}  // namespace isolab::animation
