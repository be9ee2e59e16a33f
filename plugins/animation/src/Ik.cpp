#include "Ik.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace isolab::animation {
namespace {

/// The most a DLS step turns one joint, radians.
constexpr double kMaxTurn = 0.5;

using geom::Point3;
using geom::Vector3;

bool finite(const Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// World frames along the chain, computed with quaternions from the fixed frame above it.
struct ChainFrames {
    std::vector<Point3> positions;      ///< per chain joint, world position of its origin
    std::vector<Quaternion> rotations;  ///< per chain joint, world rotation
};

class ChainSolver {
public:
    ChainSolver(const Skeleton& skeleton, Pose pose, std::span<const int> chain, const Point3& target, const IkOptions& options)
        : m_skeleton(skeleton), m_pose(std::move(pose)), m_chain(chain.begin(), chain.end()), m_target(target), m_options(options) {
        // The frame of chain[0]'s parent does not change while solving: compute it once.
        const int parent = skeleton.joint(m_chain.front()).parent;
        if (parent >= 0) {
            const auto worldFromJoint = forwardKinematics(skeleton, m_pose);
            const auto worldRotations = jointWorldRotations(skeleton, m_pose);
            m_baseRotation = worldRotations[static_cast<std::size_t>(parent)];
            m_basePosition = worldFromJoint[static_cast<std::size_t>(parent)](Point3::origin());
        }
        m_limits.resize(m_chain.size());
        for (const auto& limit : options.limits)
            for (std::size_t k = 0; k < m_chain.size(); ++k)
                if (m_chain[k] == limit.joint) m_limits[k] = limit;
        for (std::size_t k = 0; k + 1 < m_chain.size(); ++k) applyLimit(k);
    }

    ChainFrames frames() const {
        ChainFrames f;
        f.positions.resize(m_chain.size());
        f.rotations.resize(m_chain.size());
        for (std::size_t k = 0; k < m_chain.size(); ++k) {
            const auto j = static_cast<std::size_t>(m_chain[k]);
            const Joint& joint = m_skeleton.joints()[j];
            const Quaternion local = m_pose.rotations[j].normalized();
            const Quaternion parentRotation = k == 0 ? m_baseRotation : f.rotations[k - 1];
            if (joint.parent < 0) {
                f.positions[k] = Point3::origin() + m_pose.rootTranslation;
            } else {
                const Vector3& offset = m_pose.offsets.empty() ? joint.offset : m_pose.offsets[j];
                const Point3 parentPosition = k == 0 ? m_basePosition : f.positions[k - 1];
                f.positions[k] = parentPosition + parentRotation.rotate(offset);
            }
            f.rotations[k] = (parentRotation * local).normalized();
        }
        return f;
    }
    double error(const ChainFrames& f) const { return geom::distance(f.positions.back(), m_target); }

    /// Turns chain joint @p k by the world rotation @p delta about its own origin.
    void rotateWorld(std::size_t k, const Quaternion& delta, const ChainFrames& f) {
        const Quaternion parentRotation = k == 0 ? m_baseRotation : f.rotations[k - 1];
        auto& q = m_pose.rotations[static_cast<std::size_t>(m_chain[k])];
        // worldFromJoint = P q; turning it by delta in the world: P q' = delta P q.
        q = (parentRotation.conjugate() * delta * parentRotation * q).normalized();
        applyLimit(k);
    }

    Result<IkResult> ccd() {
        IkResult out;
        ChainFrames f = frames();
        out.error = error(f);
        while (out.error > m_options.tolerance && out.iterations < m_options.maxIterations) {
            const double before = out.error;
            for (std::size_t k = m_chain.size() - 1; k-- > 0;) {
                const Vector3 toEffector = f.positions.back() - f.positions[k];
                const Vector3 toTarget = m_target - f.positions[k];
                rotateWorld(k, rotationBetween(toEffector, toTarget), f);
                f = frames();
            }
            ++out.iterations;
            out.error = error(f);
            if (!(before - out.error > 1e-12 * std::max(1.0, before))) break;  // no progress: stretched out, or held by limits
        }
        return finish(std::move(out));
    }

    Result<IkResult> dls() {
        IkResult out;
        ChainFrames f = frames();
        out.error = error(f);
        const double reach = chainReach(m_skeleton, m_pose, m_chain);
        const double maxStep = std::max(m_options.maxStepFraction * reach, m_options.tolerance);
        const double lambda2 = m_options.damping * m_options.damping;
        const std::size_t moving = m_chain.size() - 1;
        int stalled = 0;
        while (out.error > m_options.tolerance && out.iterations < m_options.maxIterations) {
            Vector3 e = m_target - f.positions.back();
            if (geom::length(e) > maxStep) e = geom::normalized(e) * maxStep;
            // Column (k, a) of J is axis_a × (effector − p_k): the effector's velocity for a unit
            // angular velocity about world axis a at joint k. J Jᵀ is 3 × 3, so only a 3 × 3 solve.
            std::vector<Vector3> r(moving);
            geom::Mat3d jjt;
            jjt.a.fill(0);
            for (std::size_t k = 0; k < moving; ++k) {
                r[k] = f.positions.back() - f.positions[k];
                // Σ_a (e_a × r)(e_a × r)ᵀ = |r|² I − r rᵀ
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) jjt(i, j) += (i == j ? geom::lengthSquared(r[k]) : 0.0) - r[k][i] * r[k][j];
            }
            for (int i = 0; i < 3; ++i) jjt(i, i) += std::max(lambda2, 1e-12 * std::max(1.0, reach * reach));
            const geom::Vec3d y = jjt.inverse() * e.vec();
            // Jᵀ y for joint k: the components (e_a × r) · y = e_a · (r × y), i.e. the vector r × y.
            // Kept as rotation vectors and scaled before they become quaternions: near a stretched
            // chain the undamped direction along it makes |Jᵀ y| tens of radians, and a quaternion
            // of such a turn has lost its size modulo 4π, so halving it would not shorten the step.
            std::vector<Vector3> omegas(moving, Vector3{0, 0, 0});
            double largest = 0;
            for (std::size_t k = 0; k < moving; ++k) {
                const Vector3 omega = geom::cross(r[k], Vector3(y));
                if (!finite(omega)) continue;
                largest = std::max(largest, geom::length(omega));
                omegas[k] = omega;
            }
            ++out.iterations;
            const double before = out.error;
            if (largest < 1e-9) {
                // Singular pose: every r_k is parallel to the error (a straight chain pointing away
                // from the target), so the gradient vanishes. Nudge the chain root off the line.
                const Vector3 axis = geom::anyPerpendicular(geom::normalized(r[0]));
                rotateWorld(0, Quaternion::fromAxisAngle(axis, 0.1), f);
                f = frames();
                out.error = error(f);
                continue;
            }
            // Backtracking: near singular (stretched) poses the damped step can overshoot; halve it
            // until the error drops, so the iteration is monotone and settles instead of oscillating.
            const std::vector<Quaternion> saved = m_pose.rotations;
            bool improved = false;
            // No joint turns more than kMaxTurn in one step (Buss's clamping of the joint change).
            const double first = std::min(1.0, kMaxTurn / largest);
            for (int halving = 0; halving < 12 && !improved; ++halving) {
                const double scale = first * std::ldexp(1.0, -halving);
                for (std::size_t k = 0; k < moving; ++k) rotateWorld(k, Quaternion::fromRotationVector(omegas[k] * scale), f);
                const ChainFrames trial = frames();
                const double e2 = error(trial);
                if (e2 < before) {
                    improved = true;
                    f = trial;
                    out.error = e2;
                } else {
                    m_pose.rotations = saved;
                }
            }
            stalled = improved && before - out.error > 1e-12 * std::max(1.0, before) ? 0 : stalled + 1;
            if (stalled >= 3) break;  // no progress: out of reach, or held by limits
        }
        return finish(std::move(out));
    }

private:
    void applyLimit(std::size_t k) {
        if (!m_limits[k]) return;
        auto& q = m_pose.rotations[static_cast<std::size_t>(m_chain[k])];
        q = clampToLimit(q, m_skeleton.joint(m_chain[k]).rotationOrder(), *m_limits[k]);
    }
    Result<IkResult> finish(IkResult out) {
        out.converged = out.error <= m_options.tolerance;
        out.pose = std::move(m_pose);
        return out;
    }

    const Skeleton& m_skeleton;
    Pose m_pose;
    std::vector<int> m_chain;
    Point3 m_target;
    IkOptions m_options;
    std::vector<std::optional<JointLimit>> m_limits;
    Quaternion m_baseRotation;
    Point3 m_basePosition;
};

Status checkInputs(const Skeleton& skeleton, const Pose& start, std::span<const int> chain, const Point3& target, const IkOptions& options) {
    if (auto ok = checkIkChain(skeleton, chain); !ok) return ok;
    if (start.rotations.size() != skeleton.size() || (!start.offsets.empty() && start.offsets.size() != skeleton.size()))
        return Status::failure("IK: the pose does not fit the skeleton (" + std::to_string(start.rotations.size()) + " rotations for " +
                               std::to_string(skeleton.size()) + " joints)");
    if (!finite(start.rootTranslation)) return Status::failure("IK: the pose's root translation is not finite");
    for (const auto& q : start.rotations)
        if (!q.isFinite() || q.normSquared() == 0) return Status::failure("IK: the pose holds a non-finite or zero rotation");
    for (const auto& o : start.offsets)
        if (!finite(o)) return Status::failure("IK: the pose holds a non-finite offset");
    if (!std::isfinite(target.x) || !std::isfinite(target.y) || !std::isfinite(target.z)) return Status::failure("IK: the target is not finite");
    if (!(options.tolerance >= 0) || !std::isfinite(options.tolerance)) return Status::failure("IK: tolerance must be finite and >= 0");
    if (options.maxIterations < 0) return Status::failure("IK: maxIterations must be >= 0");
    if (!(options.damping >= 0) || !std::isfinite(options.damping)) return Status::failure("IK: damping must be finite and >= 0");
    if (!(options.maxStepFraction > 0) || !std::isfinite(options.maxStepFraction)) return Status::failure("IK: maxStepFraction must be positive");
    for (const auto& limit : options.limits)
        for (int a = 0; a < 3; ++a) {
            const double lo = limit.minDegrees[static_cast<std::size_t>(a)], hi = limit.maxDegrees[static_cast<std::size_t>(a)];
            if (!(lo <= hi) || lo < -180 || hi > 180)
                return Status::failure("IK: limit of joint " + std::to_string(limit.joint) + ", axis " + std::to_string(a) +
                                       ": need -180 <= min <= max <= 180 degrees");
        }
    return Ok{};
}

}  // namespace

Status checkIkChain(const Skeleton& skeleton, std::span<const int> chain) {
    if (auto ok = skeleton.checkHierarchy(); !ok) return Status::failure("IK: " + ok.errorText());
    if (chain.size() < 2) return Status::failure("IK: a chain needs at least two joints (a root and an end effector)");
    const auto n = static_cast<int>(skeleton.size());
    for (std::size_t k = 0; k < chain.size(); ++k) {
        if (chain[k] < 0 || chain[k] >= n) return Status::failure("IK: chain joint " + std::to_string(chain[k]) + " is not a joint of the skeleton");
        if (k > 0 && skeleton.joint(chain[k]).parent != chain[k - 1])
            return Status::failure("IK: chain is broken: '" + skeleton.joint(chain[k - 1]).name + "' is not the parent of '" + skeleton.joint(chain[k]).name + "'");
    }
    return Ok{};
}

double chainReach(const Skeleton& skeleton, const Pose& pose, std::span<const int> chain) {
    double reach = 0;
    for (std::size_t k = 1; k < chain.size(); ++k) {
        const auto j = static_cast<std::size_t>(chain[k]);
        reach += geom::length(pose.offsets.empty() ? skeleton.joints()[j].offset : pose.offsets[j]);
    }
    return reach;
}

Quaternion clampToLimit(const Quaternion& rotation, const EulerOrder& order, const JointLimit& limit) {
    auto angles = eulerFromQuaternion(rotation, order);
    bool changed = false;
    for (std::size_t a = 0; a < 3; ++a) {
        const double lo = geom::radiansFromDegrees(limit.minDegrees[a]), hi = geom::radiansFromDegrees(limit.maxDegrees[a]);
        const double clamped = std::clamp(angles[a], lo, hi);
        changed = changed || clamped != angles[a];
        angles[a] = clamped;
    }
    return changed ? quaternionFromEuler(order, angles) : rotation.normalized();
}

bool withinLimit(const Quaternion& rotation, const EulerOrder& order, const JointLimit& limit, double slackDegrees) {
    const auto angles = eulerFromQuaternion(rotation, order);
    for (std::size_t a = 0; a < 3; ++a) {
        const double deg = geom::degreesFromRadians(angles[a]);
        if (deg < limit.minDegrees[a] - slackDegrees || deg > limit.maxDegrees[a] + slackDegrees) return false;
    }
    return true;
}

Result<IkResult> solveIkCcd(const Skeleton& skeleton, const Pose& start, std::span<const int> chain, const Point3& target, const IkOptions& options) {
    if (auto ok = checkInputs(skeleton, start, chain, target, options); !ok) return Result<IkResult>::failure(ok.diagnostics());
    return ChainSolver(skeleton, start, chain, target, options).ccd();
}

Result<IkResult> solveIkDls(const Skeleton& skeleton, const Pose& start, std::span<const int> chain, const Point3& target, const IkOptions& options) {
    if (auto ok = checkInputs(skeleton, start, chain, target, options); !ok) return Result<IkResult>::failure(ok.diagnostics());
    return ChainSolver(skeleton, start, chain, target, options).dls();
}

}  // namespace isolab::animation
