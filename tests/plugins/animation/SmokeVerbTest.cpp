// Smoke (stable fluids with buoyancy, vorticity confinement and a source; the `smoke` verb) against
// analytic truth: a closed box without a source keeps its smoke, the projected velocity is
// divergence-free, smoke never enters an obstacle, a buoyant plume rises, 1 and 2 threads write the
// same bytes, and bad input fails with its message and nothing written.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "Fluid.h"
#include "RunProcess.h"
#include "SceneNodes.h"
#include "TempDir.h"
#include "isolab/geom/PngFile.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using namespace isolab::animation;
using Catch::Matchers::Contains;

namespace {

test::ProcessRun cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args); }

std::string bytesOf(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Σ dye and the dye-weighted mean height (grid axis @p up, m) of a solver's smoke.
std::pair<double, double> massAndHeight(const StableFluidSolver& solver, int up) {
    const MacGrid& g = solver.grid();
    double mass = 0, moment = 0;
    for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
            for (int i = 0; i < g.nx(); ++i) {
                const double d = solver.dye()[g.cellIndex(i, j, k)];
                mass += d;
                moment += d * g.cellCentre(i, j, k)[up];
            }
    return {mass, moment / mass};
}

}  // namespace

TEST_CASE("smoke: a closed box without a source keeps its smoke, stays divergence-free, and the hot blob rises", "[fluid][smoke]") {
    const bool threeD = GENERATE(false, true);
    CAPTURE(threeD);
    FluidGridSpec spec;
    spec.cells = threeD ? std::array<int, 3>{20, 20, 28} : std::array<int, 3>{48, 64, 1};
    spec.cellSize = 0.01;
    auto grid = MacGrid::create(spec);
    REQUIRE(grid);
    const int up = threeD ? 2 : 1;
    StableFluidOptions options;
    options.gravity = {0, 0, 0};
    options.smoke.temperatureAcceleration[up] = 1.0;  // m/s² per unit temperature
    options.smoke.vorticityConfinement = 0.2;
    auto solver = StableFluidSolver::create(std::move(*grid), options);
    REQUIRE(solver);
    // A hot, smoky ball, 8 cells above the floor, in the middle.
    const MacGrid& g = solver->grid();
    for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
            for (int i = 0; i < g.nx(); ++i) {
                const auto p = g.cellCentre(i, j, k);
                const double dx = p.x - 0.5 * g.nx() * 0.01, dy = threeD ? p.y - 0.1 : p.y - 0.08, dz = threeD ? p.z - 0.08 : 0.0;
                // Smooth (a Gaussian of 3 cells): trilinear interpolation then errs by O(h²), not
                // by a step's jump.
                solver->dye()[g.cellIndex(i, j, k)] = solver->temperature()[g.cellIndex(i, j, k)] = std::exp(-(dx * dx + dy * dy + dz * dz) / (0.03 * 0.03));
            }
    const auto [mass0, height0] = massAndHeight(*solver, up);
    for (int s = 0; s < 30; ++s) REQUIRE(solver->step(0.02));
    const auto [mass1, height1] = massAndHeight(*solver, up);
    CAPTURE(mass0, mass1, height0, height1, solver->lastProjection().maxDivergenceBefore, solver->lastProjection().maxDivergenceAfter);
    // Semi-Lagrangian advection is not conservative: the backtrace map of a swirling flow is not
    // volume-preserving (det(I − Δt∇u) = 1 + O(Δt²ω²)) and MacCormack's limiter clamps; measured
    // here 3.0 % (2-D) and 3.1 % (3-D) lost in 0.6 s, semi-Lagrangian alone 3.9 % and 4.0 %. A
    // wrong advection (a missed cell, a wall leak) loses or makes far more.
    CHECK(std::abs(mass1 - mass0) < 0.05 * mass0);
    // Buoyancy: the blob's centre rises (from rest, 0.6 s at up to 1 m/s² of lift: measured 3.4 cm).
    CHECK(height1 > height0 + 0.02);
    // The projection: the velocity is divergence-free (LDLT in 2-D; CG to 1e-8 in 3-D).
    CHECK(solver->lastProjection().maxDivergenceBefore > 1e-3);
    CHECK(solver->lastProjection().maxDivergenceAfter < (threeD ? 1e-6 : 1e-10) * solver->lastProjection().maxDivergenceBefore);
    CHECK(solver->grid().maxAbsDivergence() == solver->lastProjection().maxDivergenceAfter);
}

TEST_CASE("smoke verb: a plume rises round a sphere it never enters, the volumes read back, and 1 and 2 threads write the same bytes", "[animation][fluid][smoke][cli]") {
    test::TempDir dir;
    // A sphere of radius 50 mm at (120, 120, 180), over the emitter (a sphere of 40 mm at z = 50).
    plugin::Scene scene;
    REQUIRE(scene.reset({test::sceneNode(1, "group", "Scene", {}, {2}),
                         test::sceneNode(2, "primitive", "ball", {{"shape", std::string("sphere")}, {"radius", 50.0},
                                                                  {"transform", plugin::transformValue(geom::Transform::translate({120, 120, 180}))}})},
                        1, 10));
    const auto scenePath = dir.path() / "ball.scene.json";
    REQUIRE(plugin::saveScene(scene, scenePath));
    const auto volumes = dir.path() / "volumes";
    const std::vector<std::string> common{"smoke", scenePath.string(), "--cells", "24,24,32", "--cell", "10", "--source-radius", "40", "--frames", "7",
                                          "--fps", "6", "--dt", "0.05", "--vorticity", "0.2"};
    auto args = common;
    args.insert(args.end(), {"--volumes", volumes.string(), "-o", (dir.path() / "two.nrrd").string(), "--threads", "2"});
    const auto run = cli(args);
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(run.out);
    CHECK(report["dimension"] == 3);
    CHECK(report["obstacle_cells"].get<int>() > 200);  // 4/3 π 5³ ≈ 524 cells
    CHECK(report["max_divergence"].get<double>() < 1e-6);
    // The plume rises: the smoke's centre of mass goes up by more than two cells in one second.
    CHECK(report["centre_last_mm"][2].get<double>() > report["centre_first_mm"][2].get<double>() + 20);
    for (int f = 0; f < 7; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "density_%04d.nrrd", f);
        auto frame = volume::readVolume(volumes / name);
        INFO(name << ": " << frame.errorText());
        REQUIRE(frame);
        const volume::Volume& v = frame->volume;
        REQUIRE(v.dims() == volume::Dims{24, 24, 32});
        CHECK(v.geometry.spacingMm[0] == Approx(10));
        CHECK(v.geometry.originMm[2] == Approx(5));  // voxel (0, 0, 0) at the centre of cell (0, 0, 0)
        double inside = 0, total = 0;
        for (std::int64_t k = 0; k < 32; ++k)
            for (std::int64_t j = 0; j < 24; ++j)
                for (std::int64_t i = 0; i < 24; ++i) {
                    const double d = v.value(i, j, k);
                    total += d;
                    if (std::hypot(i * 10 + 5 - 120.0, j * 10 + 5 - 120.0, k * 10 + 5 - 180.0) < 50) inside = std::max(inside, std::abs(d));
                }
        CHECK(total > 0);
        CHECK(inside == 0);  // never any smoke in a cell of the obstacle
    }
    // Threads change nothing: the last frame, 1 thread against 2, byte for byte.
    args = common;
    args.insert(args.end(), {"-o", (dir.path() / "one.nrrd").string(), "--threads", "1"});
    const auto single = cli(args);
    INFO(single.err);
    REQUIRE(single.status == 0);
    CHECK(bytesOf(dir.path() / "one.nrrd") == bytesOf(dir.path() / "two.nrrd"));
}

TEST_CASE("smoke verb: 2-D images show the plume rising", "[animation][fluid][smoke][cli]") {
    test::TempDir dir;
    const auto images = dir.path() / "images";
    const auto run = cli({"smoke", "--cells", "32,48,1", "--cell", "10", "--source-radius", "40", "--frames", "6", "--fps", "5", "--images", images.string()});
    INFO(run.err);
    REQUIRE(run.status == 0);
    CHECK(nlohmann::json::parse(run.out)["dimension"] == 2);
    // The bright rows' mean height, rows counted from the bottom.
    auto height = [&](int f) {
        char name[32];
        std::snprintf(name, sizeof name, "density_%04d.png", f);
        auto image = geom::readPng(images / name, 1);
        REQUIRE(image);
        REQUIRE(image->width == 32);
        REQUIRE(image->height == 48);
        double sum = 0, moment = 0;
        for (int y = 0; y < image->height; ++y)
            for (int x = 0; x < image->width; ++x) {
                const double v = *image->at(x, y);
                sum += v;
                moment += v * (image->height - 1 - y);
            }
        REQUIRE(sum > 0);
        return moment / sum;
    };
    const double first = height(0), last = height(5);
    CAPTURE(first, last);
    CHECK(first == Approx(3.5).margin(0.3));  // the emitter: a disc of radius 4 cells, its centre 40 mm (row 3.5) up
    CHECK(last > first + 3);
    CHECK_FALSE(std::filesystem::exists(images / "density_0006.png"));
}

TEST_CASE("smoke verb: bad input fails with its message and writes nothing", "[animation][fluid][smoke][cli]") {
    struct Bad {
        std::vector<std::string> args;
        int status;
        std::string message;
    };
    const std::vector<Bad> table{
        {{"--cell", "-5"}, 2, "'cell' -5 is outside the range"},
        {{"--dt", "nan"}, 2, "'dt' needs a finite number"},
        {{"--viscosity", "-1"}, 2, "'viscosity' -1 is outside the range"},
        {{"--source-density", "inf"}, 2, "'source-density' needs a finite number"},
        {{"--origin", "nan,0,0"}, 2, "'origin' needs a finite number"},
        {{"--cells", "32.5,48,1"}, 2, "'cells' must be whole numbers"},
        {{"--cells", "1,48,1"}, 2, "'cells' must be whole numbers"},
        {{"--source-centre", "1000,100,5"}, 2, "'source-centre' lies outside the domain: the source spans 960 to 1040 mm along x, the domain 0 to 320 mm"},
        {{"--source-radius", "400"}, 2, "'source-radius' lies outside the domain"},
        {{"--source-radius", "1"}, 2, "'source' holds no free cell"},
        {{"--cells", "4096,4096,4096"}, 3, "4096 x 4096 x 4096 cells need"},
        {{"--max-memory", "1K"}, 3, "over the budget of 1.0 KiB"},
        {{"--inflow", "0,1e12,0"}, 3, "the fluid diverged at step 0"},
    };
    for (const Bad& bad : table) {
        test::TempDir dir;
        std::vector<std::string> args{"smoke", "--cells", "32,48,1", "--cell", "10", "--source-radius", "40", "--frames", "3",
                                      "-o", (dir.path() / "out.nrrd").string(), "--volumes", (dir.path() / "volumes").string(),
                                      "--images", (dir.path() / "new" / "images").string()};
        args.insert(args.end(), bad.args.begin(), bad.args.end());
        const auto run = cli(args);
        CAPTURE(bad.args, run.err);
        CHECK(run.status == bad.status);
        CHECK_THAT(run.err, Contains(bad.message));
        CHECK(std::filesystem::is_empty(dir.path()));  // no file, no frame, no folder, no temporary left
    }
    const auto nowhere = cli({"smoke", "--cells", "32,48,1"});
    CHECK(nowhere.status == 2);
    CHECK_THAT(nowhere.err, Contains("'output' is required (or --volumes, or --images)"));
}
