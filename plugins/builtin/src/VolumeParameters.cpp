// The built-in volume algorithms' shared parameters, their values as libvolume options, and the
// mesh part of their reports.
#include "VolumeParameters.h"

#include <algorithm>
#include <climits>

#include "isolab/geom/AtomicFile.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/spec/MeshOutput.h"

namespace isolab::builtin {

using nlohmann::json;
using namespace isolab::plugin;

ParameterSpec volumeInputParameter() {
    return param::path("input", PathRole::Input)
        .withLabel("Volume")
        .withHelp("the volume: .nii, .nii.gz, .hdr/.img, .nrrd, .nhdr, .mha, .mhd, or a folder of DICOM files");
}

ParameterSpec meshOutputParameter() {
    return param::path("output", PathRole::Output)
        .withShortName('o')
        .withExtensions({".ply", ".stl", ".obj", ".off"})
        .withHelp("write the mesh (.ply and .stl binary)")
        .makeOptional();
}

std::vector<ParameterSpec> volumeChoiceParameters() {
    return {param::text("series")
                .withLabel("DICOM series")
                .withHelp("DICOM folder: the SeriesInstanceUID to read (default: the series with most slices)")
                .makeOptional(),
            param::integer("volume")
                .withLabel("Volume of a 4-D file")
                .withMinimum(0)
                .withHelp("4-D NIfTI, NRRD or MetaImage, or a 4-D DICOM series' phase: the 3-D volume to read, from 0 "
                          "(info reports how many there are)")
                .makeOptional()};
}

std::vector<ParameterSpec> resourceParameters() {
    return {param::integer("threads", 0).withRange(0, 1024).withHelp("worker threads (0: all cores)"),
            param::text("max-memory")
                .withLabel("Memory budget")
                .withHelp("memory budget, e.g. 2G or 512M (default: available physical memory)")
                .makeOptional()};
}

std::vector<ParameterSpec> postProcessingParameters() {
    return {param::integer("smooth", 0).withRange(0, 10000).withHelp("volume-preserving Taubin smoothing, N iterations"),
            param::real("decimate", 1.0)
                .withRange(0, 1, true, false)
                .withHelp("quadric-error decimation to this fraction of the triangles (1: none)"),
            param::boolean("largest", false).withHelp("keep only the largest connected component (by area)")};
}

std::vector<ParameterSpec> concat(std::initializer_list<std::vector<ParameterSpec>> groups) {
    std::vector<ParameterSpec> all;
    for (const auto& g : groups) all.insert(all.end(), g.begin(), g.end());
    return all;
}

Result<volume::MemoryBudget> budgetOf(const ParameterValues& values, const std::string& owner) {
    volume::MemoryBudget budget;
    if (values.has("max-memory")) {
        auto bytes = volume::parseMemorySize(values.getString("max-memory"));
        if (!bytes) return Result<volume::MemoryBudget>::failure({parameterError("max-memory", bytes.errorText(), owner)});
        budget.bytes = *bytes;
    }
    return budget;
}

volume::ProgressFn progressOf(Context& context) {
    return [&context](double fraction, const char* stage) { return context.progress(fraction, stage ? stage : ""); };
}

Result<volume::ReadOptions> readOptionsOf(const ParameterValues& values, Context& context, const std::string& owner) {
    auto budget = budgetOf(values, owner);
    if (!budget) return Result<volume::ReadOptions>::failureFrom(budget);
    volume::ReadOptions options;
    options.budget = *budget;
    options.threads = static_cast<int>(values.getInt("threads"));
    if (values.has("series")) options.seriesUid = values.getString("series");
    // Past the last volume either way: the reader names how many there are.
    if (values.has("volume")) options.volumeIndex = static_cast<int>(std::min<std::int64_t>(values.getInt("volume"), INT_MAX));
    options.progress = progressOf(context);
    return options;
}

Result<volume::MeshPostOptions> postOptionsOf(const ParameterValues& values, const std::string& owner) {
    volume::MeshPostOptions post;
    post.smoothIterations = static_cast<int>(values.getInt("smooth"));
    post.decimateFraction = values.getDouble("decimate");
    post.largest = values.getBool("largest");
    if (auto ok = volume::checkMeshPostOptions(post); !ok) return Result<volume::MeshPostOptions>::failure(ok.errorText(), owner);
    return post;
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

Result<double> writeMeshOutput(const geom::TriangleMesh& mesh, const ParameterValues& values, const std::string& owner) {
    if (!values.has("output")) return 0.0;
    const auto start = Clock::now();
    const std::string& output = values.getString("output");
    auto format = geom::meshFormatFromPath(output);
    if (!format) return Result<double>::failure({parameterError("output", format.errorText(), owner)});
    if (auto ok = geom::writeMesh(mesh, output, *format); !ok) return Result<double>::failure(ok.errorText());
    return secondsSince(start);
}

Status writeJsonFile(const json& j, const std::filesystem::path& path) {
    AtomicFile file(path);
    if (auto ok = file.open(); !ok) return ok;
    const std::string text = j.dump(2) + "\n";
    file.write(text.data(), text.size());
    return file.commit();
}

Result<RunOutput> reportOutput(Context& context, const json& report) {
    context.setReportJson(report.dump());
    return RunOutput{};
}

ParameterSpec addToSceneParameter() {
    return param::boolean("add-to-scene", false).withHelp("also add the mesh to the document as a mesh node (with --scene FILE)");
}

Result<RunOutput> meshOutput(Context& context, const json& report, const ParameterValues& values, geom::TriangleMesh mesh,
                             std::string name, const std::string& owner) {
    context.setReportJson(report.dump());
    RunOutput out;
    if (values.getBool("add-to-scene")) out.command = spec::addMeshNode(std::move(mesh), std::move(name), owner);
    return out;
}

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace isolab::builtin
