#pragma once
/// @file Ik.h
/// @brief Inverse kinematics on a chain of a skeleton (course notes: human figure animation):
/// cyclic coordinate descent (Wang and Chen, "A combined optimization method for solving the
/// inverse kinematics problem of mechanical manipulators", 1991) and damped least squares
/// (Wampler 1986; Nakamura and Hanafusa 1986; Buss, "Introduction to inverse kinematics with
/// Jacobian transpose, pseudoinverse and damped least squares methods", 2004).
///
/// A chain is a list of joint indices from a chain root down to an end effector, each joint the
/// parent of the next (e.g. shoulder, elbow, wrist, hand end site). The solvers change the local
/// rotations of every chain joint but the last; the end effector is the world position of the
/// last joint's origin. Nothing above the chain moves. Lengths are the skeleton's units; the
/// target is in the world frame of Skeleton.h.
///
/// Joint limits are per-axis Euler angle ranges in the joint's own rotation order
/// (Joint::rotationOrder(), e.g. Z, X, Y for "Zrotation Xrotation Yrotation"): the local rotation
/// is decomposed by eulerFromQuaternion, each angle clamped to its range, and recomposed. The
/// middle angle of that decomposition lies in [−90°, 90°], so a middle range wider than that
/// acts as [−90°, 90°]. Limits are applied to the starting pose and after every update, so the
/// result always satisfies them.

#include <array>
#include <span>
#include <vector>

#include "Skeleton.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"

namespace isolab::animation {

/// Range of a joint's local rotation: angles (degrees) about the axes of its rotation order, the
/// k-th entry for the k-th axis of Joint::rotationOrder(). min <= max, each in [−180, 180].
struct JointLimit {
    int joint = -1;
    std::array<double, 3> minDegrees{-180, -90, -180};
    std::array<double, 3> maxDegrees{180, 90, 180};
};

struct IkOptions {
    /// Stop when the end effector is this close to the target (length units).
    double tolerance = 1e-3;
    /// Most iterations: CCD sweeps over the chain, or DLS steps.
    int maxIterations = 200;
    /// DLS damping λ (length units): larger is steadier near singular (stretched) poses, slower.
    double damping = 0.1;
    /// DLS: the error vector is clamped to this fraction of the chain's reach per step (Buss's
    /// clamped error), so far targets do not give huge rotations.
    double maxStepFraction = 0.2;
    /// Limits of chain joints; joints without an entry are free. Entries for joints outside the
    /// chain are ignored.
    std::vector<JointLimit> limits;
};

struct IkResult {
    /// The start pose with the chain joints' rotations solved.
    Pose pose;
    /// Whether the end effector came within tolerance of the target.
    bool converged = false;
    /// Iterations used (CCD sweeps or DLS steps).
    int iterations = 0;
    /// Final distance from end effector to target (length units). For a target out of reach the
    /// chain ends stretched toward it, so error = distance(chain root, target) − reach.
    double error = 0;
};

/// Success when @p chain has at least two joints of @p skeleton (valid) and each is the parent of
/// the next; the message says which link is broken.
Status checkIkChain(const Skeleton& skeleton, std::span<const int> chain);

/// Sum of the bone lengths along @p chain in @p pose (length units): the farthest the end effector
/// can get from the chain root.
double chainReach(const Skeleton& skeleton, const Pose& pose, std::span<const int> chain);

/// Cyclic coordinate descent: each sweep turns every chain joint, from the effector's parent up to
/// the chain root, so that the effector points at the target as seen from that joint, then
/// clamps it to its limits. It converges linearly, and slowly for targets near full reach (the
/// chain almost straight): a few thousand sweeps there, against tens elsewhere. Fails on an invalid chain, a pose that does not fit the skeleton or
/// holds non-finite values, a non-finite target, or invalid limits.
Result<IkResult> solveIkCcd(const Skeleton& skeleton, const Pose& start, std::span<const int> chain, const geom::Point3& target,
                            const IkOptions& options = {});

/// Damped least squares: each step solves (J Jᵀ + λ² I) y = e, Δθ = Jᵀ y, with J the 3 × 3m Jacobian
/// of the effector position with respect to three world-axis rotations at each of the m moving
/// joints and e the (clamped) error, applies Δθ as small rotations about each joint and clamps to
/// the limits. At a singular pose where the step vanishes (a straight chain pointing away from the
/// target) it turns the chain root by 0.1 rad about an axis perpendicular to the chain and goes on.
/// Same failures as solveIkCcd.
Result<IkResult> solveIkDls(const Skeleton& skeleton, const Pose& start, std::span<const int> chain, const geom::Point3& target,
                            const IkOptions& options = {});

/// @p rotation clamped to @p limit in @p order (see the file comment).
Quaternion clampToLimit(const Quaternion& rotation, const EulerOrder& order, const JointLimit& limit);

/// Whether @p rotation lies within @p limit in @p order, to @p slackDegrees.
bool withinLimit(const Quaternion& rotation, const EulerOrder& order, const JointLimit& limit, double slackDegrees = 1e-6);

}  // namespace isolab::animation
