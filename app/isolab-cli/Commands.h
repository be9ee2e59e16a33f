#pragma once
#include <chrono>
#include <string>
#include <vector>

#include "Args.h"
#include "isolab/volume/IsoPipeline.h"
#include <nlohmann/json.hpp>

#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::cli {

enum ExitCode { ExitOk = 0, ExitUsage = 2, ExitInvalidInput = 3 };

/// Thrown inside a verb for a bad option value; runVerb turns it into exit status 2.
struct UsageError {
    std::string message;
};

// Shared by the verbs (also those in other files).
void fail(const std::string& message);  ///< "isolab-cli: message" on stderr
double parseNumber(const ParsedArgs& args, const std::string& name, double fallback);
int parseThreads(const ParsedArgs& args);
volume::MemoryBudget parseBudget(const ParsedArgs& args);
volume::ProgressFn terminalProgress();  ///< empty unless stderr is a terminal
volume::ReadOptions readOptions(const ParsedArgs& args);  ///< --series, --threads, --max-memory
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t);
/// Options shared by verbs that read a volume (functions, so registrations in other files can use
/// them during static initialisation).
inline OptionSpec seriesOption() {
    return {"series", 0, true, "UID", "DICOM folder: the SeriesInstanceUID to read (default: the series with most slices)"};
}
inline OptionSpec threadsOption() { return {"threads", 0, true, "N", "worker threads (default 0: all cores)"}; }
inline OptionSpec maxMemoryOption() {
    return {"max-memory", 0, true, "SIZE", "memory budget, e.g. 2G or 512M (default: available physical memory)"};
}

/// --largest, --smooth N, --decimate F: applied in that order after a mesh is made (iso, implicit),
/// by the one pipeline (volume/IsoPipeline.h) the application uses too.
using PostProcessing = volume::MeshPostOptions;
PostProcessing parsePostProcessing(const ParsedArgs& args);  ///< throws UsageError
/// The post-processing report as JSON: one entry per step run ({"largest": ..., "smooth": ..., "decimate": ...}).
nlohmann::json postReportJson(const volume::MeshPostReport& report);
/// Runs the steps (volume::postProcessMesh); `report` gets postReportJson of what ran.
Result<geom::TriangleMesh> postProcess(geom::TriangleMesh mesh, const PostProcessing& steps, nlohmann::json& report);
inline OptionSpec smoothOption() { return {"smooth", 0, true, "N", "volume-preserving Taubin smoothing, N iterations"}; }
inline OptionSpec decimateOption() {
    return {"decimate", 0, true, "F", "quadric-error decimation to the fraction F of the triangles, in (0, 1]"};
}
inline OptionSpec largestOption() { return {"largest", 0, false, "", "keep only the largest connected component (by area)"}; }

/// triangles, vertices, area_mm2, volume_mm3, watertight, manifold, components, boundary_edges,
/// euler_characteristic, centroid_mm (null unless watertight): the mesh part of iso's and implicit's JSON.
nlohmann::json meshReportJson(const geom::TriangleMesh& mesh);

struct Verb {
    VerbSpec spec;
    int (*run)(const ParsedArgs& args);
};

/// Every verb: the built-in ones (Commands.cpp) and those registered from other files, by name.
std::vector<Verb> verbs();

/// Registers a verb from its own file:  static const VerbRegistration reg{{spec...}, &run};
struct VerbRegistration {
    explicit VerbRegistration(Verb verb);
};

}  // namespace isolab::cli

namespace isolab::cli {
/// Runs a verb, turning usage errors inside it into exit status 2.
int runVerb(const Verb& verb, const ParsedArgs& args);
}  // namespace isolab::cli
