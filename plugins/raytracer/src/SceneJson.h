#pragma once
/// @file SceneJson.h
/// @brief The JSON scene format of docs/raytracer-scene.md read into a RenderScene: camera, lights,
/// objects (every primitive of Primitives.h, meshes, CSG nodes) with transforms and materials.
/// Validation is strict: unknown keys, wrong types and out-of-range values are errors whose
/// location is the JSON pointer ("/objects/2/radius"). Objects' "transform"s are the one transform
/// dialect of the spec files (isolab/spec/SpecTransform.h, plugins/shared).

#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "Renderer.h"
#include "isolab/geom/Result.h"

namespace isolab::raytracer {

/// Parses @p text; mesh files are resolved against @p baseDirectory.
Result<std::shared_ptr<RenderScene>> parseSceneJson(const std::string& text, const std::filesystem::path& baseDirectory);

/// Reads and parses the scene file @p path.
Result<std::shared_ptr<RenderScene>> readSceneJson(const std::filesystem::path& path);

/// The frame the reader places axis primitives (cylinder, cone, disc) with: their +z onto
/// @p axisUnit, their origin at @p base.
Transform sceneJsonAxisFrame(const Point3& base, const Vector3& axisUnit);

}  // namespace isolab::raytracer
