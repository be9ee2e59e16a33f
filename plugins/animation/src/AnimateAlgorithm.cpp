// animation.animate (verb `animate`): the scene rendered at every frame of a time span by a scene
// renderer (the ray tracer by default) into a numbered PNG sequence and/or a video (FFmpeg), with
// progress and cancel; nothing is left behind by a failed or cancelled run. Parameter table at the
// top, then the run.
#include "AnimationAlgorithms.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include "VideoWriter.h"
#include "isolab/geom/AtomicFolder.h"
#include "isolab/geom/PngFile.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::animation {

using namespace plugin;

namespace {

constexpr const char* kId = "animation.animate";

std::vector<ParameterSpec> animateParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions({".json"}).makeOptional()
            .withHelp("a document scene; without it, the document (--scene DOC.json)"),
        param::path("output", PathRole::Output).withExtensions({".mp4", ".mkv", ".mov", ".avi", ".webm"}).withShortName('o').makeOptional()
            .withHelp("the video (H.264 in .mp4, .mkv and .mov; MPEG-4 in .avi; VP9 in .webm), written atomically"),
        param::path("sequence", PathRole::Output).makeOptional().withHelp("a folder: every frame as frame_0000.png, frame_0001.png, ..."),
        param::real("start", 0.0).withUnits("s").withHelp("the first frame's time"),
        param::real("end", 0.0).withUnits("s").withHelp("the last frame's time (0: the scene's last key)"),
        param::real("fps", 24.0).withRange(0, 240, true).withUnits("1/s").withHelp("frames per second"),
        param::integer("width", 640).withRange(2, 8192).withHelp("frame width in pixels (even for a video)"),
        param::integer("height", 480).withRange(2, 8192).withHelp("frame height in pixels (even for a video)"),
        param::integer("aa", 1).withRange(1, 16).withHelp("antialiasing: N x N samples per pixel"),
        param::integer("quality", 18).withRange(0, 51).withHelp("video quality: H.264's constant rate factor (0 lossless, 18 near lossless, 28 small)"),
        param::vec3("background", Vec3{0.02, 0.025, 0.035}).withHelp("the colour behind everything, linear RGB (frames are opaque)"),
        param::text("renderer", "raytracer.whitted").withHelp("the scene renderer (a plugin's; `isolab-cli plugins` lists them)"),
        param::integer("threads", 0).withRange(0, 1024).withHelp("render threads (0: all cores)"),
    };
}

AlgorithmInfo animateInfo() {
    return {.id = kId, .label = "Render animation",
            .summary = "Renders the scene at every frame of a time span into a PNG sequence and/or a video (FFmpeg).",
            .category = "Animation", .verb = "animate", .positionals = {"input"},
            .details = "Each frame is the scene at its time (its animation nodes evaluated there) through the scene's first camera.\n"
                       "JSON keys: frames, start_s, end_s, fps, width, height, renderer, codec, rays, seconds, output, sequence."};
}

Result<RunOutput> runAnimate(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    if (!values.has("output") && !values.has("sequence"))
        return R::failure({parameterError("output", "is required (or --sequence): where the frames go", kId)});
    std::optional<Scene> loaded;
    auto chosen = inputScene(values, context, loaded);
    if (!chosen) return R::failureFrom(chosen);
    const Scene* scene = *chosen;
    if (!scene) return R::failure({parameterError("input", "is required: a document scene file, or the document (--scene DOC.json)", kId)});
    const SceneRenderer* renderer = context.registry() ? context.registry()->sceneRenderer(values.getString("renderer")) : nullptr;
    if (!renderer) {
        std::string known;
        if (context.registry())
            for (const SceneRenderer& r : context.registry()->sceneRenderers()) known += (known.empty() ? "" : ", ") + r.id;
        return R::failure({parameterError("renderer", "'" + values.getString("renderer") + "' is not a loaded scene renderer (" + (known.empty() ? "none is" : known) + ")", kId)});
    }
    const double start = values.getDouble("start"), fps = values.getDouble("fps");
    double end = values.getDouble("end");
    if (end == 0) {
        const auto range = animationRange(*scene);
        if (!range) return R::failure({parameterError("end", "is needed: nothing in the scene is animated, so it has no last key", kId)});
        end = range->second;
    }
    if (!(end >= start)) return R::failure({parameterError("end", "lies before the start", kId)});
    const auto frames = static_cast<std::int64_t>(std::floor((end - start) * fps + 1e-9)) + 1;
    if (frames > 100000) return R::failure({parameterError("fps", std::to_string(frames) + " frames is more than 100000: shorten the span or lower the rate", kId)});

    RenderRequest request;
    request.width = static_cast<int>(values.getInt("width"));
    request.height = static_cast<int>(values.getInt("height"));
    request.samplesPerAxis = static_cast<int>(values.getInt("aa"));
    request.adaptive = request.samplesPerAxis > 1;
    request.threads = static_cast<int>(values.getInt("threads"));
    request.background = values.getVec3("background");
    std::optional<VideoWriter> video;
    if (values.has("output")) {
        VideoOptions options{.width = request.width, .height = request.height, .framesPerSecond = fps, .quality = static_cast<int>(values.getInt("quality"))};
        auto opened = VideoWriter::open(values.getString("output"), options);
        if (!opened) return R::failureFrom(opened);
        video = std::move(*opened);
    }
    std::optional<AtomicFolder> folder;  // the PNGs, moved in only when every frame is written
    if (values.has("sequence")) {
        folder.emplace(values.getString("sequence"));
        if (auto ok = folder->open(); !ok) return R::failureFrom(ok);
    }
    std::uint64_t rays = 0;
    double seconds = 0;
    for (std::int64_t f = 0; f < frames; ++f) {
        request.time = start + static_cast<double>(f) / fps;
        if (!context.progress(static_cast<double>(f) / static_cast<double>(frames), "frame " + std::to_string(f + 1) + " of " + std::to_string(frames)))
            return R::failure({cancelledDiagnostic(kId)});
        auto image = renderer->render(*scene, request, context, {});
        if (!image) return R::failureFrom(image);
        rays += image->rays;
        seconds += image->seconds;
        for (std::size_t i = 3; i < image->rgba.size(); i += 4) image->rgba[i] = 255;  // opaque: the background is a colour
        if (video)
            if (auto ok = video->addFrame(image->rgba); !ok) return R::failureFrom(ok);
        if (folder) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%04lld.png", static_cast<long long>(f));
            geom::PngImage png{.width = image->width, .height = image->height, .channels = 4, .pixels = std::move(image->rgba)};
            if (auto ok = geom::writePng(png, folder->temporaryPath() / name); !ok) return R::failureFrom(ok);
        }
    }
    RunOutput out;
    if (video) {
        if (auto ok = video->finish(); !ok) return R::failureFrom(ok);
        out.report["output"] = values.getString("output");
        out.report["codec"] = video->codecName();
        out.files.push_back(values.getString("output"));
    }
    if (folder) {
        if (auto ok = folder->commit(); !ok) return R::failureFrom(ok);
        out.report["sequence"] = values.getString("sequence");
    }
    out.report["frames"] = frames;
    out.report["start_s"] = start;
    out.report["end_s"] = end;
    out.report["fps"] = fps;
    out.report["width"] = static_cast<std::int64_t>(request.width);
    out.report["height"] = static_cast<std::int64_t>(request.height);
    out.report["renderer"] = renderer->id;
    out.report["rays"] = static_cast<std::int64_t>(rays);
    out.report["seconds"] = seconds;
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeAnimateAlgorithm() { return makeAlgorithm(animateInfo(), animateParameters(), runAnimate); }

}  // namespace isolab::animation
