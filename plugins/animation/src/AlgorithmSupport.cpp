// What the animation plugin's verbs share (AnimationAlgorithms.h).
#include <cstdio>

#include "AnimationAlgorithms.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"

namespace isolab::animation {

using namespace plugin;

Result<const Scene*> inputScene(const ParameterValues& values, Context& context, std::optional<Scene>& holder) {
    if (!values.has("input")) return context.scene();
    auto read = loadScene(values.getString("input"), context.registry() ? &context.registry()->nodeTypes() : nullptr);
    if (!read) return Result<const Scene*>::failureFrom(read);
    holder = std::move(*read);
    return &*holder;
}

Status writeMeshFrames(const std::filesystem::path& folder, std::size_t count, const std::function<geom::TriangleMesh(std::size_t)>& frame, Context& context,
                       RunOutput& out, double from, double to, const std::string& algorithmId) {
    if (!context.registry()) return Status::failure("no registry to write meshes with", algorithmId);
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) return Status::failure("cannot make the folder: " + ec.message(), folder.string());
    for (std::size_t f = 0; f < count; ++f) {
        if (!context.progress(from + (to - from) * static_cast<double>(f) / static_cast<double>(count), "writing frame " + std::to_string(f)))
            return Status::failure({cancelledDiagnostic(algorithmId)});
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04zu.ply", f);
        if (auto ok = context.registry()->writeMesh(frame(f), folder / name, context); !ok) return ok;
        out.files.push_back(folder / name);
    }
    out.report["sequence"] = folder.string();
    return Ok{};
}

}  // namespace isolab::animation
