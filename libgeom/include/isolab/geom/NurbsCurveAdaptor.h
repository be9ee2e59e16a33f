#pragma once
/// @file NurbsCurveAdaptor.h
/// @brief A NURBS curve as a geom::Curve (Curve.h), so that sweeps (Sweep.h) take NURBS paths:
/// t is the curve's own parameter u in [uMin, uMax]; closed when C(uMin) = C(uMax) (within 1e-12
/// of the curve's size); not smooth at interior knots where the one-sided tangent directions differ.
/// sampleParameters gives the parameters of tessellateCurve at 1e-3 of the curve's size, plus
/// uniform ones per span up to the requested minimum, and every corner.

#include "isolab/geom/Curve.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

class NurbsCurveAdaptor final : public Curve {
public:
    static Result<NurbsCurveAdaptor> create(const NurbsCurve& curve);

    double tMin() const override { return m_eval.uMin(); }
    double tMax() const override { return m_eval.uMax(); }
    Point3 evaluate(double t) const override { return m_eval.point(t); }
    Vector3 tangent(double t) const override { return m_eval.derivatives(t).first; }
    bool closed() const override { return m_closed; }
    bool smoothAt(double t) const override;
    std::vector<double> sampleParameters(int minimumSamples = 0) const override;
    const CurveEvaluator& evaluator() const { return m_eval; }

private:
    NurbsCurveAdaptor(CurveEvaluator e, NurbsCurve c) : m_eval(std::move(e)), m_curve(std::move(c)) {}
    CurveEvaluator m_eval;
    NurbsCurve m_curve;
    bool m_closed = false;
};

}  // namespace isolab::geom
