// animation.smoke (verb `smoke`): smoke by stable fluids (Stam 1999) in a closed box of cells, 2-D or
// 3-D, with the scene's objects as obstacles, buoyancy and vorticity confinement (Fedkiw, Stam &
// Jensen 2001), a box or sphere source; each frame's smoke density written as a volume the
// clinical tools read (NRRD) and/or a PNG image (2-D: the grid; 3-D: the mid-slice). Parameter table
// at the top, then the run.
#include "AnimationAlgorithms.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include "Fluid.h"
#include "isolab/geom/AtomicFolder.h"
#include "isolab/geom/PngFile.h"
#include "isolab/volume/VolumeIO.h"
#include "isolab/volume/Volume.h"

namespace isolab::animation {

using namespace plugin;

namespace {

constexpr const char* kId = "animation.smoke";

std::vector<ParameterSpec> smokeParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".json"}).makeOptional()
            .withHelp("a document scene whose visible objects are obstacles; without it, the document (--scene DOC.json), or none"),
        param::vec3("cells", Vec3{64, 96, 1}).withMinimum(1).withHelp("grid cells along x, y, z: z = 1 is 2-D in the x-y plane (up +y), else 3-D (up +z)"),
        param::real("cell", 10.0).withMinimum(0, true).withUnits("mm").withHelp("the cells' edge"),
        param::vec3("origin", Vec3{0, 0, 0}).withUnits("mm").withHelp("the domain's lowest corner (a closed, free-slip box)"),
        param::real("dt", 0.02).withRange(0, 10, true).withUnits("s").withHelp("the time step (split further to keep the CFL number at most 1)"),
        param::integer("frames", 48).withRange(1, 100000).withHelp("frames, the initial state included"),
        param::real("fps", 24.0).withRange(0, 1000, true).withUnits("1/s").withHelp("frames per second"),
        param::real("viscosity", 0.0).withMinimum(0).withUnits("mm^2/s").withHelp("kinematic viscosity (air: 15)"),
        param::boolean("implicit-viscosity", false)
            .withHelp("viscosity by backward Euler (one sparse solve a step, stable at any viscosity) instead of explicit sub-steps"),
        param::real("buoyancy", 1000.0).withMinimum(0).withUnits("mm/s^2").withHelp("upward acceleration per unit temperature (hot smoke rises)"),
        param::real("weight", 0.0).withMinimum(0).withUnits("mm/s^2").withHelp("downward acceleration per unit density (heavy smoke sinks)"),
        param::real("vorticity", 0.0).withMinimum(0).withHelp("vorticity confinement epsilon (0: off; 0.1 to 0.5 keeps small swirls)"),
        param::choice("source", {"sphere", "box"}, std::string("sphere")).withHelp("the emitter's shape"),
        param::vec3("source-centre").makeOptional().withUnits("mm").withHelp("the emitter's centre (default: centred, one radius above the floor)"),
        param::real("source-radius", 50.0).withMinimum(0, true).withUnits("mm").withHelp("the sphere emitter's radius"),
        param::vec3("source-size", Vec3{100, 100, 100}).withMinimum(0, true).withUnits("mm").withHelp("the box emitter's edges"),
        param::real("source-density", 1.0).withMinimum(0).withHelp("the smoke density held in the emitter"),
        param::real("source-temperature", 1.0).withMinimum(0).withHelp("the temperature above the ambient held in the emitter (drives --buoyancy)"),
        param::vec3("inflow", Vec3{0, 0, 0}).withUnits("mm/s").withHelp("the velocity held on the emitter's faces (0: none held, the flow passes through)"),
        param::path("output", PathRole::Output).withExtensions({".nrrd", ".nii", ".mha", ".png"}).withShortName('o').makeOptional()
            .withHelp("the last frame's density: a volume (.nrrd, .nii, .mha) or a PNG image (3-D: the mid-slice), written atomically"),
        param::path("volumes", PathRole::Output).makeOptional().withHelp("a folder: every frame's density as density_0000.nrrd, ..."),
        param::path("images", PathRole::Output).makeOptional().withHelp("a folder: every frame's density as density_0000.png, ... (3-D: the mid-slice)"),
        param::text("max-memory").makeOptional().withHelp("memory budget for the grid and its solver, e.g. 2G (default: available physical memory)"),
        param::integer("threads", 0).withRange(0, 1024).withHelp("solver threads (0: all cores); the result does not depend on it"),
    };
}

AlgorithmInfo smokeInfo() {
    return {.id = kId, .label = "Smoke",
            .summary = "Simulates smoke (stable fluids) rising from a source around the scene's objects; its density each frame as a volume or an image.",
            .category = "Animation", .verb = "smoke", .positionals = {"input"},
            .details = "Incompressible: MacCormack advection, buoyancy, optional vorticity confinement, pressure projection on a MAC grid.\n"
                       "Obstacles: sphere and box primitives exactly, other objects by their bounding boxes (with a warning).\n"
                       "A folder of frames is written beside its target and moved in at the end: nothing is left on failure or cancel.\n"
                       "JSON keys: cells, dimension, obstacle_cells, source_cells, frames, steps, smoke_first and smoke_last (the sum of density times cell volume, mm³; 2-D mm²), "
                       "centre_first_mm, centre_last_mm, max_divergence, seconds."};
}

/// The density as a Float32 volume: voxel (i, j, k) at the centre of cell (i, j, k), LPS mm.
Result<volume::Volume> densityVolume(const MacGrid& grid, const std::vector<double>& density) {
    auto v = volume::Volume::allocate({grid.nx(), grid.ny(), grid.nz()}, volume::ScalarType::Float32);
    if (!v) return v;
    float* out = v->dataAs<float>();
    for (std::size_t c = 0; c < density.size(); ++c) out[c] = static_cast<float>(density[c]);
    const double h = grid.cellSize() / kMetresPerMm;
    v->geometry.spacingMm = {h, h, h};
    const geom::Point3 centre = grid.cellCentre(0, 0, 0);
    v->geometry.originMm = {centre.x / kMetresPerMm, centre.y / kMetresPerMm, centre.z / kMetresPerMm};
    return v;
}

/// The density as a grey image, @p full white: 2-D the grid, 3-D the x-z slice through the middle
/// of y; up is up (the image's first row is the top of the domain).
geom::PngImage densityImage(const MacGrid& grid, const std::vector<double>& density, double full) {
    const bool flat = grid.is2D();
    geom::PngImage image;
    image.channels = 1;
    image.width = grid.nx();
    image.height = flat ? grid.ny() : grid.nz();
    image.pixels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
    for (int row = 0; row < image.height; ++row)
        for (int i = 0; i < image.width; ++i) {
            const int up = image.height - 1 - row;
            const double d = density[flat ? grid.cellIndex(i, up, 0) : grid.cellIndex(i, grid.ny() / 2, up)];
            image.pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(std::lround(255 * std::clamp(d / full, 0.0, 1.0)));
        }
    return image;
}

Status writeDensity(const MacGrid& grid, const std::vector<double>& density, double full, const std::filesystem::path& path) {
    if (path.extension() == ".png") return geom::writePng(densityImage(grid, density, full), path);
    auto v = densityVolume(grid, density);
    if (!v) return Status::failureFrom(v);
    return volume::writeVolume(*v, path);
}

bool finite3(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

Result<RunOutput> runSmoke(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    const auto t0 = std::chrono::steady_clock::now();
    if (!values.has("output") && !values.has("volumes") && !values.has("images"))
        return R::failure({parameterError("output", "is required (or --volumes, or --images): where the density goes", kId)});
    for (const char* name : {"cells", "origin", "source-size", "inflow"})
        if (!finite3(values.getVec3(name))) return R::failure({parameterError(name, "must be finite", kId)});
    if (values.has("source-centre") && !finite3(values.getVec3("source-centre")))
        return R::failure({parameterError("source-centre", "must be finite", kId)});
    std::optional<Scene> loaded;
    auto chosen = inputScene(values, context, loaded);
    if (!chosen) return R::failureFrom(chosen);
    auto budget = memoryBudgetOption(values, kId);
    if (!budget) return R::failureFrom(budget);

    const Vec3 cells = values.getVec3("cells"), origin = values.getVec3("origin");
    const double cell = values.getDouble("cell");
    FluidGridSpec spec;
    for (std::size_t a = 0; a < 3; ++a) {
        if (cells[a] != std::floor(cells[a]) || cells[a] > 4096 || (a < 2 && cells[a] < 2))
            return R::failure({parameterError("cells", "must be whole numbers, 2 to 4096 along x and y, 1 to 4096 along z", kId)});
        spec.cells[a] = static_cast<int>(cells[a]);
    }
    spec.cellSize = cell * kMetresPerMm;
    spec.origin = {origin[0] * kMetresPerMm, origin[1] * kMetresPerMm, origin[2] * kMetresPerMm};
    spec.memoryBudgetBytes = *budget;
    auto grid = MacGrid::create(spec);  // the memory budget is checked here, before anything is allocated
    if (!grid) return R::failureFrom(grid);
    const bool flat = grid->is2D();
    const int upAxis = flat ? 1 : 2;
    auto obstacles = markSceneObstacles(*chosen, *grid, context, kId);
    if (!obstacles) return R::failureFrom(obstacles);

    // The source: its centre defaults to the middle of the floor, one radius (or half a box) up.
    const bool sphere = values.getString("source") == "sphere";
    const double radius = values.getDouble("source-radius");
    const Vec3 size = values.getVec3("source-size");
    Vec3 half = sphere ? Vec3{radius, radius, radius} : Vec3{size[0] / 2, size[1] / 2, size[2] / 2};
    Vec3 lo{}, hi{};
    for (std::size_t a = 0; a < 3; ++a) lo[a] = origin[a], hi[a] = origin[a] + cells[a] * cell;
    Vec3 centre{};
    for (std::size_t a = 0; a < 3; ++a) centre[a] = (lo[a] + hi[a]) / 2;
    centre[std::size_t(upAxis)] = lo[std::size_t(upAxis)] + half[std::size_t(upAxis)];
    if (values.has("source-centre")) centre = values.getVec3("source-centre");
    if (flat) centre[2] = (lo[2] + hi[2]) / 2, half[2] = cell / 2;  // 2-D: the source's slice through the plane
    for (int a = 0; a < (flat ? 2 : 3); ++a) {
        const std::size_t u = std::size_t(a);
        if (centre[u] - half[u] < lo[u] - 1e-9 || centre[u] + half[u] > hi[u] + 1e-9) {
            char what[200];
            std::snprintf(what, sizeof what, "lies outside the domain: the source spans %g to %g mm along %c, the domain %g to %g mm", centre[u] - half[u],
                          centre[u] + half[u], "xyz"[a], lo[u], hi[u]);
            return R::failure({parameterError(values.has("source-centre") ? "source-centre" : (sphere ? "source-radius" : "source-size"), what, kId)});
        }
    }
    FluidSource source;
    source.cells.assign(grid->cellCount(), 0);
    std::size_t sourceCells = 0;
    for (int k = 0; k < grid->nz(); ++k)
        for (int j = 0; j < grid->ny(); ++j)
            for (int i = 0; i < grid->nx(); ++i) {
                const geom::Point3 p = grid->cellCentre(i, j, k);
                const double d[3] = {p.x / kMetresPerMm - centre[0], p.y / kMetresPerMm - centre[1], flat ? 0.0 : p.z / kMetresPerMm - centre[2]};
                const bool inside = sphere ? d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= radius * radius
                                           : std::abs(d[0]) <= half[0] && std::abs(d[1]) <= half[1] && std::abs(d[2]) <= half[2];
                if (inside && grid->cellType(i, j, k) != CellType::Solid) source.cells[grid->cellIndex(i, j, k)] = 1, ++sourceCells;
            }
    if (sourceCells == 0)
        return R::failure({parameterError("source", "holds no free cell (smaller than a cell, or inside an obstacle): nothing would be emitted", kId)});
    source.dye = values.getDouble("source-density");
    source.temperature = values.getDouble("source-temperature");
    const Vec3 inflow = values.getVec3("inflow");
    // A zero inflow holds no velocity: the buoyant flow then passes through the source.
    if (inflow[0] != 0 || inflow[1] != 0 || (!flat && inflow[2] != 0))
        source.velocity = geom::Vector3{inflow[0] * kMetresPerMm, inflow[1] * kMetresPerMm, flat ? 0.0 : inflow[2] * kMetresPerMm};

    StableFluidOptions options;
    options.density = 1.2;  // air, kg/m³: only scales the pressure
    options.viscosity = values.getDouble("viscosity") * kMetresPerMm * kMetresPerMm;
    options.viscosityScheme = values.getBool("implicit-viscosity") ? ViscosityScheme::Implicit : ViscosityScheme::Explicit;
    options.gravity = {0, 0, 0};  // the smoke's weight and lift are the buoyancy terms
    options.threads = static_cast<int>(values.getInt("threads"));
    options.smoke.temperatureAcceleration[upAxis] = values.getDouble("buoyancy") * kMetresPerMm;
    options.smoke.densityAcceleration[upAxis] = -values.getDouble("weight") * kMetresPerMm;
    options.smoke.vorticityConfinement = values.getDouble("vorticity");
    auto solver = StableFluidSolver::create(std::move(*grid), options);
    if (!solver) return R::failureFrom(solver);
    if (auto ok = solver->setSource(source); !ok) return R::failureFrom(ok);
    detail::applySource(solver->grid(), source, solver->dye(), solver->temperature(), options.threads);  // frame 0 shows the source

    // Frames go into temporary folders beside their targets, moved in at the end: a failure or a
    // cancel leaves nothing.
    std::optional<AtomicFolder> volumes, images;
    for (auto [name, folder] : {std::pair{"volumes", &volumes}, std::pair{"images", &images}}) {
        if (!values.has(name)) continue;
        folder->emplace(values.getString(name));
        if (auto ok = (*folder)->open(); !ok) return R::failureFrom(ok);
    }
    std::vector<std::filesystem::path> frameFiles;

    const int frames = static_cast<int>(values.getInt("frames"));
    const double fps = values.getDouble("fps");
    const int stepsPerFrame = std::max(1, static_cast<int>(std::ceil(1 / (fps * values.getDouble("dt")) - 1e-9)));
    const double dt = 1 / (fps * stepsPerFrame);
    const double cellMm3 = std::pow(cell, flat ? 2 : 3);  // 2-D: mm² of the plane
    auto measure = [&](double& mass, Vec3& com) {
        mass = 0;
        com = {0, 0, 0};
        const MacGrid& g = solver->grid();
        for (int k = 0; k < g.nz(); ++k)
            for (int j = 0; j < g.ny(); ++j)
                for (int i = 0; i < g.nx(); ++i) {
                    const double d = solver->dye()[g.cellIndex(i, j, k)];
                    const geom::Point3 p = g.cellCentre(i, j, k);
                    mass += d;
                    com[0] += d * p.x, com[1] += d * p.y, com[2] += d * p.z;
                }
        for (auto& c : com) c = mass > 0 ? c / mass / kMetresPerMm : 0;
        mass *= cellMm3;
    };
    double massFirst = 0, massLast = 0;
    Vec3 comFirst{}, comLast{};
    measure(massFirst, comFirst);
    const double full = std::max(source.dye, 1e-12);
    for (int f = 0; f < frames; ++f) {
        for (int s = 0; f > 0 && s < stepsPerFrame; ++s)
            if (auto ok = solver->step(dt); !ok) return R::failure(ok.errorText() + " (frame " + std::to_string(f) + "); nothing was written", kId);
        if (!context.progress(static_cast<double>(f + 1) / (frames + 1), "frame " + std::to_string(f + 1) + " of " + std::to_string(frames)))
            return R::failure({cancelledDiagnostic(kId)});
        for (auto [folder, extension] : {std::pair{&volumes, ".nrrd"}, std::pair{&images, ".png"}}) {
            if (!*folder) continue;
            char name[32];
            std::snprintf(name, sizeof name, "density_%04d%s", f, extension);
            if (auto ok = writeDensity(solver->grid(), solver->dye(), full, (*folder)->temporaryPath() / name); !ok) return R::failureFrom(ok);
            frameFiles.push_back((*folder)->target() / name);
        }
    }
    measure(massLast, comLast);

    RunOutput out;
    if (values.has("output")) {
        const std::filesystem::path output = values.getString("output");
        if (auto ok = writeDensity(solver->grid(), solver->dye(), full, output); !ok) return R::failureFrom(ok);
        out.report["output"] = output.string();
        out.files.push_back(output);
    }
    for (auto [name, folder] : {std::pair{"volumes", &volumes}, std::pair{"images", &images}}) {
        if (!*folder) continue;
        if (auto ok = (*folder)->commit(); !ok) return R::failureFrom(ok);
        out.report[name] = values.getString(name);
    }
    out.files.insert(out.files.end(), frameFiles.begin(), frameFiles.end());
    const MacGrid& g = solver->grid();
    out.report["cells"] = static_cast<std::int64_t>(g.cellCount());
    out.report["dimension"] = static_cast<std::int64_t>(g.dimension());
    out.report["obstacle_cells"] = static_cast<std::int64_t>(*obstacles);
    out.report["source_cells"] = static_cast<std::int64_t>(sourceCells);
    out.report["frames"] = static_cast<std::int64_t>(frames);
    out.report["steps"] = static_cast<std::int64_t>(solver->stepCount());
    out.report["smoke_first"] = massFirst;
    out.report["smoke_last"] = massLast;
    out.report["centre_first_mm"] = comFirst;
    out.report["centre_last_mm"] = comLast;
    out.report["max_divergence"] = solver->lastProjection().maxDivergenceAfter;
    out.report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeSmokeAlgorithm() { return makeAlgorithm(smokeInfo(), smokeParameters(), runSmoke); }

}  // namespace isolab::animation
