// animation.gltf (verb `gltf`): a BVH figure and its motion, optionally with a mesh skinned to it by
// automatic weights, as glTF 2.0 (GltfExport.h). Parameter table at the top, then the run.
#include "AnimationAlgorithms.h"

#include "Bvh.h"
#include "FigureRig.h"
#include "GltfExport.h"
#include "isolab/plugin/Registry.h"

namespace isolab::animation {

using namespace plugin;

namespace {

constexpr const char* kId = "animation.gltf";

std::vector<ParameterSpec> gltfParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".bvh"}).withHelp("the BVH motion capture whose skeleton and motion are written"),
        param::path("output", PathRole::Output).withExtensions({".glb", ".gltf"}).withShortName('o')
            .withHelp("the glTF 2.0 file: .glb (binary) or .gltf (the buffer embedded); written atomically"),
        param::path("mesh", PathRole::Input).withExtensions({".ply", ".stl", ".obj", ".off"}).makeOptional()
            .withHelp("a mesh in the skeleton's rest pose, in the frame `mocap` gives the figure (same --scale/--height/--up), skinned to it"),
        param::choice("weights", {"heat", "distance"}, "heat").withHelp("--mesh: automatic weights by heat diffusion or inverse distance"),
        param::integer("influences", 4).withRange(1, 4).withHelp("--mesh: bones per vertex at most"),
        param::real("scale", 0.0).withMinimum(0).withUnits("mm per unit").withHelp("mm per BVH unit, as for mocap (0: from --height, or 1); glTF is written in metres"),
        param::real("height", 0.0).withMinimum(0).withUnits("mm").withHelp("the skeleton's rest height, as for mocap (0: use --scale)"),
        param::choice("up", {"z", "y"}, "z").withHelp("--mesh: its up axis (glTF's is +y; a +z mesh is turned onto it)"),
        param::real("fps", 30.0).withRange(0, 1000).withUnits("1/s").withHelp("keys per second (0: every frame of the file)"),
        param::real("start", 0.0).withMinimum(0).withUnits("s").withHelp("the first time written"),
        param::real("end", 0.0).withMinimum(0).withUnits("s").withHelp("the last time written (0: the motion's last frame)"),
    };
}

AlgorithmInfo gltfInfo() {
    return {.id = kId, .label = "Export figure (glTF)",
            .summary = "Writes a BVH figure and its motion, optionally with a mesh skinned to it, as glTF 2.0 for any viewer.",
            .category = "Animation", .verb = "gltf", .positionals = {"input"},
            .details = "Joints become nodes, the motion one animation (rotation and translation channels, linear: slerp); a --mesh is bound by\n"
                       "automatic weights (JOINTS_0/WEIGHTS_0 and inverse bind matrices of the rest pose).\n"
                       "JSON keys: input, output, nodes, joints, channels, keys, vertices, scale_mm_per_unit."};
}

Result<RunOutput> runGltf(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    const std::string input = values.getString("input");
    auto motion = readBvh(input);
    if (!motion) return R::failureFrom(motion);
    for (const auto& d : motion.diagnostics()) context.warn(d.location + ": " + d.message, kId);
    GltfFigureOptions options;
    options.name = std::filesystem::path(input).stem().string();
    options.mmPerUnit = figureScale(values.getDouble("scale"), values.getDouble("height"), motion->skeleton);
    options.meshZUp = values.getString("up") == "z";
    options.keysPerSecond = values.getDouble("fps");
    options.startSeconds = values.getDouble("start");
    options.endSeconds = values.getDouble("end");

    std::optional<geom::TriangleMesh> mesh;
    std::optional<SkinBinding> binding;
    GltfSkin skin;
    if (values.has("mesh")) {
        if (!context.registry()) return R::failure("no registry to read meshes with", kId);
        auto read = context.registry()->readMesh(values.getString("mesh"), context);
        if (!read) return R::failureFrom(read);
        mesh = std::move(*read);
        const FigureRig rig = figureRig(motion->skeleton, sceneFromSkeleton(options.mmPerUnit, options.meshZUp));
        if (rig.segments.empty()) return R::failure(input + ": the skeleton has no bone of non-zero length to bind to", kId);
        if (!context.progress(0.2, "weights")) return R::failure({cancelledDiagnostic(kId)});
        WeightOptions weights;
        weights.method = values.getString("weights") == "heat" ? WeightMethod::Heat : WeightMethod::Distance;
        weights.maxInfluences = static_cast<int>(values.getInt("influences"));
        auto bound = automaticWeights(*mesh, rig.segments, weights);
        if (!bound) return R::failureFrom(bound);
        binding = std::move(*bound);
        skin = {&*mesh, &*binding, rig.joints};
    }
    if (!context.progress(0.7, "writing")) return R::failure({cancelledDiagnostic(kId)});
    GltfSummary summary;
    const std::filesystem::path output = values.getString("output");
    if (auto ok = writeFigureGltf(*motion, output, options, mesh ? &skin : nullptr, &summary); !ok) return R::failureFrom(ok);
    RunOutput out;
    out.report["input"] = input;
    out.report["output"] = output.string();
    out.report["nodes"] = static_cast<std::int64_t>(summary.nodes);
    out.report["joints"] = static_cast<std::int64_t>(summary.joints);
    out.report["channels"] = static_cast<std::int64_t>(summary.channels);
    out.report["keys"] = static_cast<std::int64_t>(summary.keys);
    out.report["vertices"] = static_cast<std::int64_t>(summary.vertices);
    out.report["scale_mm_per_unit"] = options.mmPerUnit;
    out.files.push_back(output);
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeGltfAlgorithm() { return makeAlgorithm(gltfInfo(), gltfParameters(), runGltf); }

}  // namespace isolab::animation
