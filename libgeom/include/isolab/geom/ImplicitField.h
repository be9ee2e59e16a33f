#pragma once
/// @file ImplicitField.h
/// @brief Implicit surfaces (course notes 8.3.1, exercise 8.3.3.8): field functions from point,
/// ellipsoid and line-segment sources with the classic kernels, combined by a tree of blending
/// (sum) and CSG-like operators (max/min).
///
/// Convention, throughout: a field is a density. A point p is inside the surface when
/// value(p) >= level, as in the volume engine (MarchingCubes.h), so a sampled field is polygonised
/// by marching cubes at the same level. With this convention
///  - sum blends ("blobby" objects, Blinn 1982; Wyvill, McPheeters & Wyvill 1986);
///  - max is CSG union and min is CSG intersection: max(a, b) >= T exactly where a >= T or b >= T,
///    whatever the kernels, so the set operations are exact at the shared level T (exercise 8);
///  - difference A \ B is min(a, 2T - b): 2T - b is the complement of B mirrored about the level;
///  - smooth union is a polynomial smooth maximum (the mirror of Quilez's smooth minimum), see
///    smoothMax().
///
/// All positions are LPS millimetres.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "isolab/geom/Math.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

/// Radial profile of a source, as a function of the normalised distance q = r / R (r the distance
/// to the source's skeleton, R its radius; for an ellipsoid q = |(p - c) / axes|). Values for
/// strength 1:
enum class ImplicitKernel {
    Blinn,     ///< "blobby" (Blinn 1982): exp(-a q^2), a = blobbiness (default 1); infinite support
    Wyvill,    ///< soft object (Wyvill, McPheeters & Wyvill 1986): 1 - 4/9 q^6 + 17/9 q^4 - 22/9 q^2 for q <= 1, else 0; C(1/2) = 1/2
    Metaball,  ///< Nishimura et al. 1985: 1 - 3 q^2 for q <= 1/3, 3/2 (1 - q)^2 for q <= 1, else 0
    Distance,  ///< signed distance, mm, positive inside: R - r (exact for points and segments; a
               ///< first-order approximation for ellipsoids); use level 0 for a surface at radius R
};

/// "blinn", "wyvill", "metaball", "distance".
const char* implicitKernelName(ImplicitKernel kernel);
/// The kernel named (case-sensitive, as above), or nullopt.
std::optional<ImplicitKernel> implicitKernelFromName(std::string_view name);

/// The profile of a bounded kernel (Blinn, Wyvill, Metaball) at normalised distance q >= 0, for
/// strength 1. @p blobbiness is Blinn's a (ignored by the others). Not for ImplicitKernel::Distance.
double kernelProfile(ImplicitKernel kernel, double q, double blobbiness = 1);

enum class SourceShape {
    Point,      ///< at centreMm, radius radiusMm
    Ellipsoid,  ///< at centreMm, semi-axes axesMm along L, P, S (they take the place of the radius)
    Segment,    ///< from startMm to endMm, radius radiusMm (a capsule-shaped field)
};
const char* sourceShapeName(SourceShape shape);  ///< "point", "ellipsoid", "segment"

/// One skeletal source: a shape, a kernel and its parameters.
struct ImplicitSource {
    SourceShape shape = SourceShape::Point;
    ImplicitKernel kernel = ImplicitKernel::Wyvill;
    Vec3d centreMm;            ///< point and ellipsoid
    Vec3d axesMm{1, 1, 1};     ///< ellipsoid semi-axes, mm (> 0)
    Vec3d startMm, endMm;      ///< segment endpoints
    double radiusMm = 1;       ///< R of points and segments, mm (> 0)
    double strength = 1;       ///< multiplies the profile (non-zero; > 0 for Distance)
    double blobbiness = 1;     ///< Blinn's a (> 0)

    /// The field of this source alone at a point.
    double value(const Vec3d& pointMm) const;
};

/// What is wrong with a source's parameters ("radius: must be positive"), or nullopt.
std::optional<std::string> validateSource(const ImplicitSource& source);

/// A field defined outside this library, seen as a signed distance (mm, positive inside): for
/// example the isosurface of a CT volume (volume/ImplicitPolygonise.h). Evaluated concurrently.
class DistanceFunction {
public:
    virtual ~DistanceFunction() = default;
    /// Signed distance to the surface, mm, positive inside (may be clamped far from the surface).
    virtual double insideDistanceMm(const Vec3d& pointMm) const = 0;
    /// Box containing every point whose insideDistanceMm is >= -marginMm (marginMm >= 0).
    virtual Bounds boundsWithin(double marginMm) const = 0;
};

enum class ImplicitOp {
    Source,        ///< a leaf: ImplicitNode::source
    External,      ///< a leaf: level + gain * distance->insideDistanceMm(p)
    Sum,           ///< blending: a + b + ...
    Union,         ///< max(a, b, ...)
    Intersection,  ///< min(a, b, ...)
    Difference,    ///< first minus the others: min(a, 2T - b, 2T - c, ...)
    SmoothUnion,   ///< smoothMax folded left over the children, blend radius blendRadius
};
/// "source", "volume", "sum", "union", "intersection", "difference", "smooth-union".
const char* implicitOpName(ImplicitOp op);

/// A node of the combination tree.
struct ImplicitNode {
    ImplicitOp op = ImplicitOp::Source;
    ImplicitSource source;                             ///< Source
    std::shared_ptr<const DistanceFunction> distance;  ///< External
    double gain = 1;                                   ///< External: field units per mm (> 0)
    double blendRadius = 0;                            ///< SmoothUnion: k, in field units (> 0)
    std::vector<ImplicitNode> children;                ///< operators: one or more (Difference, SmoothUnion: two or more)

    static ImplicitNode leaf(ImplicitSource source);
    static ImplicitNode external(std::shared_ptr<const DistanceFunction> distance, double gain = 1);
    static ImplicitNode combine(ImplicitOp op, std::vector<ImplicitNode> children, double blendRadius = 0);
};

/// Polynomial smooth maximum of a and b with blend radius k > 0 (the mirror of the quadratic
/// smooth minimum of I. Quilez, "Smooth minimum", 2013):
///   h = max(k - |a - b|, 0) / k,  smoothMax = max(a, b) + k h^2 / 4.
/// It equals max(a, b) where |a - b| >= k, is C1, and max(a, b) <= smoothMax <= max(a, b) + k/4,
/// so a smooth union contains the union. With compact kernels (zero far away) keep k < 4 * level,
/// or the blend reaches the level everywhere.
double smoothMax(double a, double b, double k);

/// A combination tree and the level of its surface.
class ImplicitField {
public:
    ImplicitField(ImplicitNode root, double level) : m_root(std::move(root)), m_level(level) {}

    /// The field at a point (thread-safe). The tree must be valid: bounds() checks it first.
    double value(const Vec3d& pointMm) const;
    double level() const { return m_level; }
    const ImplicitNode& root() const { return m_root; }

    /// A box (LPS mm) outside which value < level, from the kernels' supports and radii (Blinn:
    /// where the kernel has fallen below its share of the level). Fails when the field is not
    /// bounded (level <= 0 with bounded kernels, a blend too wide, an operator with no children,
    /// invalid source parameters) or never reaches the level (empty surface).
    Result<Bounds> bounds() const;

private:
    ImplicitNode m_root;
    double m_level;
};

}  // namespace isolab::geom
