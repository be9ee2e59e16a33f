// animation.ik (verb `ik`): inverse kinematics on a chain of a figure's joint nodes (the groups
// `mocap` makes, or any nested nodes with rigid transforms): the chain's joints turn so that the
// effector's origin reaches a target at a time t, and their transforms are keyed there (one undo
// step). Parameter table at the top, then the run.
#include "AnimationAlgorithms.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "Ik.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneKeys.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::animation {

using namespace plugin;

namespace {

constexpr const char* kId = "animation.ik";

std::vector<ParameterSpec> ikParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".json"}).makeOptional()
            .withHelp("a scene file with the figure (as `mocap` writes it); without it, the document (--scene DOC.json)"),
        param::text("effector").withHelp("the joint node (by name) whose origin reaches the target, e.g. LeftHand or an end site such as LeftHand_End"),
        param::nodeRef("figure", "group").makeOptional().withHelp("look for the effector under this group only (a scene with several figures)"),
        param::integer("joints", 2).withRange(1, 64).withHelp("how many joints turn: the effector's parent and that many minus one above it"),
        param::vec3("target").withUnits("mm").withHelp("the point the effector reaches, in scene coordinates"),
        param::real("time", 0.0).withUnits("s").withHelp("the time the pose is solved at and keyed"),
        param::choice("method", {"dls", "ccd"}, "dls").withHelp("damped least squares (smooth, all joints together) or cyclic coordinate descent (joint by joint)"),
        param::real("tolerance", 0.5).withMinimum(0, true).withUnits("mm").withHelp("stop when the effector is this close to the target"),
        param::integer("max-iterations", 500).withRange(1, 100000).withHelp("DLS steps or CCD sweeps at most"),
        param::text("limits", "").withHelp("joint limits, degrees about the joint's z, x and y axes (its Z X Y order), min and max each: "
                                            "'JOINT zmin zmax xmin xmax ymin ymax; ...'; they replace a joint's 'joint_limits' property"),
        param::real("damping", 0.0).withMinimum(0).withUnits("mm").withHelp("DLS damping (0: a hundredth of the chain's reach)"),
        param::path("output", PathRole::Output).withExtensions({".json"}).withShortName('o').makeOptional()
            .withHelp("write the scene with the keyed pose (written atomically)"),
        param::boolean("add-to-scene", false).withHelp("key the pose in the document (one undo step)"),
    };
}

AlgorithmInfo ikInfo() {
    return {.id = kId, .label = "Inverse kinematics",
            .summary = "Turns a chain of a figure's joints so that its effector reaches a target, keying the pose at a time t.",
            .category = "Animation", .verb = "ik", .positionals = {"input"},
            .details = "The joints' transforms must be rigid (rotation and translation). A target out of reach leaves the chain stretched toward it\n"
                       "(converged false, error the distance left).\n"
                       "Joint limits: a joint node's 'joint_limits' property (six numbers: zmin zmax xmin xmax ymin ymax, degrees, the Euler angles of its\n"
                       "local rotation in Z X Y order) or --limits; the middle (x) range acts as at most [-90, 90]. The pose always satisfies them.\n"
                       "JSON keys: effector, joints [names, chain root first], method, limited_joints, converged, iterations, error_mm, reach_mm, output."};
}

/// The node named @p name that is not an animation node, under @p within (kNoNode: anywhere).
Result<NodeId> nodeNamed(const Scene& scene, const std::string& name, NodeId within) {
    std::vector<NodeId> found;
    const auto inside = [&](NodeId id) {
        for (NodeId n = id; n != kNoNode; n = scene.node(n).parent)
            if (n == within) return true;
        return within == kNoNode;
    };
    for (NodeId id : scene.nodeIds())
        if (scene.node(id).name == name && scene.node(id).type != "animation" && inside(id)) found.push_back(id);
    const std::string where = within == kNoNode ? "the scene" : describeNode(scene.node(within));
    if (found.empty()) return Result<NodeId>::failure(where + " has no node named '" + name + "'", kId);
    if (found.size() > 1)
        return Result<NodeId>::failure(std::to_string(found.size()) + " nodes of " + where + " are named '" + name + "': rename them apart or give --figure", kId);
    return found.front();
}

/// Limits as degrees (zmin zmax xmin xmax ymin ymax) into the solver's form (ranges in the Z X Y
/// order the chain's joints use), checked.
Result<JointLimit> limitFrom(const std::vector<double>& six, const std::string& joint) {
    using R = Result<JointLimit>;
    if (six.size() != 6) return R::failure("joint " + joint + ": limits are six numbers (zmin zmax xmin xmax ymin ymax, degrees), not " + std::to_string(six.size()), kId);
    JointLimit limit;
    for (int a = 0; a < 3; ++a) {
        const double lo = six[static_cast<std::size_t>(2 * a)], hi = six[static_cast<std::size_t>(2 * a + 1)];
        if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi || lo < -180 || hi > 180)
            return R::failure("joint " + joint + ": each limit is a range min <= max within [-180, 180] degrees", kId);
        limit.minDegrees[static_cast<std::size_t>(a)] = lo;
        limit.maxDegrees[static_cast<std::size_t>(a)] = hi;
    }
    return limit;
}

/// --limits "JOINT zmin zmax xmin xmax ymin ymax; ...", by joint name.
Result<std::map<std::string, JointLimit>> parseLimits(const std::string& text) {
    using R = Result<std::map<std::string, JointLimit>>;
    std::map<std::string, JointLimit> out;
    std::istringstream entries(text);
    std::string entry;
    while (std::getline(entries, entry, ';')) {
        std::istringstream words(entry);
        std::string name;
        if (!(words >> name)) continue;
        std::vector<double> numbers;
        std::string word;
        while (words >> word) {
            char* end = nullptr;
            const double v = std::strtod(word.c_str(), &end);
            if (end == word.c_str() || *end) return R::failure({parameterError("limits", "'" + word + "' (joint " + name + ") is not a number", kId)});
            numbers.push_back(v);
        }
        auto limit = limitFrom(numbers, name);
        if (!limit) return R::failure({parameterError("limits", limit.diagnostics().front().message, kId)});
        out[name] = *limit;
    }
    return out;
}

Result<RunOutput> runIk(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    std::optional<Scene> loaded;
    auto chosen = inputScene(values, context, loaded);
    if (!chosen) return R::failureFrom(chosen);
    const Scene* scene = *chosen;
    if (!scene) return R::failure({parameterError("input", "is required: a scene file, or the document (--scene DOC.json)", kId)});
    if (!values.has("output") && !values.getBool("add-to-scene"))
        return R::failure({parameterError("output", "is required (or --add-to-scene): where the keyed pose goes", kId)});
    const double time = values.getDouble("time");
    auto evaluated = sceneAtTime(*scene, time);
    if (!evaluated) return R::failureFrom(evaluated);
    const NodeId within = values.has("figure") ? values.getNodeRef("figure").id : kNoNode;
    if (within != kNoNode && !evaluated->contains(within))
        return R::failure({parameterError("figure", "node " + std::to_string(within) + " is not in the scene", kId)});
    auto limitsGiven = parseLimits(values.getString("limits"));
    if (!limitsGiven) return R::failureFrom(limitsGiven);
    auto effector = nodeNamed(*evaluated, values.getString("effector"), within);
    if (!effector) return R::failureFrom(effector);

    // The chain, root first: the effector and its `joints` ancestors (never the scene's root).
    const int moving = static_cast<int>(values.getInt("joints"));
    std::vector<NodeId> chain{*effector};
    while (static_cast<int>(chain.size()) <= moving) {
        const NodeId parent = evaluated->node(chain.back()).parent;
        if (parent == kNoNode || parent == evaluated->rootId())
            return R::failure(describeNode(evaluated->node(*effector)) + " has only " + std::to_string(chain.size() - 1) + " joint(s) above it, not " +
                                  std::to_string(moving),
                              kId);
        chain.push_back(parent);
    }
    std::reverse(chain.begin(), chain.end());
    auto base = worldTransform(*evaluated, evaluated->node(chain.front()).parent);
    if (!base) return R::failureFrom(base);

    Skeleton skeleton;
    Pose pose;
    IkOptions options;
    int limited = 0;
    for (std::size_t i = 0; i < chain.size(); ++i) {
        const Node& node = evaluated->node(chain[i]);
        auto local = localTransform(node);
        if (!local) return R::failureFrom(local);
        const geom::Mat3d l = local->linear();
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
                double d = 0;
                for (int c = 0; c < 3; ++c) d += l(c, a) * l(c, b);
                if (std::abs(d - (a == b ? 1.0 : 0.0)) > 1e-6 || l.determinant() < 0)
                    return R::failure(describeNode(node) + "'s transform scales, shears or mirrors: inverse kinematics turns rigid joints only", kId);
            }
        const auto& m = local->matrix();
        Joint joint;
        joint.name = node.name;
        joint.parent = static_cast<int>(i) - 1;
        joint.offset = {m(0, 3), m(1, 3), m(2, 3)};
        joint.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
        skeleton.addJoint(joint);
        pose.rotations.push_back(Quaternion::fromRotationMatrix(l));
        if (i == 0) pose.rootTranslation = joint.offset;
        // The moving joints' limits: --limits first, else the node's own property.
        if (i + 1 == chain.size()) continue;
        if (auto given = limitsGiven->find(node.name); given != limitsGiven->end()) {
            options.limits.push_back(given->second);
        } else if (const Value* stored = node.property("joint_limits")) {
            const auto* six = std::get_if<std::vector<double>>(stored);
            auto limit = limitFrom(six ? *six : std::vector<double>{}, node.name);
            if (!limit) return R::failure(describeNode(node) + ": property 'joint_limits': " + limit.diagnostics().front().message, kId);
            options.limits.push_back(*limit);
        } else {
            continue;
        }
        options.limits.back().joint = static_cast<int>(i);
        ++limited;
    }
    for (const auto& [name, limit] : *limitsGiven) {
        bool turning = false;
        for (std::size_t i = 0; i + 1 < chain.size(); ++i) turning = turning || evaluated->node(chain[i]).name == name;
        if (!turning) context.warn("--limits names '" + name + "', which is not one of the joints that turn: ignored", kId);
    }
    std::vector<int> indices(chain.size());
    for (std::size_t i = 0; i < chain.size(); ++i) indices[i] = static_cast<int>(i);
    const Vec3 t = values.getVec3("target");
    const geom::Point3 target = base->inverse()(geom::Point3{t[0], t[1], t[2]});
    options.tolerance = values.getDouble("tolerance");
    options.maxIterations = static_cast<int>(values.getInt("max-iterations"));
    const double reach = chainReach(skeleton, pose, indices);
    options.damping = values.getDouble("damping") > 0 ? values.getDouble("damping") : std::max(reach / 100, 1e-6);
    if (!context.progress(0.1, "solving")) return R::failure({cancelledDiagnostic(kId)});
    auto solved = values.getString("method") == "ccd" ? solveIkCcd(skeleton, pose, indices, target, options) : solveIkDls(skeleton, pose, indices, target, options);
    if (!solved) return R::failureFrom(solved);
    if (!solved->converged)
        context.warn("the effector stopped " + std::to_string(solved->error) + " mm from the target (reach " + std::to_string(reach) + " mm" +
                         (solved->error > options.tolerance ? "; out of reach or limited" : "") + ")",
                     kId);

    // Key every turned joint's transform at the time, in the scene as stored.
    const auto keys = [&]() -> Result<std::unique_ptr<MacroCommand>> {
        auto macro = std::make_unique<MacroCommand>("Inverse kinematics");
        for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
            const Joint& joint = skeleton.joint(static_cast<int>(i));
            const geom::Transform local = geom::Transform::translate(joint.offset) * solved->pose.rotations[i].normalized().toTransform();
            auto key = setKeyCommand(*scene, chain[i], "transform", time, transformValue(local));
            if (!key) return Result<std::unique_ptr<MacroCommand>>::failureFrom(key);
            macro->add(std::move(*key));
        }
        return macro;
    };
    RunOutput out;
    out.report["effector"] = values.getString("effector");
    std::string joints;
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) joints += (i ? ", " : "") + skeleton.joint(static_cast<int>(i)).name;
    out.report["joints"] = joints;
    out.report["method"] = values.getString("method");
    out.report["limited_joints"] = static_cast<std::int64_t>(limited);
    out.report["converged"] = solved->converged;
    out.report["iterations"] = static_cast<std::int64_t>(solved->iterations);
    out.report["error_mm"] = solved->error;
    out.report["reach_mm"] = reach;
    if (values.has("output")) {
        auto macro = keys();
        if (!macro) return R::failureFrom(macro);
        Scene copy = scene->detachedCopy();
        if (auto ok = (*macro)->redo(copy); !ok) return R::failureFrom(ok);
        if (auto ok = checkScene(copy); !ok) return R::failureFrom(ok);
        const std::filesystem::path output = values.getString("output");
        if (auto ok = saveScene(copy, output); !ok) return R::failureFrom(ok);
        out.report["output"] = output.string();
        out.files.push_back(output);
    }
    if (values.getBool("add-to-scene")) {
        if (loaded) {
            context.warn("the pose is keyed in the input file's scene, not the document (leave out the input to key the document)", kId);
        } else {
            auto macro = keys();
            if (!macro) return R::failureFrom(macro);
            out.command = std::move(*macro);
        }
    }
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeIkAlgorithm() { return makeAlgorithm(ikInfo(), ikParameters(), runIk); }

}  // namespace isolab::animation
