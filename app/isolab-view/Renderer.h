#pragma once
/// @file Renderer.h
/// @brief Z-buffer scan conversion of a MeshSet with OpenGL 3.3 core (course notes 1.1.3, 1.1.5):
/// flat, Gouraud and Phong shading, see-through wireframe and hidden-line drawing, back faces in
/// their own colour. Needs a current context with gl::loadFunctions() done.
#include <array>
#include <string>
#include <vector>

#include "Camera.h"
#include "MeshSet.h"
#include "isolab/geom/PngFile.h"
#include "isolab/geom/Result.h"

namespace isolab::view {

enum class Shading { Flat, Gouraud, Phong };
enum class DrawMode { Solid, Wireframe, HiddenLine };

struct RenderSettings {
    Shading shading = Shading::Phong;
    DrawMode mode = DrawMode::Solid;
    bool distinctBackFaces = true;
};

/// Colours (linear 0..1) the tests and users can rely on. Lighting is computed in linear light and
/// written sRGB-encoded (geom::srgbFromLinear), so these show as the encoded values noted.
inline constexpr std::array<float, 3> kBackgroundColour{0.0100f, 0.0116f, 0.0174f};  ///< shows 0.10, 0.11, 0.14
inline constexpr std::array<float, 3> kFrontColour{0.4480f, 0.5382f, 0.7106f};       ///< pale blue-grey
inline constexpr std::array<float, 3> kBackColour{0.6921f, 0.1005f, 0.0196f};        ///< orange
inline constexpr std::array<float, 3> kLineColour{0.8900f, 0.8900f, 0.6038f};

/// A scene light for the shader: position (w = 1) or the direction towards it (w = 0), in world
/// coordinates, and its colour times intensity.
struct SceneLight {
    std::array<float, 4> position{0, 0, 0, 1};
    std::array<float, 3> colour{1, 1, 1};
};
/// The shader's light slots; without lights a headlight above-left of the eye shades the meshes.
inline constexpr int kMaxLights = 4;

const char* shadingName(Shading s);
const char* drawModeName(DrawMode m);

class Renderer {
public:
    Renderer() = default;
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Compiles the shaders; fails with the driver's log.
    Status initialise();
    /// Uploads each mesh into a vertex array (interleaved position and normal, 32-bit indices; vertex
    /// colours, when the mesh has them, as 8-bit sRGB in a buffer of their own). A mesh with vertex
    /// colours is drawn in them (interpolated across each triangle; lit, or with NamedMesh::unlit
    /// exactly as they are), not in its NamedMesh::colour.
    void upload(const MeshSet& set);
    /// The lights to shade with (the first kMaxLights are used); none: the headlight.
    void setLights(std::vector<SceneLight> lights) { m_lights = std::move(lights); }
    /// Draws into the bound framebuffer's viewport (0, 0, width, height).
    void draw(const OrbitCamera& camera, int width, int height, const RenderSettings& settings) const;

private:
    struct GpuMesh {
        unsigned vao = 0, vbo = 0, ebo = 0, cbo = 0;  ///< cbo: the vertex colours (0: none)
        int indexCount = 0;
        bool hasColour = false;
        std::array<float, 3> colour{};
        bool vertexColours = false;
        bool unlit = false;
        float opacity = 1.0f;
        std::array<float, 3> centre{};  ///< of its bounds, for the back-to-front order of translucent meshes
    };
    /// The per-mesh uniforms of the solid programs.
    struct SurfaceUniforms {
        int frontColour = -1, vertexColours = -1, unlit = -1, opacity = -1;
    };
    /// Draws every mesh; with @p surface, each mesh's own colour (or the default), whether it has
    /// vertex colours, whether it is unlit and its opacity are set first, and with @p viewFromWorld
    /// too the translucent meshes are drawn after the opaque ones, farthest first, blended, without
    /// writing depth.
    void drawTriangles(const SurfaceUniforms* surface = nullptr, const float* viewFromWorld = nullptr) const;
    void drawMesh(const GpuMesh& m, const SurfaceUniforms* surface) const;
    std::vector<SceneLight> m_lights;
    unsigned m_programs[3] = {0, 0, 0};  ///< by Shading
    unsigned m_lineProgram = 0;
    std::vector<GpuMesh> m_meshes;
};

/// A framebuffer object with colour and depth renderbuffers, for snapshots of a fixed size
/// independent of the window.
class OffscreenTarget {
public:
    ~OffscreenTarget();
    OffscreenTarget() = default;
    OffscreenTarget(const OffscreenTarget&) = delete;
    OffscreenTarget& operator=(const OffscreenTarget&) = delete;
    Status create(int width, int height);
    void bind() const;
    /// Reads the colour buffer, rows top to bottom.
    geom::PngImage read() const;

private:
    unsigned m_fbo = 0, m_colour = 0, m_depth = 0;
    int m_width = 0, m_height = 0;
};

}  // namespace isolab::view
