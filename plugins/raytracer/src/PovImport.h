#pragma once
/// @file PovImport.h
/// @brief The POV-Ray subset (docs/raytracer-pov-subset.md) as document nodes, so the app and
/// isolab-view open .pov scenes: the scene importer "raytracer.pov".
///
/// The tree's root is a group whose transform mirrors z (POV-Ray's frame is left-handed, the
/// document's right-handed), so the document renderer draws the same image as `render FILE.pov`.
/// Spheres, boxes, cylinders, pointed cones, tori, discs and superquadrics become "primitive" nodes
/// (with libgeom's tessellation as their mesh payload); CSG "csg" nodes; planes, polygons and
/// quadrics (and infinite cylinders, as quadrics) the raytracer.* types; meshes and truncated cones
/// "mesh" nodes; lights point "light" nodes; the camera a "camera" node (its horizontal angle turned
/// into the vertical field of view for POV-Ray's default 4:3 image); finishes "material" nodes under
/// a "Materials" group. What the document cannot hold (a finish's ambient and diffuse weights,
/// filter, a disc's hole, the background) is reported as a warning naming the POV object.

#include <filesystem>
#include <string>

#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/IO.h"
#include "isolab/plugin/Scene.h"

namespace isolab::raytracer {

/// POV scene text as a node tree (nodes[0] the root group, ids 1...); mesh files are resolved
/// against @p baseDirectory; @p name names the root group. Diagnostics carry "line:column".
Result<plugin::NodeTree> importPovText(const std::string& text, const std::filesystem::path& baseDirectory, const std::string& name,
                                       plugin::Context& context);

/// Reads a .pov file into a node tree; diagnostics carry "path:line:column".
Result<plugin::NodeTree> importPovFile(const std::filesystem::path& path, plugin::Context& context);

/// The importer the plugin registers (id "raytracer.pov", extension ".pov").
plugin::SceneImporter makePovImporter();

}  // namespace isolab::raytracer
