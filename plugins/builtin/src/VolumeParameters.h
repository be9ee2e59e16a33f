#pragma once
// What the built-in volume algorithms share: their common parameters (how a volume is read, the mesh
// post-processing, the mesh output), reading those values back into libvolume's options, progress
// through the run's context, and the mesh part of their JSON reports.
#include <chrono>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/volume/IsoPipeline.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::builtin {

using plugin::ParameterSpec;
using plugin::ParameterValues;

/// "input": the volume file or DICOM folder (the verbs' positional PATH).
ParameterSpec volumeInputParameter();
/// "output" (-o): a mesh file, .ply, .stl, .obj or .off; optional.
ParameterSpec meshOutputParameter();
/// series, volume (4-D index): which volume of a file or folder to read.
std::vector<ParameterSpec> volumeChoiceParameters();
/// threads, max-memory.
std::vector<ParameterSpec> resourceParameters();
/// smooth, decimate, largest: volume::MeshPostOptions.
std::vector<ParameterSpec> postProcessingParameters();

/// The table of @p groups, in order.
std::vector<ParameterSpec> concat(std::initializer_list<std::vector<ParameterSpec>> groups);

/// --max-memory as a budget; a size that does not parse is a parameterError (a usage error).
Result<volume::MemoryBudget> budgetOf(const ParameterValues& values, const std::string& owner);
/// The read options of volumeChoiceParameters and resourceParameters, progress through @p context.
Result<volume::ReadOptions> readOptionsOf(const ParameterValues& values, plugin::Context& context, const std::string& owner);
/// The post-processing of postProcessingParameters (checked by volume::checkMeshPostOptions).
Result<volume::MeshPostOptions> postOptionsOf(const ParameterValues& values, const std::string& owner);
/// A libvolume progress function reporting through @p context (false when it was cancelled).
volume::ProgressFn progressOf(plugin::Context& context);

/// The post-processing report: one entry per step run ({"largest": ..., "smooth": ..., "decimate": ...}).
nlohmann::json postReportJson(const volume::MeshPostReport& report);
/// triangles, vertices, area_mm2, volume_mm3, watertight, manifold, components, boundary_edges,
/// euler_characteristic, centroid_mm (null unless watertight): the mesh part of iso's and implicit's JSON.
nlohmann::json meshReportJson(const geom::TriangleMesh& mesh);
/// Writes @p mesh to the "output" parameter's file when it is given (format from its extension);
/// the seconds it took (0 without one), or the failure naming the file.
Result<double> writeMeshOutput(const geom::TriangleMesh& mesh, const ParameterValues& values, const std::string& owner);
/// Writes @p j indented, atomically (a failure leaves an existing file as it was).
Status writeJsonFile(const nlohmann::json& j, const std::filesystem::path& path);
/// The run's output with @p report as the context's JSON report.
Result<plugin::RunOutput> reportOutput(plugin::Context& context, const nlohmann::json& report);
/// "add-to-scene": also add the mesh to the document (the app's Preview; isolab-cli --scene FILE).
ParameterSpec addToSceneParameter();
/// The report, with the command adding @p mesh as a mesh node named @p name when "add-to-scene" is on.
Result<plugin::RunOutput> meshOutput(plugin::Context& context, const nlohmann::json& report, const ParameterValues& values,
                                     geom::TriangleMesh mesh, std::string name, const std::string& owner);
/// A failure carrying @p result's first error as one line (as the CLI prints it).
template <class T>
Result<plugin::RunOutput> failed(const Result<T>& result) {
    return Result<plugin::RunOutput>::failure(result.errorText());
}

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t);

}  // namespace isolab::builtin
