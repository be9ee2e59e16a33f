// primitives.csg: read the spec strictly (nothing is computed or written for a bad one), mesh the
// tree, write the result with its error bound.
#include "CsgAlgorithm.h"

#include "CsgSpec.h"
#include "isolab/spec/MeshOutput.h"
#include "isolab/spec/SpecReader.h"

namespace isolab::primitives {

using namespace plugin;

namespace {

std::vector<ParameterSpec> csgParameters() {
    return {
        param::path("spec", PathRole::Input).withExtensions({".json"}).withHelp("the CSG spec (docs/csg-spec.md)"),
        param::path("output", PathRole::Output)
            .withExtensions({".ply", ".stl", ".obj", ".off"})
            .withShortName('o')
            .makeOptional()
            .withHelp("where to write the mesh (PLY, STL, OBJ or OFF; written atomically)"),
        param::real("voxel", 0.0)
            .withRange(0, 1000)
            .withUnits("mm")
            .withHelp("level-set voxel size; 0 uses the spec's voxel_mm. The error bound is sqrt(3)/2 of it"),
        param::boolean("add-to-scene", false).withHelp("also add the result to the document as a mesh node"),
    };
}

AlgorithmInfo csgInfo() {
    return {.id = "primitives.csg", .label = "CSG from spec",
            .summary = "Meshes a CSG tree of primitives, mesh files and sweeps (docs/csg-spec.md) through level sets.",
            .category = "Primitives", .verb = "csg", .positionals = {"spec"},
            .details = "JSON keys: spec, output, leaves, voxel_mm, error_bound_mm (the surface lies within it of the exact\n"
                       "combination), vertices, triangles, volume_mm3, area_mm2, watertight, boundary_edges, scene_changed.\n"
                       "A bad spec is one line naming the JSON path (exit 3, nothing written)."};
}

Result<RunOutput> runCsg(const ParameterValues& values, Context& context) {
    const std::string id = csgInfo().id;
    if (!values.has("output") && !values.getBool("add-to-scene"))
        return Result<RunOutput>::failure("nothing to do: give an output file (-o OUT.ply) or --add-to-scene", id);
    const std::filesystem::path specFile = values.getString("spec");
    auto json = spec::readSpecFile(specFile);
    if (!json) return Result<RunOutput>::failureFrom(json);
    auto spec = readCsgSpec(*json, specFile, context);
    if (!spec) return Result<RunOutput>::failureFrom(spec);
    if (!context.progress(0.1, "level sets")) return Result<RunOutput>::failure({cancelledDiagnostic(id)});

    geom::CsgTreeOptions options;
    options.csg.voxelSizeMm = values.getDouble("voxel") > 0 ? values.getDouble("voxel") : spec->voxelMm;
    options.chordErrorFraction = spec->chordErrorFraction;
    auto result = geom::meshFromCsgTree(*spec->root, options);
    if (!result) {
        std::vector<Diagnostic> diagnostics = result.diagnostics();
        for (auto& d : diagnostics) d.location = specFile.string() + ": /root" + (d.location.empty() ? "" : " (" + d.location + ")");
        return Result<RunOutput>::failure(std::move(diagnostics));
    }
    if (!context.progress(0.9, "writing")) return Result<RunOutput>::failure({cancelledDiagnostic(id)});

    RunOutput out;
    const std::filesystem::path output = values.has("output") ? values.getString("output") : std::string();
    if (auto ok = spec::writeAndReport(result->mesh, output, context, out); !ok) return Result<RunOutput>::failureFrom(ok);
    out.report["spec"] = specFile.string();
    out.report["leaves"] = static_cast<std::int64_t>(spec->leaves);
    out.report["voxel_mm"] = result->voxelSizeMm;
    out.report["error_bound_mm"] = result->errorBoundMm;
    if (values.getBool("add-to-scene")) out.command = spec::addMeshNode(std::move(result->mesh), specFile.stem().string(), id);
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeCsgAlgorithm() { return makeAlgorithm(csgInfo(), csgParameters(), runCsg); }

}  // namespace isolab::primitives
