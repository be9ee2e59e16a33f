// animation.skin (verb `skin`): a mesh bound to a BVH skeleton by automatic weights and posed at a
// time t (or at every key of a span, as a numbered sequence) by linear-blend or dual-quaternion
// skinning. Parameter table at the top, then the run.
#include "AnimationAlgorithms.h"

#include <cmath>
#include <cstdio>

#include "Bvh.h"
#include "FigureRig.h"
#include "Skinning.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/volume/MemoryBudget.h"

namespace isolab::animation {

using namespace plugin;

namespace {

constexpr const char* kId = "animation.skin";

std::vector<ParameterSpec> skinParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".ply", ".stl", ".obj", ".off"}).makeOptional()
            .withHelp("the mesh to skin, in the skeleton's rest (bind) pose, mm, in the scene frame `mocap` gives the figure (same --scale/--height/--up)"),
        param::nodeRef("node", "mesh").makeOptional()
            .withHelp("instead of a file: a mesh node of the document (--scene DOC.json), placed by its transforms: a model made in the app, an isosurface"),
        param::path("motion", PathRole::Input).withExtensions({".bvh"}).withHelp("the BVH file whose skeleton and motion move the mesh"),
        param::path("output", PathRole::Output).withExtensions({".ply", ".stl", ".obj", ".off"}).withShortName('o').makeOptional()
            .withHelp("the mesh posed at --time (written atomically)"),
        param::path("sequence", PathRole::Output).makeOptional()
            .withHelp("a folder: the mesh posed at every key from --start to --end at --fps, as frame_0000.ply, frame_0001.ply, ..."),
        param::real("time", 0.0).withMinimum(0).withUnits("s").withHelp("--output: the time of the pose, from the motion's first frame"),
        param::real("start", 0.0).withMinimum(0).withUnits("s").withHelp("--sequence and --add-to-scene: the first time"),
        param::real("end", 0.0).withMinimum(0).withUnits("s").withHelp("--sequence and --add-to-scene: the last time (0: the motion's last frame)"),
        param::real("fps", 30.0).withRange(0, 1000, true).withUnits("1/s").withHelp("--sequence and --add-to-scene: frames per second"),
        param::choice("method", {"dual-quaternion", "linear-blend"}, "dual-quaternion")
            .withHelp("dual-quaternion skinning (keeps a twisted limb's volume) or linear blend skinning"),
        param::choice("weights", {"heat", "distance"}, "heat")
            .withHelp("automatic weights: heat diffusion over the surface (Baran & Popovic 2007) or inverse distance to the bones"),
        param::integer("influences", 4).withRange(1, 4).withHelp("bones per vertex at most"),
        param::real("falloff", 2.0).withRange(0, 16, true).withHelp("distance weights: the power of 1 / distance"),
        param::real("scale", 0.0).withMinimum(0).withUnits("mm per unit").withHelp("mm per BVH unit, as for mocap (0: from --height, or 1)"),
        param::real("height", 0.0).withMinimum(0).withUnits("mm").withHelp("the skeleton's rest height, as for mocap (0: use --scale)"),
        param::choice("up", {"z", "y"}, "z").withHelp("the skeleton's up axis in the mesh's frame, as for mocap"),
        param::integer("threads", 0).withRange(0, 1024).withHelp("worker threads (0: all cores)"),
        param::text("max-memory").makeOptional().withHelp("memory budget for the heat weights' solve, e.g. 2G (default: available physical memory)"),
        param::boolean("add-to-scene", false)
            .withHelp("add the mesh posed at every frame from --start to --end at --fps to the document, one frame shown at a time (one undo step)"),
    };
}

AlgorithmInfo skinInfo() {
    return {.id = kId, .label = "Skin mesh",
            .summary = "Binds a mesh to a BVH skeleton by automatic weights and poses it by dual-quaternion or linear blend skinning.",
            .category = "Animation", .verb = "skin", .positionals = {"input"},
            .details = "The bones are the segments from each joint to its children in the rest pose; a vertex follows up to four of them.\n"
                       "JSON keys: input, motion, vertices, bones, method, weights, time_s, frames, max_displacement_mm, output, sequence."};
}

Result<RunOutput> runSkin(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    if (!context.registry()) return R::failure("no registry to read meshes with", kId);
    const std::string motionPath = values.getString("motion");
    if (values.has("input") == values.has("node"))
        return R::failure({parameterError("input", "or --node is needed, not both: the mesh file or the document's mesh node to skin", kId)});
    if (!values.has("output") && !values.has("sequence") && !values.getBool("add-to-scene"))
        return R::failure({parameterError("output", "is required (or --sequence, or --add-to-scene): where the skinned mesh goes", kId)});
    // The mesh as it stands in the scene (a node's payload placed by its and its ancestors'
    // transforms), or the file's.
    std::string input;
    Result<geom::TriangleMesh> mesh = Result<geom::TriangleMesh>::failure("no mesh", kId);
    if (values.has("node")) {
        const NodeId id = values.getNodeRef("node").id;
        if (!context.scene() || !context.scene()->contains(id))
            return R::failure({parameterError("node", "node " + std::to_string(id) + " is not in the document (give it with --scene DOC.json)", kId)});
        input = describeNode(context.scene()->node(id));
        mesh = worldMesh(*context.scene(), id);
    } else {
        input = values.getString("input");
        mesh = context.registry()->readMesh(input, context);
    }
    if (!mesh) return R::failureFrom(mesh);
    auto motion = readBvh(motionPath);
    if (!motion) return R::failureFrom(motion);
    for (const auto& d : motion.diagnostics()) context.warn(d.location + ": " + d.message, kId);
    const Skeleton& skeleton = motion->skeleton;
    const double mm = figureScale(values.getDouble("scale"), values.getDouble("height"), skeleton);
    const geom::Transform frame = sceneFromSkeleton(mm, values.getString("up") == "z");
    const FigureRig rig = figureRig(skeleton, frame);
    if (rig.segments.empty()) return R::failure(motionPath + ": the skeleton has no bone of non-zero length to bind to", kId);

    WeightOptions weights;
    weights.method = values.getString("weights") == "heat" ? WeightMethod::Heat : WeightMethod::Distance;
    weights.maxInfluences = static_cast<int>(values.getInt("influences"));
    weights.falloff = values.getDouble("falloff");
    if (values.has("max-memory")) {
        auto bytes = volume::parseMemorySize(values.getString("max-memory"));
        if (!bytes) return R::failure({parameterError("max-memory", bytes.errorText(), kId)});
        weights.maxMemoryBytes = static_cast<std::size_t>(*bytes);
    } else {
        weights.maxMemoryBytes = static_cast<std::size_t>(volume::availablePhysicalMemory());
    }
    if (!context.progress(0.1, "weights")) return R::failure({cancelledDiagnostic(kId)});
    auto binding = automaticWeights(*mesh, rig.segments, weights);
    if (!binding) return R::failureFrom(binding);
    if (!context.progress(0.5, "skinning")) return R::failure({cancelledDiagnostic(kId)});

    SkinOptions skin;
    skin.method = values.getString("method") == "dual-quaternion" ? SkinningMethod::DualQuaternion : SkinningMethod::LinearBlend;
    skin.threads = static_cast<int>(values.getInt("threads"));
    const auto bind = sceneJointTransforms(skeleton, skeleton.restPose(), frame);
    const auto posedAt = [&](double t) -> Result<geom::TriangleMesh> {
        const auto now = sceneJointTransforms(skeleton, poseAt(*motion, t), frame);
        std::vector<geom::Transform> perBone;
        perBone.reserve(rig.joints.size());
        for (int j : rig.joints) perBone.push_back(now[static_cast<std::size_t>(j)] * bind[static_cast<std::size_t>(j)].inverse());
        return skinMesh(*mesh, *binding, perBone, skin);
    };

    RunOutput out;
    out.report["input"] = input;
    out.report["motion"] = motionPath;
    out.report["vertices"] = static_cast<std::int64_t>(mesh->vertexCount());
    out.report["bones"] = static_cast<std::int64_t>(rig.segments.size());
    out.report["method"] = values.getString("method");
    out.report["weights"] = values.getString("weights");
    const double t = values.getDouble("time");
    auto posed = posedAt(t);
    if (!posed) return R::failureFrom(posed);
    double moved = 0;
    for (std::size_t v = 0; v < mesh->vertexCount(); ++v) {
        const auto &a = mesh->positions[v], &b = posed->positions[v];
        moved = std::max(moved, static_cast<double>(std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2])));
    }
    out.report["time_s"] = t;
    out.report["max_displacement_mm"] = moved;
    if (values.has("output")) {
        const std::filesystem::path output = values.getString("output");
        if (auto ok = context.registry()->writeMesh(*posed, output, context); !ok) return R::failureFrom(ok);
        out.report["output"] = output.string();
        out.files.push_back(output);
    }
    if (values.has("sequence") || values.getBool("add-to-scene")) {
        // The mesh posed at every frame from start to end at fps.
        const double start = values.getDouble("start"), fps = values.getDouble("fps");
        const double end = values.getDouble("end") > 0 ? std::min(values.getDouble("end"), motion->durationSeconds()) : motion->durationSeconds();
        if (start > end) return R::failure({parameterError("start", "lies after the end of the motion (" + std::to_string(end) + " s)", kId)});
        const auto frames = static_cast<std::size_t>(std::floor((end - start) * fps + 1e-9)) + 1;
        const double bytes = static_cast<double>(frames) * static_cast<double>(mesh->vertexCount() * 24 + mesh->triangleCount() * 12);
        if (bytes > static_cast<double>(weights.maxMemoryBytes))
            return R::failure(std::to_string(frames) + " posed frames need " + volume::formatBytes(static_cast<std::uint64_t>(bytes)) +
                                  ", over the memory budget: lower --fps or shorten --start/--end",
                              kId);
        std::vector<geom::TriangleMesh> meshes;
        for (std::size_t f = 0; f < frames; ++f) {
            if (!context.progress(0.5 + 0.4 * static_cast<double>(f) / static_cast<double>(frames), "posing frame " + std::to_string(f)))
                return R::failure({cancelledDiagnostic(kId)});
            auto pose = posedAt(start + static_cast<double>(f) / fps);
            if (!pose) return R::failureFrom(pose);
            meshes.push_back(std::move(*pose));
        }
        out.report["frames"] = static_cast<std::int64_t>(frames);
        // In the scene: named after the mesh node or file.
        const std::string name = (values.has("node") ? context.scene()->node(values.getNodeRef("node").id).name : std::filesystem::path(input).stem().string()) + " skinned";
        const auto posedFrame = [&meshes](std::size_t f, bool last) { return last ? std::move(meshes[f]) : meshes[f]; };
        if (auto ok = emitMeshFrames(values, frames, posedFrame, name, start, fps, 0.9, context, out, kId); !ok) return R::failureFrom(ok);
    }
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeSkinAlgorithm() { return makeAlgorithm(skinInfo(), skinParameters(), runSkin); }

}  // namespace isolab::animation
