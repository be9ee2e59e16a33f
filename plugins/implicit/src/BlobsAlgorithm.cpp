// implicit.blobs: blobs, metaballs and soft objects from point sources, blended with each other and
// optionally with a volume's isosurface (course notes 8.3.1, 8.3.2), polygonised by the project's
// isosurface engine (volume/ImplicitPolygonise.h).
#include "BlobsAlgorithm.h"

#include <cmath>

#include "isolab/spec/MeshOutput.h"
#include "isolab/volume/ImplicitPolygonise.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::implicit {

using namespace plugin;

namespace {

constexpr const char* kId = "implicit.blobs";

std::vector<ParameterSpec> blobsParameters() {
    return {
        param::choice("kernel", {"wyvill", "metaball", "blinn", "distance"}, "wyvill")
            .withHelp("field of each source: wyvill (soft object, 0 beyond R, 1/2 at R/2), metaball (Nishimura, 0 beyond R), "
                      "blinn (blobby, exp(-a q^2)), distance (R - r mm; use level 0)"),
        param::doubleList("sources", std::vector<double>{-6, 0, 0, 10, 6, 0, 0, 10})
            .withListShape(4)
            .withUnits("mm")
            .withHelp("point sources: x,y,z,R for each (LPS mm; R the radius of influence)"),
        param::doubleList("strengths", std::vector<double>{})
            .withHelp("one strength per source, multiplying its field (empty: all 1; negative: a source that carves)"),
        param::real("blobbiness", 1.0).withMinimum(0, true).withHelp("Blinn's a: how fast a blinn source falls off"),
        param::real("level", 0.5).withHelp("the surface is where the field equals this level (inside: above it)"),
        param::choice("combine", {"sum", "union", "smooth-union"}, "sum")
            .withHelp("how the sources combine: sum (blend, the classic blobby object), union (max), smooth-union"),
        param::real("blend", 0.2).withMinimum(0, true).withHelp("smooth-union blend width, in field units (keep it below 4 x level)"),
        param::boolean("with-volume", false)
            .withHelp("unite the blobs with the isosurface of a volume: --volume-file, else the scene's volume node (the open CT)"),
        param::path("volume-file", PathRole::Input).makeOptional().withHelp("the volume file or DICOM folder to blend with"),
        param::real("volume-level", 300.0).withHelp("the volume's iso value (its units: HU for CT)"),
        param::real("volume-blend", 0.0).withMinimum(0).withHelp("smooth blend of the blobs into the volume surface, field units (0: plain union)"),
        param::real("resolution", 0.5).withRange(0.01, 100).withUnits("mm").withHelp("voxel size of the sample grid"),
        param::boolean("narrow-band", false).withHelp("sample only 8^3-voxel blocks near the surface (OpenVDB) instead of a dense grid"),
        param::path("output", PathRole::Output)
            .withExtensions({".ply", ".stl", ".obj", ".off"})
            .withShortName('o')
            .makeOptional()
            .withHelp("where to write the mesh (PLY, STL, OBJ or OFF; written atomically)"),
        param::boolean("add-to-scene", false).withHelp("also add the mesh to the document as a mesh node"),
    };
}

AlgorithmInfo blobsInfo() {
    return {.id = kId, .label = "Implicit surface",
            .summary = "Blobs, metaballs or soft objects from point sources, blended with each other and optionally with a volume's isosurface "
                       "(course notes 8.3).",
            .category = "Implicit surfaces", .verb = "blobs", .positionals = {},
            .details = "Example: isolab-cli blobs --sources=-6,0,0,10,6,0,0,10 --kernel wyvill --level 0.5 -o blobs.ply\n"
                       "A point p is inside where the field is at least the level; one Wyvill source of radius R alone gives a sphere of\n"
                       "radius R/2 at level 0.5. The JSON spec of isolab-cli implicit describes the same fields (and ellipsoids, segments).\n"
                       "JSON keys: output, vertices, triangles, volume_mm3, area_mm2, watertight, boundary_edges, sources, grid_dims, samples,\n"
                       "volume (the volume blended with, when any), scene_changed."};
}

/// The volume to blend with: --volume-file, else the scene's first volume node (its loaded volume
/// when the host attached one, else its file).
Result<std::shared_ptr<const volume::Volume>> blendVolume(const ParameterValues& values, Context& context, std::string& name) {
    using R = Result<std::shared_ptr<const volume::Volume>>;
    std::string path = values.has("volume-file") ? values.getString("volume-file") : std::string();
    std::string series;
    if (path.empty()) {
        const Scene* scene = context.scene();
        const Node* node = nullptr;
        if (scene)
            for (NodeId id : scene->node(scene->rootId()).children)
                if (scene->node(id).type == "volume") {
                    node = &scene->node(id);
                    break;
                }
        if (!node) return R::failure("--with-volume needs a volume: give --volume-file, or a scene (--scene DOC.json; the app's open volume)", kId);
        name = node->name;
        if (node->volume) return node->volume;
        const Value* p = node->property("path");
        const Value* s = node->property("series");
        if (p && std::holds_alternative<std::string>(*p)) path = std::get<std::string>(*p);
        if (s && std::holds_alternative<std::string>(*s)) series = std::get<std::string>(*s);
        if (path.empty()) return R::failure("the scene's volume node names no file (property 'path')", kId);
    }
    if (name.empty()) name = std::filesystem::path(path).filename().string();
    volume::ReadOptions options;
    options.seriesUid = series;
    options.progress = [&context](double fraction, const char*) { return context.progress(0.3 * fraction, "reading the volume"); };
    auto loaded = volume::readVolume(path, options);
    if (!loaded) return R::failureFrom(loaded);
    return std::make_shared<const volume::Volume>(std::move(loaded->volume));
}

Result<RunOutput> runBlobs(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    if (!values.has("output") && !values.getBool("add-to-scene"))
        return R::failure("nothing to do: give an output file (-o OUT.ply) or --add-to-scene", kId);
    auto field = blobsField(values);
    if (!field) return R::failureFrom(field);
    volume::PolygoniseOptions options;
    options.resolutionMm = values.getDouble("resolution");
    options.narrowBand = values.getBool("narrow-band");
    volume::PolygoniseStats stats;
    std::string volumeName;
    Result<geom::TriangleMesh> mesh = geom::TriangleMesh{};
    if (values.getBool("with-volume")) {
        auto blend = blendVolume(values, context, volumeName);
        if (!blend) return R::failureFrom(blend);
        if (!context.progress(0.35, "blending with the volume")) return R::failure({cancelledDiagnostic(kId)});
        mesh = volume::uniteWithVolumeSurface(**blend, values.getDouble("volume-level"), *field, values.getDouble("volume-blend"), options);
    } else {
        if (!context.progress(0.1, "polygonising")) return R::failure({cancelledDiagnostic(kId)});
        mesh = volume::polygoniseImplicit(*field, options, &stats);
    }
    if (!mesh) return R::failure(mesh.errorText(), kId);
    if (!context.progress(0.9, "writing")) return R::failure({cancelledDiagnostic(kId)});
    RunOutput out;
    const std::filesystem::path output = values.has("output") ? values.getString("output") : std::string();
    if (auto ok = spec::writeAndReport(*mesh, output, context, out); !ok) return R::failureFrom(ok);
    out.report["sources"] = static_cast<std::int64_t>(values.getList("sources").size() / 4);
    if (!volumeName.empty()) out.report["volume"] = volumeName;
    else {
        out.report["grid_dims"] = std::vector<double>{double(stats.gridDims[0]), double(stats.gridDims[1]), double(stats.gridDims[2])};
        out.report["samples"] = static_cast<std::int64_t>(stats.samples);
    }
    if (values.getBool("add-to-scene"))
        out.command = spec::addMeshNode(std::move(*mesh), volumeName.empty() ? "Blobs" : "Blobs + " + volumeName, kId);
    context.progress(1.0, "done");
    return out;
}

}  // namespace

Result<geom::ImplicitField> blobsField(const ParameterValues& values) {
    using R = Result<geom::ImplicitField>;
    const auto kernel = geom::implicitKernelFromName(values.getString("kernel"));
    if (!kernel) return R::failure("unknown kernel '" + values.getString("kernel") + "'", std::string(kId) + ": kernel");
    const std::vector<double>& sources = values.getList("sources");
    const std::vector<double>& strengths = values.getList("strengths");
    if (sources.empty()) return R::failure("needs at least one source (x,y,z,R)", std::string(kId) + ": sources");
    const std::size_t count = sources.size() / 4;
    if (!strengths.empty() && strengths.size() != count)
        return R::failure("needs one strength per source (" + std::to_string(count) + "), got " + std::to_string(strengths.size()),
                          std::string(kId) + ": strengths");
    std::vector<geom::ImplicitNode> leaves;
    for (std::size_t i = 0; i < count; ++i) {
        geom::ImplicitSource source;
        source.shape = geom::SourceShape::Point;
        source.kernel = *kernel;
        source.centreMm = {sources[4 * i], sources[4 * i + 1], sources[4 * i + 2]};
        source.radiusMm = sources[4 * i + 3];
        source.strength = strengths.empty() ? 1.0 : strengths[i];
        source.blobbiness = values.getDouble("blobbiness");
        if (auto problem = geom::validateSource(source))
            return R::failure("source " + std::to_string(i + 1) + ": " + *problem, std::string(kId) + ": sources");
        leaves.push_back(geom::ImplicitNode::leaf(source));
    }
    const std::string combine = values.getString("combine");
    const geom::ImplicitOp op = combine == "union" ? geom::ImplicitOp::Union : combine == "smooth-union" ? geom::ImplicitOp::SmoothUnion
                                                                                                        : geom::ImplicitOp::Sum;
    geom::ImplicitNode root = leaves.size() == 1 ? std::move(leaves.front())
                              : op == geom::ImplicitOp::SmoothUnion
                                  ? geom::ImplicitNode::combine(op, std::move(leaves), values.getDouble("blend"))
                                  : geom::ImplicitNode::combine(op, std::move(leaves));
    return geom::ImplicitField(std::move(root), values.getDouble("level"));
}

std::unique_ptr<Algorithm> makeBlobsAlgorithm() { return makeAlgorithm(blobsInfo(), blobsParameters(), runBlobs); }

}  // namespace isolab::implicit
