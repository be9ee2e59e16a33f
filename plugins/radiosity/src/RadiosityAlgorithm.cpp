// radiosity.solve (verb `radiosity`) and the radiosity.gather scene renderer: parameter table at
// the top, then the run (mesh, solve, bake, write, render).
#include "RadiosityAlgorithm.h"

#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>

#include "Bake.h"
#include "FinalGather.h"
#include "RadiosityModel.h"
#include "Solver.h"
#include "Visibility.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/geom/PngFile.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/volume/MemoryBudget.h"

namespace isolab::radiosity {

using namespace plugin;

namespace {

constexpr const char* kId = "radiosity.solve";
using Clock = std::chrono::steady_clock;

std::vector<ParameterSpec> solveParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".json"}).makeOptional()
            .withHelp("a document scene (\"format\": \"isolab-scene\"); without it, the document (--scene DOC.json)"),
        param::choice("solver", {"hierarchical", "progressive", "southwell", "gauss-seidel", "jacobi", "direct"}, "hierarchical")
            .withHelp("hierarchical (Hanrahan-Salzman-Aupperle, links refined by the BF criterion), progressive refinement (shooting, "
                      "with the ambient term), Southwell, Gauss-Seidel or Jacobi on the form factor matrix, or a direct LU solve"),
        param::choice("form-factors", {"ray-cast", "hemicube", "analytic"}, "ray-cast")
            .withHelp("element form factors (all but hierarchical): ray-cast point-to-area with visibility rays (analytic times the visible fraction for close neighbours), the hemicube, or "
                      "analytic point-to-polygon times the visible fraction"),
        param::real("tolerance", 0.01).withRange(0, 1, true).withHelp("stop at this residual: the unbalanced power over the emitted power"),
        param::real("element-size", 0.0).withMinimum(0).withUnits("mm")
            .withHelp("the longest element edge (0: the scene's size / 32); patches are split conformingly until every edge is shorter"),
        param::integer("max-iterations", 0).withMinimum(0).withHelp("sweeps or shots at most (0: the solver's default)"),
        param::integer("ray-samples", 4).withRange(1, 4096).withHelp("ray-cast and analytic: sample points on the source element per form factor"),
        param::integer("hemicube-resolution", 128).withRange(8, 4096).withHelp("hemicube: cells along the top face's side"),
        param::real("bf-epsilon", 0.1).withRange(0, 10, true).withHelp("hierarchical: refine a link while the radiosity it brings (B F) exceeds this fraction of the mean source radiosity; smaller is finer"),
        param::real("min-area", 0.0).withMinimum(0).withUnits("mm^2").withHelp("hierarchical and adaptive: the smallest element (0: automatic; hierarchical: the mean element's area / 4)"),
        param::integer("adaptive", 0).withRange(0, 8).withHelp("passes of adaptive subdivision where radiosity changes fast (shadow boundaries)"),
        param::real("adaptive-threshold", 0.25).withMinimum(0, true)
            .withHelp("adaptive: split elements whose luminance differs from a neighbour's by more than this times the mean"),
        param::boolean("ambient", true).withHelp("progressive: show the ambient term (the unshot light spread evenly)"),
        param::boolean("substructure", false)
            .withHelp("progressive: shoot from the patches (input triangles) to the elements: shots a few times the patches instead of the elements "
                      "(ray-cast form factors, 4 x ray-samples rays; analytic stays analytic)"),
        param::real("exposure", 0.0).withRange(-20, 20).withUnits("EV")
            .withHelp("tone mapping: 0 maps the 99th percentile of the lit surfaces' radiosity to white; +1 is twice as bright"),
        param::path("output", PathRole::Output).withExtensions({".ply"}).withShortName('o').makeOptional()
            .withHelp("write the lit surfaces as one PLY with the tone-mapped radiosity as vertex colours (written atomically)"),
        param::path("image", PathRole::Output).withExtensions({".png"}).makeOptional()
            .withHelp("also render the solution by final gather from the camera to this PNG"),
        param::integer("width", 640).withRange(1, 16384).withHelp("--image: width in pixels"),
        param::integer("height", 480).withRange(1, 16384).withHelp("--image: height in pixels"),
        param::integer("gather-rays", 64).withRange(1, 65536).withHelp("--image: hemisphere rays per pixel for the indirect term"),
        param::integer("camera", 0).withMinimum(0).withHelp("--image: the camera node's id (0: the first visible camera node)"),
        param::integer("threads", 0).withRange(0, 1024).withHelp("worker threads (0: all cores)"),
        param::text("max-memory").makeOptional()
            .withHelp("memory budget, e.g. 2G or 512M (default: available physical memory); models, matrices and hierarchies estimated beyond it are refused"),
        param::boolean("add-to-scene", false)
            .withHelp("bake into the document: each lit node's mesh becomes its refined elements with the radiosity as vertex colours, drawn unlit (undoable)"),
    };
}

AlgorithmInfo solveInfo() {
    return {.id = kId, .label = "Radiosity",
            .summary = "Lights the scene by radiosity (diffuse inter-reflection): form factors, hierarchical or progressive solvers, baked vertex colours, final gather.",
            .category = "Render", .verb = "radiosity", .positionals = {"input"},
            .details = "Emitters are surfaces whose material has an emission colour; point, spot and directional lights light the surfaces\n"
                       "directly (inverse square, their colour x intensity at 1000 mm). Surfaces are one-sided: they receive and emit on\n"
                       "the side their triangles wind counter-clockwise about (outside of closed meshes; a room must face inwards).\n"
                       "JSON keys: surfaces, elements, sources, solver, form_factors, iterations, residual, converged, links, leaves,\n"
                       "emitted_power, absorbed_power, tone_white, seconds {mesh, solve, bake, write, image}, surface_radiosity [...],\n"
                       "output, image."};
}

Rgb toRgb(const Vec3& v) { return {v[0], v[1], v[2]}; }

/// A solve's whole run, shared by the algorithm and the renderer.
struct Lit {
    Model model;
    std::unique_ptr<Visibility> visibility;
    Solution solution;
    ToneMap tone;
    double meshSeconds = 0;
};

double sceneDiagonal(const std::vector<Surface>& surfaces) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const Surface& s : surfaces)
        for (const auto& p : s.mesh.positions)
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], static_cast<double>(p[static_cast<std::size_t>(k)]));
                hi[k] = std::max(hi[k], static_cast<double>(p[static_cast<std::size_t>(k)]));
            }
    return lo[0] > hi[0] ? 0 : std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

Result<Lit> light(const Scene& scene, const SolveOptions& options, double elementSize, int adaptivePasses, double adaptiveThreshold,
                  double exposure, Context& context) {
    using R = Result<Lit>;
    const auto t0 = Clock::now();
    // The surfaces once, unrefined (their size sets the automatic element size), then refined.
    auto coarse = modelFromScene(scene, {.maxElementSize = 0, .memoryBudgetBytes = 0}, context);
    if (!coarse) return R::failureFrom(coarse);
    if (!(elementSize > 0)) elementSize = sceneDiagonal(coarse->surfaces) / 32;
    auto model = buildModel(std::move(coarse->surfaces), std::move(coarse->sources),
                            {.maxElementSize = elementSize, .memoryBudgetBytes = options.memoryBudgetBytes});
    if (!model) return R::failureFrom(model);
    if (!context.progress(0.05, "meshed")) return R::failure({cancelledDiagnostic(kId)});
    Lit lit;
    lit.meshSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    lit.model = std::move(*model);
    auto solved = adaptivePasses > 0 ? solveAdaptive(lit.model, options, adaptivePasses, adaptiveThreshold)
                                     : [&]() {
                                           lit.visibility = std::make_unique<Visibility>(lit.model);
                                           return solve(lit.model, *lit.visibility, options);
                                       }();
    if (!solved) return R::failureFrom(solved);
    if (!lit.visibility) lit.visibility = std::make_unique<Visibility>(lit.model);
    lit.solution = std::move(*solved);
    if (!lit.solution.converged)
        context.warn("the solver stopped at residual " + std::to_string(lit.solution.residual) + " after " +
                         std::to_string(lit.solution.iterations) + " iterations, above the tolerance " + std::to_string(options.tolerance) +
                         " (give more --max-iterations)",
                     kId);
    lit.tone = autoToneMap(lit.model, lit.solution, exposure);
    return lit;
}

nlohmann::json rgbJson(const Rgb& c) { return nlohmann::json::array({c.r, c.g, c.b}); }

/// The camera for --image: the node asked for, else the first visible camera node.
Result<RenderView> viewOf(const Scene& scene, NodeId cameraNode) {
    using R = Result<RenderView>;
    NodeId cam = cameraNode;
    if (cam != kNoNode) {
        const Node* n = scene.find(cam);
        if (!n) return R::failure({parameterError("camera", "there is no node " + std::to_string(cam), kId)});
        if (n->type != "camera") return R::failure({parameterError("camera", describeNode(*n) + " is not a camera node", kId)});
    } else {
        cam = firstVisibleCamera(scene);
    }
    if (cam == kNoNode) return R::failure("the scene has no camera node to render from: add one, or leave out --image", kId);
    auto world = worldTransform(scene, cam);
    if (!world) return R::failureFrom(world);
    return cameraFromNode(scene.node(cam), *world);
}

Result<RunOutput> runSolve(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    const bool toFile = values.has("output"), toImage = values.has("image"), toScene = values.getBool("add-to-scene");
    // The scene: the file given, else the document.
    Scene loaded;
    const Scene* scene = context.scene();
    if (values.has("input")) {
        auto read = loadScene(values.getString("input"), context.registry() ? &context.registry()->nodeTypes() : nullptr);
        if (!read) return R::failureFrom(read);
        loaded = std::move(*read);
        scene = &loaded;
    }
    if (!scene) return R::failure({parameterError("input", "is required: a document scene file, or the document (--scene DOC.json)", kId)});
    SolveOptions options;
    options.method = *solverMethodFromName(values.getString("solver"));
    const std::string ff = values.getString("form-factors");
    options.formFactors = ff == "hemicube" ? FormFactorMethod::Hemicube : ff == "analytic" ? FormFactorMethod::Analytic : FormFactorMethod::RayCast;
    options.tolerance = values.getDouble("tolerance");
    options.maxIterations = static_cast<int>(values.getInt("max-iterations"));
    options.raySamples = static_cast<int>(values.getInt("ray-samples"));
    options.hemicubeResolution = static_cast<int>(values.getInt("hemicube-resolution"));
    options.bfEpsilon = values.getDouble("bf-epsilon");
    options.minArea = values.getDouble("min-area");
    options.ambient = values.getBool("ambient");
    options.substructure = values.getBool("substructure");
    if (options.substructure && options.method != SolverMethod::Progressive)
        context.warn("--substructure applies to the progressive solver only; the " + values.getString("solver") + " solver ignores it", kId);
    else if (options.substructure && options.formFactors == FormFactorMethod::Hemicube)
        context.warn("--substructure shoots from the patches with ray-cast form factors: the hemicube is not used", kId);
    options.threads = static_cast<int>(values.getInt("threads"));
    volume::MemoryBudget budget;
    if (values.has("max-memory")) {
        auto bytes = volume::parseMemorySize(values.getString("max-memory"));
        if (!bytes) return R::failure({parameterError("max-memory", bytes.errorText(), kId)});
        budget.bytes = *bytes;
    }
    options.memoryBudgetBytes = static_cast<std::size_t>(budget.limit());
    options.progress = [&context](double fraction, double residual) {
        return context.progress(0.05 + 0.75 * fraction, "solving, residual " + std::to_string(residual));
    };
    // Check the camera before the work.
    std::optional<RenderView> view;
    if (toImage) {
        auto v = viewOf(*scene, static_cast<NodeId>(values.getInt("camera")));
        if (!v) return R::failureFrom(v);
        view = *v;
    }
    auto lit = light(*scene, options, values.getDouble("element-size"), static_cast<int>(values.getInt("adaptive")),
                     values.getDouble("adaptive-threshold"), values.getDouble("exposure"), context);
    if (!lit) return R::failureFrom(lit);
    const Model& model = lit->model;
    const Solution& solution = lit->solution;

    const auto tBake = Clock::now();
    const auto baked = bake(model, solution, lit->tone);
    const auto source = sourceTerm(model, *lit->visibility, options.threads);
    const EnergyBalance energy = energyBalance(model, source, solution);
    const double bakeSeconds = std::chrono::duration<double>(Clock::now() - tBake).count();

    RunOutput out;
    double writeSeconds = 0, imageSeconds = 0;
    if (toFile) {
        const auto t = Clock::now();
        const std::filesystem::path path = values.getString("output");
        if (auto ok = geom::writeMesh(mergeBaked(baked), path); !ok) return R::failureFrom(ok);
        out.files.push_back(path);
        writeSeconds = std::chrono::duration<double>(Clock::now() - t).count();
    }
    if (toImage) {
        const auto t = Clock::now();
        GatherOptions g;
        g.width = static_cast<int>(values.getInt("width"));
        g.height = static_cast<int>(values.getInt("height"));
        g.gatherRays = static_cast<int>(values.getInt("gather-rays"));
        g.threads = options.threads;
        g.tone = lit->tone;
        g.progress = [&context](double f) { return context.progress(0.8 + 0.19 * f, "rendering"); };
        auto image = renderFinalGather(model, *lit->visibility, solution, *view, g);
        if (!image) return R::failureFrom(image);
        if (image->cancelled) return R::failure({cancelledDiagnostic(kId)});
        geom::PngImage rgb{image->width, image->height, 3, {}};
        rgb.pixels.reserve(image->rgba.size() / 4 * 3);
        for (std::size_t i = 0; i < image->rgba.size(); i += 4) rgb.pixels.insert(rgb.pixels.end(), {image->rgba[i], image->rgba[i + 1], image->rgba[i + 2]});
        const std::filesystem::path path = values.getString("image");
        if (auto ok = geom::writePng(rgb, path); !ok) return R::failureFrom(ok);
        out.files.push_back(path);
        imageSeconds = std::chrono::duration<double>(Clock::now() - t).count();
    }
    if (toScene && values.has("input")) {
        // The panels always ask for the document; an input file's nodes are not the document's.
        context.warn("the result is not baked into the document: it lit the input file's scene (leave out the input to bake the document)", kId);
    } else if (toScene) {
        // Each lit node's payload becomes its baked surface, in the node's own coordinates.
        auto macro = std::make_unique<MacroCommand>("Radiosity");
        for (const BakedSurface& b : baked) {
            const Surface& s = model.surfaces[b.surface];
            if (s.node == kNoNode || !scene->contains(s.node)) continue;
            auto world = worldTransform(*scene, s.node);
            if (!world) return R::failureFrom(world);
            geom::TriangleMesh local = b.mesh;
            if (!(*world == geom::Transform{})) geom::transformMesh(local, world->inverse());
            macro->add(std::make_unique<SetMeshCommand>(s.node, std::make_shared<const geom::TriangleMesh>(std::move(local)), "Radiosity"));
            macro->add(std::make_unique<SetPropertyCommand>(s.node, "baked_lighting", Value(true)));
        }
        if (macro->size() > 0) out.command = std::move(macro);
    }
    context.progress(1.0, "done");

    out.report["surfaces"] = static_cast<std::int64_t>(model.surfaces.size());
    out.report["elements"] = static_cast<std::int64_t>(model.size());
    out.report["sources"] = static_cast<std::int64_t>(model.sources.size());
    out.report["solver"] = solution.method;
    out.report["form_factors"] = static_cast<std::int64_t>(solution.formFactors);
    out.report["iterations"] = static_cast<std::int64_t>(solution.iterations);
    out.report["residual"] = solution.residual;
    out.report["converged"] = solution.converged;
    out.report["links"] = static_cast<std::int64_t>(solution.links);
    out.report["leaves"] = static_cast<std::int64_t>(solution.leaves);
    out.report["emitted_power"] = energy.emitted;
    out.report["absorbed_power"] = energy.absorbed;
    out.report["tone_white"] = lit->tone.white;
    out.report["seconds"] = lit->meshSeconds + solution.seconds + bakeSeconds + writeSeconds + imageSeconds;
    if (toFile) out.report["output"] = values.getString("output");
    if (toImage) out.report["image"] = values.getString("image");

    nlohmann::json j;
    for (const auto& [key, value] : out.report) {
        if (const auto* b = std::get_if<bool>(&value)) j[key] = *b;
        else if (const auto* i = std::get_if<std::int64_t>(&value)) j[key] = *i;
        else if (const auto* d = std::get_if<double>(&value)) j[key] = *d;
        else if (const auto* s = std::get_if<std::string>(&value)) j[key] = *s;
    }
    j["seconds"] = {{"mesh", lit->meshSeconds}, {"solve", solution.seconds}, {"bake", bakeSeconds}, {"write", writeSeconds}, {"image", imageSeconds}};
    // The residual history, thinned to at most 64 values (first and last kept).
    nlohmann::json history = nlohmann::json::array();
    const std::size_t count = solution.residuals.size(), step = std::max<std::size_t>(1, (count + 63) / 64);
    for (std::size_t k = 0; k < count; k += step) history.push_back(solution.residuals[k]);
    if (count > 0 && (count - 1) % step != 0) history.push_back(solution.residuals.back());
    j["residuals"] = history;
    nlohmann::json perSurface = nlohmann::json::array();
    for (const BakedSurface& b : baked) {
        const Surface& s = model.surfaces[b.surface];
        perSurface.push_back({{"name", s.name}, {"node", s.node}, {"area_mm2", b.area}, {"mean_radiosity", rgbJson(b.meanRadiosity)},
                              {"reflectance", rgbJson(s.reflectance)}, {"emission", rgbJson(s.emission)}});
    }
    j["surface_radiosity"] = perSurface;
    context.setReportJson(j.dump());
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeSolveAlgorithm() { return makeAlgorithm(solveInfo(), solveParameters(), runSolve); }

SceneRenderer makeGatherRenderer() {
    SceneRenderer r;
    r.id = "radiosity.gather";
    r.label = "Radiosity (final gather)";
    r.render = [](const Scene& scene, const RenderRequest& request, Context& context,
                  const std::function<void(const RenderTile&)>& onTile) -> Result<RenderedImage> {
        using R = Result<RenderedImage>;
        const auto t0 = Clock::now();
        RenderView view;
        if (request.view) {
            view = *request.view;
        } else {
            auto v = viewOf(scene, kNoNode);
            if (!v) return R::failure("the scene has no camera node to render from", "radiosity.gather");
            view = *v;
        }
        SolveOptions options;
        options.threads = request.threads;
        options.progress = [&context](double fraction, double) { return context.progress(0.6 * fraction, "solving radiosity"); };
        auto lit = light(scene, options, 0, 0, 0, 0, context);
        if (!lit) return R::failureFrom(lit);
        GatherOptions g;
        g.width = request.width;
        g.height = request.height;
        g.samplesPerAxis = request.samplesPerAxis;
        g.threads = request.threads;
        g.background = toRgb(request.background);
        g.tone = lit->tone;
        g.progress = [&context](double f) { return context.progress(0.6 + 0.4 * f, "rendering"); };
        g.onTile = onTile;
        auto image = renderFinalGather(lit->model, *lit->visibility, lit->solution, view, g);
        if (!image) return R::failureFrom(image);
        if (image->cancelled) return R::failure({cancelledDiagnostic("radiosity.gather")});
        RenderedImage out;
        out.width = image->width;
        out.height = image->height;
        out.rgba = std::move(image->rgba);
        out.rays = image->rays;
        out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        return out;
    };
    return r;
}

}  // namespace isolab::radiosity
