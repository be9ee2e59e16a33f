#pragma once
/// @file NurbsShape.h
/// @brief A NURBS surface as a ray-traced shape, intersected exactly (not its tessellation):
/// the surface is cut into its rational Bezier patches (geom::decomposeBezierPatches), each patch
/// is subdivided (homogeneous de Casteljau) until its sub-patches are nearly bilinear, and the
/// sub-patches' control-net boxes go into one binned-SAH BVH (Bvh.h). With positive weights a
/// rational patch lies in the convex hull of its projected control points, so the boxes bound it.
/// A ray is written as the intersection of two planes and Newton's method solves the 2 x 2 system
/// (N1·(S(u, v) − O), N2·(S(u, v) − O)) = 0 from the centre of each sub-patch the ray meets,
/// front to back (Martin, Cohen, Fish and Shirley, "Practical ray tracing of trimmed NURBS
/// surfaces", JGT 2000). Where Newton fails from the centre (near silhouettes, where the Jacobian
/// degenerates) the sub-patch is refined by subdivision: its net projected onto the two planes,
/// g_ij = w_ij (N1·(P_ij − O), N2·(P_ij − O)), is a polynomial Bezier patch whose zeros are the
/// hits, and lies in the convex hull of g_ij; a (sub-)patch whose box of g_ij excludes the origin
/// holds no hit, any other is split in four and Newton restarted from each quarter's centre, to
/// kMaxRefineDepth levels (the bisection form of Nishita, Sederberg and Kakimoto's Bezier
/// clipping, SIGGRAPH 1990).
///
/// Convergence: the two plane residuals are distances (mm) from the ray; Newton stops when both
/// are below kNewtonTolerance (1e-12) times the surface's scale, the larger of its bounding box's
/// diagonal and its largest absolute coordinate (the size of the rounding error of a coordinate),
/// so hit points lie on the surface to about 1e-12 of that scale. A root is kept when it lies in
/// its patch's parameter square (1e-9 slack; the neighbour finds it otherwise): seams of closed
/// surfaces and patch boundaries are found from both sides, so there is no crack.
///
/// The crossing's normal is the exact Su × Sv, normalised (outward for libgeom's spheres, tori,
/// cylinders); where it degenerates (a pole, a collapsed row of control points) it is
/// geom::SurfaceEvaluator::normal, the limit from just inside the domain. "entering" is whether
/// the ray opposes that normal, as for meshes. A surface does not enclose a volume for the ray
/// tracer (isSolid() is false): it cannot be a CSG operand.
///
/// Per ray nothing is allocated: the patches' and leaves' nets are flat arrays, evaluation uses
/// stack buffers (RationalBezierPatch.h; degrees up to kMaxPatchDegree), and so does refinement for
/// patches of up to 4 x 4 points (larger ones use a per-thread buffer that grows once).

#include <cstdint>
#include <memory>
#include <string>

#include "Bvh.h"
#include "RationalBezierPatch.h"
#include "Shape.h"
#include "isolab/geom/Nurbs.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/Result.h"

namespace isolab::raytracer {

/// Newton's stopping residual relative to the surface's scale (see above).
inline constexpr double kNewtonTolerance = 1e-12;
/// Subdivisions of a sub-patch where Newton fails from its centre (each halves u and v).
inline constexpr int kMaxRefineDepth = 10;

/// How a surface is cut into the BVH's sub-patches.
struct NurbsShapeOptions {
    /// A sub-patch is a BVH leaf when every projected control point lies within this fraction of
    /// the sub-patch's box diagonal from the bilinear interpolation of its four corners.
    double flatness = 0.03;
    int minDepth = 1;  ///< subdivisions of each Bezier patch (each halves u and v) at least,
    int maxDepth = 6;  ///< and at most
};

/// An exact hit on the surface: what intersectFirst returns, with the parameters.
struct SurfaceHit {
    double t = 0;
    double u = 0, v = 0;  ///< the surface's own (knot) parameters
    Point3 point;         ///< S(u, v)
    Normal3 normal;       ///< unit, see above
};

class NurbsShape final : public Shape {
public:
    /// Checks @p surface (geom::checkNurbsSurface; the failure names the field, prefixed by
    /// @p location) and builds the patches and their BVH. Fails for a degree above kMaxPatchDegree.
    static Result<std::shared_ptr<const NurbsShape>> create(const geom::NurbsSurface& surface, const std::string& location = {},
                                                                const NurbsShapeOptions& options = {});

    void intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const override;
    std::optional<Crossing> intersectFirst(const Ray& ray, double tMin) const override;
    /// The nearest hit with tMin < t < ray.tMax, with its parameters.
    std::optional<SurfaceHit> hit(const Ray& ray, double tMin) const;
    Aabb bounds() const override { return m_bounds; }
    bool isSolid() const override { return false; }
    bool contains(const Point3&) const override { return false; }

    std::size_t patchCount() const { return m_patches.size(); }
    std::size_t leafCount() const { return m_leaves.size(); }
    /// How often refinement ran (Newton failed from a leaf's centre and the leaf may hold a hit),
    /// on this thread since it started: for tests and benchmarks.
    static std::uint64_t refinements();
    /// The scale of the convergence test (mm).
    double scale() const { return m_scale; }

private:
    struct Patch {
        std::uint32_t firstPoint = 0;  ///< into m_net: (degreeU + 1) x (degreeV + 1) points
        int degreeU = 0, degreeV = 0;
        PatchEvaluateFn evaluate = nullptr;
        double u0 = 0, u1 = 1, v0 = 0, v1 = 1;  ///< its square in the surface's parameters
    };
    /// A parameter rectangle of a patch, local coordinates in [0, 1].
    struct Rect {
        double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
        bool contains(double u, double v) const { return u >= u0 && u <= u1 && v >= v0 && v <= v1; }
    };
    /// A BVH primitive: a sub-patch, with its own control net (for refinement).
    struct Leaf {
        std::uint32_t patch = 0;
        std::uint32_t firstPoint = 0;  ///< into m_leafNets, as many points as its patch has
        Rect rect;
    };
    struct Root {
        double t = 0, u = 0, v = 0;  ///< local u, v
        std::uint32_t patch = 0;
        PatchSample sample;
    };
    struct RayPlanes;

    explicit NurbsShape(geom::SurfaceEvaluator evaluator) : m_evaluator(std::move(evaluator)) {}
    void addPatch(const geom::NurbsSurface& bezier, double u0, double u1, double v0, double v1, const NurbsShapeOptions& options,
                  std::vector<Aabb>& boxes, std::vector<Leaf>& leaves);
    PatchSample evaluate(const Patch& patch, double u, double v) const {
        return patch.evaluate(m_net.data() + patch.firstPoint, patch.degreeU, patch.degreeV, u, v);
    }
    /// Newton from the centre of @p rect of @p patch; false when it does not converge near the
    /// rectangle. A converged root may still lie outside the patch or the ray's interval.
    bool newton(std::uint32_t patch, const Rect& rect, const RayPlanes& planes, Root& root) const;
    /// One more Newton step from a converged root, kept when it lowers the residual.
    void polish(Root& root, const RayPlanes& planes) const;
    /// The roots found in @p leaf (Newton from its centre, refinement where that fails), each
    /// passed to @p accept (returns whether it is a wanted root).
    template <class Accept>
    void solveLeaf(const Leaf& leaf, const RayPlanes& planes, Root& scratch, Accept&& accept) const;
    /// Refinement by subdivision of the leaf's net projected onto the ray's planes.
    template <class Accept>
    void refineLeaf(const Leaf& leaf, const RayPlanes& planes, Root& scratch, Accept& accept) const;
    Crossing crossing(const Root& root, const Ray& ray) const;
    Normal3 normalAt(const Root& root) const;

    geom::SurfaceEvaluator m_evaluator;  ///< of the whole surface: the normal at poles
    std::vector<geom::HomogeneousPoint> m_net;      ///< the patches' nets
    std::vector<geom::HomogeneousPoint> m_leafNets;  ///< the leaves' nets
    std::vector<Patch> m_patches;
    std::vector<Leaf> m_leaves;  ///< in the BVH's leaf order (Bvh::traverseLeafOrder)
    Bvh m_bvh;
    Aabb m_bounds;
    double m_scale = 1, m_tolerance = 1e-12;
};

}  // namespace isolab::raytracer
