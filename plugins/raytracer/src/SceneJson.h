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

/// A scene format's parser: the text and the folder its relative paths are read from.
using SceneParser = Result<std::shared_ptr<RenderScene>> (*)(const std::string& text, const std::filesystem::path& baseDirectory);

/// Reads the scene file @p path whole and parses it with @p parse: "cannot open the scene file" when
/// it cannot be read, the parser's diagnostics located in the file ("scene.pov:3:7") when it fails.
Result<std::shared_ptr<RenderScene>> readSceneFile(const std::filesystem::path& path, SceneParser parse);

/// The frame the reader places axis primitives (cylinder, cone, disc) with: their +z onto
/// @p axisUnit, their origin at @p base.
Transform sceneJsonAxisFrame(const Point3& base, const Vector3& axisUnit);

}  // namespace isolab::raytracer
