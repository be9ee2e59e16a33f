// volume.info, volume.iso and volume.slice: isolab-cli's info, iso and slice verbs as parameter
// tables and run functions. Each computes on its input and writes its output atomically; a failure
// is one diagnostic naming the file and the reason (isolab-cli: exit 3), a bad value a parameter
// error (exit 2).
#include <algorithm>
#include <sstream>

#include "VolumeInfoJson.h"
#include "VolumeParameters.h"
#include "isolab/builtin/BuiltinAlgorithms.h"
#include "isolab/geom/AtomicFile.h"
#include "isolab/volume/SliceImage.h"

namespace isolab::builtin {

using nlohmann::json;
using namespace isolab::plugin;
namespace fs = std::filesystem;

namespace {

// --- info ------------------------------------------------------------------------------------------

const char* kInfoId = "volume.info";

Result<RunOutput> runInfo(const ParameterValues& values, Context& context) {
    auto options = readOptionsOf(values, context, kInfoId);
    if (!options) return Result<RunOutput>::failureFrom(options);
    auto loaded = volume::readVolume(values.getString("input"), *options);
    if (!loaded) return failed(loaded);
    json j = volumeInfoJson(*loaded);
    const auto& report = loaded->volume.report;
    j["volumes"] = report.volumeCount;
    j["volume_index"] = report.volumeIndex;
    std::string source = report.orientationSource;
    if (source.empty() && loaded->format == volume::VolumeFormat::DicomSeries) source = "ImageOrientationPatient";
    j["orientation_source"] = source.empty() ? json(nullptr) : json(source);
    if (values.has("output")) {
        const fs::path out = values.getString("output");
        if (auto ok = writeJsonFile(j, out); !ok) return Result<RunOutput>::failureFrom(ok);
    }
    return reportOutput(context, j);
}

std::unique_ptr<Algorithm> infoAlgorithm() {
    AlgorithmInfo info{kInfoId, "Volume Information", "Reads a volume (NIfTI, NRRD, MetaImage or a DICOM folder) and prints its geometry report as JSON.",
                       "Volume", "info", {"input"},
                       "JSON keys (docs/info-json.md): format, dims, spacing, origin, direction (rows: LPS directions of i, j, k),\n"
                       "scalar_type, range, geometry {uniform, tilt_degrees, nominal_slice_spacing_mm, per_slice_positions, gaps,\n"
                       "spacing_histogram}, warnings, volumes, volume_index, orientation_source, and for DICOM folders\n"
                       "series [{uid, description, modality, slices, rows, columns}] and selected_series."};
    ParameterSpec output = param::path("output", PathRole::Output)
                               .withShortName('o')
                               .withExtensions({".json"})
                               .withHelp("also write the report to this file (as printed, indented)")
                               .makeOptional();
    return makeAlgorithm(std::move(info), concat({{volumeInputParameter(), output}, volumeChoiceParameters(), resourceParameters()}),
                         &runInfo);
}

// --- iso -------------------------------------------------------------------------------------------

const char* kIsoId = "volume.iso";

/// "12.5" rather than "12.500000": the level in a node name.
std::string levelText(double level) {
    std::ostringstream s;
    s << level;
    return s.str();
}

}  // namespace

ParameterSpec pieceParameter();  // PieceAlgorithms.cpp
Result<RunOutput> runIsoPiece(const ParameterValues& values, Context& context, const std::string& owner);

namespace {

Result<RunOutput> runIso(const ParameterValues& values, Context& context) {
    if (values.has("piece")) {
        if (values.getString("path") == "sparse")
            return Result<RunOutput>::failure({parameterError("path", "pieces are extracted on the dense engine (--path sparse needs the whole volume)", kIsoId)});
        return runIsoPiece(values, context, kIsoId);
    }
    const fs::path path = values.getString("input");
    const double level = values.getDouble("level");
    auto post = postOptionsOf(values, kIsoId);
    if (!post) return Result<RunOutput>::failureFrom(post);
    auto options = readOptionsOf(values, context, kIsoId);
    if (!options) return Result<RunOutput>::failureFrom(options);
    volume::IsoPipelineOptions pipeline;
    pipeline.post = *post;
    volume::IsoOptions& iso = pipeline.iso;
    iso.level = level;
    iso.method = values.getString("method") == "mc" ? volume::IsoMethod::MarchingCubes : volume::IsoMethod::MC33;
    iso.normals = values.getBool("normals");
    const std::string pathName = values.getString("path");
    pipeline.path = pathName == "dense" ? volume::IsoPath::Dense : pathName == "sparse" ? volume::IsoPath::Sparse : volume::IsoPath::Auto;
    pipeline.progress = progressOf(context);
    // A volume over the memory budget is streamed from disk in slabs (uncompressed NIfTI, NRRD raw,
    // MetaImage raw); everything else is read whole.
    auto result = volume::isosurfacePipeline(path, *options, pipeline);
    if (!result) return failed(result);

    auto writeSeconds = writeMeshOutput(result->mesh, values, kIsoId);
    if (!writeSeconds) return Result<RunOutput>::failureFrom(writeSeconds);
    json j = meshReportJson(result->mesh);
    j["level"] = level;
    j["method"] = iso.method == volume::IsoMethod::MC33 ? "mc33" : "mc";
    j["streamed"] = result->streamed;
    j["path"] = {{"asked", pathName},
                 {"taken", volume::isoPathName(result->path.taken)},
                 {"active_bricks_percent", 100 * result->path.activeBrickFraction},
                 {"sampled_bricks", result->path.sampledBricks},
                 {"report", result->path.line}};
    if (result->path.taken == volume::IsoPath::Sparse) j["path"]["grid_bytes"] = result->path.gridBytes;
    j["postprocess"] = postReportJson(result->post);
    j["seconds"] = {{"load", result->loadSeconds}, {"extract", result->extractSeconds}, {"write", *writeSeconds}};
    if (values.has("output")) j["output"] = values.getString("output");
    j["warnings"] = result->warnings;
    return meshOutput(context, j, values, std::move(result->mesh), path.filename().string() + " at " + levelText(level), kIsoId);
}

std::unique_ptr<Algorithm> isoAlgorithm() {
    AlgorithmInfo info{kIsoId, "Isosurface", "Extracts the isosurface at a level (marching cubes) in patient LPS mm and optionally writes it.",
                       "Volume", "iso", {"input"},
                       "A volume larger than --max-memory is streamed from disk in slabs (uncompressed .nii, raw .nrrd/.nhdr,\n"
                       "raw .mha/.mhd) with the same result as in memory. Post-processing runs after extraction: --largest,\n"
                       "then --smooth, then --decimate; each keeps a watertight mesh watertight.\n"
                       "--piece I/N writes piece I of N (I from 0) as a piece file for 'merge', reading only its slices of a\n"
                       "raw file; its JSON keys: piece {index, count}, layers, dims, level, method, triangles, vertices,\n"
                       "shared_vertices, output, seconds {extract, write}.\n"
                       "--path chooses the engine (the same triangles either way); the report's 'path' says which ran and why.\n"
                       "JSON keys: level, method, streamed, path {asked, taken, active_bricks_percent, sampled_bricks, report, grid_bytes},\n"
                       "triangles, vertices, area_mm2, volume_mm3, watertight, manifold,\n"
                       "components, boundary_edges, euler_characteristic, centroid_mm, postprocess, seconds {load, extract, write},\n"
                       "output, warnings."};
    std::vector<ParameterSpec> own{
        param::real("level").withLabel("Level").withHelp("iso value in the data's units (HU for CT)"),
        meshOutputParameter(),
        param::choice("method", {"mc33", "mc"}, "mc33")
            .withHelp("mc33: Marching Cubes 33 (the topology of the trilinear interpolant); mc: Lorensen & Cline"),
        param::boolean("normals", true).withHelp("gradient normals on the vertices"),
        param::choice("path", {"auto", "dense", "sparse"}, "auto")
            .withHelp("dense: the MC33 engine; sparse: the same cells over an OpenVDB grid of the volume (the same triangles); auto: the faster (dense in memory)"),
        addToSceneParameter(), pieceParameter()};
    return makeAlgorithm(std::move(info),
                         concat({{volumeInputParameter()}, own, volumeChoiceParameters(), resourceParameters(), postProcessingParameters()}),
                         &runIso);
}

// --- slice -----------------------------------------------------------------------------------------

const char* kSliceId = "volume.slice";

Result<RunOutput> runSlice(const ParameterValues& values, Context& context) {
    const fs::path path = values.getString("input");
    const std::string axisName = values.getString("axis");
    const volume::SliceAxis axis = axisName == "coronal"    ? volume::SliceAxis::Coronal
                                   : axisName == "sagittal" ? volume::SliceAxis::Sagittal
                                                            : volume::SliceAxis::Axial;
    const std::string out = values.getString("output");
    auto options = readOptionsOf(values, context, kSliceId);
    if (!options) return Result<RunOutput>::failureFrom(options);
    auto loaded = volume::readVolume(path, *options);
    if (!loaded) return failed(loaded);
    const volume::Volume& v = loaded->volume;
    const auto extent = volume::patientExtentAlong(v, volume::sliceAxisNormal(axis));
    auto given = [&](const char* name, double fallback) { return values.has(name) ? values.getDouble(name) : fallback; };
    const double position = given("position", 0.5 * (extent[0] + extent[1]));
    // Default window: CT soft tissue for HU data, else the full range.
    const auto range = v.range();
    const bool ct = !v.isColour() && (range[0] <= -900 || (v.metadata.count("Modality") && v.metadata.at("Modality") == "CT"));
    // Colour images: every channel's full 8-bit range (the colours as stored).
    const double window = given("window", v.isColour() ? 255.0 : ct ? 400.0 : std::max(range[1] - range[0], 1e-6));
    const double levelValue = given("wl", v.isColour() ? 127.5 : ct ? 40.0 : 0.5 * (range[0] + range[1]));
    auto image = volume::reslice(v, axis, position, values.getDouble("pixel-size"));
    if (!image) return Result<RunOutput>::failure(path.string() + ": " + image.errorText());
    if (auto ok = volume::writeSlicePng(*image, window, levelValue, out); !ok) return failed(ok);
    const auto labels = volume::sliceAxisLabels(axis);
    json j{{"output", out},
           {"axis", axisName},
           {"position_mm", position},
           {"extent_mm", {extent[0], extent[1]}},
           {"width", image->width},
           {"height", image->height},
           {"pixel_size_mm", image->pixelSizeMm},
           {"window", window},
           {"level", levelValue},
           {"labels", {{"left", labels[0]}, {"right", labels[1]}, {"top", labels[2]}, {"bottom", labels[3]}}}};
    return reportOutput(context, j);
}

std::unique_ptr<Algorithm> sliceAlgorithm() {
    AlgorithmInfo info{kSliceId, "Slice Image",
                       "Writes one slice as an 8-bit PNG (RGB for colour images) in true physical proportions (radiological convention).",
                       "Volume", "slice", {"input"},
                       "Axial: screen right = patient left, down = posterior. Coronal: right = left, down = inferior.\n"
                       "Sagittal: right = posterior, down = inferior."};
    std::vector<ParameterSpec> own{
        param::path("output", PathRole::Output).withShortName('o').withExtensions({".png"}).withHelp("the PNG to write"),
        param::choice("axis", {"axial", "coronal", "sagittal"}, "axial").withHelp("the slice orientation"),
        param::real("position").withUnits("mm").withHelp("LPS coordinate along the axis normal (default: the middle)").makeOptional(),
        param::real("window")
            .withHelp("display window (default: 400 for CT, 255 for colour images, else the data range)")
            .makeOptional(),
        param::real("wl").withHelp("display level (default: 40 for CT, 127.5 for colour images, else mid-range)").makeOptional(),
        param::real("pixel-size", 0.0).withMinimum(0).withUnits("mm").withHelp("output pixel size (0: the finest in-plane spacing)")};
    return makeAlgorithm(std::move(info), concat({{volumeInputParameter()}, own, volumeChoiceParameters(), resourceParameters()}),
                         &runSlice);
}

}  // namespace

std::unique_ptr<Algorithm> implicitAlgorithm();  // ImplicitAlgorithm.cpp
void registerSegmentationAlgorithms(Registrar& registrar);  // SegmentationAlgorithms.cpp
std::vector<std::string> segmentationVerbs();
void registerDicomNetworkAlgorithms(Registrar& registrar);  // DicomNetworkAlgorithms.cpp
std::vector<std::string> dicomNetworkVerbs();
std::unique_ptr<Algorithm> mergeAlgorithm();  // PieceAlgorithms.cpp
std::vector<std::string> pieceVerbs();

void registerBuiltinAlgorithms(Registrar& registrar) {
    registrar.addAlgorithm(infoAlgorithm());
    registrar.addAlgorithm(isoAlgorithm());
    registrar.addAlgorithm(sliceAlgorithm());
    registrar.addAlgorithm(implicitAlgorithm());
    registerSegmentationAlgorithms(registrar);
    registerDicomNetworkAlgorithms(registrar);
    registrar.addAlgorithm(mergeAlgorithm());
}

std::vector<std::string> builtinVerbs() {
    std::vector<std::string> verbs{"info", "iso", "slice", "implicit"};
    for (const auto& v : segmentationVerbs()) verbs.push_back(v);
    for (const auto& v : dicomNetworkVerbs()) verbs.push_back(v);
    for (const auto& v : pieceVerbs()) verbs.push_back(v);
    return verbs;
}

std::vector<std::string> fixedCliVerbs() { return {"help", "plugins", "run"}; }

void addBuiltinAlgorithms(PluginHost& host) {
    Registrar builtins(kBuiltinOwner);
    registerBuiltinAlgorithms(builtins);
    ISOLAB_CHECK(host.registry().add(std::move(builtins)).ok());
    std::vector<std::string> reserved = fixedCliVerbs();
    for (const auto& verb : builtinVerbs()) reserved.push_back(verb);
    host.registry().reserveVerbs(reserved);
}

}  // namespace isolab::builtin
