// raytracer.render: read a JSON or POV-Ray-subset scene, ray trace it on all cores, write an sRGB PNG atomically.
#include "RenderAlgorithm.h"

#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "DocumentScene.h"
#include "Renderer.h"
#include "PovParser.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"

namespace isolab::raytracer {

using namespace plugin;

namespace {

std::vector<ParameterSpec> renderParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".json", ".pov"}).withHelp("the scene file: the ray tracer's JSON (docs/raytracer-scene.md), the POV-Ray subset (docs/raytracer-pov-subset.md) or a document scene (\"format\": \"isolab-scene\")"),
        param::path("output", PathRole::Output).withExtensions({".png"}).withShortName('o').withHelp("the PNG to write (atomically)"),
        param::integer("width", 640).withRange(1, 16384).withHelp("image width in pixels"),
        param::integer("height", 480).withRange(1, 16384).withHelp("image height in pixels"),
        param::integer("aa", 1).withRange(1, 16).withHelp("N: N×N stratified samples per pixel"),
        param::boolean("adaptive", false).withHelp("with --aa N > 1: trace the pixel corners first and supersample N×N only where they differ (POV-Ray's method 1)"),
        param::real("aa-threshold", 0.3).withRange(0, 3).withHelp("--adaptive: the corner colour difference (sum of |Δr|, |Δg|, |Δb|) above which a pixel is supersampled"),
        param::integer("threads", 0).withRange(0, 1024).withHelp("worker threads (0: all cores)"),
        param::integer("camera", 0).withMinimum(0).withHelp("document scenes: the camera node's id (0: the first visible camera node)"),
        param::real("time", 0.0).withUnits("s").withHelp("document scenes: the time the scene is rendered at (its animation nodes evaluated there)"),
    };
}

AlgorithmInfo renderInfo() {
    return {.id = "raytracer.render", .label = "Ray trace",
            .summary = "Renders a JSON, POV-Ray-subset or document scene by Whitted ray tracing (exact primitives, CSG, reflection, refraction) to a PNG.",
            .category = "Render", .verb = "render", .positionals = {"input"},
            .details = "A .json file whose \"format\" is \"isolab-scene\" is a document scene (the app's; isolab-cli's --scene files):\n"
                       "its visible nodes are drawn by the raytracer.whitted scene renderer, seen from --camera or its first visible camera\n"
                       "(its report has no primary_rays or supersampled_pixels).\n"
                       "JSON keys: output, width, height, aa, threads, adaptive, primary_rays, supersampled_pixels, objects, lights, seconds, rays, mrays_per_s."};
}

/// The image settings both scene kinds share (--width, --height, --aa, --threads, --adaptive,
/// --aa-threshold), into RenderOptions (the ray tracer's own scenes) or RenderRequest (document scenes).
template <typename Settings>
Settings imageSettings(const ParameterValues& values) {
    Settings settings;
    settings.width = static_cast<int>(values.getInt("width"));
    settings.height = static_cast<int>(values.getInt("height"));
    settings.samplesPerAxis = static_cast<int>(values.getInt("aa"));
    settings.threads = static_cast<int>(values.getInt("threads"));
    settings.adaptive = values.getBool("adaptive");
    settings.adaptiveThreshold = values.getDouble("aa-threshold");
    return settings;
}

/// The report keys both scene kinds share: the PNG written (also the run's file), its size, the
/// sampling settings, the scene's counts and the ray throughput.
template <typename Settings>
RunOutput imageReport(const std::filesystem::path& output, int width, int height, const Settings& settings, std::int64_t objects,
                      std::int64_t lights, double seconds, std::int64_t rays) {
    RunOutput out;
    out.report["output"] = output.string();
    out.report["width"] = static_cast<std::int64_t>(width);
    out.report["height"] = static_cast<std::int64_t>(height);
    out.report["aa"] = static_cast<std::int64_t>(settings.samplesPerAxis);
    out.report["threads"] = static_cast<std::int64_t>(settings.threads);
    out.report["adaptive"] = settings.adaptive;
    out.report["objects"] = objects;
    out.report["lights"] = lights;
    out.report["seconds"] = seconds;
    out.report["rays"] = rays;
    out.report["mrays_per_s"] = seconds > 0 ? static_cast<double>(rays) / seconds * 1e-6 : 0.0;
    out.files.push_back(output);
    return out;
}

/// A .json file whose top-level "format" is "isolab-scene" (anything unreadable is left to the
/// JSON scene reader's messages).
bool isDocumentScene(const std::filesystem::path& path) {
    if (path.extension() != ".json") return false;
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        return j.is_object() && j.contains("format") && j.at("format") == kSceneFormatName;
    } catch (const nlohmann::json::exception&) {
        return false;
    }
}

/// A document scene through the same code as the app's renderer (renderDocument).
Result<RunOutput> runDocument(const ParameterValues& values, Context& context) {
    const std::filesystem::path scenePath = values.getString("input");
    const std::filesystem::path output = values.getString("output");
    auto document = loadScene(scenePath, context.registry() ? &context.registry()->nodeTypes() : nullptr);
    if (!document) return Result<RunOutput>::failureFrom(document);
    auto request = imageSettings<RenderRequest>(values);
    request.time = values.getDouble("time");
    auto done = renderDocument(*document, request, context, {}, static_cast<NodeId>(values.getInt("camera")));
    if (!done) {
        std::vector<Diagnostic> d = done.diagnostics();
        for (auto& x : d)
            if (x.message != "cancelled") x.location = scenePath.string() + (x.location.empty() ? "" : ": " + x.location);
        return Result<RunOutput>::failure(d);
    }
    const RenderedImage& image = done->image;
    geom::PngImage rgb{image.width, image.height, 3, {}};
    rgb.pixels.reserve(image.rgba.size() / 4 * 3);
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) rgb.pixels.insert(rgb.pixels.end(), {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]});
    if (auto ok = geom::writePng(rgb, output); !ok) return Result<RunOutput>::failureFrom(ok);
    context.progress(1.0, "done");
    RunOutput out = imageReport(output, image.width, image.height, request, static_cast<std::int64_t>(done->objects),
                                static_cast<std::int64_t>(done->lights), image.seconds, static_cast<std::int64_t>(image.rays));
    out.report["time"] = request.time;
    return out;
}

Result<RunOutput> runRender(const ParameterValues& values, Context& context) {
    const std::string id = renderInfo().id;
    const std::filesystem::path scenePath = values.getString("input");
    const std::filesystem::path output = values.getString("output");
    if (isDocumentScene(scenePath)) return runDocument(values, context);
    if (values.getInt("camera") != 0)
        return Result<RunOutput>::failure("--camera applies to document scenes (\"format\": \"isolab-scene\") only", id + ": camera");
    if (values.getDouble("time") != 0)
        return Result<RunOutput>::failure("--time applies to document scenes (\"format\": \"isolab-scene\") only: these files are static", id + ": time");
    auto scene = readScene(scenePath);
    if (!scene) return Result<RunOutput>::failureFrom(scene);
    auto options = imageSettings<RenderOptions>(values);
    options.progress = [&context](double f) { return context.progress(0.95 * f, "rendering"); };
    RenderStats stats;
    const Image image = render(**scene, options, stats);
    if (stats.cancelled) return Result<RunOutput>::failure({cancelledDiagnostic(id)});
    if (auto ok = geom::writePng(toSrgb8(image), output); !ok) return Result<RunOutput>::failureFrom(ok);
    context.progress(1.0, "done");
    RunOutput out = imageReport(output, options.width, options.height, options, static_cast<std::int64_t>((*scene)->objectCount()),
                                static_cast<std::int64_t>((*scene)->lights.size()), stats.seconds, static_cast<std::int64_t>(stats.rays));
    out.report["primary_rays"] = static_cast<std::int64_t>(stats.primaryRays);
    out.report["supersampled_pixels"] = static_cast<std::int64_t>(stats.supersampledPixels);
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeRenderAlgorithm() { return makeAlgorithm(renderInfo(), renderParameters(), runRender); }

}  // namespace isolab::raytracer
