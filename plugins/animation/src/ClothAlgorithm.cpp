// animation.cloth (verb `cloth`): a square cloth dropped onto the scene's objects (spheres exactly,
// other primitives and meshes by their triangles, an optional floor) and simulated by the implicit
// (Baraff-Witkin), position-based or explicit integrator; the frames are baked and written as a
// mesh sequence, the last one as a mesh or into the document. Parameter table at the top, then the run.
#include "AnimationAlgorithms.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "Cloth.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneDisplay.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"
#include "isolab/volume/MemoryBudget.h"

namespace isolab::animation {

using namespace plugin;

namespace {

constexpr const char* kId = "animation.cloth";
constexpr double kMetresPerMm = 0.001;

std::vector<ParameterSpec> clothParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".json"}).makeOptional()
            .withHelp("a document scene whose visible objects the cloth falls onto; without it, the document (--scene DOC.json), or nothing but --floor"),
        param::real("size", 1000.0).withMinimum(0, true).withUnits("mm").withHelp("the square cloth's side"),
        param::integer("particles", 31).withRange(2, 1000).withHelp("particles along each side"),
        param::vec3("centre").makeOptional().withUnits("mm")
            .withHelp("the cloth's centre at the start, flat in z (default: over the middle of the objects, 100 mm above the highest)"),
        param::choice("pin", {"none", "corners", "edge"}, "none").withHelp("pinned particles: none, the four corners, or the whole edge at the cloth's far side (+y)"),
        param::real("mass", 0.5).withMinimum(0, true).withUnits("kg").withHelp("the cloth's mass"),
        param::real("stiffness", 2000.0).withMinimum(0, true).withUnits("N/m").withHelp("structural springs (shear a quarter of it)"),
        param::real("bend", 20.0).withMinimum(0).withUnits("N/m").withHelp("bend springs (0: none)"),
        param::real("damping", 1.0).withMinimum(0).withUnits("N s/m").withHelp("spring damping (structural; shear and bend in proportion)"),
        param::real("air-damping", 0.2).withMinimum(0).withUnits("1/s").withHelp("drag on every particle"),
        param::choice("integrator", {"implicit", "position-based", "explicit"}, "implicit")
            .withHelp("implicit backward Euler (Baraff & Witkin: stable at large steps), position-based dynamics, or explicit (symplectic) Euler"),
        param::integer("frames", 48).withRange(1, 100000).withHelp("frames to bake, the initial state included"),
        param::real("fps", 24.0).withRange(0, 1000, true).withUnits("1/s").withHelp("frames per second"),
        param::integer("substeps", 10).withRange(1, 10000).withHelp("time steps per frame"),
        param::real("thickness", 5.0).withMinimum(0).withUnits("mm").withHelp("the distance kept from objects (and, with self-collision, between layers)"),
        param::real("friction", 0.3).withMinimum(0).withHelp("Coulomb friction against objects"),
        param::boolean("self-collision", false).withHelp("keep the cloth's layers apart (slower)"),
        param::integer("threads", 0).withRange(0, 1024).withHelp("solver threads (0: all cores; the result is the same on any number)"),
        param::real("floor").withUnits("mm").makeOptional().withHelp("a floor plane at this height (z)"),
        param::path("output", PathRole::Output).withExtensions({".ply", ".stl", ".obj", ".off"}).withShortName('o').makeOptional()
            .withHelp("the last frame's mesh (written atomically)"),
        param::path("sequence", PathRole::Output).makeOptional().withHelp("a folder: every frame as frame_0000.ply, frame_0001.ply, ..."),
        param::text("max-memory").makeOptional().withHelp("memory budget for the baked frames, e.g. 512M (default: available physical memory)"),
        param::boolean("add-to-scene", false).withHelp("add the baked frames to the document: a group of meshes shown one at a time, scrubbed in the Timeline (one undo step)"),
    };
}

AlgorithmInfo clothInfo() {
    return {.id = kId, .label = "Cloth",
            .summary = "Drops a cloth onto the scene's objects and simulates it (mass-spring: implicit Baraff-Witkin, position-based or explicit), baked frame by frame.",
            .category = "Animation", .verb = "cloth", .positionals = {"input"},
            .details = "The cloth is a grid of particles with structural, shear and bend springs, falling under gravity (-z). Spheres collide\n"
                       "exactly; other primitives, meshes and isosurfaces by their triangles. A simulation that diverges (a step too large for\n"
                       "the stiffness) stops, says at which step, and writes nothing.\n"
                       "JSON keys: particles, springs, obstacles, frames, time_step_s, integrator, lowest_mm, seconds, output, sequence."};
}

struct Obstacles {
    ClothColliders colliders;
    std::size_t count = 0;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    void grow(const geom::Point3& p) {
        const double c[3] = {p.x, p.y, p.z};
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
    }
};

/// The scene's visible objects as colliders, in metres: spheres exactly (a uniformly scaled sphere
/// primitive), every other object with a mesh (payload or display mesh) by its triangles.
Result<Obstacles> obstaclesOf(const Scene& scene, double thicknessM, double friction) {
    using R = Result<Obstacles>;
    Obstacles out;
    auto evaluated = sceneAtTime(scene, 0);
    if (!evaluated) return R::failureFrom(evaluated);
    for (NodeId id : evaluated->nodeIds()) {
        const Node& node = evaluated->node(id);
        if (!shownInScene(*evaluated, id) || node.type == "volume") continue;
        auto world = worldTransform(*evaluated, id);
        if (!world) return R::failureFrom(world);
        if (node.type == "primitive" && !node.mesh) {
            auto shape = textProperty(node, "shape", "sphere");
            const geom::Mat3d l = world->linear();
            const double sx = std::hypot(l(0, 0), l(1, 0), l(2, 0)), sy = std::hypot(l(0, 1), l(1, 1), l(2, 1)), sz = std::hypot(l(0, 2), l(1, 2), l(2, 2));
            if (shape && *shape == "sphere" && std::abs(sx - sy) < 1e-9 * sx && std::abs(sx - sz) < 1e-9 * sx) {
                auto radius = realProperty(node, "radius", 1.0);
                if (!radius) return R::failureFrom(radius);
                const geom::Point3 c = (*world)(geom::Point3{0, 0, 0});
                out.colliders.spheres.push_back({geom::Point3{c.x * kMetresPerMm, c.y * kMetresPerMm, c.z * kMetresPerMm}, *radius * sx * kMetresPerMm, thicknessM, friction});
                out.grow({c.x - *radius * sx, c.y - *radius * sx, c.z - *radius * sx});
                out.grow({c.x + *radius * sx, c.y + *radius * sx, c.z + *radius * sx});
                ++out.count;
                continue;
            }
        }
        geom::TriangleMesh mesh;
        if (node.mesh) mesh = *node.mesh;
        else if (hasDisplayMesh(node.type)) {
            auto made = displayMesh(node);
            if (!made) return R::failureFrom(made);
            mesh = std::move(*made);
        } else {
            continue;
        }
        if (mesh.triangleCount() == 0 || node.type == "curve") continue;
        geom::transformMesh(mesh, *world);
        for (const auto& p : mesh.positions) out.grow({p[0], p[1], p[2]});
        auto collider = MeshCollider::create(mesh, kMetresPerMm, thicknessM, friction);
        if (!collider) return R::failureFrom(collider);
        out.colliders.meshes.push_back(std::move(*collider));
        ++out.count;
    }
    return out;
}

Result<RunOutput> runCloth(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    const auto t0 = std::chrono::steady_clock::now();
    if (!values.has("output") && !values.has("sequence") && !values.getBool("add-to-scene"))
        return R::failure({parameterError("output", "is required (or --sequence, or --add-to-scene): where the cloth goes", kId)});
    std::optional<Scene> loaded;
    auto chosen = inputScene(values, context, loaded);
    if (!chosen) return R::failureFrom(chosen);
    const Scene* scene = *chosen;
    const double thickness = values.getDouble("thickness") * kMetresPerMm, friction = values.getDouble("friction");
    Obstacles obstacles;
    if (scene) {
        auto found = obstaclesOf(*scene, thickness, friction);
        if (!found) return R::failureFrom(found);
        obstacles = std::move(*found);
    }
    if (values.has("floor")) {
        const double z = values.getDouble("floor");
        obstacles.colliders.planes.push_back({geom::Point3{0, 0, z * kMetresPerMm}, geom::Vector3{0, 0, 1}, thickness, friction});
        obstacles.grow({0, 0, z});
        ++obstacles.count;
    }
    if (obstacles.count == 0 && values.getString("pin") == "none")
        context.warn("nothing to fall onto and nothing pinned: the cloth falls freely (give a scene with objects, --floor or --pin)", kId);

    // The cloth: flat in z, centred over the objects unless placed.
    const double size = values.getDouble("size");
    Vec3 centre{0, 0, 0};
    if (values.has("centre")) centre = values.getVec3("centre");
    else if (obstacles.lo[0] <= obstacles.hi[0])
        centre = {(obstacles.lo[0] + obstacles.hi[0]) / 2, (obstacles.lo[1] + obstacles.hi[1]) / 2, obstacles.hi[2] + 100};
    const int n = static_cast<int>(values.getInt("particles"));
    GridClothOptions grid;
    grid.nx = grid.ny = n;
    grid.width = grid.height = size * kMetresPerMm;
    grid.origin = {(centre[0] - size / 2) * kMetresPerMm, (centre[1] - size / 2) * kMetresPerMm, centre[2] * kMetresPerMm};
    grid.totalMass = values.getDouble("mass");
    const double k = values.getDouble("stiffness"), damping = values.getDouble("damping"), bend = values.getDouble("bend");
    grid.structural = {k, damping, 1};
    grid.shear = {k / 4, damping / 2, 1};
    grid.bend = {bend, damping / 20, 0.5, bend > 0};
    if (values.getString("pin") == "corners") grid.pinned = {{0, 0}, {n - 1, 0}, {0, n - 1}, {n - 1, n - 1}};
    else if (values.getString("pin") == "edge")
        for (int i = 0; i < n; ++i) grid.pinned.emplace_back(i, n - 1);
    auto system = makeGridCloth(grid);
    if (!system) return R::failureFrom(system);
    const std::size_t particles = system->size(), springs = system->springs.size();

    ClothSolverOptions solver;
    const std::string integrator = values.getString("integrator");
    solver.integrator = integrator == "implicit" ? Integrator::ImplicitEuler : integrator == "position-based" ? Integrator::PositionBased : Integrator::SymplecticEuler;
    solver.airDamping = values.getDouble("air-damping");
    solver.threads = static_cast<int>(values.getInt("threads"));
    solver.selfCollision.enabled = values.getBool("self-collision");
    solver.selfCollision.thickness = std::min(thickness > 0 ? thickness : 0.005, 0.9 * size * kMetresPerMm / (n - 1));
    BakeOptions bake;
    bake.frameCount = static_cast<int>(values.getInt("frames"));
    bake.framesPerSecond = values.getDouble("fps");
    bake.substepsPerFrame = static_cast<int>(values.getInt("substeps"));
    if (values.has("max-memory")) {
        auto bytes = volume::parseMemorySize(values.getString("max-memory"));
        if (!bytes) return R::failure({parameterError("max-memory", bytes.errorText(), kId)});
        bake.memoryBudgetBytes = *bytes;
    } else {
        bake.memoryBudgetBytes = volume::availablePhysicalMemory();
    }
    bake.progress = [&context](double f) { return context.progress(0.9 * f, "simulating"); };
    auto baked = bakeCloth(std::move(*system), std::move(obstacles.colliders), solver, bake);
    if (!baked) return R::failureFrom(baked);
    if (baked->outcome == BakeOutcome::Cancelled) return R::failure({cancelledDiagnostic(kId)});
    if (baked->outcome == BakeOutcome::Diverged) {
        // The bake's message ends with how many frames it kept; the verb keeps none.
        std::string message = baked->message;
        if (const auto kept = message.rfind("; "); kept != std::string::npos) message.erase(kept);
        return R::failure(message + "; nothing was written", kId);
    }
    const ClothCache& cache = baked->cache;
    geom::TriangleMesh last = cache.mesh(cache.frameCount() - 1, 1000);
    double lowest = 1e300;
    for (const auto& p : last.positions) lowest = std::min(lowest, static_cast<double>(p[2]));

    RunOutput out;
    out.report["particles"] = static_cast<std::int64_t>(particles);
    out.report["springs"] = static_cast<std::int64_t>(springs);
    out.report["obstacles"] = static_cast<std::int64_t>(obstacles.count);
    out.report["frames"] = static_cast<std::int64_t>(cache.frameCount());
    out.report["time_step_s"] = 1 / (bake.framesPerSecond * bake.substepsPerFrame);
    out.report["integrator"] = integrator;
    out.report["lowest_mm"] = lowest;
    if (values.has("output")) {
        const std::filesystem::path output = values.getString("output");
        if (!context.registry()) return R::failure("no registry to write meshes with", kId);
        if (auto ok = context.registry()->writeMesh(last, output, context); !ok) return R::failureFrom(ok);
        out.report["output"] = output.string();
        out.files.push_back(output);
    }
    // The whole bake, one frame shown at a time: scrub it in the Timeline.
    const auto frame = [&cache](std::size_t f, bool) { return cache.mesh(f, 1000); };
    if (auto ok = emitMeshFrames(values, cache.frameCount(), frame, "cloth", 0, bake.framesPerSecond, 0.9, context, out, kId); !ok)
        return R::failureFrom(ok);
    out.report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeClothAlgorithm() { return makeAlgorithm(clothInfo(), clothParameters(), runCloth); }

}  // namespace isolab::animation
