#pragma once
/// @file DocumentScene.h
/// @brief The document scene (plugin::Scene, the tree every plugin and view shares) as a ray-traced
/// RenderScene, and the "raytracer.whitted" SceneRenderer (SceneRenderer.h) built on it.
///
/// The walk starts at the root, composes the nodes' "transform" (parent-from-local) down the tree and
/// skips invisible nodes with their subtrees. "primitive" nodes become the exact shapes in the
/// canonical frame of libgeom's tessellation (geom/Primitives.h: sphere, torus and box about the
/// origin, cylinder and cone along +z from z = 0, disc in z = 0; a mesh payload lies in the node's
/// local frame, like the exact shape); "csg" nodes the exact CSG of their children, folded left in
/// order (the children are operands, drawn only through the CSG, hidden or not); nodes with a mesh
/// payload (mesh, sweep, isosurfaces) triangle meshes; "surface" nodes the exact spline surface
/// (NurbsShape.h, control points in scene coordinates by worldSurface; not a CSG operand); the
/// raytracer.plane / .polygon / .quadric types (raytracerNodeTypes()) the POV-Ray shapes the core
/// types lack. Point lights are exact;
/// directional, spot and area lights get the nearest point light with a warning naming the node.
/// Materials come from the "material" node a node refers to, else its nearest ancestor's.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "Renderer.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneRenderer.h"

namespace isolab::raytracer {

/// A document scene ready to trace: the objects and lights (prepared), and the camera node's view.
struct DocumentScene {
    std::shared_ptr<RenderScene> scene;
    /// The requested camera node's view, else the first visible camera node's (nullopt: none).
    std::optional<plugin::RenderView> camera;
};

/// Builds the render scene; warnings (skipped nodes, approximated lights) go to @p context. Fails
/// naming the node for bad references (a material that is missing or not a material node), shapes
/// that cannot be traced (a non-solid CSG operand, a singular transform), or a @p cameraNode that is
/// not a camera node of the scene (kNoNode: the first visible camera).
Result<DocumentScene> buildDocumentScene(const plugin::Scene& scene, plugin::Context& context,
                                         plugin::NodeId cameraNode = plugin::kNoNode);

/// The ray tracer's camera for a document view at an image size: right-handed, the vertical field
/// of view turned into the horizontal angle for width / height. Fails for a degenerate view.
Result<Camera> cameraForView(const plugin::RenderView& view, int width, int height);

/// What renderDocument returns besides the image.
struct DocumentRender {
    plugin::RenderedImage image;
    std::size_t objects = 0, lights = 0;
};

/// The SceneRenderer contract (SceneRenderer.h) for the document @p scene, with an optional camera
/// node that overrides the first visible one when @p request has no view.
Result<DocumentRender> renderDocument(const plugin::Scene& scene, const plugin::RenderRequest& request, plugin::Context& context,
                                      const std::function<void(const plugin::RenderTile&)>& onTile,
                                      plugin::NodeId cameraNode = plugin::kNoNode);

/// The renderer the plugin registers: id "raytracer.whitted", label "Ray tracer (Whitted)".
plugin::SceneRenderer makeWhittedRenderer();

/// The node types for POV-Ray shapes the core types lack: "raytracer.plane" (normal, distance),
/// "raytracer.polygon" (points, 3 reals each) and "raytracer.quadric" (coefficients A..J).
std::vector<plugin::NodeTypeSpec> raytracerNodeTypes();

}  // namespace isolab::raytracer
