// volume.implicit (isolab-cli implicit SPEC.json): polygonises an implicit-surface spec
// (docs/implicit-spec.md), optionally blended with a volume's isosurface, and writes one mesh in
// LPS mm.
#include "ImplicitSpec.h"
#include "VolumeParameters.h"
#include "isolab/spec/SpecReader.h"
#include "isolab/volume/ImplicitPolygonise.h"

namespace isolab::builtin {

using nlohmann::json;
using namespace isolab::plugin;
namespace fs = std::filesystem;

namespace {

const char* kImplicitId = "volume.implicit";
constexpr double kDefaultResolutionMm = 0.5;

Result<RunOutput> invalid(const std::string& message) { return Result<RunOutput>::failure(message); }

Result<RunOutput> runImplicit(const ParameterValues& values, Context& context) {
    const fs::path specPath = values.getString("spec");
    const std::string specName = specPath.string();
    auto post = postOptionsOf(values, kImplicitId);
    if (!post) return Result<RunOutput>::failureFrom(post);
    auto budget = budgetOf(values, kImplicitId);
    if (!budget) return Result<RunOutput>::failureFrom(budget);
    const int threads = static_cast<int>(values.getInt("threads"));
    const auto start = Clock::now();

    auto specJson = spec::readSpecFile(specPath);  // "spec.json: not valid JSON: ...", like every spec
    if (!specJson) return invalid(specJson.errorText());
    auto spec = parseImplicitSpec(*specJson, specPath.parent_path());
    if (!spec) return invalid(specName + ": " + spec.errorText());
    const double resolutionMm =
        values.has("resolution") ? values.getDouble("resolution") : spec->resolutionMm.value_or(kDefaultResolutionMm);

    double loadSeconds = 0;
    if (spec->volume) {
        const auto loadStart = Clock::now();
        volume::ReadOptions options;
        options.budget = *budget;
        options.threads = threads;
        if (spec->volume->series) options.seriesUid = *spec->volume->series;
        options.progress = progressOf(context);
        auto loaded = volume::readVolume(spec->volume->path, options);
        if (!loaded) return invalid(loaded.errorText());
        volume::VolumeDistanceOptions distanceOptions;
        distanceOptions.level = spec->volume->level;
        distanceOptions.voxelSizeMm = resolutionMm;
        distanceOptions.bandMm = spec->volumeBlendMm;
        distanceOptions.threads = threads;
        distanceOptions.budget = *budget;
        auto distance = volume::volumeDistanceField(loaded->volume, distanceOptions);
        if (!distance) return invalid(specName + ": /volume: " + spec->volume->path.string() + ": " + distance.errorText());
        attachVolumeDistance(spec->root, *distance);
        loadSeconds = secondsSince(loadStart);
    }

    const auto polygoniseStart = Clock::now();
    const geom::ImplicitField field(spec->root, spec->level);
    volume::PolygoniseOptions options;
    options.resolutionMm = resolutionMm;
    options.narrowBand = values.getBool("narrow-band");
    options.threads = threads;
    options.budget = *budget;
    volume::PolygoniseStats stats;
    auto mesh = volume::polygoniseImplicit(field, options, &stats);
    if (!mesh) return invalid(specName + ": " + mesh.errorText());
    const double polygoniseSeconds = secondsSince(polygoniseStart);

    const auto postStart = Clock::now();
    json postReport = json::object();
    if (post->any()) {
        volume::MeshPostReport steps;
        auto processed = volume::postProcessMesh(std::move(*mesh), *post, &steps);
        if (!processed) return invalid(specName + ": " + processed.errorText());
        postReport = postReportJson(steps);
        mesh = std::move(processed);
    }
    const double postSeconds = secondsSince(postStart);

    auto writeSeconds = writeMeshOutput(*mesh, values, kImplicitId);
    if (!writeSeconds) return Result<RunOutput>::failureFrom(writeSeconds);
    json j = meshReportJson(*mesh);
    j["level"] = spec->level;
    j["resolution_mm"] = resolutionMm;
    j["narrow_band"] = options.narrowBand;
    j["bounds_mm"] = {{"min", {stats.boundsMm.min.x, stats.boundsMm.min.y, stats.boundsMm.min.z}},
                      {"max", {stats.boundsMm.max.x, stats.boundsMm.max.y, stats.boundsMm.max.z}}};
    j["grid_dims"] = stats.gridDims;
    j["samples"] = stats.samples;
    if (options.narrowBand) j["active_blocks"] = stats.activeBlocks;
    j["postprocess"] = postReport;
    j["seconds"] = {{"load", loadSeconds}, {"polygonise", polygoniseSeconds}, {"postprocess", postSeconds},
                    {"write", *writeSeconds}, {"total", secondsSince(start)}};
    if (values.has("output")) j["output"] = values.getString("output");
    return meshOutput(context, j, values, std::move(*mesh), fs::path(specName).stem().string(), kImplicitId);
}

}  // namespace

std::unique_ptr<Algorithm> implicitAlgorithm() {
    AlgorithmInfo info{
        kImplicitId, "Implicit Surface",
        "Polygonises an implicit-surface spec (blobby sources, CSG-like combinations, optional CT blend) into one mesh in LPS mm.",
        "Volume", "implicit", {"spec"},
        "Spec (full reference: docs/implicit-spec.md). A point p is inside where field(p) >= level.\n"
        "  {\"level\": 0.5, \"resolution\": 0.5,\n"
        "   \"sources\": [{\"type\": \"point\", \"centre\": [x,y,z], \"radius\": R, \"kernel\": K, \"strength\": 1},\n"
        "               {\"type\": \"ellipsoid\", \"centre\": [x,y,z], \"axes\": [a,b,c], \"kernel\": K},\n"
        "               {\"type\": \"segment\", \"endpoints\": [[x,y,z],[x,y,z]], \"radius\": R, \"kernel\": K}],\n"
        "   \"combine\": {\"op\": \"smooth-union\", \"blend\": 0.2, \"of\": [0, {\"op\": \"sum\", \"of\": [1, 2]}, \"volume\"]},\n"
        "   \"volume\": {\"path\": \"ct.nii.gz\", \"level\": 300, \"gain\": 1}}\n"
        "Kernels: blinn (exp(-a q^2), optional \"blobbiness\" a), wyvill (soft object, 0 beyond R; C(R/2) = 1/2),\n"
        "metaball (Nishimura, 0 beyond R), distance (R - r mm: use level 0). q = r/R; positions LPS mm.\n"
        "Operators: sum (blend), union (max), intersection (min), difference (first minus the rest: min(a, 2L - b)),\n"
        "smooth-union (polynomial smooth max, \"blend\" in field units). Leaves: a source index or \"volume\"\n"
        "(the volume's isosurface at its level as level + gain * signed distance in mm; path relative to the spec).\n"
        "Without \"combine\": the sum of all sources, united with the volume. Unknown keys are errors.\n"
        "Errors: one line naming the file and the JSON path, exit 3, nothing written.\n"
        "JSON keys: triangles, vertices, area_mm2, volume_mm3, watertight, manifold, components, euler_characteristic,\n"
        "level, resolution_mm, narrow_band, bounds_mm, grid_dims, samples, active_blocks, postprocess,\n"
        "seconds {load, polygonise, postprocess, write, total}, output."};
    std::vector<ParameterSpec> own{
        param::path("spec", PathRole::Input).withHelp("the implicit-surface spec (docs/implicit-spec.md)"),
        meshOutputParameter(),
        param::real("resolution")
            .withMinimum(0, true)
            .withUnits("mm")
            .withHelp("sample grid voxel size (default: the spec's \"resolution\", else 0.5)")
            .makeOptional(),
        param::boolean("narrow-band", false).withHelp("sample only 8^3-voxel blocks near the surface (OpenVDB) instead of a dense grid"),
        addToSceneParameter()};
    return makeAlgorithm(std::move(info), concat({own, postProcessingParameters(), resourceParameters()}), &runImplicit);
}

}  // namespace isolab::builtin
