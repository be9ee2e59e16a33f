// Surface knot operations as curve operations on the rows or columns of the homogeneous net
// (NurbsSurfaceOps.h).
#include "isolab/geom/NurbsSurfaceOps.h"

#include <cmath>
#include <functional>
#include <string>

#include "isolab/geom/NurbsCurveOps.h"
#include "spline/HomogeneousCurve.h"

namespace isolab::geom {

using namespace detail;

namespace {

/// The curves of control points along @p d: for U, countV curves of countU points each.
std::vector<HCurve> curvesAlong(const NurbsSurface& s, SurfaceDirection d) {
    const bool alongU = d == SurfaceDirection::U;
    const int curves = alongU ? s.countV : s.countU, count = alongU ? s.countU : s.countV;
    std::vector<HCurve> out(static_cast<std::size_t>(curves));
    for (int c = 0; c < curves; ++c) {
        HCurve& h = out[static_cast<std::size_t>(c)];
        h.p = alongU ? s.degreeU : s.degreeV;
        h.U = alongU ? s.knotsU : s.knotsV;
        for (int k = 0; k < count; ++k) {
            const int i = alongU ? k : c, j = alongU ? c : k;
            h.Pw.push_back(HomogeneousPoint::weighted(s.point(i, j), s.weight(i, j)));
        }
    }
    return out;
}

/// The surface whose curves along @p d are @p curves (all with one knot vector), the other
/// direction as in @p s.
NurbsSurface surfaceFrom(const std::vector<HCurve>& curves, SurfaceDirection d, const NurbsSurface& s) {
    NurbsSurface out = s;
    const bool alongU = d == SurfaceDirection::U;
    const int count = static_cast<int>(curves.front().Pw.size());
    if (alongU) {
        out.degreeU = curves.front().p;
        out.knotsU = curves.front().U;
        out.countU = count;
    } else {
        out.degreeV = curves.front().p;
        out.knotsV = curves.front().U;
        out.countV = count;
    }
    out.points.assign(static_cast<std::size_t>(out.countU) * static_cast<std::size_t>(out.countV), {});
    out.weights.assign(out.points.size(), 1.0);
    for (std::size_t c = 0; c < curves.size(); ++c)
        for (int k = 0; k < count; ++k) {
            const int i = alongU ? k : static_cast<int>(c), j = alongU ? static_cast<int>(c) : k;
            const auto idx = static_cast<std::size_t>(i) * static_cast<std::size_t>(out.countV) + static_cast<std::size_t>(j);
            out.points[idx] = curves[c].Pw[static_cast<std::size_t>(k)].projected();
            out.weights[idx] = curves[c].Pw[static_cast<std::size_t>(k)].w;
        }
    return out;
}

NurbsSurface mapAlong(const NurbsSurface& s, SurfaceDirection d, const std::function<HCurve(const HCurve&)>& op) {
    auto curves = curvesAlong(s, d);
    for (auto& c : curves) c = op(c);
    return surfaceFrom(curves, d, s);
}

/// The first curve along @p d as a NurbsCurve, so that the curve checks of NurbsCurveOps apply to
/// the direction's degree and knots.
NurbsCurve probe(const NurbsSurface& s, SurfaceDirection d) { return fromHomogeneous(curvesAlong(s, d).front()); }

}  // namespace

Result<NurbsSurface> insertSurfaceKnot(const NurbsSurface& surface, SurfaceDirection direction, double t, int times) {
    if (auto ok = checkNurbsSurface(surface); !ok) return Result<NurbsSurface>::failureFrom(ok);
    if (auto ok = insertKnot(probe(surface, direction), t, times); !ok) return Result<NurbsSurface>::failureFrom(ok);
    const int target = multiplicity(direction == SurfaceDirection::U ? surface.knotsU : surface.knotsV, t) + times;
    return mapAlong(surface, direction, [&](const HCurve& h) { return insertToMultiplicity(h, t, target); });
}

Result<NurbsSurface> refineSurfaceKnots(const NurbsSurface& surface, SurfaceDirection direction, const std::vector<double>& knots) {
    if (auto ok = checkNurbsSurface(surface); !ok) return Result<NurbsSurface>::failureFrom(ok);
    if (auto ok = refineKnots(probe(surface, direction), knots); !ok) return Result<NurbsSurface>::failureFrom(ok);
    return mapAlong(surface, direction, [&](const HCurve& h) { return refine(h, knots); });
}

Result<NurbsSurface> elevateSurfaceDegree(const NurbsSurface& surface, SurfaceDirection direction, int times) {
    if (auto ok = checkNurbsSurface(surface); !ok) return Result<NurbsSurface>::failureFrom(ok);
    if (times < 0 || times > 32) return Result<NurbsSurface>::failure("times: must be in [0, 32]");
    if (times == 0) return surface;
    if (direction == SurfaceDirection::U ? discontinuous(surface.knotsU, surface.degreeU) : discontinuous(surface.knotsV, surface.degreeV))
        return Result<NurbsSurface>::failure("knots: an interior knot of multiplicity degree + 1 (a possible jump)");
    // Elevate every curve's Bezier segments, then remove the surplus knots only where every curve
    // allows it, so that all curves keep one knot vector.
    auto curves = curvesAlong(surface, direction);
    const HCurve original = clamp(curves.front());
    for (auto& c : curves) {
        const HCurve h = clamp(c);
        std::vector<std::pair<double, double>> spans;
        const auto segments = decompose(h, &spans);
        const int ph = h.p + times;
        HCurve e{ph, std::vector<double>(static_cast<std::size_t>(ph) + 1, spans.front().first), {}};
        for (std::size_t s = 0; s < segments.size(); ++s) {
            const auto up = elevateBezier(segments[s], times);
            e.Pw.insert(e.Pw.end(), up.begin() + (s == 0 ? 0 : 1), up.end());
            e.U.insert(e.U.end(), static_cast<std::size_t>(s + 1 == segments.size() ? ph + 1 : ph), spans[s].second);
        }
        c = std::move(e);
    }
    double tol = 1e300;
    for (const auto& c : curves) {
        double extent = 0;
        for (const auto& q : c.Pw) extent = std::max(extent, length(q.projected().fromOrigin()));
        tol = std::min(tol, homogeneousTolerance(c, 1e-9 * (1 + extent)));
    }
    std::vector<double> breaks(curves.front().U.begin() + curves.front().p + 1, curves.front().U.end() - curves.front().p - 1);
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    for (double u : breaks) {
        for (int k = multiplicity(original.U, u); k < original.p; ++k) {
            auto trial = curves;
            bool all = true;
            for (auto& c : trial) all = all && detail::removeKnot(c, u, 1, tol) == 1;
            if (!all) break;
            curves = std::move(trial);
        }
    }
    return surfaceFrom(curves, direction, surface);
}

Result<NurbsSurface> clampSurface(const NurbsSurface& surface) {
    if (auto ok = checkNurbsSurface(surface); !ok) return Result<NurbsSurface>::failureFrom(ok);
    const NurbsSurface s = mapAlong(surface, SurfaceDirection::U, [](const HCurve& h) { return clamp(h); });
    return mapAlong(s, SurfaceDirection::V, [](const HCurve& h) { return clamp(h); });
}

Result<BezierPatches> decomposeBezierPatches(const NurbsSurface& surface) {
    if (auto ok = checkNurbsSurface(surface); !ok) return Result<BezierPatches>::failureFrom(ok);
    if (discontinuous(surface.knotsU, surface.degreeU) || discontinuous(surface.knotsV, surface.degreeV))
        return Result<BezierPatches>::failure("knots: an interior knot of multiplicity degree + 1 (a possible jump); split the surface there first");
    auto clampedSurface = clampSurface(surface);
    if (!clampedSurface) return Result<BezierPatches>::failureFrom(clampedSurface);
    NurbsSurface s = *clampedSurface;
    BezierPatches out;
    // Every interior knot to multiplicity p in both directions: the net is then a grid of patches.
    for (auto d : {SurfaceDirection::U, SurfaceDirection::V}) {
        const bool alongU = d == SurfaceDirection::U;
        const auto& knots = alongU ? s.knotsU : s.knotsV;
        const int p = alongU ? s.degreeU : s.degreeV;
        std::vector<double> breaks(knots.begin() + p, knots.end() - p);
        breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
        std::vector<double> extra;
        for (std::size_t b = 1; b + 1 < breaks.size(); ++b)
            extra.insert(extra.end(), static_cast<std::size_t>(std::max(0, p - multiplicity(knots, breaks[b]))), breaks[b]);
        s = mapAlong(s, d, [&](const HCurve& h) { return refine(h, extra); });
        (alongU ? out.breaksU : out.breaksV) = breaks;
    }
    out.spansU = static_cast<int>(out.breaksU.size()) - 1;
    out.spansV = static_cast<int>(out.breaksV.size()) - 1;
    const int p = s.degreeU, q = s.degreeV;
    for (int a = 0; a < out.spansU; ++a)
        for (int b = 0; b < out.spansV; ++b) {
            NurbsSurface patch;
            patch.degreeU = p;
            patch.degreeV = q;
            patch.countU = p + 1;
            patch.countV = q + 1;
            patch.knotsU.assign(static_cast<std::size_t>(p) + 1, out.breaksU[static_cast<std::size_t>(a)]);
            patch.knotsU.insert(patch.knotsU.end(), static_cast<std::size_t>(p) + 1, out.breaksU[static_cast<std::size_t>(a) + 1]);
            patch.knotsV.assign(static_cast<std::size_t>(q) + 1, out.breaksV[static_cast<std::size_t>(b)]);
            patch.knotsV.insert(patch.knotsV.end(), static_cast<std::size_t>(q) + 1, out.breaksV[static_cast<std::size_t>(b) + 1]);
            for (int i = 0; i <= p; ++i)
                for (int j = 0; j <= q; ++j) {
                    patch.points.push_back(s.point(a * p + i, b * q + j));
                    patch.weights.push_back(s.weight(a * p + i, b * q + j));
                }
            out.patches.push_back(std::move(patch));
        }
    return out;
}

}  // namespace isolab::geom
