#pragma once
/// @file Renderer.h
/// @brief Whitted ray tracing (course notes 1.1, Figures 12–13): a scene of placed shapes with
/// Phong materials and point lights; per hit, ambient + diffuse (Lambert) + Phong specular from each
/// unshadowed light, plus recursively traced reflection and refraction (Snell, total internal
/// reflection) to a depth limit and POV-Ray's adaptive depth control. Pixels are averaged over an N×N stratified (jittered) pattern,
/// everywhere or adaptively (only where the pixel's corner samples differ, each corner traced once
/// for the tiles that share it); shadow rays stop at the
/// first opaque blocker and try the light's last blocker first (a per-thread shadow cache);
/// tiles are rendered on all cores. Colours are linear RGB; toSrgb8 makes the 8-bit image that
/// geom::writePng writes.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "Bvh.h"
#include "Shape.h"
#include "isolab/geom/PngFile.h"

namespace isolab::raytracer {

/// Linear RGB, components nominally in [0, 1].
struct Rgb {
    double r = 0, g = 0, b = 0;
    constexpr Rgb operator+(const Rgb& o) const { return {r + o.r, g + o.g, b + o.b}; }
    constexpr Rgb operator*(const Rgb& o) const { return {r * o.r, g * o.g, b * o.b}; }
    constexpr Rgb operator*(double s) const { return {r * s, g * s, b * s}; }
    constexpr Rgb& operator+=(const Rgb& o) { r += o.r; g += o.g; b += o.b; return *this; }
};

/// POV-Ray 3.7-style finish and pigment: colour × (ambient × ambient light + diffuse × Σ N·L) × (1 −
/// transmit) + phong × Σ (R·V)^phongSize + specular × Σ (N·H)^(1/roughness) (highlights in the light's
/// colour, not dimmed by transparency, as in POV-Ray) + reflection × traced + transmittance ×
/// refracted (after total internal reflection: the reflected ray, unfiltered, instead of both).
/// @c transmit is POV-Ray's filter + transmit; @c filter (≤ transmit) is the share of it tinted by
/// the colour, so the transmittance is colour × filter + (transmit − filter). Shadow rays pass through
/// transmitting surfaces, attenuated by the transmittance at each crossing (as POV-Ray does without
/// photons).
struct Material {
    Rgb colour{1, 1, 1};
    double ambient = 0.1, diffuse = 0.6, phong = 0, phongSize = 40, reflection = 0, transmit = 0, ior = 1;
    double filter = 0;
    double specular = 0, roughness = 0.05;  ///< Blinn highlight, POV-Ray's defaults
    /// The fraction of light passing one crossing of the surface, per channel.
    Rgb transmittance() const { return colour * filter + Rgb{1, 1, 1} * (transmit - filter); }
};

struct PointLight {
    Point3 position;
    Rgb colour{1, 1, 1};
};

/// A pinhole camera: @c angleDegrees is the horizontal field of view, the image plane is centred on
/// the view direction, @c up fixes the roll (+up at the top of the image).
struct Camera {
    Point3 location{0, 0, -5};
    Point3 lookAt{0, 0, 0};
    Vector3 up{0, 1, 0};
    double angleDegrees = 60;
    /// false: POV-Ray's left-handed screen frame (right = up × forward); true: the right-handed one of
    /// the document scene and VTK (right = forward × up), which mirrors the image left to right.
    bool rightHanded = false;
};

/// The render scene: world-space shapes (usually Transformed), a BVH over the bounded ones.
class RenderScene {
public:
    Camera camera;
    std::vector<PointLight> lights;
    Rgb background{0, 0, 0};
    Rgb ambientLight{1, 1, 1};
    int maxTraceLevel = 5;
    /// POV-Ray's adaptive depth control (adc_bailout, its default 1/255): a reflected or refracted
    /// ray whose weight (the product of the reflection and transmittance factors, largest channel,
    /// along its path from the camera) is below this is not traced and adds black. 0 traces all.
    double adcBailout = 1.0 / 255;
    Material defaultMaterial;

    /// Adds a world-space object; @p material is used where the shape's crossings carry none.
    void add(ShapePtr shape, std::shared_ptr<const Material> material);
    /// Keeps a material alive for shapes that point at it (CSG children).
    const Material* keep(std::shared_ptr<const Material> material);
    /// Builds the BVH; call after the last add().
    void prepare();
    std::size_t objectCount() const { return m_objects.size(); }
    /// The box around every bounded object (planes and other infinite shapes left out; empty when
    /// there is none).
    Aabb boundedExtent() const;

    /// The nearest crossing with tMin < t < ray.tMax, its material resolved.
    std::optional<Crossing> intersect(const Ray& ray, double tMin) const;
    /// Whether anything lies between the origin (after tMin) and ray.tMax.
    bool occluded(const Ray& ray, double tMin) const;
    /// The fraction of light that reaches ray.tMax from the origin (after tMin): the product of the
    /// transmittance of every crossing in between; 0 as soon as an opaque one is met.
    /// @p blocker (optional, POV-Ray's shadow cache): an object index tested first, as it likely
    /// blocks this light again; set to the object that blocked, when one did. Only a hint: the
    /// result is the same with or without it.
    Rgb shadowTransmittance(const Ray& ray, double tMin, std::uint32_t* blocker = nullptr) const;

private:
    struct Object {
        ShapePtr shape;
        const Material* material;
        bool opaque = false;  ///< every material of its crossings is opaque: shadow rays ask occluded()
    };
    std::vector<Object> m_objects;
    std::vector<std::shared_ptr<const Material>> m_materials;
    std::vector<std::uint32_t> m_unbounded;
    Bvh m_bvh;
    std::vector<std::uint32_t> m_bounded;  ///< BVH primitive index -> object
};

/// A linear-RGB image, row 0 at the top.
struct Image {
    int width = 0, height = 0;
    std::vector<Rgb> pixels;
    const Rgb& at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
};

struct RenderOptions {
    int width = 320, height = 240;
    int samplesPerAxis = 1;  ///< N: N×N stratified samples per pixel
    /// With samplesPerAxis N > 1: adaptive supersampling (like POV-Ray's method 1). Rays are first
    /// traced through the pixel corners (shared with the neighbours); a pixel whose four corners
    /// differ by at most @c adaptiveThreshold is their average, any other pixel gets the full N×N
    /// stratified pattern (the same samples as without adaptive).
    bool adaptive = false;
    /// The corner difference that triggers supersampling: the largest |Δr| + |Δg| + |Δb| between two
    /// corners, colours clamped to [0, 1] (POV-Ray's +A threshold, default 0.3).
    double adaptiveThreshold = 0.3;
    int threads = 0;         ///< workers (geom::parallelFor, oneTBB); 0: every core
    /// Called from the calling thread, after each tile it renders, with the finished fraction;
    /// false cancels (the tiles not yet started are skipped).
    std::function<bool(double)> progress;
    /// Called once per finished tile: pixels [x0, x1) × [y0, y1) of @p image are final. From a
    /// worker thread, never two calls at once; must return quickly (copy the pixels out).
    std::function<void(const Image& image, int x0, int y0, int x1, int y1)> onTile;
};

/// The rays one trace casts, by kind (POV-Ray's statistics list the same kinds apart).
struct RayCounts {
    std::uint64_t primary = 0;    ///< camera rays
    std::uint64_t reflected = 0;  ///< mirror rays, total internal reflection included
    std::uint64_t refracted = 0;
    std::uint64_t shadow = 0;     ///< one per lit point and light facing it
    std::uint64_t saved = 0;      ///< reflected and refracted rays not cast (RenderScene::adcBailout)
    std::uint64_t total() const { return primary + reflected + refracted + shadow; }
    RayCounts& operator+=(const RayCounts& o);
};

struct RenderStats {
    double seconds = 0;
    std::uint64_t rays = 0;         ///< primary, shadow, reflected and refracted
    std::uint64_t primaryRays = 0;  ///< camera rays only
    RayCounts counts;               ///< every ray cast, by kind (counts.total() == rays)
    std::uint64_t supersampledPixels = 0;  ///< pixels given the N×N pattern (N > 1; all unless adaptive)
    bool cancelled = false;
};

/// The camera ray through image position (px, py) in pixels (0, 0 the top-left corner).
Ray primaryRay(const Camera& camera, int width, int height, double px, double py);

/// Whitted's recursive trace of @p ray (weight 1, counted as a primary ray); @p counts gets every
/// ray cast, by kind.
Rgb trace(const RenderScene& scene, const Ray& ray, int depth, RayCounts& counts);
/// The same; @p rays counts every ray cast.
Rgb trace(const RenderScene& scene, const Ray& ray, int depth, std::uint64_t& rays);

/// Renders the scene; on cancel the image is incomplete and stats.cancelled is set.
Image render(const RenderScene& scene, const RenderOptions& options, RenderStats& stats);

/// Linear → sRGB transfer (IEC 61966-2-1), clamped, as an 8-bit value.
std::uint8_t linearToSrgb8(double linear);

/// The image as 8-bit sRGB RGB (linearToSrgb8 on each channel), for geom::writePng.
geom::PngImage toSrgb8(const Image& image);

}  // namespace isolab::raytracer
