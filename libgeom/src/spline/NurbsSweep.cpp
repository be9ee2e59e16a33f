// The sweep of a section along a path with rotation-minimising frames, by skinning (NurbsShapes.h).
#include <algorithm>
#include <cmath>

#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/SplineFit.h"

namespace isolab::geom {

namespace {

struct Frame {
    Point3 origin;
    Vector3 x, y, t;  ///< section x, section y, tangent (x × y = t)
    Point3 place(const Point3& local) const { return origin + x * local.x + y * local.y + t * local.z; }
};

/// Rotation-minimising frames at @p params by double reflection (Wang, Jüttler, Zheng, Liu 2008).
std::vector<Frame> rotationMinimisingFrames(const CurveEvaluator& path, const std::vector<double>& params, const Vector3& initialX) {
    std::vector<Frame> frames(params.size());
    for (std::size_t k = 0; k < params.size(); ++k) {
        const CurvePoint c = path.derivatives(params[k]);
        frames[k].origin = c.point;
        frames[k].t = normalized(c.first);
    }
    Vector3 r = initialX - frames[0].t * dot(initialX, frames[0].t);
    r = length(r) > 1e-12 ? normalized(r) : anyPerpendicular(frames[0].t);
    frames[0].x = r;
    for (std::size_t k = 0; k + 1 < params.size(); ++k) {
        const Vector3 v1 = frames[k + 1].origin - frames[k].origin;
        const double c1 = dot(v1, v1);
        Vector3 rL = frames[k].x, tL = frames[k].t;
        if (c1 > 0) {
            rL = rL - v1 * (2 / c1 * dot(v1, rL));
            tL = tL - v1 * (2 / c1 * dot(v1, tL));
        }
        const Vector3 v2 = frames[k + 1].t - tL;
        const double c2 = dot(v2, v2);
        Vector3 next = c2 > 0 ? rL - v2 * (2 / c2 * dot(v2, rL)) : rL;
        next = normalized(next - frames[k + 1].t * dot(next, frames[k + 1].t));
        frames[k + 1].x = next;
    }
    for (auto& f : frames) f.y = cross(f.t, f.x);
    return frames;
}

}  // namespace

Result<SweptSurface> sweptSurface(const NurbsCurve& section, const NurbsCurve& path, const SweepSurfaceOptions& options) {
    using R = Result<SweptSurface>;
    auto sec = CurveEvaluator::create(section, "section");
    if (!sec) return R::failureFrom(sec);
    auto pth = CurveEvaluator::create(path, "path");
    if (!pth) return R::failureFrom(pth);
    if (options.sections == 1 || options.sections < 0) return R::failure("sections: must be 0 (automatic) or at least 2");
    if (!std::isfinite(options.initialX.x) || !std::isfinite(options.initialX.y) || !std::isfinite(options.initialX.z))
        return R::failure("initial_x: must be finite");
    int spans = 0;
    for (std::size_t k = static_cast<std::size_t>(path.degree); k + static_cast<std::size_t>(path.degree) + 1 < path.knots.size(); ++k)
        spans += path.knots[k] < path.knots[k + 1] ? 1 : 0;
    const int K = options.sections > 0 ? options.sections : std::max(16, 4 * spans);
    constexpr int kSteps = 16;  // frame steps per copy
    const double v0 = pth->uMin(), v1 = pth->uMax();
    std::vector<double> fine(static_cast<std::size_t>((K - 1) * kSteps + 1));
    for (std::size_t k = 0; k < fine.size(); ++k) fine[k] = v0 + (v1 - v0) * double(k) / double(fine.size() - 1);
    for (std::size_t k = 0; k < fine.size(); ++k)
        if (!(length(pth->derivatives(fine[k]).first) > 0)) return R::failure("path: has a zero tangent at u = " + std::to_string(fine[k]));
    const auto frames = rotationMinimisingFrames(*pth, fine, options.initialX);
    std::vector<double> params(static_cast<std::size_t>(K));
    for (int k = 0; k < K; ++k) params[static_cast<std::size_t>(k)] = fine[static_cast<std::size_t>(k * kSteps)];
    const int degreeV = std::min(3, K - 1);
    NurbsSurface s;
    s.degreeU = section.degree;
    s.knotsU = section.knots;
    s.countU = static_cast<int>(section.points.size());
    s.countV = K;
    s.degreeV = degreeV;
    s.points.resize(section.points.size() * static_cast<std::size_t>(K));
    s.weights.resize(s.points.size());
    for (std::size_t i = 0; i < section.points.size(); ++i) {
        // The track of control point i through its rigid placements (weights ride along unchanged).
        std::vector<Point3> track(static_cast<std::size_t>(K));
        for (int k = 0; k < K; ++k) track[static_cast<std::size_t>(k)] = frames[static_cast<std::size_t>(k * kSteps)].place(section.points[i]);
        auto fit = interpolateCurve(track, degreeV, params);
        if (!fit) return R::failure("path: " + fit.errorText());
        s.knotsV = fit->knots;
        for (int k = 0; k < K; ++k) {
            s.points[i * static_cast<std::size_t>(K) + static_cast<std::size_t>(k)] = fit->points[static_cast<std::size_t>(k)];
            s.weights[i * static_cast<std::size_t>(K) + static_cast<std::size_t>(k)] = section.weights[i];
        }
    }
    auto surface = SurfaceEvaluator::create(s);
    if (!surface) return R::failureFrom(surface);
    double error = 0;
    for (int k = 0; k + 1 < K; ++k) {
        const Frame& f = frames[static_cast<std::size_t>(k * kSteps + kSteps / 2)];
        const double v = fine[static_cast<std::size_t>(k * kSteps + kSteps / 2)];
        for (int a = 0; a <= 16; ++a) {
            const double u = sec->uMin() + (sec->uMax() - sec->uMin()) * a / 16.0;
            error = std::max(error, distance(surface->point(u, v), f.place(sec->point(u))));
        }
    }
    return SweptSurface{std::move(s), error};
}

}  // namespace isolab::geom
