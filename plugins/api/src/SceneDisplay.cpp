// Display meshes of spline nodes (SceneDisplay.h).
#include "isolab/plugin/SceneDisplay.h"

#include <algorithm>
#include <cmath>

#include "isolab/geom/NurbsCurveAdaptor.h"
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

}  // namespace

bool hasDisplayMesh(const std::string& type) { return type == "curve" || type == "surface"; }

Result<geom::TriangleMesh> displayMesh(const Node& node) {
    if (node.type == "surface") return surfaceMesh(node);
    if (node.type == "curve") return curveTube(node);
    return Result<geom::TriangleMesh>::failure("has no display mesh (only curves and surfaces do)", describeNode(node));
}

}  // namespace isolab::plugin
