// Display meshes of spline nodes (SceneDisplay.h).
#include "isolab/plugin/SceneDisplay.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "isolab/geom/NurbsCurveAdaptor.h"
#include "isolab/geom/Primitives.h"
#include "isolab/geom/SplineTessellate.h"
#include "isolab/geom/Sweep.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::plugin {

namespace {

constexpr double kTolerance = 1e-3;       ///< of the control net's size
constexpr double kTubeRadius = 5e-3;      ///< of the control polygon's size
constexpr std::size_t kMaxTriangles = 4'000'000;

/// The bounding-box diagonal of @p points (mm), at least 1e-9.
double sizeOf(const std::vector<geom::Point3>& points) {
    geom::Point3 lo = points.front(), hi = points.front();
    for (const auto& p : points) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    return std::max(std::hypot(hi.x - lo.x, hi.y - lo.y, hi.z - lo.z), 1e-9);
}

Result<geom::TriangleMesh> surfaceMesh(const Node& node) {
    auto desc = surfaceFromNode(node);
    if (!desc) return Result<geom::TriangleMesh>::failureFrom(desc);
    geom::SurfaceTessellationOptions options;
    options.chordalToleranceMm = kTolerance * sizeOf(desc->surface.points);
    options.maxTriangles = kMaxTriangles;
    auto t = geom::tessellateSurface(desc->surface, options);
    if (!t) return Result<geom::TriangleMesh>::failure(t.errorText(), describeNode(node));
    return std::move(t->mesh);
}

Result<geom::TriangleMesh> curveTube(const Node& node) {
    auto desc = curveFromNode(node);
    if (!desc) return Result<geom::TriangleMesh>::failureFrom(desc);
    auto path = geom::NurbsCurveAdaptor::create(desc->curve);
    if (!path) return Result<geom::TriangleMesh>::failure(path.errorText(), describeNode(node));
    const double size = sizeOf(desc->curve.points);
    geom::SweepOptions options;
    options.capped = true;
    // Thinner tubes where a bend is too tight for the first (the sweep refuses crossing sections).
    std::string why;
    for (double radius = kTubeRadius * size; radius > 1e-4 * size; radius /= 4) {
        auto tube = geom::sweep(geom::circleSection(radius, 12), *path, options);
        if (tube) return tube;
        why = tube.errorText();
    }
    return Result<geom::TriangleMesh>::failure("cannot draw the curve as a tube: " + why, describeNode(node));
}

/// A primitive's properties, read typed (a property of another kind is the failure).
struct PrimitiveShape {
    std::string shape;
    double radius = 1, height = 1, minor = 0.25;
    Vec3 size{1, 1, 1}, exponents{1, 1, 1};
    int resolution = 32;
    bool capped = true;
};
Result<PrimitiveShape> primitiveShape(const Node& n) {
    using R = Result<PrimitiveShape>;
    PrimitiveShape s;
    auto shape = textProperty(n, "shape", "sphere");
    auto radius = realProperty(n, "radius", 1), height = realProperty(n, "height", 1), minor = realProperty(n, "minor_radius", 0.25);
    auto size = vec3Property(n, "size", {1, 1, 1}), exponents = vec3Property(n, "exponents", {1, 1, 1});
    auto resolution = realProperty(n, "resolution", 32);
    auto caps = textProperty(n, "caps", "closed");
    if (!shape) return R::failureFrom(shape);
    if (!radius) return R::failureFrom(radius);
    if (!height) return R::failureFrom(height);
    if (!minor) return R::failureFrom(minor);
    if (!size) return R::failureFrom(size);
    if (!exponents) return R::failureFrom(exponents);
    if (!resolution) return R::failureFrom(resolution);
    if (!caps) return R::failureFrom(caps);
    s.shape = *shape;
    s.radius = *radius;
    s.height = *height;
    s.minor = *minor;
    s.size = *size;
    s.exponents = *exponents;
    s.resolution = std::isfinite(*resolution) ? static_cast<int>(std::clamp(*resolution, 3.0, 4096.0)) : 32;
    s.capped = *caps != "open";
    return s;
}

Result<geom::TriangleMesh> primitiveMesh(const Node& n) {
    using R = Result<geom::TriangleMesh>;
    auto read = primitiveShape(n);
    if (!read) return R::failureFrom(read);
    const PrimitiveShape& s = *read;
    const std::string where = describeNode(n);
    const int res = s.resolution, rings = std::max(2, res / 2);
    const double r = s.radius, h = s.height;
    const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    if (s.shape == "sphere") {
        if (!positive(r)) return R::failure("the radius must be positive", where);
        return geom::uvSphere({.radius = r, .rings = rings, .segments = res});
    }
    if (s.shape == "box") {
        if (!positive(s.size[0]) || !positive(s.size[1]) || !positive(s.size[2])) return R::failure("the box size must be positive", where);
        return geom::box({.halfX = s.size[0] / 2, .halfY = s.size[1] / 2, .halfZ = s.size[2] / 2});
    }
    if (s.shape == "cylinder" || s.shape == "cone") {
        if (!positive(r) || !positive(h)) return R::failure("the radius and height must be positive", where);
        if (s.shape == "cylinder") return geom::cylinder({.radius = r, .height = h, .segments = res, .capped = s.capped});
        return geom::cone({.bottomRadius = r, .topRadius = 0, .height = h, .segments = res, .capped = s.capped});
    }
    if (s.shape == "disc") {
        if (!positive(r)) return R::failure("the radius must be positive", where);
        return geom::disc({.radius = r, .segments = res});
    }
    if (s.shape == "torus") {
        if (!positive(s.minor) || !(s.minor < r)) return R::failure("a torus needs 0 < minor_radius < radius", where);
        return geom::torus({.majorRadius = r, .minorRadius = s.minor, .majorSegments = res, .minorSegments = std::max(3, rings)});
    }
    if (s.shape == "superquadric") {
        const auto& e = s.exponents;
        if (!positive(s.size[0]) || !positive(s.size[1]) || !positive(s.size[2]) || !(e[0] > 0 && e[0] <= 2) || !(e[1] > 0 && e[1] <= 2))
            return R::failure("a superquadric needs positive semi-axes (size) and exponents in (0, 2]", where);
        return geom::superquadric({.radiusX = s.size[0], .radiusY = s.size[1], .radiusZ = s.size[2], .northSouthExponent = e[0],
                                   .eastWestExponent = e[1], .rings = rings, .segments = res});
    }
    return R::failure("unknown primitive shape '" + s.shape + "'", where);
}

}  // namespace

bool hasDisplayMesh(const std::string& type) { return type == "curve" || type == "surface" || type == "primitive"; }

Result<geom::TriangleMesh> displayMesh(const Node& node) {
    if (node.type == "surface") return surfaceMesh(node);
    if (node.type == "curve") return curveTube(node);
    if (node.type == "primitive") return primitiveMesh(node);
    return Result<geom::TriangleMesh>::failure("has no display mesh (only curves, surfaces and primitives do)", describeNode(node));
}

bool payloadMatchesShape(const Node& n) {
    if (n.type != "primitive" || !n.mesh) return true;
    auto read = primitiveShape(n);
    if (!read) return false;
    const PrimitiveShape& s = *read;
    const double r = s.radius, h = s.height, minor = s.minor;
    const Vec3& size = s.size;
    std::array<double, 3> lo{}, hi{};
    if (s.shape == "sphere") lo = {-r, -r, -r}, hi = {r, r, r};
    else if (s.shape == "box") lo = {-size[0] / 2, -size[1] / 2, -size[2] / 2}, hi = {size[0] / 2, size[1] / 2, size[2] / 2};
    else if (s.shape == "cylinder" || s.shape == "cone") lo = {-r, -r, 0}, hi = {r, r, h};
    else if (s.shape == "disc") lo = {-r, -r, 0}, hi = {r, r, 0};
    else if (s.shape == "torus") lo = {-(r + minor), -(r + minor), -minor}, hi = {r + minor, r + minor, minor};
    else if (s.shape == "superquadric") lo = {-size[0], -size[1], -size[2]}, hi = {size[0], size[1], size[2]};
    else return true;  // an unknown shape: the payload is all there is
    double extent = 0;
    for (std::size_t i = 0; i < 3; ++i) extent = std::max(extent, hi[i] - lo[i]);
    const double tolerance = 0.1 * extent + 1e-6;
    std::array<double, 3> mlo{1e300, 1e300, 1e300}, mhi{-1e300, -1e300, -1e300};
    for (const auto& p : n.mesh->positions)
        for (std::size_t i = 0; i < 3; ++i) {
            mlo[i] = std::min(mlo[i], double(p[i]));
            mhi[i] = std::max(mhi[i], double(p[i]));
        }
    for (std::size_t i = 0; i < 3; ++i)
        if (std::abs(mlo[i] - lo[i]) > tolerance || std::abs(mhi[i] - hi[i]) > tolerance) return false;
    return true;
}

}  // namespace isolab::plugin
