#pragma once
/// @file SceneRenderer.h
/// @brief A renderer a plugin offers for the document scene (the ray tracer now; radiosity and
/// others later): it renders a Scene, read-only, through a camera into an sRGB image, tile by
/// tile, handing each finished tile to the host so the host can show a progressive preview.
/// Progress and cancel go through the Context, as for algorithms; a cancelled render fails with
/// cancelledDiagnostic() and its partial image is not returned.
///
/// What a renderer draws: every visible node it understands (primitive, csg, mesh, sweep with a
/// mesh payload, ...), placed by the product of the "transform" properties from the root down,
/// lit by the scene's light nodes, with the materials its nodes reference. Nodes it cannot draw
/// are skipped with a Context warning naming the node, never silently.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Value.h"

namespace isolab::plugin {

class Context;
class Scene;

/// A pinhole camera in scene coordinates (LPS mm for the app's documents), right-handed: the image
/// shows +up at the top and the right-hand side of the view direction on the right (as VTK's
/// camera; the camera node's properties mean the same).
struct RenderView {
    Vec3 position{0, 0, 500};
    Vec3 target{0, 0, 0};
    Vec3 up{0, 1, 0};
    double verticalFovDegrees = 30;  ///< vertical field of view (VTK's view angle, the camera node's "fov")
};

struct RenderRequest {
    int width = 640, height = 480;
    /// Antialiasing: N×N stratified samples per pixel (1: one ray through each pixel centre).
    int samplesPerAxis = 1;
    /// With samplesPerAxis > 1: supersample only pixels whose first samples disagree by more than
    /// adaptiveThreshold (sum of the absolute RGB differences, as POV-Ray's +A).
    bool adaptive = false;
    double adaptiveThreshold = 0.3;
    int threads = 0;  ///< 0: all cores
    /// The time in seconds the scene is rendered at: its animation nodes evaluated there
    /// (sceneAtTime, SceneTime.h). A scene without animation nodes is the same at every time.
    double time = 0;
    /// The camera; nullopt: the scene's first visible camera node (none: the renderer frames the
    /// scene with a default camera and a warning, or fails when nothing is bounded).
    std::optional<RenderView> view;
    /// Linear RGB behind everything.
    Vec3 background{0, 0, 0};
    /// Without light nodes in the scene: a white point light at the camera (else the image is
    /// black apart from ambient light).
    bool headlightWhenUnlit = true;
};

/// 8-bit sRGB, RGBA interleaved (alpha 255 where a ray hit something, 0 for background), row 0 at
/// the top.
struct RenderedImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    double seconds = 0;
    std::uint64_t rays = 0;
};

/// A finished part of the image: @c rgba holds width × height × 4 bytes, row by row.
struct RenderTile {
    int x = 0, y = 0, width = 0, height = 0;
    const std::uint8_t* rgba = nullptr;
};

struct SceneRenderer {
    std::string id;     ///< "raytracer.whitted"
    std::string label;  ///< "Ray tracer (Whitted)"
    /// Renders; @p onTile (may be empty) is called once per finished tile, from any of the
    /// render's threads but never two at once, and must return quickly (copy the pixels).
    std::function<Result<RenderedImage>(const Scene& scene, const RenderRequest& request, Context& context,
                                        const std::function<void(const RenderTile&)>& onTile)>
        render;
};

}  // namespace isolab::plugin
