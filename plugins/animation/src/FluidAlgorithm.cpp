// animation.fluid (verb `fluid`): a free-surface liquid (FLIP) in a tank with the scene's objects as
// obstacles, its surface extracted every frame by the isosurface engine (libvolume's MC33) and
// written as a mesh sequence or baked into the document. Parameter table at the top, then the run.
#include "AnimationAlgorithms.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "Fluid.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/MemoryBudget.h"
#include "isolab/volume/Volume.h"

namespace isolab::animation {

using namespace plugin;

namespace {

constexpr const char* kId = "animation.fluid";

std::vector<ParameterSpec> fluidParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".json"}).makeOptional()
            .withHelp("a document scene whose visible objects are obstacles in the tank; without it, the document (--scene DOC.json), or none"),
        param::vec3("tank", Vec3{1000, 500, 600}).withMinimum(0, true).withUnits("mm").withHelp("the tank's size (x, y, z; z up)"),
        param::vec3("origin", Vec3{0, 0, 0}).withUnits("mm").withHelp("the tank's lowest corner"),
        param::real("cell", 25.0).withMinimum(0, true).withUnits("mm").withHelp("the grid's cell size"),
        param::vec3("liquid", Vec3{400, 500, 400}).withMinimum(0, true).withUnits("mm")
            .withHelp("the liquid's box at the start, from the tank's lowest corner (a dam break: a column against the -x wall)"),
        param::integer("frames", 48).withRange(1, 100000).withHelp("frames, the initial state included"),
        param::real("fps", 24.0).withRange(0, 1000, true).withUnits("1/s").withHelp("frames per second"),
        param::real("flip-ratio", 0.95).withRange(0, 1).withHelp("the FLIP share of the particle update (1: pure FLIP, 0: pure PIC)"),
        param::path("output", PathRole::Output).withExtensions({".ply", ".stl", ".obj", ".off"}).withShortName('o').makeOptional()
            .withHelp("the last frame's liquid surface (written atomically)"),
        param::path("sequence", PathRole::Output).makeOptional().withHelp("a folder: every frame's surface as frame_0000.ply, frame_0001.ply, ..."),
        param::text("max-memory").makeOptional().withHelp("memory budget for the grid, the particles and the surfaces, e.g. 2G (default: available physical memory)"),
        param::integer("threads", 0).withRange(0, 1024).withHelp("threads of the solver and the surface extraction (0: all cores); the result does not depend on it"),
        param::boolean("add-to-scene", false)
            .withHelp("add the frames' surfaces to the document, one shown at a time, scrubbed in the Timeline (one undo step)"),
    };
}

AlgorithmInfo fluidInfo() {
    return {.id = kId, .label = "Liquid",
            .summary = "Simulates a free-surface liquid (FLIP) in a tank around the scene's objects; its surface each frame by the isosurface engine.",
            .category = "Animation", .verb = "fluid", .positionals = {"input"},
            .details = "Incompressible: pressure projection on a MAC grid with a sparse solver, free surface p = 0, gravity -z, no-slip walls.\n"
                       "Obstacles: sphere and box primitives exactly, other objects by their bounding boxes (with a warning).\n"
                       "JSON keys: cells, particles, obstacle_cells, frames, liquid_cells_first, liquid_cells_last, volume_first_mm3, volume_last_mm3, seconds."};
}

Result<RunOutput> runFluid(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    const auto t0 = std::chrono::steady_clock::now();
    if (!values.has("output") && !values.has("sequence") && !values.getBool("add-to-scene"))
        return R::failure({parameterError("output", "is required (or --sequence, or --add-to-scene): where the surfaces go", kId)});
    std::optional<Scene> loaded;
    auto chosen = inputScene(values, context, loaded);
    if (!chosen) return R::failureFrom(chosen);
    const Scene* scene = *chosen;
    auto memory = memoryBudgetOption(values, kId);
    if (!memory) return R::failureFrom(memory);
    const std::size_t budget = *memory;
    const Vec3 tank = values.getVec3("tank"), origin = values.getVec3("origin"), liquid = values.getVec3("liquid");
    const double cell = values.getDouble("cell");
    FluidGridSpec spec;
    for (int a = 0; a < 3; ++a) {
        const double n = std::round(tank[static_cast<std::size_t>(a)] / cell);
        if (n < 2 || n > 4096) return R::failure({parameterError("cell", "gives " + std::to_string(static_cast<long long>(n)) + " cells along an axis (2 to 4096)", kId)});
        spec.cells[static_cast<std::size_t>(a)] = static_cast<int>(n);
    }
    spec.cellSize = cell * kMetresPerMm;
    spec.origin = {origin[0] * kMetresPerMm, origin[1] * kMetresPerMm, origin[2] * kMetresPerMm};
    spec.memoryBudgetBytes = budget;
    for (auto& wall : spec.walls) wall.type = WallType::NoSlip;
    auto grid = MacGrid::create(spec);
    if (!grid) return R::failureFrom(grid);

    // Obstacles: spheres and boxes exactly, other objects by their bounding boxes.
    auto obstacles = markSceneObstacles(scene, *grid, context, kId);
    if (!obstacles) return R::failureFrom(obstacles);
    const std::size_t obstacleCells = *obstacles;
    FlipOptions options;
    options.gravity = {0, 0, -9.81};
    options.flipRatio = values.getDouble("flip-ratio");
    options.threads = static_cast<int>(values.getInt("threads"));
    auto solver = FlipSolver::create(std::move(*grid), options);
    if (!solver) return R::failureFrom(solver);
    const std::size_t particles = solver->addLiquidBox(spec.origin, {spec.origin.x + liquid[0] * kMetresPerMm, spec.origin.y + liquid[1] * kMetresPerMm,
                                                                     spec.origin.z + liquid[2] * kMetresPerMm});
    if (particles == 0) return R::failure({parameterError("liquid", "holds no free cell of the tank: nothing to simulate", kId)});

    const int frames = static_cast<int>(values.getInt("frames"));
    const double fps = values.getDouble("fps");
    volume::IsoOptions iso;
    iso.threads = static_cast<int>(values.getInt("threads"));
    std::vector<geom::TriangleMesh> surfaces;
    std::vector<std::size_t> liquidCells;
    double surfaceBytes = 0;
    for (int f = 0; f < frames; ++f) {
        // Steps of at most one cell per step (CFL 1) at the particles' speed plus what gravity adds.
        for (double remaining = f > 0 ? 1 / fps : 0; remaining > 1e-12;) {
            double fastest = 0;
            for (const auto& v : solver->velocities()) fastest = std::max(fastest, geom::length(v));
            const double dt = std::min(remaining, spec.cellSize / (fastest + std::sqrt(9.81 * spec.cellSize)));
            if (auto ok = solver->step(dt); !ok) return R::failure(ok.errorText() + " (frame " + std::to_string(f) + "); nothing was written", kId);
            remaining -= dt;
        }
        if (!context.progress(static_cast<double>(f) / frames, "frame " + std::to_string(f + 1) + " of " + std::to_string(frames)))
            return R::failure({cancelledDiagnostic(kId)});
        auto density = particleDensityGrid(*solver);
        if (!density) return R::failureFrom(density);
        // A layer of empty nodes all round, so the surface closes where liquid touches the walls.
        const std::array<std::int64_t, 3> d{density->dims[0], density->dims[1], density->dims[2]};
        auto voxels = volume::Volume::allocate({d[0] + 2, d[1] + 2, d[2] + 2}, volume::ScalarType::Float32);
        if (!voxels) return R::failureFrom(voxels);
        float* v = voxels->dataAs<float>();
        std::fill(v, v + voxels->voxelCount(), 0.0f);
        for (std::int64_t k = 0; k < d[2]; ++k)
            for (std::int64_t j = 0; j < d[1]; ++j)
                for (std::int64_t i = 0; i < d[0]; ++i) v[voxels->index(i + 1, j + 1, k + 1)] = density->values[static_cast<std::size_t>(i + d[0] * (j + d[1] * k))];
        const double spacing = density->spacing / kMetresPerMm;
        voxels->geometry.spacingMm = {spacing, spacing, spacing};
        voxels->geometry.originMm = {density->origin.x / kMetresPerMm - spacing, density->origin.y / kMetresPerMm - spacing, density->origin.z / kMetresPerMm - spacing};
        iso.level = density->isoLevel;
        auto surface = volume::extractIsosurface(*voxels, iso);
        if (!surface) return R::failureFrom(surface);
        surfaceBytes += static_cast<double>(surface->vertexCount() * 24 + surface->triangleCount() * 12);
        if (surfaceBytes > static_cast<double>(budget))
            return R::failure("the surfaces of " + std::to_string(f + 1) + " frames already need " + volume::formatBytes(static_cast<std::uint64_t>(surfaceBytes)) +
                                  ", over the memory budget: fewer frames or a coarser --cell",
                              kId);
        surfaces.push_back(std::move(*surface));
        liquidCells.push_back(solver->liquidCellCount());
    }

    RunOutput out;
    out.report["cells"] = static_cast<std::int64_t>(spec.cells[0]) * spec.cells[1] * spec.cells[2];
    out.report["particles"] = static_cast<std::int64_t>(particles);
    out.report["obstacle_cells"] = static_cast<std::int64_t>(obstacleCells);
    out.report["frames"] = static_cast<std::int64_t>(frames);
    out.report["liquid_cells_first"] = static_cast<std::int64_t>(liquidCells.front());
    out.report["liquid_cells_last"] = static_cast<std::int64_t>(liquidCells.back());
    out.report["volume_first_mm3"] = geom::enclosedVolumeMm3(surfaces.front());
    out.report["volume_last_mm3"] = geom::enclosedVolumeMm3(surfaces.back());
    if (values.has("output")) {
        if (!context.registry()) return R::failure("no registry to write meshes with", kId);
        const std::filesystem::path output = values.getString("output");
        if (auto ok = context.registry()->writeMesh(surfaces.back(), output, context); !ok) return R::failureFrom(ok);
        out.report["output"] = output.string();
        out.files.push_back(output);
    }
    const auto surface = [&surfaces](std::size_t f, bool last) { return last ? std::move(surfaces[f]) : surfaces[f]; };
    if (auto ok = emitMeshFrames(values, surfaces.size(), surface, "liquid", 0, fps, 0.95, context, out, kId); !ok) return R::failureFrom(ok);
    out.report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeFluidAlgorithm() { return makeAlgorithm(fluidInfo(), fluidParameters(), runFluid); }

}  // namespace isolab::animation
