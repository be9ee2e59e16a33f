#pragma once
/// @file RadiosityModel.h
/// @brief The radiosity model (course notes 9; Cohen and Wallace 1993): the scene's surfaces as
/// patches (their input triangles) refined into elements (a conforming triangle mesh, no
/// T-junctions, every edge at most the maximum element size), each with the diffuse reflectance
/// rho and emission E of its surface's material, plus the scene's point sources. Qt- and VTK-free.
///
/// Units: positions in mm (the scene's); radiosity B and emission E per unit area (the material's
/// "emission" colour is E); a point source's irradiance is colour x intensity at 1000 mm and
/// falls off with the squared distance (RadiosityModel.cpp, directIrradiance).

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/geom/Vector3.h"
#include "isolab/plugin/Value.h"

namespace isolab::plugin {
class Context;
class Scene;
}  // namespace isolab::plugin

namespace isolab::radiosity {

using geom::Point3;
using geom::Vector3;

/// Linear RGB (radiosity, emission, reflectance).
struct Rgb {
    double r = 0, g = 0, b = 0;
    constexpr Rgb operator+(const Rgb& o) const { return {r + o.r, g + o.g, b + o.b}; }
    constexpr Rgb operator-(const Rgb& o) const { return {r - o.r, g - o.g, b - o.b}; }
    constexpr Rgb operator*(const Rgb& o) const { return {r * o.r, g * o.g, b * o.b}; }
    constexpr Rgb operator*(double s) const { return {r * s, g * s, b * s}; }
    constexpr Rgb operator/(double s) const { return {r / s, g / s, b / s}; }
    constexpr Rgb& operator+=(const Rgb& o) { r += o.r; g += o.g; b += o.b; return *this; }
    constexpr Rgb& operator-=(const Rgb& o) { r -= o.r; g -= o.g; b -= o.b; return *this; }
    constexpr Rgb& operator*=(double s) { r *= s; g *= s; b *= s; return *this; }
    constexpr double operator[](int c) const { return c == 0 ? r : c == 1 ? g : b; }
    double& operator[](int c) { return c == 0 ? r : c == 1 ? g : b; }
    constexpr double sum() const { return r + g + b; }
    constexpr double maxComponent() const { return r > g ? (r > b ? r : b) : (g > b ? g : b); }
    constexpr bool operator==(const Rgb&) const = default;
};
inline Rgb absolute(const Rgb& c) { return {std::abs(c.r), std::abs(c.g), std::abs(c.b)}; }
/// Rec. 709 luminance of linear RGB.
constexpr double luminance(const Rgb& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }
inline bool finite(const Rgb& c) { return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b); }

/// A triangle in world coordinates, counter-clockwise seen from its front (the side its normal,
/// (b - a) x (c - a), points to: the side that receives and emits).
struct Triangle {
    Point3 a, b, c;
    Vector3 crossEdges() const { return cross(b - a, c - a); }
    double area() const { return 0.5 * length(crossEdges()); }
    /// The unit normal (zero for a degenerate triangle).
    Vector3 normal() const {
        const Vector3 n = crossEdges();
        const double l = length(n);
        return l > 0 ? n / l : Vector3{0, 0, 0};
    }
    Point3 centroid() const { return {(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3, (a.z + b.z + c.z) / 3}; }
    /// The point at barycentric (u, v): a + u (b - a) + v (c - a).
    Point3 at(double u, double v) const { return a + (b - a) * u + (c - a) * v; }
};

/// A surface of the scene: one node's mesh in world coordinates with its material. Its triangles
/// are the patches.
struct Surface {
    plugin::NodeId node = plugin::kNoNode;  ///< where it came from (kNoNode: built by code)
    std::string name;
    Rgb reflectance{0.8, 0.8, 0.8};  ///< diffuse rho, each component in [0, 1)
    Rgb emission;                    ///< E, non-negative
    geom::TriangleMesh mesh;         ///< world coordinates; normals ignored (the winding decides the front)
};

/// An isotropic point source (the scene's point, spot and directional lights): it lights the
/// elements directly (the first bounce, with shadows); it is not a patch.
struct PointSource {
    plugin::NodeId node = plugin::kNoNode;
    enum class Kind { Point, Spot, Directional } kind = Kind::Point;
    Point3 position;          ///< point and spot
    Vector3 direction{0, 0, -1};  ///< unit: spot axis; directional: the direction light travels
    double cosCone = -1;      ///< spot: cos of the half angle (inside: lit)
    Rgb irradiance{1, 1, 1};  ///< at 1000 mm, facing the source (directional: everywhere)
};

/// One element: a triangle of the refined mesh.
struct Element {
    std::array<std::uint32_t, 3> v{};  ///< corners, indices into Model::points
    std::uint32_t surface = 0;         ///< index into Model::surfaces
    std::uint32_t patch = 0;           ///< the input triangle of that surface it lies in
    Point3 centre;
    Vector3 normal;                    ///< unit
    double area = 0;
};

struct Model {
    std::vector<Surface> surfaces;
    std::vector<PointSource> sources;
    /// Element corners; a point belongs to one surface (surfaces never share points).
    std::vector<Point3> points;
    std::vector<Element> elements;

    std::size_t size() const { return elements.size(); }
    Triangle triangle(std::size_t e) const {
        const auto& v = elements[e].v;
        return {points[v[0]], points[v[1]], points[v[2]]};
    }
    const Rgb& reflectance(std::size_t e) const { return surfaces[elements[e].surface].reflectance; }
    const Rgb& emission(std::size_t e) const { return surfaces[elements[e].surface].emission; }
    /// The patch (input triangle) element @p e lies in, in world coordinates.
    Triangle patchTriangle(std::size_t e) const;
    /// Σ A_i E_i: the emitted power of the patches (without the point sources).
    Rgb emittedPower() const;
};

struct MeshingOptions {
    /// The longest edge an element may have (mm); 0: the patches themselves are the elements.
    double maxElementSize = 0;
    /// Refuse models estimated above this many bytes (the memory budget; 0: no limit).
    std::size_t memoryBudgetBytes = 0;
};

/// Bytes a model of @p elements elements takes (with its visibility BVH).
std::size_t modelBytes(std::size_t elements);

/// The model of @p surfaces: checks the materials (reflectance in [0, 1), emission >= 0, all
/// finite) and the meshes (finite positions, indices in range; triangles of zero area are left out
/// with a warning counting them; a surface with no area left fails), estimates the element count
/// and refuses it beyond the budget (saying the estimate), then refines every patch by conforming
/// longest-edge splits (red-green: each pass halves every edge longer than the maximum, a
/// triangle with one, two or three halved edges splits into two, three or four) until no edge is
/// longer than the maximum. Failures name the surface.
Result<Model> buildModel(std::vector<Surface> surfaces, std::vector<PointSource> sources, const MeshingOptions& options);

/// The document's visible surfaces: mesh payloads of any node (meshes, isosurfaces, CSG results,
/// sweeps, subdivision surfaces, primitives the primitives plugin made), spline "surface" nodes
/// tessellated as the views draw them (SceneDisplay.h), "primitive" nodes without a payload
/// tessellated by libgeom; each with its effective material (diffuse -> rho, emission -> E; a node
/// without one: grey 0.8, no emission). Lights become PointSources (area lights: a point source at
/// their position, with a warning). Curves, cameras, volumes and nodes without a surface are
/// skipped (a warning for each drawable one skipped). Fails for a bad scene (checkScene), a scene
/// with nothing to light, or by buildModel's rules.
Result<Model> modelFromScene(const plugin::Scene& scene, const MeshingOptions& options, plugin::Context& context);

/// Splits the elements listed (adaptive subdivision) into four by their edge midpoints, and
/// neighbours as needed to stay conforming (two or three pieces). Returns, for every new
/// element, the element it came from (the parent's index in the old list), so a solver can start
/// from the parents' values.
std::vector<std::uint32_t> splitElements(Model& model, const std::vector<std::uint32_t>& elements);

}  // namespace isolab::radiosity
