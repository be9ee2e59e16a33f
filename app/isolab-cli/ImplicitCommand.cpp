// isolab-cli implicit SPEC.json: polygonises an implicit-surface spec (docs/implicit-spec.md),
// optionally blended with a volume's isosurface, and writes one mesh in LPS mm.
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "ImplicitSpec.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/MeshPostProcess.h"
#include "isolab/spec/SpecReader.h"
#include "isolab/volume/ImplicitPolygonise.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kDefaultResolutionMm = 0.5;

int invalid(const std::string& message) {
    fail(message);
    return ExitInvalidInput;
}

int runImplicit(const ParsedArgs& args) {
    const fs::path specPath = args.positionals[0];
    const std::string specName = specPath.string();
    std::optional<geom::MeshFormat> format;
    if (auto out = args.get("output")) {
        auto f = geom::meshFormatFromPath(*out);
        if (!f) throw UsageError{"-o: " + f.errorText()};
        format = *f;
    }
    std::optional<double> resolution;
    if (args.has("resolution")) {
        resolution = parseNumber(args, "resolution", kDefaultResolutionMm);
        if (!(*resolution > 0)) throw UsageError{"--resolution needs a positive number of mm"};
    }
    const PostProcessing postSteps = parsePostProcessing(args);
    const int threads = parseThreads(args);
    const volume::MemoryBudget budget = parseBudget(args);
    const auto start = Clock::now();

    auto specJson = spec::readSpecFile(specPath);  // "spec.json: not valid JSON: ...", like every spec
    if (!specJson) return invalid(specJson.errorText());
    auto spec = parseImplicitSpec(*specJson, specPath.parent_path());
    if (!spec) return invalid(specName + ": " + spec.errorText());
    const double resolutionMm = resolution.value_or(spec->resolutionMm.value_or(kDefaultResolutionMm));

    double loadSeconds = 0;
    if (spec->volume) {
        const auto loadStart = Clock::now();
        volume::ReadOptions options;
        options.budget = budget;
        options.threads = threads;
        if (spec->volume->series) options.seriesUid = *spec->volume->series;
        options.progress = terminalProgress();
        auto loaded = volume::readVolume(spec->volume->path, options);
        if (!loaded) return invalid(loaded.errorText());
        volume::VolumeDistanceOptions distanceOptions;
        distanceOptions.level = spec->volume->level;
        distanceOptions.voxelSizeMm = resolutionMm;
        distanceOptions.bandMm = spec->volumeBlendMm;
        distanceOptions.threads = threads;
        distanceOptions.budget = budget;
        auto distance = volume::volumeDistanceField(loaded->volume, distanceOptions);
        if (!distance) return invalid(specName + ": /volume: " + spec->volume->path.string() + ": " + distance.errorText());
        attachVolumeDistance(spec->root, *distance);
        loadSeconds = secondsSince(loadStart);
    }

    const auto polygoniseStart = Clock::now();
    const geom::ImplicitField field(spec->root, spec->level);
    volume::PolygoniseOptions options;
    options.resolutionMm = resolutionMm;
    options.narrowBand = args.has("narrow-band");
    options.threads = threads;
    options.budget = budget;
    volume::PolygoniseStats stats;
    auto mesh = volume::polygoniseImplicit(field, options, &stats);
    if (!mesh) return invalid(specName + ": " + mesh.errorText());
    const double polygoniseSeconds = secondsSince(polygoniseStart);

    const auto postStart = Clock::now();
    json post = json::object();
    if (postSteps.any()) {
        auto processed = postProcess(std::move(*mesh), postSteps, post);
        if (!processed) return invalid(specName + ": " + processed.errorText());
        mesh = std::move(processed);
    }
    const double postSeconds = secondsSince(postStart);

    double writeSeconds = 0;
    if (auto out = args.get("output")) {
        const auto writeStart = Clock::now();
        if (auto ok = geom::writeMesh(*mesh, *out, *format); !ok) return invalid(ok.errorText());
        writeSeconds = secondsSince(writeStart);
    }
    json j = meshReportJson(*mesh);
    j["level"] = spec->level;
    j["resolution_mm"] = resolutionMm;
    j["narrow_band"] = options.narrowBand;
    j["bounds_mm"] = {{"min", {stats.boundsMm.min.x, stats.boundsMm.min.y, stats.boundsMm.min.z}},
                      {"max", {stats.boundsMm.max.x, stats.boundsMm.max.y, stats.boundsMm.max.z}}};
    j["grid_dims"] = stats.gridDims;
    j["samples"] = stats.samples;
    if (options.narrowBand) j["active_blocks"] = stats.activeBlocks;
    j["postprocess"] = post;
    j["seconds"] = {{"load", loadSeconds}, {"polygonise", polygoniseSeconds}, {"postprocess", postSeconds},
                    {"write", writeSeconds}, {"total", secondsSince(start)}};
    if (auto out = args.get("output")) j["output"] = *out;
    std::cout << j.dump(2) << std::endl;
    return ExitOk;
}

const VerbRegistration registration{Verb{
    {"implicit",
     "Polygonises an implicit-surface spec (blobby sources, CSG-like combinations, optional CT blend) into one mesh in LPS mm.",
     {"SPEC.json"},
     {{"output", 'o', true, "OUT", "write the mesh: .ply (binary), .stl (binary), .obj or .off"},
      {"resolution", 0, true, "MM", "sample grid voxel size (default: the spec's \"resolution\", else 0.5)"},
      {"narrow-band", 0, false, "", "sample only 8^3-voxel blocks near the surface (OpenVDB) instead of a dense grid"},
      smoothOption(), decimateOption(), largestOption(),
      threadsOption(), maxMemoryOption()},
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
     "seconds {load, polygonise, postprocess, write, total}, output."},
    &runImplicit}};

}  // namespace
}  // namespace isolab::cli
