// A skeleton and its motion as scene nodes (FigureScene.h).
#include "FigureScene.h"

#include <cmath>

#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::animation {

using plugin::Node;
using plugin::NodeId;
using plugin::NodeRef;
using plugin::Value;

namespace {

/// parentFromJoint of joint @p j in pose @p pose, translations in mm.
geom::Transform jointTransform(const Skeleton& skeleton, const Pose& pose, int j, double mmPerUnit) {
    const Joint& joint = skeleton.joint(j);
    geom::Vector3 t = joint.offset;
    if (joint.parent < 0) t = pose.rootTranslation;
    else if (!pose.offsets.empty()) t = pose.offsets[static_cast<std::size_t>(j)];
    const Quaternion q = pose.rotations[static_cast<std::size_t>(j)].normalized();
    return geom::Transform::translate(t * mmPerUnit) * q.toTransform();
}

void append(std::vector<double>& out, const geom::Transform& t) {
    const auto m = plugin::transformValue(t);
    out.insert(out.end(), m.begin(), m.end());
}

}  // namespace

Result<plugin::NodeTree> figureTree(const Motion& motion, const FigureOptions& options, FigureSummary* summary) {
    using R = Result<plugin::NodeTree>;
    const Skeleton& skeleton = motion.skeleton;
    if (auto ok = skeleton.checkHierarchy(); !ok) return R::failureFrom(ok);
    if (motion.frames.empty()) return R::failure("the motion has no frames to key");
    if (!(options.mmPerUnit > 0) || !std::isfinite(options.mmPerUnit)) return R::failure("the scale (mm per file unit) must be a positive number");
    if (!(options.keysPerSecond >= 0) || !std::isfinite(options.keysPerSecond)) return R::failure("keys per second must be 0 (every frame) or positive");
    const double duration = motion.durationSeconds();
    const double start = options.startSeconds, end = options.endSeconds > 0 ? std::min(options.endSeconds, duration) : duration;
    if (!(start >= 0) || start > end) return R::failure("the time span " + std::to_string(start) + " to " + std::to_string(end) + " s is empty or outside the motion's 0 to " + std::to_string(duration) + " s");
    // The key times: start, start + 1/rate, ..., and the span's end.
    std::vector<double> times;
    const double step = options.keysPerSecond > 0 ? 1 / options.keysPerSecond : motion.frameTimeSeconds;
    const auto count = static_cast<std::size_t>(std::floor((end - start) / step + 1e-9)) + 1;
    std::size_t keyed = 0;
    for (const Joint& j : skeleton.joints()) keyed += j.endSite ? 0 : 1;
    if (count * keyed > options.maxKeys)
        return R::failure(std::to_string(count) + " keys for each of " + std::to_string(keyed) + " joints exceed the limit of " + std::to_string(options.maxKeys) +
                          " keys: lower the key rate or the time span");
    for (std::size_t i = 0; i < count; ++i) times.push_back(start + static_cast<double>(i) * step);
    if (end - times.back() > 1e-9) times.push_back(end);
    std::vector<Pose> poses;
    poses.reserve(times.size());
    for (double t : times) poses.push_back(poseAt(motion, t));

    // Bone radius from the rest height (in mm) unless given.
    const double height = restHeight(skeleton) * options.mmPerUnit;
    const double radius = options.boneRadiusMm > 0 ? options.boneRadiusMm : std::max(height / 60, 1e-3);

    plugin::NodeTree tree;
    NodeId next = 1;
    Node root;
    root.id = 0;
    root.type = "group";
    root.name = options.name;
    if (options.zUp) root.properties["transform"] = Value(plugin::transformValue(geom::Transform::rotateX(M_PI / 2)));
    tree.nodes.push_back(root);
    const NodeId material = next++;
    {
        Node m;
        m.id = material;
        m.type = "material";
        m.name = "bone";
        m.properties = {{"diffuse", Value(plugin::Vec3{0.85, 0.78, 0.62})}, {"specular", Value(plugin::Vec3{0.2, 0.2, 0.2})}, {"shininess", Value(24.0)}};
        tree.nodes.push_back(m);
        tree.nodes[0].children.push_back(material);
    }
    FigureSummary s;
    s.joints = skeleton.size();
    s.startSeconds = times.front();
    s.endSeconds = times.back();
    s.heightMm = height;
    std::vector<NodeId> nodeOf(skeleton.size(), plugin::kNoNode);
    std::vector<std::size_t> indexOf(skeleton.size(), 0);
    const auto add = [&tree](Node node, std::size_t parentIndex) {
        const NodeId id = node.id;
        tree.nodes.push_back(std::move(node));
        tree.nodes[parentIndex].children.push_back(id);
        return tree.nodes.size() - 1;
    };
    for (int j : skeleton.topologicalOrder()) {
        const Joint& joint = skeleton.joint(j);
        const std::size_t parentIndex = joint.parent < 0 ? 0 : indexOf[static_cast<std::size_t>(joint.parent)];
        Node group;
        group.id = next++;
        group.type = "group";
        group.name = joint.name;
        group.properties["transform"] = Value(plugin::transformValue(jointTransform(skeleton, poses.front(), j, options.mmPerUnit)));
        nodeOf[static_cast<std::size_t>(j)] = group.id;
        indexOf[static_cast<std::size_t>(j)] = add(std::move(group), parentIndex);
        const std::size_t self = indexOf[static_cast<std::size_t>(j)];
        if (!joint.endSite && times.size() > 1) {
            std::vector<double> values;
            values.reserve(times.size() * 16);
            for (const Pose& pose : poses) append(values, jointTransform(skeleton, pose, j, options.mmPerUnit));
            Node track;
            track.id = next++;
            track.type = "animation";
            track.name = joint.name + " motion";
            track.properties = {{"property", Value(std::string("transform"))}, {"times", Value(times)}, {"values", Value(std::move(values))},
                                {"interpolation", Value(options.interpolation)}};
            add(std::move(track), self);
            ++s.keyedJoints;
            s.keys += times.size();
        }
        if (!options.bones) continue;
        // A sphere at the joint, and a cylinder along +z turned onto each child's offset.
        Node ball;
        ball.id = next++;
        ball.type = "primitive";
        ball.name = joint.name + " joint";
        ball.properties = {{"shape", Value(std::string("sphere"))}, {"radius", Value(radius * 1.4)}, {"resolution", Value(std::int64_t{12})},
                           {"material", Value(NodeRef{material})}};
        add(std::move(ball), self);
        for (int c : skeleton.children(j)) {
            const geom::Vector3 offset = skeleton.joint(c).offset * options.mmPerUnit;
            const double length = geom::length(offset);
            if (!(length > radius * 1e-3)) continue;
            Node bone;
            bone.id = next++;
            bone.type = "primitive";
            bone.name = joint.name + " to " + skeleton.joint(c).name;
            const geom::Transform turn = rotationBetween({0, 0, 1}, offset / length).toTransform();
            bone.properties = {{"shape", Value(std::string("cylinder"))}, {"radius", Value(radius)}, {"height", Value(length)},
                               {"resolution", Value(std::int64_t{12})}, {"caps", Value(std::string("closed"))},
                               {"material", Value(NodeRef{material})}, {"transform", Value(plugin::transformValue(turn))}};
            add(std::move(bone), self);
            ++s.bones;
        }
    }
    if (summary) *summary = s;
    return tree;
}

}  // namespace isolab::animation
