// raytracer.render: read a JSON or POV-Ray-subset scene, ray trace it on all cores, write an sRGB PNG atomically.
#include "RenderAlgorithm.h"

#include "PngWriter.h"
#include "Renderer.h"
#include "PovParser.h"

namespace isolab::raytracer {

using namespace plugin;

namespace {

std::vector<ParameterSpec> renderParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".json", ".pov"}).withHelp("the scene file: JSON (docs/raytracer-scene.md) or the POV-Ray subset (docs/raytracer-pov-subset.md)"),
        param::path("output", PathRole::Output).withExtensions({".png"}).withShortName('o').withHelp("the PNG to write (atomically)"),
        param::integer("width", 640).withRange(1, 16384).withHelp("image width in pixels"),
        param::integer("height", 480).withRange(1, 16384).withHelp("image height in pixels"),
        param::integer("aa", 1).withRange(1, 16).withHelp("N: N×N stratified samples per pixel"),
        param::integer("threads", 0).withRange(0, 1024).withHelp("worker threads (0: all cores)"),
    };
}

AlgorithmInfo renderInfo() {
    AlgorithmInfo info;
    info.id = "raytracer.render";
    info.label = "Ray trace";
    info.summary = "Renders a JSON or POV-Ray-subset scene by Whitted ray tracing (exact primitives, CSG, reflection, refraction) to a PNG.";
    info.category = "Render";
    info.verb = "render";
    info.positionals = {"input"};
    info.details = "JSON keys: output, width, height, aa, threads, objects, lights, seconds, rays, mrays_per_s.";
    return info;
}

class RenderAlgorithm : public Algorithm {
public:
    AlgorithmInfo info() const override { return renderInfo(); }
    std::vector<ParameterSpec> parameters() const override { return renderParameters(); }

    Result<RunOutput> run(const ParameterValues& values, Context& context) const override {
        const std::string id = renderInfo().id;
        const std::filesystem::path scenePath = values.getString("input");
        const std::filesystem::path output = values.getString("output");
        auto scene = readScene(scenePath);
        if (!scene) return Result<RunOutput>::failureFrom(scene);
        RenderOptions options;
        options.width = static_cast<int>(values.getInt("width"));
        options.height = static_cast<int>(values.getInt("height"));
        options.samplesPerAxis = static_cast<int>(values.getInt("aa"));
        options.threads = static_cast<int>(values.getInt("threads"));
        options.progress = [&context](double f) { return context.progress(0.95 * f, "rendering"); };
        RenderStats stats;
        const Image image = render(**scene, options, stats);
        if (stats.cancelled) return Result<RunOutput>::failure({cancelledDiagnostic(id)});
        if (auto ok = writeImagePng(image, output); !ok) return Result<RunOutput>::failureFrom(ok);
        context.progress(1.0, "done");
        RunOutput out;
        out.report["output"] = output.string();
        out.report["width"] = static_cast<std::int64_t>(options.width);
        out.report["height"] = static_cast<std::int64_t>(options.height);
        out.report["aa"] = static_cast<std::int64_t>(options.samplesPerAxis);
        out.report["threads"] = static_cast<std::int64_t>(options.threads);
        out.report["objects"] = static_cast<std::int64_t>((*scene)->objectCount());
        out.report["lights"] = static_cast<std::int64_t>((*scene)->lights.size());
        out.report["seconds"] = stats.seconds;
        out.report["rays"] = static_cast<std::int64_t>(stats.rays);
        out.report["mrays_per_s"] = stats.seconds > 0 ? static_cast<double>(stats.rays) / stats.seconds * 1e-6 : 0.0;
        out.files.push_back(output);
        return out;
    }
};

}  // namespace

std::unique_ptr<Algorithm> makeRenderAlgorithm() { return std::make_unique<RenderAlgorithm>(); }

}  // namespace isolab::raytracer
