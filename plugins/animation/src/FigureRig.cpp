// A skeleton placed in a scene frame for skinning (FigureRig.h).
#include "FigureRig.h"

#include <cmath>

namespace isolab::animation {

std::vector<geom::Transform> sceneJointTransforms(const Skeleton& skeleton, const Pose& pose, const geom::Transform& frame) {
    std::vector<geom::Transform> out = forwardKinematics(skeleton, pose);
    for (auto& t : out) t = frame * t;
    return out;
}

FigureRig figureRig(const Skeleton& skeleton, const geom::Transform& frame) {
    FigureRig rig;
    const auto world = sceneJointTransforms(skeleton, skeleton.restPose(), frame);
    for (int j = 0; j < static_cast<int>(skeleton.size()); ++j) {
        if (skeleton.joint(j).endSite) continue;
        const geom::Point3 from = world[static_cast<std::size_t>(j)](geom::Point3{0, 0, 0});
        for (int c : skeleton.children(j)) {
            const geom::Point3 to = world[static_cast<std::size_t>(c)](geom::Point3{0, 0, 0});
            if (!(geom::length(to - from) > 1e-6)) continue;
            rig.segments.push_back({from, to});
            rig.joints.push_back(j);
        }
    }
    return rig;
}

geom::Transform sceneFromSkeleton(double mmPerUnit, bool zUp) {
    return (zUp ? geom::Transform::rotateX(M_PI / 2) : geom::Transform{}) * geom::Transform::scale(mmPerUnit);
}

double figureScale(double scale, double heightMm, const Skeleton& skeleton) {
    const double rest = restHeight(skeleton);
    return scale > 0 ? scale : heightMm > 0 && rest > 0 ? heightMm / rest : 1.0;
}

}  // namespace isolab::animation
