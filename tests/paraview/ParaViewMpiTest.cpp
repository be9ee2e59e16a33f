// The Isolab plugin for ParaView (plugins/paraview) as users run it: `mpiexec -n N pvbatch --mpi
// --symmetric` over a data-synth volume, each rank extracting its piece from its ghosted extent, the
// pieces welded on rank 0 (tests/paraview/iso_mpi.py). The merged surface must be the mesh
// `isolab-cli iso` makes on one process: the same vertices and triangles after a canonical sort,
// watertight, the same area and volume. And the plugin must keep VTK 9.1 out of the ParaView process.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "MeshCompare.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"

using namespace isolab;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const fs::path kPlugin = fs::path(ISOLAB_PARAVIEW_BUILD_DIR) / "lib/isolab/paraview/IsolabParaView/IsolabParaView.so";

/// Runs the pvbatch script on @p ranks ranks (oversubscribed: more ranks than cores is fine).
test::ProcessRun runPvbatch(int ranks, const std::vector<std::string>& scriptArgs) {
    std::vector<std::string> args = {"--oversubscribe", "--bind-to", "none", "-n", std::to_string(ranks), "-x", "PYTHONPATH",
                                     ISOLAB_PVBATCH, "--mpi", "--symmetric", ISOLAB_PARAVIEW_SCRIPT, kPlugin.string()};
    args.insert(args.end(), scriptArgs.begin(), scriptArgs.end());
    // python3-paraview unpacked by scripts/build (it conflicts with python3-vtk9); Open MPI refuses
    // root unless told (CI containers run as root).
    return test::runProcess(ISOLAB_MPIEXEC, args,
                            {{"PYTHONPATH", ISOLAB_PYTHON3_PARAVIEW_DIR}, {"OMPI_ALLOW_RUN_AS_ROOT", "1"}, {"OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1"}});
}

void requirePlugin() {
    INFO("the plugin is built by scripts/build after the main tree (cmake -S plugins/paraview -B build/release/paraview ...)");
    REQUIRE(fs::exists(kPlugin));
    REQUIRE(fs::exists(fs::path(ISOLAB_PYTHON3_PARAVIEW_DIR) / "paraview/simple.py"));
}

/// A data-synth volume with the surface through every z-slab of 4 pieces, noise for ambiguous cells:
/// a NIfTI file (read out of core, slab by slab) or a DICOM series with gantry tilt and two missing
/// slices (read whole; its exact slice positions reach the isosurface through the field data).
fs::path phantom(bool dicom) {
    static test::TempDir dir;
    const fs::path p = dir / (dicom ? "ellipsoid-dicom" : "ellipsoid.nii");
    if (fs::exists(p)) return p;
    std::vector<std::string> args = {"ellipsoid", "-o", p.string(), "--dims", "46,42,37", "--spacing", "0.9,1.1,1.4", "--radii", "18,19,24", "--noise", "40"};
    if (dicom) args.insert(args.end(), {"--format", "dicom", "--tilt", "12", "--missing", "9,20"});
    auto r = test::runProcess(ISOLAB_SYNTH, args);
    INFO(r.err);
    REQUIRE(r.status == 0);
    return p;
}

}  // namespace

TEST_CASE("paraview plugin: links ParaView's VTK 9.2 and Isolab's VTK-free cores, never VTK 9.1", "[paraview]") {
    requirePlugin();
    for (const auto& library : {kPlugin, kPlugin.parent_path() / "libIsolabParaViewFilters.so"}) {
        CAPTURE(library);
        auto r = test::runProcess("ldd", {library.string()});
        REQUIRE(r.status == 0);
        CHECK_THAT(r.out, Contains("libisolab_cores.so"));
        CHECK_THAT(r.out, Contains("libvtkCommonCore-pv5.11.so"));
        CHECK_THAT(r.out, !Contains("libvtkCommonCore-9.1") && !Contains("libQt5"));
    }
}

TEST_CASE("paraview plugin: pvbatch over MPI merges to the one-process isolab-cli iso mesh", "[paraview]") {
    requirePlugin();
    const auto [dicom, ranks] = GENERATE(std::pair{false, 1}, std::pair{false, 2}, std::pair{false, 4}, std::pair{true, 3});
    CAPTURE(dicom, ranks);
    test::TempDir dir;
    const double level = 500;
    const fs::path reference = dir / "reference.ply", merged = dir / "merged.ply";
    auto cli = test::runProcess(ISOLAB_CLI, {"iso", phantom(dicom).string(), "--level", "500", "-o", reference.string()});
    INFO(cli.err);
    REQUIRE(cli.status == 0);
    const auto cliReport = nlohmann::json::parse(cli.out);
    auto run = runPvbatch(ranks, {phantom(dicom).string(), std::to_string(level), merged.string()});
    INFO(run.out + run.err);
    REQUIRE(run.status == 0);
    // Every rank extracted a piece with triangles in it.
    for (int r = 0; r < ranks; ++r) CHECK_THAT(run.out, Contains("rank " + std::to_string(r) + " of " + std::to_string(ranks) + ": piece of "));
    CHECK_THAT(run.out, !Contains(": piece of 0 triangles"));

    auto a = geom::readMesh(reference);
    auto b = geom::readMesh(merged);
    REQUIRE(a);
    REQUIRE(b);
    REQUIRE(a->triangles.size() > 1000);
    // Exactly the same vertices (float positions, bit for bit within 1e-9 mm) and triangles.
    const auto difference = test::compareMeshes(*a, *b, 1e-9);
    INFO(difference.text());
    CHECK(difference.identical());
    const auto topology = geom::analyseTopology(*b);
    CHECK(topology.watertight());
    CHECK(geom::surfaceAreaMm2(*b) == Approx(cliReport["area_mm2"].get<double>()).epsilon(1e-9));
    CHECK(geom::enclosedVolumeMm3(*b) == Approx(cliReport["volume_mm3"].get<double>()).epsilon(1e-9));
    // The plugin's mesh report (Isolab Mesh Report on rank 0) says the same.
    std::ifstream reportFile(merged.string() + ".json");
    const auto report = nlohmann::json::parse(reportFile);
    CHECK(report["ranks"].get<int>() == ranks);
    CHECK(report["watertight"].get<double>() == 1);
    CHECK(report["triangles"].get<double>() == double(a->triangles.size()));
    CHECK(report["volume_mm3"].get<double>() == Approx(cliReport["volume_mm3"].get<double>()).epsilon(1e-9));

    // The reader's geometry is isolab-cli info's: dims, spacing, origin, direction (LPS mm) in the
    // field data and on the image itself, and the geometry report's lines.
    auto info = test::runProcess(ISOLAB_CLI, {"info", phantom(dicom).string()});
    REQUIRE(info.status == 0);
    const auto expected = nlohmann::json::parse(info.out);
    const auto& g = report["geometry"];
    const auto isolabGeometry = g["isolab"].get<std::vector<double>>();
    REQUIRE(isolabGeometry.size() == 15);
    const auto wholeExtent = g["whole_extent"].get<std::vector<int>>();
    for (int a = 0; a < 3; ++a) {
        CAPTURE(a);
        CHECK(wholeExtent[std::size_t(2 * a + 1)] - wholeExtent[std::size_t(2 * a)] + 1 == expected["dims"][a].get<int>());
        CHECK(isolabGeometry[std::size_t(a)] == Approx(expected["spacing"][a].get<double>()).epsilon(1e-12));
        CHECK(isolabGeometry[std::size_t(3 + a)] == Approx(expected["origin"][a].get<double>()).margin(1e-9));
        CHECK(g["image_spacing"][a].get<double>() == isolabGeometry[std::size_t(a)]);
        CHECK(g["image_origin"][a].get<double>() == isolabGeometry[std::size_t(3 + a)]);
        for (int r = 0; r < 3; ++r) {
            // info lists the direction's columns (the unit steps of i, j, k); the field data is row-major.
            CHECK(isolabGeometry[std::size_t(6 + 3 * r + a)] == Approx(expected["direction"][a][r].get<double>()).margin(1e-12));
            CHECK(g["image_direction"][3 * r + a].get<double>() == isolabGeometry[std::size_t(6 + 3 * r + a)]);
        }
    }
    CHECK(g["slice_positions"].get<bool>() == dicom);  // the gapped series keeps its exact positions
    const std::string lines = g["report"].dump();
    CHECK_THAT(lines, Contains("spacing_mm") && Contains("origin_lps_mm") && Contains("direction"));
    if (dicom) CHECK_THAT(lines, Contains("uniform no") && Contains("gaps 2") && Contains("tilt 12"));
}

TEST_CASE("paraview plugin: a volume that does not exist is a clear error and a non-zero exit", "[paraview]") {
    requirePlugin();
    test::TempDir dir;
    auto run = runPvbatch(2, {(dir / "missing.nii").string(), "500", (dir / "merged.ply").string()});
    CHECK(run.status != 0);
    CHECK_THAT(run.out + run.err, Contains("missing.nii"));
    CHECK_FALSE(fs::exists(dir / "merged.ply"));
}
