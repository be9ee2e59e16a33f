// CSG by merging crossing lists with the in/out state machine (course notes 8.2.1).
#include "Csg.h"

#include <algorithm>

namespace isolab::raytracer {

CsgShape::CsgShape(CsgOp op, ShapePtr a, ShapePtr b) : m_op(op), m_a(std::move(a)), m_b(std::move(b)) {
    ISOLAB_CHECK(m_a && m_b && m_a->isSolid() && m_b->isSolid());
    const Aabb ba = m_a->bounds(), bb = m_b->bounds();
    switch (op) {
        case CsgOp::Union: m_bounds = ba; m_bounds.extend(bb); break;
        case CsgOp::Intersection:
            for (int i = 0; i < 3; ++i) {
                m_bounds.min[i] = std::max(ba.min[i], bb.min[i]);
                m_bounds.max[i] = std::min(ba.max[i], bb.max[i]);
            }
            break;
        case CsgOp::Difference: m_bounds = ba; break;
        case CsgOp::ReverseDifference: m_bounds = bb; break;
    }
}

void CsgShape::intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const {
    ScratchCrossings scratchA, scratchB;
    std::vector<Crossing>& la = *scratchA;
    std::vector<Crossing>& lb = *scratchB;
    // The operands are classified over the whole ray beyond tMin: a crossing past ray.tMax can still
    // decide the state, and the result is clipped at the end.
    Ray unbounded = ray;
    unbounded.tMax = kInfinity;
    m_a->intersectAll(unbounded, tMin, la);
    m_b->intersectAll(unbounded, tMin, lb);
    // The "inside" flag: a list that starts by leaving began inside; an empty one asks the solid.
    const Point3 start = ray.at(tMin);
    bool inA = la.empty() ? m_a->contains(start) : !la.front().entering;
    bool inB = lb.empty() ? m_b->contains(start) : !lb.front().entering;
    bool inside = csgInside(m_op, inA, inB);
    std::size_t i = 0, j = 0;
    while (i < la.size() || j < lb.size()) {
        const bool fromA = j >= lb.size() || (i < la.size() && la[i].t <= lb[j].t);
        Crossing c = fromA ? la[i++] : lb[j++];
        (fromA ? inA : inB) = c.entering;
        const bool now = csgInside(m_op, inA, inB);
        if (now == inside) continue;
        inside = now;
        if (c.t >= ray.tMax) break;
        if (c.entering != now) c.normal = -c.normal;  // a cut face: B's inside is the result's outside
        c.entering = now;
        out.push_back(c);
    }
}

void CsgShape::collectMaterials(std::vector<const Material*>& out) const {
    m_a->collectMaterials(out);
    m_b->collectMaterials(out);
}

SurfaceUnion::SurfaceUnion(std::vector<ShapePtr> operands) : m_operands(std::move(operands)) {
    ISOLAB_CHECK(!m_operands.empty());
    for (const ShapePtr& s : m_operands) {
        ISOLAB_CHECK(s && s->isSolid());
        m_bounds.extend(s->bounds());
    }
}

void SurfaceUnion::intersectAll(const Ray& ray, double tMin, std::vector<Crossing>& out) const {
    const std::size_t first = out.size();
    for (const ShapePtr& s : m_operands) {
        const std::size_t before = out.size();
        s->intersectAll(ray, tMin, out);  // each operand's own list is sorted
        std::inplace_merge(out.begin() + static_cast<std::ptrdiff_t>(first), out.begin() + static_cast<std::ptrdiff_t>(before), out.end(),
                           [](const Crossing& a, const Crossing& b) { return a.t < b.t; });
    }
}

std::optional<Crossing> SurfaceUnion::intersectFirst(const Ray& ray, double tMin) const {
    std::optional<Crossing> nearest;
    Ray bounded = ray;
    for (const ShapePtr& s : m_operands) {
        auto c = s->intersectFirst(bounded, tMin);
        if (!c) continue;
        nearest = c;
        bounded.tMax = c->t;  // the next operand must be nearer
    }
    return nearest;
}

bool SurfaceUnion::occluded(const Ray& ray, double tMin) const {
    return std::any_of(m_operands.begin(), m_operands.end(), [&](const ShapePtr& s) { return s->occluded(ray, tMin); });
}

void SurfaceUnion::collectMaterials(std::vector<const Material*>& out) const {
    for (const ShapePtr& s : m_operands) s->collectMaterials(out);
}

bool SurfaceUnion::contains(const Point3& p) const {
    return std::any_of(m_operands.begin(), m_operands.end(), [&](const ShapePtr& s) { return s->contains(p); });
}

}  // namespace isolab::raytracer
