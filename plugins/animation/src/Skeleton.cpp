#include "Skeleton.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <Eigen/Dense>

namespace isolab::animation {
namespace {

constexpr std::string_view kChannelNames[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};

geom::Vector3 unitAxis(int axis) {
    geom::Vector3 v;
    v[axis] = 1;
    return v;
}

std::string jointLabel(const Joint& j, std::size_t i) { return "joint '" + j.name + "' (" + std::to_string(i) + ")"; }

}  // namespace

std::string_view channelName(Channel c) { return kChannelNames[static_cast<std::size_t>(c)]; }

std::optional<Channel> channelFromName(std::string_view name) {
    for (std::size_t i = 0; i < 6; ++i)
        if (kChannelNames[i] == name) return static_cast<Channel>(i);
    return std::nullopt;
}

Quaternion quaternionFromEuler(const EulerOrder& order, const std::array<double, 3>& radians) {
    Quaternion q;
    for (int k = 0; k < 3; ++k) q = q * Quaternion::fromAxisAngle(unitAxis(order[static_cast<std::size_t>(k)]), radians[static_cast<std::size_t>(k)]);
    return q.normalized();
}

std::array<double, 3> eulerFromQuaternion(const Quaternion& q, const EulerOrder& order) {
    // R = R_i(a) R_j(b) R_k(c) with (i, j, k) a permutation of the axes; s = +1 for a cyclic one
    // (XYZ, YZX, ZXY), −1 otherwise. Then R_ik = s sin b, R_jk = −s sin a cos b, R_kk = cos a cos b,
    // R_ij = −s cos b sin c, R_ii = cos b cos c (expand the product; XYZ is the textbook case).
    const int i = order[0], j = order[1], k = order[2];
    const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    const geom::Mat3d r = q.normalized().toRotationMatrix();
    const double sinB = std::clamp(s * r(i, k), -1.0, 1.0);
    const double b = std::asin(sinB);
    double a = 0, c = 0;
    if (std::abs(sinB) < 1 - 1e-12) {
        a = std::atan2(-s * r(j, k), r(k, k));
        c = std::atan2(-s * r(i, j), r(i, i));
    } else {
        // Gimbal lock: only a ± c is determined; put it all in a. With c = 0, R = R_i(a) R_j(b), whose
        // column j is R_i(a) e_j: R_jj = cos a, R_kj = s sin a.
        a = std::atan2(s * r(k, j), r(j, j));
    }
    return {a, b, c};
}

EulerOrder Joint::rotationOrder() const {
    EulerOrder order{};
    std::size_t n = 0;
    for (Channel c : channels)
        if (isRotation(c) && n < 3) order[n++] = channelAxis(c);
    if (n < 3) return {2, 0, 1};
    return order;
}

bool Joint::hasPositionChannels() const {
    return std::any_of(channels.begin(), channels.end(), [](Channel c) { return !isRotation(c); });
}

int Skeleton::addJoint(Joint joint) {
    m_joints.push_back(std::move(joint));
    return static_cast<int>(m_joints.size() - 1);
}

std::optional<int> Skeleton::find(std::string_view name) const {
    for (std::size_t i = 0; i < m_joints.size(); ++i)
        if (m_joints[i].name == name) return static_cast<int>(i);
    return std::nullopt;
}

std::vector<int> Skeleton::children(int i) const {
    std::vector<int> out;
    for (std::size_t c = 0; c < m_joints.size(); ++c)
        if (m_joints[c].parent == i) out.push_back(static_cast<int>(c));
    return out;
}

int Skeleton::root() const {
    for (std::size_t i = 0; i < m_joints.size(); ++i)
        if (m_joints[i].parent < 0) return static_cast<int>(i);
    return -1;
}

std::vector<int> Skeleton::chain(int ancestor, int descendant) const {
    const int n = static_cast<int>(m_joints.size());
    if (ancestor < 0 || ancestor >= n || descendant < 0 || descendant >= n) return {};
    std::vector<int> path;
    for (int j = descendant; j >= 0 && static_cast<int>(path.size()) <= n; j = m_joints[static_cast<std::size_t>(j)].parent) {
        path.push_back(j);
        if (j == ancestor) {
            std::reverse(path.begin(), path.end());
            return path;
        }
    }
    return {};
}

Pose Skeleton::restPose() const {
    Pose pose;
    pose.rotations.assign(m_joints.size(), Quaternion{});
    const int r = root();
    if (r >= 0) pose.rootTranslation = m_joints[static_cast<std::size_t>(r)].offset;
    return pose;
}

Status Skeleton::checkHierarchy() const {
    const std::size_t n = m_joints.size();
    if (n == 0) return Status::failure("skeleton has no joints");
    int roots = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Joint& j = m_joints[i];
        if (j.parent < 0) {
            if (j.parent != -1) return Status::failure(jointLabel(j, i) + ": parent index " + std::to_string(j.parent) + " is not -1 or a joint");
            ++roots;
        } else if (static_cast<std::size_t>(j.parent) >= n) {
            return Status::failure(jointLabel(j, i) + ": parent index " + std::to_string(j.parent) + " is out of range (" + std::to_string(n) + " joints)");
        } else if (static_cast<std::size_t>(j.parent) == i) {
            return Status::failure(jointLabel(j, i) + " is its own parent (the hierarchy is cyclic)");
        }
        if (!std::isfinite(j.offset.x) || !std::isfinite(j.offset.y) || !std::isfinite(j.offset.z))
            return Status::failure(jointLabel(j, i) + ": offset is not finite");
    }
    if (roots != 1) return Status::failure("skeleton has " + std::to_string(roots) + " roots, expected exactly one");
    // Depth by memoised walks up the parent chain: state 0 = unvisited, 1 = on the current walk, 2 = done.
    std::vector<std::uint8_t> state(n, 0);
    std::vector<std::size_t> walk;
    for (std::size_t start = 0; start < n; ++start) {
        walk.clear();
        std::size_t j = start;
        while (state[j] == 0) {
            state[j] = 1;
            walk.push_back(j);
            if (m_joints[j].parent < 0) break;
            j = static_cast<std::size_t>(m_joints[j].parent);
        }
        if (state[j] == 1 && m_joints[j].parent >= 0)
            return Status::failure(jointLabel(m_joints[j], j) + ": its parent chain loops (the hierarchy is cyclic)");
        for (std::size_t w : walk) state[w] = 2;
    }
    return Ok{};
}

std::vector<int> Skeleton::topologicalOrder() const {
    const std::size_t n = m_joints.size();
    std::vector<std::vector<int>> kids(n);
    int r = -1;
    for (std::size_t i = 0; i < n; ++i) {
        const int p = m_joints[i].parent;
        if (p < 0) {
            r = static_cast<int>(i);
        } else {
            ISOLAB_CHECK(static_cast<std::size_t>(p) < n);
            kids[static_cast<std::size_t>(p)].push_back(static_cast<int>(i));
        }
    }
    std::vector<int> order;
    if (r < 0) return order;
    order.reserve(n);
    order.push_back(r);
    for (std::size_t k = 0; k < order.size(); ++k)  // breadth first
        for (int c : kids[static_cast<std::size_t>(order[k])]) order.push_back(c);
    ISOLAB_CHECK(order.size() == n);  // a valid skeleton reaches every joint from its root
    return order;
}

std::vector<geom::Transform> forwardKinematics(const Skeleton& skeleton, const Pose& pose) {
    const auto& joints = skeleton.joints();
    ISOLAB_CHECK(pose.rotations.size() == joints.size());
    ISOLAB_CHECK(pose.offsets.empty() || pose.offsets.size() == joints.size());
    std::vector<geom::Transform> worldFromJoint(joints.size());
    for (int i : skeleton.topologicalOrder()) {
        const auto k = static_cast<std::size_t>(i);
        const Joint& j = joints[k];
        const geom::Transform rotation = pose.rotations[k].normalized().toTransform();
        if (j.parent < 0) {
            worldFromJoint[k] = geom::Transform::translate(pose.rootTranslation) * rotation;
        } else {
            const geom::Vector3& offset = pose.offsets.empty() ? j.offset : pose.offsets[k];
            const geom::Transform parentFromJoint = geom::Transform::translate(offset) * rotation;
            worldFromJoint[k] = worldFromJoint[static_cast<std::size_t>(j.parent)] * parentFromJoint;
        }
    }
    return worldFromJoint;
}

std::vector<geom::Point3> jointWorldPositions(const Skeleton& skeleton, const Pose& pose) {
    std::vector<geom::Point3> out;
    out.reserve(skeleton.size());
    for (const auto& t : forwardKinematics(skeleton, pose)) out.push_back(t(geom::Point3::origin()));
    return out;
}

std::vector<Quaternion> jointWorldRotations(const Skeleton& skeleton, const Pose& pose) {
    std::vector<Quaternion> world(skeleton.size());
    for (int i : skeleton.topologicalOrder()) {
        const auto k = static_cast<std::size_t>(i);
        const Quaternion local = pose.rotations.at(k).normalized();
        const int p = skeleton.joints()[k].parent;
        world[k] = p < 0 ? local : (world[static_cast<std::size_t>(p)] * local).normalized();
    }
    return world;
}

double restHeight(const Skeleton& skeleton) {
    if (skeleton.empty()) return 0;
    const auto points = jointWorldPositions(skeleton, skeleton.restPose());
    const auto [lo, hi] = std::minmax_element(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.y < b.y; });
    return hi->y - lo->y;
}

double restHipHeight(const Skeleton& skeleton) {
    if (skeleton.empty()) return 0;
    const auto points = jointWorldPositions(skeleton, skeleton.restPose());
    const auto lo = std::min_element(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.y < b.y; });
    return points[static_cast<std::size_t>(skeleton.root())].y - lo->y;
}

namespace {

/// The rotation that best turns each pair's first direction onto its second (unit vectors): the
/// shortest arc for one pair, Kabsch's least-squares rotation for more, the identity for none (or
/// when the directions do not fix a rotation, all of them on one line).
Quaternion restAlignment(const std::vector<std::pair<geom::Vector3, geom::Vector3>>& pairs) {
    if (pairs.empty()) return {};
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (const auto& [from, to] : pairs) h += Eigen::Vector3d(from.x, from.y, from.z) * Eigen::Vector3d(to.x, to.y, to.z).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const bool oneLine = svd.singularValues()(1) < 1e-9 * std::max(1.0, svd.singularValues()(0));
    if (pairs.size() == 1 || oneLine) {
        // Shortest arc from the mean first direction to the mean second one.
        geom::Vector3 a{0, 0, 0}, b{0, 0, 0};
        for (const auto& [from, to] : pairs) a = a + from, b = b + to;
        if (geom::length(a) < 1e-12 || geom::length(b) < 1e-12) return {};
        a = geom::normalized(a), b = geom::normalized(b);
        const geom::Vector3 axis = geom::cross(a, b);
        const double c = std::clamp(geom::dot(a, b), -1.0, 1.0);
        if (geom::length(axis) < 1e-12) return c > 0 ? Quaternion{} : Quaternion::fromAxisAngle(geom::anyPerpendicular(a), M_PI);
        return Quaternion::fromAxisAngle(axis, std::acos(c));
    }
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
    const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
    geom::Mat3d m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
    return Quaternion::fromRotationMatrix(m).normalized();
}

}  // namespace

Result<RetargetResult> retarget(const Skeleton& source, std::span<const Pose> frames, const Skeleton& target) {
    if (auto ok = source.checkHierarchy(); !ok) return Result<RetargetResult>::failure("source skeleton: " + ok.errorText());
    if (auto ok = target.checkHierarchy(); !ok) return Result<RetargetResult>::failure("target skeleton: " + ok.errorText());

    RetargetResult out;
    std::unordered_map<std::string_view, std::size_t> sourceByName;
    for (std::size_t i = 0; i < source.size(); ++i)
        if (!source.joints()[i].endSite) sourceByName.emplace(source.joints()[i].name, i);
    // mapping[t] = source joint for target joint t, or −1.
    std::vector<long> mapping(target.size(), -1);
    for (std::size_t t = 0; t < target.size(); ++t) {
        const Joint& j = target.joints()[t];
        if (j.endSite) continue;
        const auto it = sourceByName.find(j.name);
        if (it != sourceByName.end()) {
            mapping[t] = static_cast<long>(it->second);
            out.matched.push_back(j.name);
        } else {
            out.unmatched.push_back(j.name);
        }
    }

    const auto ratio = [](double a, double b) { return b > 0 && std::isfinite(a / b) && a / b > 0 ? a / b : 0.0; };
    out.rootScale = ratio(restHipHeight(target), restHipHeight(source));
    if (out.rootScale == 0) out.rootScale = ratio(restHeight(target), restHeight(source));
    if (out.rootScale == 0) out.rootScale = 1;

    // Rest-pose correction. In a BVH rest pose every joint's world rotation is the identity and a
    // bone points along its child's offset, so two skeletons' rest poses differ (a T-pose against
    // an A-pose) by how their bones point. For each matched joint, C turns the target's rest bone
    // directions onto the source's (the children matched by name: one pair by the shortest arc,
    // several by the best fit, Kabsch's), and the target joint's world rotation is the source's
    // times C, so that its bones point where the source's do. Same rest directions: C = 1, and the
    // local rotations are copied exactly.
    std::vector<Quaternion> correction(target.size());
    for (std::size_t t = 0; t < target.size(); ++t) {
        if (mapping[t] < 0) continue;
        const int s = static_cast<int>(mapping[t]);
        std::vector<std::pair<geom::Vector3, geom::Vector3>> pairs;  // (target, source) rest bone directions
        for (int tc : target.children(static_cast<int>(t)))
            for (int sc : source.children(s)) {
                const Joint& a = target.joints()[static_cast<std::size_t>(tc)];
                const Joint& b = source.joints()[static_cast<std::size_t>(sc)];
                const bool same = a.name == b.name || (a.endSite && b.endSite);
                if (same && geom::length(a.offset) > 0 && geom::length(b.offset) > 0)
                    pairs.push_back({geom::normalized(a.offset), geom::normalized(b.offset)});
            }
        correction[t] = restAlignment(pairs);
        out.corrected += correction[t].w < 1 - 1e-12 ? 1 : 0;
    }

    const Pose rest = target.restPose();
    out.frames.reserve(frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const Pose& in = frames[f];
        if (in.rotations.size() != source.size())
            return Result<RetargetResult>::failure("source frame " + std::to_string(f) + " has " + std::to_string(in.rotations.size()) +
                                                   " rotations for " + std::to_string(source.size()) + " joints");
        Pose pose = rest;
        pose.rootTranslation = in.rootTranslation * out.rootScale;
        if (out.corrected == 0) {  // the rest poses agree: the local rotations, exactly
            for (std::size_t t = 0; t < target.size(); ++t)
                if (mapping[t] >= 0) pose.rotations[t] = in.rotations[static_cast<std::size_t>(mapping[t])];
            out.frames.push_back(std::move(pose));
            continue;
        }
        const std::vector<Quaternion> sourceWorld = jointWorldRotations(source, in);
        std::vector<Quaternion> world(target.size());  // the target's, parents before children
        for (std::size_t t = 0; t < target.size(); ++t) {
            const int parent = target.joints()[t].parent;
            const Quaternion parentWorld = parent < 0 ? Quaternion{} : world[static_cast<std::size_t>(parent)];
            if (mapping[t] >= 0) {
                const Quaternion wanted = sourceWorld[static_cast<std::size_t>(mapping[t])] * correction[t];
                pose.rotations[t] = (parentWorld.conjugate() * wanted).normalized();
            }
            world[t] = (parentWorld * pose.rotations[t]).normalized();
        }
        out.frames.push_back(std::move(pose));
    }
    return out;
}

}  // namespace isolab::animation
