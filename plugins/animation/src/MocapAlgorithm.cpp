// animation.mocap (verb `mocap`): a BVH motion capture as a keyed figure in the scene, optionally
// retargeted to another file's skeleton by joint names. Parameter table at the top, then the run.
#include "AnimationAlgorithms.h"

#include <algorithm>
#include <cmath>

#include "Bvh.h"
#include "FigureRig.h"
#include "FigureScene.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::animation {

using namespace plugin;

namespace {

constexpr const char* kId = "animation.mocap";

std::vector<ParameterSpec> mocapParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".bvh"}).withHelp("a BVH motion capture file (Biovision Hierarchy)"),
        param::path("output", PathRole::Output).withExtensions({".json"}).withShortName('o').makeOptional()
            .withHelp("write the figure as a scene file (with a camera and a light framing the whole motion; written atomically)"),
        param::boolean("add-to-scene", false).withHelp("add the figure to the document (one undo step)"),
        param::path("retarget", PathRole::Input).withExtensions({".bvh"}).makeOptional()
            .withHelp("play the motion on this BVH file's skeleton instead: joints matched by name, the root's path scaled by the hip heights"),
        param::real("scale", 0.0).withMinimum(0).withUnits("mm per unit")
            .withHelp("mm per file unit (BVH has no unit); 0: from --height, or 1 when that is 0 too"),
        param::real("height", 0.0).withMinimum(0).withUnits("mm").withHelp("scale the figure to this rest height (0: use --scale)"),
        param::choice("up", {"z", "y"}, "z").withHelp("the figure's up axis in the scene: z (the views' up for volumes; BVH's +y turned onto +z) or y as in the file"),
        param::real("fps", 30.0).withRange(0, 1000).withUnits("1/s").withHelp("keys per second (0: one per frame of the file); poses between frames are slerped"),
        param::real("start", 0.0).withMinimum(0).withUnits("s").withHelp("the first time keyed, from the motion's first frame"),
        param::real("end", 0.0).withMinimum(0).withUnits("s").withHelp("the last time keyed (0: the motion's last frame)"),
        param::choice("interpolation", {"linear", "catmull-rom"}, "linear").withHelp("between keys: linear (slerp) or catmull-rom (squad: a smooth angular velocity)"),
        param::boolean("bones", true).withHelp("draw the skeleton: a cylinder per bone and a sphere per joint"),
        param::real("bone-radius", 0.0).withMinimum(0).withUnits("mm").withHelp("bone cylinders' radius (0: 1/60 of the rest height)"),
    };
}

AlgorithmInfo mocapInfo() {
    return {.id = kId, .label = "Motion capture",
            .summary = "Imports a BVH motion capture as a keyed figure (a group per joint, bones as cylinders), optionally retargeted to another skeleton.",
            .category = "Animation", .verb = "mocap", .positionals = {"input"},
            .details = "Each joint becomes a group whose transform is keyed at --fps by an animation node (SceneTime.h); the views, isolab-view\n"
                       "--time and `render --time` show the figure at any time. A file whose header declares fewer frames than it holds is read\n"
                       "whole, with a warning; one with more declared than present is refused as truncated.\n"
                       "JSON keys: input, joints, keyed_joints, frames, frame_rate_hz, duration_s, keys, start_s, end_s, bones, scale_mm_per_unit,\n"
                       "height_mm, retarget_target, retarget_matched, retarget_unmatched, retarget_root_scale, retarget_corrected (joints whose rest bones\n"
                       "point another way than the motion's: turned to point where its bones point), output."};
}

/// A camera in front of the figure and a light over it, framing every joint over the keyed span.
void addCameraAndLight(Scene& scene, const Motion& motion, const FigureOptions& options, const FigureSummary& summary) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    const int samples = 24;
    for (int i = 0; i <= samples; ++i) {
        const double t = summary.startSeconds + (summary.endSeconds - summary.startSeconds) * i / samples;
        for (const geom::Point3& p : jointWorldPositions(motion.skeleton, poseAt(motion, t))) {
            const geom::Point3 q = options.zUp ? geom::Point3(p.x, -p.z, p.y) : p;
            const double c[3] = {q.x * options.mmPerUnit, q.y * options.mmPerUnit, q.z * options.mmPerUnit};
            for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
        }
    }
    const Vec3 centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-3});
    // From the front: -y when z is up (LPS anterior), +z when y is up.
    const Vec3 eye = options.zUp ? Vec3{centre[0], centre[1] - 2.2 * size, centre[2] + 0.3 * size} : Vec3{centre[0], centre[1] + 0.3 * size, centre[2] + 2.2 * size};
    const Vec3 up = options.zUp ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
    const double distance = 2.3 * size;
    AddNodeCommand camera(singleNode("camera", "camera", {{"position", Value(eye)}, {"target", Value(centre)}, {"up", Value(up)}, {"fov", Value(35.0)},
                                                           {"near", Value(distance / 100)}, {"far", Value(distance * 10)}}));
    // A point light above the camera, bright enough there (intensity is the irradiance at 1000 mm).
    const Vec3 lamp = options.zUp ? Vec3{eye[0] + 0.5 * size, eye[1], eye[2] + 1.5 * size} : Vec3{eye[0] + 0.5 * size, eye[1] + 1.5 * size, eye[2]};
    const double reach = std::hypot(lamp[0] - centre[0], lamp[1] - centre[1], lamp[2] - centre[2]) / 1000;
    AddNodeCommand light(singleNode("light", "lamp", {{"kind", Value(std::string("point"))}, {"position", Value(lamp)}, {"intensity", Value(0.6 * reach * reach)}}));
    (void)camera.redo(scene);
    (void)light.redo(scene);
}

Result<RunOutput> runMocap(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    const std::string input = values.getString("input");
    if (!context.progress(0.0, "reading " + input)) return R::failure({cancelledDiagnostic(kId)});
    auto motion = readBvh(input);
    if (!motion) return R::failureFrom(motion);
    for (const auto& d : motion.diagnostics()) context.warn(d.location + ": " + d.message, kId);
    const std::size_t sourceFrames = motion->frames.size();
    const double sourceRate = motion->frameRateHz();

    RunOutput out;
    if (values.has("retarget")) {
        const std::string targetPath = values.getString("retarget");
        auto target = readBvh(targetPath);
        if (!target) return R::failureFrom(target);
        auto moved = retarget(motion->skeleton, motion->frames, target->skeleton);
        if (!moved) return R::failureFrom(moved);
        if (moved->matched.empty()) return R::failure("no joint of " + targetPath + " has the name of a joint of " + input + ": nothing to retarget", kId);
        if (!moved->unmatched.empty())
            context.warn(std::to_string(moved->unmatched.size()) + " joint(s) of the target have no namesake in the motion and keep their rest pose", kId);
        out.report["retarget_target"] = targetPath;
        out.report["retarget_matched"] = static_cast<std::int64_t>(moved->matched.size());
        out.report["retarget_unmatched"] = static_cast<std::int64_t>(moved->unmatched.size());
        out.report["retarget_root_scale"] = moved->rootScale;
        out.report["retarget_corrected"] = static_cast<std::int64_t>(moved->corrected);
        Motion retargeted;
        retargeted.skeleton = target->skeleton;
        retargeted.frameTimeSeconds = motion->frameTimeSeconds;
        retargeted.frames = std::move(moved->frames);
        *motion = std::move(retargeted);
    }
    if (!context.progress(0.3, "keying")) return R::failure({cancelledDiagnostic(kId)});

    FigureOptions options;
    options.name = std::filesystem::path(input).stem().string();
    options.mmPerUnit = figureScale(values.getDouble("scale"), values.getDouble("height"), motion->skeleton);
    options.zUp = values.getString("up") == "z";
    options.keysPerSecond = values.getDouble("fps");
    options.startSeconds = values.getDouble("start");
    options.endSeconds = values.getDouble("end");
    options.interpolation = values.getString("interpolation");
    options.bones = values.getBool("bones");
    options.boneRadiusMm = values.getDouble("bone-radius");
    FigureSummary summary;
    auto tree = figureTree(*motion, options, &summary);
    if (!tree) return R::failureFrom(tree);

    out.report["input"] = input;
    out.report["joints"] = static_cast<std::int64_t>(summary.joints);
    out.report["keyed_joints"] = static_cast<std::int64_t>(summary.keyedJoints);
    out.report["frames"] = static_cast<std::int64_t>(sourceFrames);
    out.report["frame_rate_hz"] = sourceRate;
    out.report["duration_s"] = motion->durationSeconds();
    out.report["keys"] = static_cast<std::int64_t>(summary.keys);
    out.report["start_s"] = summary.startSeconds;
    out.report["end_s"] = summary.endSeconds;
    out.report["bones"] = static_cast<std::int64_t>(summary.bones);
    out.report["scale_mm_per_unit"] = options.mmPerUnit;
    out.report["height_mm"] = summary.heightMm;

    if (values.has("output")) {
        const std::filesystem::path output = values.getString("output");
        if (!context.progress(0.7, "writing " + output.string())) return R::failure({cancelledDiagnostic(kId)});
        Scene scene;
        AddNodeCommand add(*tree);
        if (auto ok = add.redo(scene); !ok) return R::failureFrom(ok);
        addCameraAndLight(scene, *motion, options, summary);
        if (auto ok = checkScene(scene); !ok) return R::failureFrom(ok);
        if (auto ok = saveScene(scene, output); !ok) return R::failureFrom(ok);
        out.report["output"] = output.string();
        out.files.push_back(output);
    }
    if (values.getBool("add-to-scene")) out.command = std::make_unique<AddNodeCommand>(std::move(*tree));
    if (!values.has("output") && !values.getBool("add-to-scene"))
        context.warn("neither --output nor --add-to-scene was given: the motion was read and checked, nothing written", kId);
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeMocapAlgorithm() { return makeAlgorithm(mocapInfo(), mocapParameters(), runMocap); }

}  // namespace isolab::animation
