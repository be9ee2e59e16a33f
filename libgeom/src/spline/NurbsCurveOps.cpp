// Checked knot and degree operations on NURBS curves (NurbsCurveOps.h) over the homogeneous
// algorithms of HomogeneousCurve.cpp.
#include "isolab/geom/NurbsCurveOps.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "spline/HomogeneousCurve.h"

namespace isolab::geom {

using namespace detail;

namespace {

std::string number(double u) { return std::to_string(u); }

/// uMin < u < uMax, finite.
Status checkInterior(const NurbsCurve& c, double u, const char* name) {
    if (!std::isfinite(u) || !(u > c.uMin() && u < c.uMax()))
        return Status::failure(std::string(name) + ": must lie strictly inside the domain (" + number(c.uMin()) + ", " + number(c.uMax()) +
                               "), it is " + number(u));
    return Ok{};
}

}  // namespace

Result<NurbsCurve> insertKnot(const NurbsCurve& curve, double u, int times) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<NurbsCurve>::failureFrom(ok);
    if (auto ok = checkInterior(curve, u, "u"); !ok) return Result<NurbsCurve>::failureFrom(ok);
    const int s = multiplicity(curve.knots, u);
    if (times < 1 || s + times > curve.degree)
        return Result<NurbsCurve>::failure("times: knot " + number(u) + " has multiplicity " + std::to_string(s) + "; inserting it " +
                                           std::to_string(times) + " times would exceed the degree " + std::to_string(curve.degree));
    return fromHomogeneous(insertToMultiplicity(toHomogeneous(curve), u, s + times));
}

Result<NurbsCurve> refineKnots(const NurbsCurve& curve, const std::vector<double>& knots) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<NurbsCurve>::failureFrom(ok);
    for (std::size_t k = 0; k < knots.size(); ++k) {
        if (auto ok = checkInterior(curve, knots[k], ("knots[" + std::to_string(k) + "]").c_str()); !ok) return Result<NurbsCurve>::failureFrom(ok);
        if (k > 0 && knots[k] < knots[k - 1]) return Result<NurbsCurve>::failure("knots[" + std::to_string(k) + "]: decreases");
        const int total = multiplicity(curve.knots, knots[k]) + static_cast<int>(std::count(knots.begin(), knots.end(), knots[k]));
        if (total > curve.degree)
            return Result<NurbsCurve>::failure("knots[" + std::to_string(k) + "]: knot " + number(knots[k]) + " would have multiplicity " +
                                               std::to_string(total) + ", above the degree " + std::to_string(curve.degree));
    }
    return fromHomogeneous(refine(toHomogeneous(curve), knots));
}

Result<KnotRemoval> removeKnot(const NurbsCurve& curve, double u, int times, double toleranceMm) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<KnotRemoval>::failureFrom(ok);
    if (auto ok = checkInterior(curve, u, "u"); !ok) return Result<KnotRemoval>::failureFrom(ok);
    if (multiplicity(curve.knots, u) == 0) return Result<KnotRemoval>::failure("u: " + number(u) + " is not a knot of the curve");
    if (times < 1) return Result<KnotRemoval>::failure("times: must be at least 1");
    if (!(toleranceMm >= 0) || !std::isfinite(toleranceMm)) return Result<KnotRemoval>::failure("tolerance: must be a finite number >= 0");
    HCurve h = toHomogeneous(curve);
    const int removed = detail::removeKnot(h, u, times, homogeneousTolerance(h, toleranceMm));
    return KnotRemoval{fromHomogeneous(h), removed};
}

Result<NurbsCurve> elevateDegree(const NurbsCurve& curve, int times) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<NurbsCurve>::failureFrom(ok);
    if (times < 0 || times > 32) return Result<NurbsCurve>::failure("times: must be in [0, 32] (it is " + std::to_string(times) + ")");
    if (discontinuous(curve.knots, curve.degree))
        return Result<NurbsCurve>::failure("knots: an interior knot of multiplicity degree + 1 (a possible jump); split the curve there first");
    return fromHomogeneous(elevate(toHomogeneous(curve), times));
}

Result<std::pair<NurbsCurve, NurbsCurve>> splitCurve(const NurbsCurve& curve, double u) {
    using R = Result<std::pair<NurbsCurve, NurbsCurve>>;
    if (auto ok = checkNurbsCurve(curve); !ok) return R::failureFrom(ok);
    if (auto ok = checkInterior(curve, u, "u"); !ok) return R::failureFrom(ok);
    const HCurve h = insertToMultiplicity(toHomogeneous(curve), u, curve.degree);
    return std::pair{fromHomogeneous(clamp(leftOf(h, u))), fromHomogeneous(clamp(rightOf(h, u)))};
}

Result<std::vector<NurbsCurve>> decomposeBezier(const NurbsCurve& curve) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<std::vector<NurbsCurve>>::failureFrom(ok);
    std::vector<std::pair<double, double>> spans;
    const auto segments = decompose(clamp(toHomogeneous(curve)), &spans);
    std::vector<NurbsCurve> out;
    for (std::size_t s = 0; s < segments.size(); ++s) {
        HCurve b{curve.degree, std::vector<double>(static_cast<std::size_t>(curve.degree) + 1, spans[s].first), segments[s]};
        b.U.insert(b.U.end(), static_cast<std::size_t>(curve.degree) + 1, spans[s].second);
        out.push_back(fromHomogeneous(b));
    }
    return out;
}

Result<NurbsCurve> clampCurve(const NurbsCurve& curve) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<NurbsCurve>::failureFrom(ok);
    return fromHomogeneous(clamp(toHomogeneous(curve)));
}

Result<NurbsCurve> reverseCurve(const NurbsCurve& curve) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<NurbsCurve>::failureFrom(ok);
    NurbsCurve r = curve;
    const double sum = curve.uMin() + curve.uMax();
    for (std::size_t k = 0; k < curve.knots.size(); ++k) r.knots[k] = sum - curve.knots[curve.knots.size() - 1 - k];
    std::reverse(r.points.begin(), r.points.end());
    std::reverse(r.weights.begin(), r.weights.end());
    return r;
}

Result<NurbsCurve> reparameterize(const NurbsCurve& curve, double a, double b) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<NurbsCurve>::failureFrom(ok);
    if (!std::isfinite(a) || !std::isfinite(b) || !(a < b)) return Result<NurbsCurve>::failure("domain: needs finite a < b");
    NurbsCurve r = curve;
    const double u0 = curve.uMin(), scale = (b - a) / (curve.uMax() - u0);
    for (auto& k : r.knots) k = a + (k - u0) * scale;
    return r;
}

}  // namespace isolab::geom
