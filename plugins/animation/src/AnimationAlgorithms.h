#pragma once
/// @file AnimationAlgorithms.h
/// @brief The animation plugin's algorithms (one file each): animation.mocap (verb `mocap`),
/// animation.skin (verb `skin`), animation.cloth (verb `cloth`), animation.ik (verb `ik`),
/// animation.animate (verb `animate`), animation.gltf (verb `gltf`),
/// animation.fluid (verb `fluid`), animation.smoke (verb `smoke`).

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Scene.h"

namespace isolab::animation {

class MacGrid;

/// The verbs take millimetres, the fluid solvers metres.
inline constexpr double kMetresPerMm = 0.001;

std::unique_ptr<plugin::Algorithm> makeMocapAlgorithm();
std::unique_ptr<plugin::Algorithm> makeSkinAlgorithm();
std::unique_ptr<plugin::Algorithm> makeClothAlgorithm();
std::unique_ptr<plugin::Algorithm> makeIkAlgorithm();
std::unique_ptr<plugin::Algorithm> makeAnimateAlgorithm();
std::unique_ptr<plugin::Algorithm> makeGltfAlgorithm();
std::unique_ptr<plugin::Algorithm> makeFluidAlgorithm();
std::unique_ptr<plugin::Algorithm> makeSmokeAlgorithm();

// Shared by the verbs (AlgorithmSupport.cpp).

/// The scene a verb works on: the "input" scene file (loaded into @p holder, types from the
/// registry), else the document (nullptr when there is none).
Result<const plugin::Scene*> inputScene(const plugin::ParameterValues& values, plugin::Context& context, std::optional<plugin::Scene>& holder);

/// Writes @p count meshes, made by @p frame(k), into @p folder as frame_0000.ply, ... (the folder
/// made if missing), with progress from @p from to @p to; the files join @p out.
Status writeMeshFrames(const std::filesystem::path& folder, std::size_t count, const std::function<geom::TriangleMesh(std::size_t)>& frame,
                       plugin::Context& context, plugin::RunOutput& out, double from, double to, const std::string& algorithmId);

/// What the verbs that make a mesh per frame (cloth, fluid, skin) do with their @p count frames:
/// --sequence writes them (writeMeshFrames, progress from @p from to 1), --add-to-scene makes them
/// the verb's command: a mesh sequence named @p name from @p start s at @p fps that the Timeline
/// plays one frame at a time. @p frame(k, last) makes frame k; @p last says it is not asked for
/// again, so a verb holding its frames may move it out.
Status emitMeshFrames(const plugin::ParameterValues& values, std::size_t count, const std::function<geom::TriangleMesh(std::size_t, bool last)>& frame,
                      const std::string& name, double start, double fps, double from, plugin::Context& context, plugin::RunOutput& out,
                      const std::string& algorithmId);

/// The "max-memory" option in bytes, or the available physical memory when it is not given.
Result<std::size_t> memoryBudgetOption(const plugin::ParameterValues& values, const std::string& algorithmId);

/// Marks the cells of @p grid (metres; the scene in mm) inside the visible objects of @p scene at
/// t = 0 as Solid: sphere and box primitives exactly, other meshes by their bounding boxes (with a
/// warning each). No scene: nothing. @return the number of cells marked.
Result<std::size_t> markSceneObstacles(const plugin::Scene* scene, MacGrid& grid, plugin::Context& context, const std::string& algorithmId);

}  // namespace isolab::animation
