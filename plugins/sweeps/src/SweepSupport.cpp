// The parts the sweeps algorithms share (SweepSupport.h).
#include "SweepSupport.h"

#include "isolab/spec/MeshOutput.h"

namespace isolab::sweeps {

using namespace plugin;

ParameterSpec outputParameter() {
    return param::path("output", PathRole::Output)
        .withExtensions({".ply", ".stl", ".obj", ".off"})
        .withShortName('o')
        .makeOptional()
        .withHelp("where to write the mesh (PLY, STL, OBJ or OFF; written atomically)");
}

ParameterSpec addToSceneParameter() {
    return param::boolean("add-to-scene", false).withHelp("also add the mesh to the document as a mesh node (the panel's preview)");
}

AlgorithmInfo sweepInfo(std::string id, std::string label, std::string verb, std::string summary, std::vector<std::string> positionals) {
    AlgorithmInfo i;
    i.id = std::move(id);
    i.label = std::move(label);
    i.verb = std::move(verb);
    i.summary = std::move(summary);
    i.category = "Sweeps";
    i.positionals = std::move(positionals);
    i.details = "JSON keys: output, vertices, triangles, volume_mm3, area_mm2, watertight, boundary_edges, scene_changed.";
    return i;
}

Status checkSomethingToDo(const ParameterValues& values, const std::string& id) {
    if (!values.has("output") && !values.getBool("add-to-scene"))
        return Status::failure("nothing to do: give an output file (-o OUT.ply) or --add-to-scene", id);
    return Ok{};
}

Result<RunOutput> finishMesh(const std::string& id, Result<geom::TriangleMesh> mesh, const ParameterValues& values, Context& context,
                             const std::string& nodeName) {
    if (!mesh) return Result<RunOutput>::failureFrom(mesh);
    if (!context.progress(0.8, "writing")) return Result<RunOutput>::failure({cancelledDiagnostic(id)});
    RunOutput out;
    const std::filesystem::path output = values.has("output") ? values.getString("output") : std::string();
    if (auto ok = spec::writeAndReport(*mesh, output, context, out); !ok) return Result<RunOutput>::failureFrom(ok);
    if (values.getBool("add-to-scene")) out.command = spec::addMeshNode(std::move(*mesh), nodeName, id);
    context.progress(1.0, "done");
    return out;
}

}  // namespace isolab::sweeps
