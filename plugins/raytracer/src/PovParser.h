#pragma once
/// @file PovParser.h
/// @brief The documented subset of POV-Ray 3.7's scene language (docs/raytracer-pov-subset.md)
/// translated onto the JSON scene of docs/raytracer-scene.md, so both formats build the same
/// RenderScene. Anything outside the subset is an error at its "line:column", never a silent skip;
/// errors the JSON reader finds in the translation (a negative radius, say) are reported at the
/// POV object they came from.

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "Renderer.h"
#include "isolab/geom/Result.h"

namespace isolab::raytracer {

/// A POV scene as a JSON scene, with the POV position ("line:column") of every JSON path that
/// stands for a POV statement (the camera, each light, each object).
struct PovTranslation {
    nlohmann::json scene;
    std::vector<std::pair<std::string, std::string>> locations;
};

/// Translates POV scene text; diagnostics carry "line:column".
Result<PovTranslation> translatePov(const std::string& text);

/// Parses POV scene text into a render scene; diagnostics carry "line:column".
Result<std::shared_ptr<RenderScene>> parseScenePov(const std::string& text, const std::filesystem::path& baseDirectory);

/// Reads and parses the POV scene file @p path; diagnostics carry "path:line:column".
Result<std::shared_ptr<RenderScene>> readScenePov(const std::filesystem::path& path);

/// Reads a scene by its extension: .pov (this subset) or .json (SceneJson.h).
Result<std::shared_ptr<RenderScene>> readScene(const std::filesystem::path& path);

}  // namespace isolab::raytracer
