#pragma once
/// @file SceneJson.h
/// @brief The JSON scene format of docs/raytracer-scene.md read into a RenderScene: camera, lights,
/// objects (every primitive of Primitives.h, meshes, CSG nodes) with transforms and materials.
/// Validation is strict: unknown keys, wrong types and out-of-range values are errors whose
/// location is the JSON path ("/objects/2/radius").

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

/// An object's "transform" list as one transform (the first entry acts first), as the reader places
/// objects; fails with the JSON path under @p path. For the document importer (PovImport.h).
Result<Transform> sceneJsonTransform(const nlohmann::json& list, const std::string& path);

/// The frame the reader places axis primitives (cylinder, cone, disc) with: their +z onto
/// @p axisUnit, their origin at @p base.
Transform sceneJsonAxisFrame(const Point3& base, const Vector3& axisUnit);

}  // namespace isolab::raytracer
