// What the animation plugin's verbs share (AnimationAlgorithms.h).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "AnimationAlgorithms.h"
#include "Fluid.h"
#include "MeshSequence.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"
#include "isolab/volume/MemoryBudget.h"

namespace isolab::animation {

using namespace plugin;

namespace {

/// Signed distance (m) of a uniformly scaled sphere or box primitive in its world frame; nullopt
/// for other nodes.
std::optional<std::function<double(const geom::Point3&)>> exactObstacle(const Node& node, const geom::Transform& world) {
    if (node.type != "primitive" || node.mesh) return std::nullopt;
    auto shape = textProperty(node, "shape", "sphere");
    if (!shape) return std::nullopt;
    const geom::Transform inverse = world.inverse();
    const geom::Mat3d l = world.linear();
    const double scale = std::hypot(l(0, 0), l(1, 0), l(2, 0));
    if (*shape == "sphere") {
        auto radius = realProperty(node, "radius", 1.0);
        if (!radius) return std::nullopt;
        const double r = *radius;
        return [inverse, r, scale](const geom::Point3& p) {
            const geom::Point3 q = inverse(geom::Point3{p.x / kMetresPerMm, p.y / kMetresPerMm, p.z / kMetresPerMm});
            return (std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z) - r) * scale * kMetresPerMm;
        };
    }
    if (*shape == "box") {
        const Value* size = node.property("size");
        const Vec3 s = size && std::holds_alternative<Vec3>(*size) ? std::get<Vec3>(*size) : Vec3{1, 1, 1};
        return [inverse, s](const geom::Point3& p) {
            const geom::Point3 q = inverse(geom::Point3{p.x / kMetresPerMm, p.y / kMetresPerMm, p.z / kMetresPerMm});
            const double d = std::max({std::abs(q.x) - s[0] / 2, std::abs(q.y) - s[1] / 2, std::abs(q.z) - s[2] / 2});
            return d;  // the sign is what marks cells
        };
    }
    return std::nullopt;
}

}  // namespace

Result<const Scene*> inputScene(const ParameterValues& values, Context& context, std::optional<Scene>& holder) {
    if (!values.has("input")) return context.scene();
    auto read = loadScene(values.getString("input"), context.registry() ? &context.registry()->nodeTypes() : nullptr);
    if (!read) return Result<const Scene*>::failureFrom(read);
    holder = std::move(*read);
    return &*holder;
}

Status emitMeshFrames(const ParameterValues& values, std::size_t count, const std::function<geom::TriangleMesh(std::size_t, bool last)>& frame,
                      const std::string& name, double start, double fps, double from, Context& context, RunOutput& out, const std::string& algorithmId) {
    const bool toScene = values.getBool("add-to-scene");
    if (values.has("sequence"))
        if (auto ok = writeMeshFrames(values.getString("sequence"), count, [&](std::size_t f) { return frame(f, !toScene); }, context, out, from, 1.0, algorithmId);
            !ok)
            return ok;
    if (!toScene) return Ok{};
    std::vector<geom::TriangleMesh> meshes;
    meshes.reserve(count);
    for (std::size_t f = 0; f < count; ++f) meshes.push_back(frame(f, true));
    auto tree = meshSequenceTree(name, std::move(meshes), start, fps, algorithmId);
    if (!tree) return Status::failureFrom(tree);
    out.command = std::make_unique<AddNodeCommand>(std::move(*tree));
    return Ok{};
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

Result<std::size_t> memoryBudgetOption(const ParameterValues& values, const std::string& algorithmId) {
    if (!values.has("max-memory")) return volume::availablePhysicalMemory();
    auto bytes = volume::parseMemorySize(values.getString("max-memory"));
    if (!bytes) return Result<std::size_t>::failure({parameterError("max-memory", bytes.errorText(), algorithmId)});
    return std::size_t(*bytes);
}

Result<std::size_t> markSceneObstacles(const Scene* scene, MacGrid& grid, Context& context, const std::string& algorithmId) {
    std::size_t obstacleCells = 0;
    if (scene) {
        auto evaluated = sceneAtTime(*scene, 0);
        if (!evaluated) return Result<std::size_t>::failureFrom(evaluated);
        for (NodeId id : evaluated->nodeIds()) {
            const Node& node = evaluated->node(id);
            if (!shownInScene(*evaluated, id) || node.type == "volume" || node.type == "group" || node.type == "animation") continue;
            auto world = worldTransform(*evaluated, id);
            if (!world) return Result<std::size_t>::failureFrom(world);
            if (auto exact = exactObstacle(node, *world)) {
                obstacleCells += grid.addSolid(*exact);
                continue;
            }
            if (!node.mesh || node.mesh->vertexCount() == 0) continue;
            double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
            for (const auto& p : node.mesh->positions) {
                const geom::Point3 q = (*world)(geom::Point3{p[0], p[1], p[2]});
                const double c[3] = {q.x, q.y, q.z};
                for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
            }
            context.warn(describeNode(node) + " is an obstacle by its bounding box", algorithmId);
            obstacleCells += grid.addSolid([lo, hi](const geom::Point3& p) {
                const double c[3] = {p.x / kMetresPerMm, p.y / kMetresPerMm, p.z / kMetresPerMm};
                double d = -1e300;
                for (int k = 0; k < 3; ++k) d = std::max({d, lo[k] - c[k], c[k] - hi[k]});
                return d;
            });
        }
    }
    return obstacleCells;
}

}  // namespace isolab::animation
