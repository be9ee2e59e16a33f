// NURBS curves behind the Curve interface of sweeps (NurbsCurveAdaptor.h).
#include "isolab/geom/NurbsCurveAdaptor.h"

#include <algorithm>
#include <cmath>

#include "isolab/geom/SplineTessellate.h"

namespace isolab::geom {

Result<NurbsCurveAdaptor> NurbsCurveAdaptor::create(const NurbsCurve& curve) {
    auto e = CurveEvaluator::create(curve);
    if (!e) return Result<NurbsCurveAdaptor>::failureFrom(e);
    NurbsCurveAdaptor a(std::move(*e), curve);
    double size = 0;
    for (const auto& p : curve.points) size = std::max(size, distance(p, curve.points.front()));
    a.m_closed = distance(a.m_eval.point(a.tMin()), a.m_eval.point(a.tMax())) <= 1e-12 * std::max(size, 1e-300);
    return a;
}

bool NurbsCurveAdaptor::smoothAt(double t) const {
    if (std::count(m_curve.knots.begin(), m_curve.knots.end(), t) == 0 || t <= tMin() || t >= tMax()) return true;
    const double h = 1e-9 * (tMax() - tMin());
    const Vector3 before = normalized(m_eval.derivatives(t - h).first), after = normalized(m_eval.derivatives(t).first);
    return length(before - after) < 1e-6;
}

std::vector<double> NurbsCurveAdaptor::sampleParameters(int minimumSamples) const {
    double size = 0;
    for (const auto& p : m_curve.points) size = std::max(size, distance(p, m_curve.points.front()));
    std::vector<double> t = tessellateCurve(m_curve, std::max(size, 1e-9) * 1e-3)->parameters;
    const int want = minimumSamples > 0 ? minimumSamples : 0;
    for (int k = 0; k < want; ++k) t.push_back(tMin() + (tMax() - tMin()) * k / std::max(1, want - 1));
    for (double k : m_curve.knots)
        if (k > tMin() && k < tMax()) t.push_back(k);
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    if (m_closed && t.size() > 1) t.pop_back();
    return t;
}

}  // namespace isolab::geom
