// Writing and reporting the mesh an algorithm made (MeshOutput.h).
#include "isolab/spec/MeshOutput.h"

#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/Registry.h"

namespace isolab::spec {

Status writeAndReport(const geom::TriangleMesh& mesh, const std::filesystem::path& output, plugin::Context& context,
                      plugin::RunOutput& out) {
    if (!output.empty()) {
        if (!context.registry()) return Status::failure("no registry to write meshes with", output.string());
        if (auto ok = context.registry()->writeMesh(mesh, output, context); !ok) return ok;
        out.files.push_back(output);
        out.report["output"] = output.string();
    }
    const geom::MeshTopology topology = geom::analyseTopology(mesh);
    out.report["vertices"] = static_cast<std::int64_t>(mesh.vertexCount());
    out.report["triangles"] = static_cast<std::int64_t>(mesh.triangleCount());
    out.report["volume_mm3"] = geom::enclosedVolumeMm3(mesh);
    out.report["area_mm2"] = geom::surfaceAreaMm2(mesh);
    out.report["watertight"] = topology.watertight();
    out.report["boundary_edges"] = static_cast<std::int64_t>(topology.boundaryEdges);
    return Ok{};
}

std::unique_ptr<plugin::Command> addMeshNode(geom::TriangleMesh mesh, std::string name, const std::string& source) {
    auto shared = std::make_shared<const geom::TriangleMesh>(std::move(mesh));
    return std::make_unique<plugin::AddNodeCommand>(plugin::singleNode("mesh", std::move(name), {{"source", plugin::Value(source)}}, std::move(shared)));
}

}  // namespace isolab::spec
