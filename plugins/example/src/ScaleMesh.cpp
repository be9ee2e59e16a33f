// example.scale-mesh: read a mesh, scale it about its centroid (or bounds centre, or origin), write it.
#include "ScaleMesh.h"

#include <cmath>

#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/Registry.h"

namespace isolab::example {

using namespace plugin;

namespace {

// The parameter table (Mitsuba style: declared once, at the top; the GUI form, the CLI verb
// `isolab-cli scale-mesh`, its --help and validation all come from it).
std::vector<ParameterSpec> scaleMeshParameters() {
    return {
        param::path("input", PathRole::Input)
            .withExtensions({".ply", ".stl", ".obj", ".off"})
            .withHelp("the mesh to scale (PLY, STL, OBJ or OFF; any format a plugin imports)"),
        param::path("output", PathRole::Output)
            .withExtensions({".ply", ".stl", ".obj", ".off"})
            .withShortName('o')
            .withHelp("where to write the scaled mesh (written atomically)"),
        param::real("factor", 2.0)
            .withRange(0, 1e6, true, false)
            .withHelp("uniform scale factor (> 0; 1 leaves the mesh as it is)"),
        param::choice("about", {"centroid", "bounds", "origin"}, "centroid")
            .withHelp("the fixed point: the solid's centroid, the bounding-box centre or the LPS origin"),
        param::boolean("add-to-scene", false).withHelp("also add the scaled mesh to the document as a mesh node"),
    };
}

AlgorithmInfo scaleMeshInfo() {
    return {.id = "example.scale-mesh", .label = "Scale mesh",
            .summary = "Scales a mesh file uniformly about its centroid and writes it (the example plugin).",
            .category = "Mesh", .verb = "scale-mesh", .positionals = {"input"},
            .details = "JSON keys: input, output, factor, about, centre_mm, vertices, triangles, volume_before_mm3,\n"
                       "volume_after_mm3 (factor^3 times before), area_before_mm2, area_after_mm2 (factor^2 times before), scene_changed."};
}

Result<RunOutput> runScaleMesh(const ParameterValues& values, Context& context) {
    const std::string id = scaleMeshInfo().id;
    const std::filesystem::path input = values.getString("input");
    const std::filesystem::path output = values.getString("output");
    const double factor = values.getDouble("factor");
    const std::string about = values.getString("about");

    Result<geom::TriangleMesh> mesh = context.registry() ? context.registry()->readMesh(input, context)
                                                         : Result<geom::TriangleMesh>::failure("no registry to read meshes with", id);
    if (!mesh) return Result<RunOutput>::failureFrom(mesh);
    if (mesh->triangleCount() == 0) context.warn("the mesh has no triangles", input.string());

    const ScaleCentre which = about == "origin" ? ScaleCentre::Origin : about == "bounds" ? ScaleCentre::BoundsCentre : ScaleCentre::Centroid;
    const geom::Vec3d centre = scaleCentre(*mesh, which);
    const double volumeBefore = geom::enclosedVolumeMm3(*mesh);
    const double areaBefore = geom::surfaceAreaMm2(*mesh);
    if (!scaleMesh(*mesh, factor, centre, &context)) return Result<RunOutput>::failure({cancelledDiagnostic(id)});
    if (!context.progress(0.9, "writing")) return Result<RunOutput>::failure({cancelledDiagnostic(id)});
    if (auto ok = context.registry()->writeMesh(*mesh, output, context); !ok) return Result<RunOutput>::failureFrom(ok);
    context.progress(1.0, "done");

    RunOutput out;
    out.report["input"] = input.string();
    out.report["output"] = output.string();
    out.report["factor"] = factor;
    out.report["about"] = about;
    out.report["centre_mm"] = Vec3{centre.x, centre.y, centre.z};
    out.report["vertices"] = static_cast<std::int64_t>(mesh->vertexCount());
    out.report["triangles"] = static_cast<std::int64_t>(mesh->triangleCount());
    out.report["volume_before_mm3"] = volumeBefore;
    out.report["volume_after_mm3"] = geom::enclosedVolumeMm3(*mesh);
    out.report["area_before_mm2"] = areaBefore;
    out.report["area_after_mm2"] = geom::surfaceAreaMm2(*mesh);
    out.files.push_back(output);
    if (values.getBool("add-to-scene")) {
        auto shared = std::make_shared<const geom::TriangleMesh>(std::move(*mesh));
        out.command = std::make_unique<AddNodeCommand>(
            singleNode("mesh", output.stem().string(), {{"source", Value(id)}}, std::move(shared)));
    }
    return out;
}

}  // namespace

geom::Vec3d scaleCentre(const geom::TriangleMesh& mesh, ScaleCentre which) {
    switch (which) {
        case ScaleCentre::Origin: return {0, 0, 0};
        case ScaleCentre::BoundsCentre: {
            const geom::Bounds b = geom::bounds(mesh);
            return b.empty ? geom::Vec3d{0, 0, 0} : (b.min + b.max) * 0.5;
        }
        case ScaleCentre::Centroid: break;
    }
    return geom::enclosedCentroidMm(mesh);
}

bool scaleMesh(geom::TriangleMesh& mesh, double factor, const geom::Vec3d& centre, Context* context) {
    const std::size_t n = mesh.positions.size();
    constexpr std::size_t kChunk = 1 << 16;
    for (std::size_t begin = 0; begin < n; begin += kChunk) {
        if (context && !context->progress(0.9 * static_cast<double>(begin) / static_cast<double>(n), "scaling")) return false;
        const std::size_t end = std::min(n, begin + kChunk);
        for (std::size_t i = begin; i < end; ++i) {
            auto& p = mesh.positions[i];
            for (int c = 0; c < 3; ++c)
                p[c] = static_cast<float>(centre[c] + factor * (static_cast<double>(p[c]) - centre[c]));
        }
    }
    return true;
}

std::unique_ptr<Algorithm> makeScaleMeshAlgorithm() { return makeAlgorithm(scaleMeshInfo(), scaleMeshParameters(), runScaleMesh); }

}  // namespace isolab::example
