#pragma once
/// @file Skeleton.h
/// @brief The human figure's joint hierarchy, its poses, forward kinematics and retargeting by
/// joint names (course notes: human figure animation). Qt- and VTK-free.
///
/// Frames and units. Lengths are in the units of the source (a BVH file does not state its unit);
/// the app scales on import. A joint's
/// local frame is placed in its parent's frame by parentFromJoint = T(offset) · R(rotation): the
/// offset is fixed by the skeleton, the rotation comes from the pose. The root's parent is the
/// world: worldFromRoot = T(pose.rootTranslation) · R(rotation) (the root translation replaces the
/// root's offset, as in BVH, where the root's position channels give its world position). "World"
/// is the BVH file's frame: Y up by convention.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "Quaternion.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Transform.h"
#include "isolab/geom/Vector3.h"

namespace isolab::animation {

/// One value of a BVH motion line: a translation (length units) or a rotation (degrees in files,
/// radians in code) about a parent-frame axis.
enum class Channel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

/// "Xposition" ... "Zrotation".
std::string_view channelName(Channel c);
/// The channel of a BVH name (case-sensitive, as BVH writes them); nullopt for anything else.
std::optional<Channel> channelFromName(std::string_view name);
constexpr bool isRotation(Channel c) { return c >= Channel::Xrotation; }
/// 0, 1, 2 for X, Y, Z.
constexpr int channelAxis(Channel c) { return static_cast<int>(c) % 3; }

/// Axes (0 = X, 1 = Y, 2 = Z) of an Euler rotation R = R_a0(θ0) · R_a1(θ1) · R_a2(θ2): the
/// first axis listed is outermost (BVH's convention: "Zrotation Xrotation Yrotation" means
/// R = Rz · Rx · Ry). The three axes must be distinct.
using EulerOrder = std::array<int, 3>;

/// The quaternion of Euler angles @p radians (θ0, θ1, θ2) about the axes of @p order.
Quaternion quaternionFromEuler(const EulerOrder& order, const std::array<double, 3>& radians);
/// Euler angles (radians) of a unit quaternion in @p order: θ1 in [−π/2, π/2], θ0 and θ2 in
/// (−π, π]; at gimbal lock (|θ1| = π/2) θ2 is 0. quaternionFromEuler of the result gives q back.
std::array<double, 3> eulerFromQuaternion(const Quaternion& q, const EulerOrder& order);

struct Joint {
    std::string name;
    /// Index of the parent joint; −1 for the root.
    int parent = -1;
    /// Translation of this joint's origin in its parent's frame (parentFromJoint's translation),
    /// length units. Ignored for the root (Pose::rootTranslation places it).
    geom::Vector3 offset;
    /// The BVH channels in the order the motion lines list them; empty for end sites.
    std::vector<Channel> channels;
    /// A BVH "End Site": a leaf without channels that marks where the last bone ends (head top,
    /// finger tip); named "<parent>_End" by the reader.
    bool endSite = false;

    /// The axes of the rotation channels in listed order; Z, X, Y (the usual BVH order) when the
    /// joint has fewer than three.
    EulerOrder rotationOrder() const;
    bool hasPositionChannels() const;
};

/// A pose of a skeleton: what one BVH motion line holds.
struct Pose {
    /// World position of the root joint's origin (length units).
    geom::Vector3 rootTranslation;
    /// Per joint (index as in Skeleton::joints), the rotation of the joint's frame relative to its
    /// parent's (the R of parentFromJoint), unit.
    std::vector<Quaternion> rotations;
    /// Empty: every joint sits at its skeleton offset. Otherwise one per joint, replacing the
    /// skeleton offsets of non-root joints (BVH files that animate position channels of joints
    /// other than the root).
    std::vector<geom::Vector3> offsets;
};

class Skeleton {
public:
    /// Appends a joint and returns its index. Nothing is checked here: call checkHierarchy() before
    /// using a skeleton built from input.
    int addJoint(Joint joint);
    const std::vector<Joint>& joints() const { return m_joints; }
    const Joint& joint(int i) const { return m_joints.at(static_cast<std::size_t>(i)); }
    std::size_t size() const { return m_joints.size(); }
    bool empty() const { return m_joints.empty(); }

    /// Index of the joint named @p name (first match), or nullopt.
    std::optional<int> find(std::string_view name) const;
    /// Indices of the children of joint @p i, in index order.
    std::vector<int> children(int i) const;
    /// Index of the root (the joint whose parent is −1), or −1 when there is none.
    int root() const;
    /// The joints from @p ancestor down to @p descendant (both included), or empty when @p ancestor
    /// is not an ancestor of (or equal to) @p descendant. The skeleton must be valid.
    std::vector<int> chain(int ancestor, int descendant) const;

    /// Every joint at its offset, unrotated; the root at its offset.
    Pose restPose() const;

    /// Success when the skeleton is non-empty and has exactly one root, every parent index names
    /// another joint, following parents never loops, and the offsets are finite. The message names
    /// the joint at fault ("joint 'Knee' (3): its parent chain loops").
    Status checkHierarchy() const;

    /// The joints so that each comes after its parent (a valid skeleton: contract).
    std::vector<int> topologicalOrder() const;

private:
    std::vector<Joint> m_joints;
};

/// worldFromJoint for every joint (index as in the skeleton). The skeleton must pass
/// checkHierarchy() and the pose hold one rotation per joint (contract, checked). Rotations are
/// normalised on the way (a non-finite one counts as the identity).
std::vector<geom::Transform> forwardKinematics(const Skeleton& skeleton, const Pose& pose);
/// The world position of every joint's origin (the translation of worldFromJoint).
std::vector<geom::Point3> jointWorldPositions(const Skeleton& skeleton, const Pose& pose);
/// The world rotation of every joint (the rotation of worldFromJoint), as unit quaternions.
std::vector<Quaternion> jointWorldRotations(const Skeleton& skeleton, const Pose& pose);

/// Height of the rest pose: max − min of the joints' world Y (length units).
double restHeight(const Skeleton& skeleton);
/// Hip (leg) height of the rest pose: the root's world Y minus the lowest joint's world Y.
double restHipHeight(const Skeleton& skeleton);

struct RetargetResult {
    /// One pose of the target skeleton per source pose.
    std::vector<Pose> frames;
    /// Target joints that took their rotations from a source joint of the same name.
    std::vector<std::string> matched;
    /// Target joints with no source joint of that name: they keep the rest (identity) rotation.
    std::vector<std::string> unmatched;
    /// Factor applied to the source root translation: target / source hip height, else target /
    /// source height, else 1 (when a skeleton is flat or the ratio is not finite).
    double rootScale = 1;
    /// Matched joints whose rest bones point another way than the source's (corrected).
    int corrected = 0;
};

/// Retargets @p frames of @p source onto @p target by joint names, the root translation scaled by
/// RetargetResult::rootScale. Each matched joint's bones point where the source's do: its world
/// rotation is the source joint's times the rotation that turns its rest bone directions (its
/// children of the same names, or its end site) onto the source's; where the rest poses agree
/// that is the source's local rotation, copied. Unmatched joints keep their rest rotation (so
/// their children follow their parents). End sites are not matched (they have no rotation).
/// Fails when either skeleton is invalid or a source pose has the wrong number of rotations.
Result<RetargetResult> retarget(const Skeleton& source, std::span<const Pose> frames, const Skeleton& target);

}  // namespace isolab::animation
