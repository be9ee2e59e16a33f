#pragma once
/// @file Csg.h
/// @brief Constructive solid geometry by ray classification (course notes 8.2.1, Figures 33–34;
/// Roth 1982): both operands' sorted crossing lists are merged, an in/out state is kept for each
/// operand (starting from the "inside" flag of a ray that begins within it), and a crossing is kept
/// where the combined state changes. Kept crossings that leave the result through an operand it
/// enters (the cut faces of a difference) get their normal flipped, so normals stay outward.

#include "Shape.h"

namespace isolab::raytracer {

/// The four operations of 8.2: union, intersection, A − B and B − A. Union is the solid's outer
/// boundary only: POV-Ray's merge (its union is SurfaceUnion).
enum class CsgOp { Union, Intersection, Difference, ReverseDifference };

/// Whether a point is in the result, given whether it is in A and in B.
constexpr bool csgInside(CsgOp op, bool inA, bool inB) {
    switch (op) {
        case CsgOp::Union: return inA || inB;
        case CsgOp::Intersection: return inA && inB;
        case CsgOp::Difference: return inA && !inB;
        case CsgOp::ReverseDifference: return inB && !inA;
    }
    return false;
}

class CsgShape final : public Shape {
public:
    /// Both operands must be solids (contract; the scene reader checks it first).
    CsgShape(CsgOp op, ShapePtr a, ShapePtr b);
    void intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const override;
    void collectMaterials(std::vector<const Material*>& out) const override;
    Aabb bounds() const override { return m_bounds; }
    bool contains(const Point3& p) const override { return csgInside(m_op, m_a->contains(p), m_b->contains(p)); }

private:
    CsgOp m_op;
    ShapePtr m_a, m_b;
    Aabb m_bounds;
};

/// POV-Ray's union of solids: every operand's whole surface, the parts inside other operands too
/// (seen through a transparent operand), where merge (CsgShape with CsgOp::Union) keeps only the
/// outer boundary. Inside it is the union's inside; as a CSG operand use the merge (a crossing list
/// with inner surfaces would confuse the in/out state machine).
class SurfaceUnion final : public Shape {
public:
    /// Every operand must be a solid (contract).
    explicit SurfaceUnion(std::vector<ShapePtr> operands);
    void intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const override;
    std::optional<Crossing> intersectFirst(const Ray& ray, double tMin) const override;
    bool occluded(const Ray& ray, double tMin) const override;
    void collectMaterials(std::vector<const Material*>& out) const override;
    Aabb bounds() const override { return m_bounds; }
    bool contains(const Point3& p) const override;

private:
    std::vector<ShapePtr> m_operands;
    Aabb m_bounds;
};

}  // namespace isolab::raytracer
