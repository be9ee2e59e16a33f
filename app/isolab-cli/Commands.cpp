// The verbs of isolab-cli. Each computes on its input and writes outputs atomically; errors are
// one line on stderr naming the file and the reason, with exit status 3 (2 for usage errors).
#include "Commands.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "Json.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/MeshPostProcess.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/StreamedIso.h"
#include "isolab/volume/SliceImage.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::cli {
using nlohmann::json;
namespace fs = std::filesystem;

void fail(const std::string& message) { std::cerr << "isolab-cli: " << message << "\n"; }

double parseNumber(const ParsedArgs& args, const std::string& name, double fallback) {
    auto v = args.get(name);
    if (!v) return fallback;
    try {
        std::size_t used = 0;
        const double d = std::stod(*v, &used);
        if (used != v->size() || !std::isfinite(d)) throw std::invalid_argument(name);
        return d;
    } catch (...) {
        throw UsageError{"--" + name + " needs a number, not '" + *v + "'"};
    }
}

int parseThreads(const ParsedArgs& args) {
    const double t = parseNumber(args, "threads", 0);
    if (t < 0 || t > 1024 || t != std::floor(t)) throw UsageError{"--threads needs a whole number from 0 (all cores) to 1024"};
    return static_cast<int>(t);
}

volume::MemoryBudget parseBudget(const ParsedArgs& args) {
    volume::MemoryBudget budget;
    if (auto v = args.get("max-memory")) {
        auto bytes = volume::parseMemorySize(*v);
        if (!bytes) throw UsageError{"--max-memory: " + bytes.errorText()};
        budget.bytes = *bytes;
    }
    return budget;
}

/// Progress on stderr, only when it is a terminal.
volume::ProgressFn terminalProgress() {
    if (!isatty(STDERR_FILENO)) return {};
    return [](double fraction, const char* stage) {
        std::fprintf(stderr, "\r%-12s %3d%%", stage, static_cast<int>(fraction * 100));
        if (fraction >= 1.0) std::fprintf(stderr, "\r%-20s\r", "");
        std::fflush(stderr);
        return true;
    };
}

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

volume::ReadOptions readOptions(const ParsedArgs& args) {
    volume::ReadOptions options;
    options.budget = parseBudget(args);
    options.threads = parseThreads(args);
    if (auto uid = args.get("series")) options.seriesUid = *uid;
    if (args.has("volume")) {
        const double n = parseNumber(args, "volume", -1);
        if (n < 0 || n > 1e9 || n != std::floor(n)) throw UsageError{"--volume needs a whole number from 0 (the first volume of a 4-D file)"};
        options.volumeIndex = static_cast<int>(n);
    }
    options.progress = terminalProgress();
    return options;
}

PostProcessing parsePostProcessing(const ParsedArgs& args) {
    PostProcessing p;
    const double smooth = parseNumber(args, "smooth", 0);
    if (smooth < 0 || smooth > 10000 || smooth != std::floor(smooth)) throw UsageError{"--smooth needs a whole number of iterations from 0 to 10000"};
    p.smoothIterations = static_cast<int>(smooth);
    if (args.has("decimate")) p.decimateFraction = parseNumber(args, "decimate", 1);
    p.largest = args.has("largest");
    if (auto ok = volume::checkMeshPostOptions(p); !ok) throw UsageError{ok.errorText()};
    return p;
}

json postReportJson(const volume::MeshPostReport& r) {
    json steps = json::object();
    if (r.largest) steps["largest"] = {{"triangles_before", r.largest->trianglesBefore}, {"triangles_after", r.largest->trianglesAfter}};
    if (r.smooth)
        steps["smooth"] = {{"method", "taubin"}, {"iterations", r.smooth->iterations}, {"volume_before_mm3", r.smooth->volumeBeforeMm3},
                           {"volume_after_mm3", r.smooth->volumeAfterMm3}};
    if (r.decimate)
        steps["decimate"] = {{"fraction", r.decimate->fraction}, {"triangles_before", r.decimate->trianglesBefore},
                             {"triangles_after", r.decimate->trianglesAfter}};
    return steps;
}

Result<geom::TriangleMesh> postProcess(geom::TriangleMesh mesh, const PostProcessing& p, nlohmann::json& report) {
    volume::MeshPostReport steps;
    auto out = volume::postProcessMesh(std::move(mesh), p, &steps);
    if (out) report = postReportJson(steps);
    return out;
}

json meshReportJson(const geom::TriangleMesh& mesh) {
    const geom::MeshTopology topology = geom::analyseTopology(mesh);
    const geom::Vec3d centroid = geom::enclosedCentroidMm(mesh);
    return {{"triangles", mesh.triangleCount()},
            {"vertices", mesh.vertexCount()},
            {"area_mm2", geom::surfaceAreaMm2(mesh)},
            {"volume_mm3", geom::enclosedVolumeMm3(mesh)},
            {"watertight", topology.watertight()},
            {"manifold", topology.manifold()},
            {"components", topology.components},
            {"boundary_edges", topology.boundaryEdges},
            {"euler_characteristic", topology.eulerCharacteristic},
            {"centroid_mm", topology.watertight() ? json::array({centroid.x, centroid.y, centroid.z}) : json(nullptr)}};
}

namespace {

OptionSpec volumeOption() {
    return {"volume", 0, true, "N", "4-D NIfTI, NRRD or MetaImage, or a 4-D DICOM series' phase: the 3-D volume to read, from 0 (info reports how many there are)"};
}

int runInfo(const ParsedArgs& args) {
    const fs::path path = args.positionals[0];
    auto loaded = volume::readVolume(path, readOptions(args));
    if (!loaded) {
        fail(loaded.errorText());
        return ExitInvalidInput;
    }
    json j = volumeInfoJson(*loaded);
    const auto& report = loaded->volume.report;
    j["volumes"] = report.volumeCount;
    j["volume_index"] = report.volumeIndex;
    std::string source = report.orientationSource;
    if (source.empty() && loaded->format == volume::VolumeFormat::DicomSeries) source = "ImageOrientationPatient";
    j["orientation_source"] = source.empty() ? json(nullptr) : json(source);
    std::cout << j.dump(2) << std::endl;
    return ExitOk;
}

int runIso(const ParsedArgs& args) {
    const fs::path path = args.positionals[0];
    const double level = parseNumber(args, "level", 0);
    volume::IsoMethod method = volume::IsoMethod::MC33;
    if (auto m = args.get("method")) {
        if (*m == "mc") method = volume::IsoMethod::MarchingCubes;
        else if (*m != "mc33") throw UsageError{"--method: '" + *m + "' is not one of mc, mc33"};
    }
    std::optional<geom::MeshFormat> format;
    if (auto out = args.get("output")) {
        auto f = geom::meshFormatFromPath(*out);
        if (!f) throw UsageError{"-o: " + f.errorText()};
        format = *f;
    }
    volume::IsoPipelineOptions pipeline;
    pipeline.post = parsePostProcessing(args);
    const volume::ReadOptions options = readOptions(args);
    volume::IsoOptions& iso = pipeline.iso;
    iso.level = level;
    iso.method = method;
    iso.normals = !args.has("no-normals");
    if (auto progress = terminalProgress()) pipeline.progress = [progress](double f, const char* stage) { return progress(f, stage); };
    // A volume over the memory budget is streamed from disk in slabs (uncompressed NIfTI, NRRD raw,
    // MetaImage raw); everything else is read whole.
    auto result = volume::isosurfacePipeline(path, options, pipeline);
    if (!result) {
        fail(result.errorText());
        return ExitInvalidInput;
    }
    const std::vector<std::string>& warnings = result->warnings;
    const bool streamed = result->streamed;
    const double loadSeconds = result->loadSeconds, extractSeconds = result->extractSeconds;
    const json postReport = postReportJson(result->post);
    auto mesh = std::move(result->mesh);

    double writeSeconds = 0;
    if (auto out = args.get("output")) {
        const auto writeStart = Clock::now();
        if (auto ok = geom::writeMesh(mesh, *out, *format); !ok) {
            fail(ok.errorText());
            return ExitInvalidInput;
        }
        writeSeconds = secondsSince(writeStart);
    }
    json j = meshReportJson(mesh);
    j["level"] = level;
    j["method"] = iso.method == volume::IsoMethod::MC33 ? "mc33" : "mc";
    j["streamed"] = streamed;
    j["postprocess"] = postReport;
    j["seconds"] = {{"load", loadSeconds}, {"extract", extractSeconds}, {"write", writeSeconds}};
    if (auto out = args.get("output")) j["output"] = *out;
    j["warnings"] = warnings;
    std::cout << j.dump(2) << std::endl;
    return ExitOk;
}

int runSlice(const ParsedArgs& args) {
    const fs::path path = args.positionals[0];
    const std::string axisName = args.get("axis").value_or("axial");
    volume::SliceAxis axis;
    if (axisName == "axial") axis = volume::SliceAxis::Axial;
    else if (axisName == "coronal") axis = volume::SliceAxis::Coronal;
    else if (axisName == "sagittal") axis = volume::SliceAxis::Sagittal;
    else throw UsageError{"--axis must be axial, coronal or sagittal, not '" + axisName + "'"};
    const std::string out = *args.get("output");
    if (fs::path(out).extension() != ".png") throw UsageError{"-o must name a .png file"};
    auto loaded = volume::readVolume(path, readOptions(args));
    if (!loaded) {
        fail(loaded.errorText());
        return ExitInvalidInput;
    }
    const volume::Volume& v = loaded->volume;
    const auto extent = volume::patientExtentAlong(v, volume::sliceAxisNormal(axis));
    const double position = parseNumber(args, "position", 0.5 * (extent[0] + extent[1]));
    // Default window: CT soft tissue for HU data, else the full range.
    const auto range = v.range();
    const bool ct = !v.isColour() && (range[0] <= -900 || (v.metadata.count("Modality") && v.metadata.at("Modality") == "CT"));
    // Colour images: every channel's full 8-bit range (the colours as stored).
    const double window = parseNumber(args, "window", v.isColour() ? 255.0 : ct ? 400.0 : std::max(range[1] - range[0], 1e-6));
    const double levelValue = parseNumber(args, "wl", v.isColour() ? 127.5 : ct ? 40.0 : 0.5 * (range[0] + range[1]));
    auto image = volume::reslice(v, axis, position, parseNumber(args, "pixel-size", 0));
    if (!image) {
        fail(path.string() + ": " + image.errorText());
        return ExitInvalidInput;
    }
    if (auto ok = volume::writeSlicePng(*image, window, levelValue, out); !ok) {
        fail(ok.errorText());
        return ExitInvalidInput;
    }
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
    std::cout << j.dump(2) << std::endl;
    return ExitOk;
}

}  // namespace

namespace {
std::vector<Verb>& registeredVerbs() {
    static std::vector<Verb> registered;
    return registered;
}
}  // namespace

VerbRegistration::VerbRegistration(Verb verb) { registeredVerbs().push_back(std::move(verb)); }

std::vector<Verb> verbs() {
    std::vector<Verb> all{
        {{"info", "Reads a volume (NIfTI, NRRD, MetaImage or a DICOM folder) and prints its geometry report as JSON.",
          {"PATH"}, {seriesOption(), volumeOption(), threadsOption(), maxMemoryOption()},
          "JSON keys (docs/info-json.md): format, dims, spacing, origin, direction (rows: LPS directions of i, j, k),\n"
          "scalar_type, range, geometry {uniform, tilt_degrees, nominal_slice_spacing_mm, per_slice_positions, gaps,\n"
          "spacing_histogram}, warnings, volumes, volume_index, orientation_source, and for DICOM folders\n"
          "series [{uid, description, modality, slices, rows, columns}] and selected_series."},
         [](const ParsedArgs& a) { return runInfo(a); }},
        {{"iso", "Extracts the isosurface at a level (marching cubes) in patient LPS mm and optionally writes it.",
          {"PATH"},
          {{"level", 0, true, "L", "iso value in the data's units (HU for CT)", true},
           {"output", 'o', true, "OUT", "write the mesh: .ply (binary), .stl (binary), .obj or .off"},
           seriesOption(), volumeOption(), threadsOption(), maxMemoryOption(),
           {"method", 0, true, "M", "mc33 (default: Marching Cubes 33, topology of the trilinear interpolant) or mc (Lorensen & Cline)"},
           {"no-normals", 0, false, "", "skip gradient normals"},
           smoothOption(), decimateOption(), largestOption()},
          "A volume larger than --max-memory is streamed from disk in slabs (uncompressed .nii, raw .nrrd/.nhdr,\n"
          "raw .mha/.mhd) with the same result as in memory. Post-processing runs after extraction: --largest,\n"
          "then --smooth, then --decimate; each keeps a watertight mesh watertight.\n"
          "JSON keys: level, method, streamed, triangles, vertices, area_mm2, volume_mm3, watertight, manifold,\n"
          "components, boundary_edges, euler_characteristic, centroid_mm, postprocess, seconds {load, extract, write},\n"
          "output, warnings."},
         [](const ParsedArgs& a) { return runIso(a); }},
        {{"slice", "Writes one slice as an 8-bit PNG (RGB for colour images) in true physical proportions (radiological convention).",
          {"PATH"},
          {{"output", 'o', true, "OUT.png", "the PNG to write", true},
           {"axis", 0, true, "AXIS", "axial (default), coronal or sagittal"},
           {"position", 0, true, "MM", "LPS coordinate along the axis normal (default: the middle)"},
           {"window", 0, true, "W", "display window (default: 400 for CT, 255 for colour images, else the data range)"},
           {"wl", 0, true, "L", "display level (default: 40 for CT, 127.5 for colour images, else mid-range)"},
           {"pixel-size", 0, true, "MM", "output pixel size (default: the finest in-plane spacing)"},
           seriesOption(), volumeOption(), threadsOption(), maxMemoryOption()},
          "Axial: screen right = patient left, down = posterior. Coronal: right = left, down = inferior.\n"
          "Sagittal: right = posterior, down = inferior."},
         [](const ParsedArgs& a) { return runSlice(a); }},
    };
    all.insert(all.end(), registeredVerbs().begin(), registeredVerbs().end());
    std::sort(all.begin() + 3, all.end(), [](const Verb& a, const Verb& b) { return a.spec.name < b.spec.name; });
    return all;
}

// Exceptions used for usage errors are caught by main (see main.cpp).
int runVerb(const Verb& verb, const ParsedArgs& args) {
    try {
        return verb.run(args);
    } catch (const UsageError& e) {
        fail(e.message);
        std::cerr << "run 'isolab-cli " << verb.spec.name << " --help' for usage\n";
        return ExitUsage;
    }
}

}  // namespace isolab::cli
