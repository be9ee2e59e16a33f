#include "isolab/geom/CsgTree.h"

#include <algorithm>
#include <cmath>

#include "isolab/geom/MeshTransform.h"
#include "isolab/geom/Primitives.h"

namespace isolab::geom {

namespace {

/// Segments of a circle of @p radius with sagitta r(1 − cos(π/n)) at most @p chord (course 3.5:
/// "adequate" resolution from the wanted accuracy).
int segmentsFor(double radius, double chord) {
    if (!(chord > 0) || chord >= radius) return 8;
    const double n = kPi / std::acos(1 - chord / radius);
    return std::clamp(static_cast<int>(std::ceil(n)), 8, 1024);
}

/// The largest stretch of the linear part (max column length), to turn a world-space chord error
/// into an object-space one.
double maxScale(const Transform& t) {
    const Mat3d l = t.linear();
    double s = 0;
    for (int c = 0; c < 3; ++c) s = std::max(s, norm(l.column(c)));
    return s > 0 ? s : 1;
}

}  // namespace

TriangleMesh tessellateLeaf(const CsgLeaf& leaf, double chordErrorMm) {
    const double chord = chordErrorMm / maxScale(leaf.worldFromObject);
    TriangleMesh mesh = std::visit(
        [&](const auto& s) -> TriangleMesh {
            using S = std::decay_t<decltype(s)>;
            if constexpr (std::is_same_v<S, CsgSphere>) {
                // The even icosphere: each level halves the edge angle (1.107 rad for the icosahedron).
                int level = 0;
                while (level < 8 && s.radius * (1 - std::cos(1.1071487 / std::pow(2.0, level) / 2)) > chord) ++level;
                return icosphere({.radius = s.radius, .level = level});
            } else if constexpr (std::is_same_v<S, CsgBox>) {
                return box({.halfX = s.halfX, .halfY = s.halfY, .halfZ = s.halfZ, .subdivisions = 1});
            } else if constexpr (std::is_same_v<S, CsgCylinder>) {
                return cylinder({.radius = s.radius, .height = s.height, .segments = segmentsFor(s.radius, chord)});
            } else if constexpr (std::is_same_v<S, CsgCone>) {
                return cone({.bottomRadius = s.bottomRadius, .topRadius = s.topRadius, .height = s.height,
                             .segments = segmentsFor(std::max(s.bottomRadius, s.topRadius), chord)});
            } else if constexpr (std::is_same_v<S, CsgTorus>) {
                return torus({.majorRadius = s.majorRadius, .minorRadius = s.minorRadius,
                              .majorSegments = segmentsFor(s.majorRadius + s.minorRadius, chord),
                              .minorSegments = segmentsFor(s.minorRadius, chord)});
            } else if constexpr (std::is_same_v<S, CsgSuperquadric>) {
                const int n = segmentsFor(std::max({s.radiusX, s.radiusY, s.radiusZ}), chord);
                return superquadric({.radiusX = s.radiusX, .radiusY = s.radiusY, .radiusZ = s.radiusZ,
                                     .northSouthExponent = s.northSouthExponent, .eastWestExponent = s.eastWestExponent,
                                     .rings = std::max(4, n / 2), .segments = n});
            } else {
                return s.mesh ? *s.mesh : TriangleMesh{};
            }
        },
        leaf.shape);
    transformMesh(mesh, leaf.worldFromObject);
    return mesh;
}

}  // namespace isolab::geom
