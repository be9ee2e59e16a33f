// Chordal-error tessellation of NURBS curves and surfaces (SplineTessellate.h).
#include "isolab/geom/SplineTessellate.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsSurfaceOps.h"
#include "isolab/geom/Parallel.h"
#include "spline/HomogeneousCurve.h"

namespace isolab::geom {

namespace {

std::size_t z(int i) { return static_cast<std::size_t>(i); }

/// Distance from @p p to the segment [a, b].
double segmentDistance(const Point3& p, const Point3& a, const Point3& b) {
    const Vector3 ab = b - a;
    const double l2 = dot(ab, ab);
    const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    return distance(p, a + ab * t);
}

/// Emits the end points (after the start) of the pieces of a homogeneous Bezier segment on
/// [t0, t1] flat within @p tol.
void flatten(const std::vector<HomogeneousPoint>& b, double t0, double t1, double tol, int depth, CurvePolyline& out) {
    const Point3 a = b.front().projected(), e = b.back().projected();
    double flat = 0;
    for (std::size_t i = 1; i + 1 < b.size(); ++i) flat = std::max(flat, segmentDistance(b[i].projected(), a, e));
    if (flat <= tol || depth >= 40) {
        out.parameters.push_back(t1);
        out.points.push_back(e);
        return;
    }
    // de Casteljau at 1/2 in 4D.
    std::vector<HomogeneousPoint> w = b, left(b.size()), right(b.size());
    const std::size_t n = b.size() - 1;
    left[0] = w[0];
    right[n] = w[n];
    for (std::size_t level = 1; level <= n; ++level) {
        for (std::size_t i = 0; i + level <= n; ++i) w[i] = (w[i] + w[i + 1]) * 0.5;
        left[level] = w[0];
        right[n - level] = w[n - level];
    }
    const double tm = 0.5 * (t0 + t1);
    flatten(left, t0, tm, tol, depth + 1, out);
    flatten(right, tm, t1, tol, depth + 1, out);
}

/// Second-derivative bounds (Muu, Muv, Mvv) of a Bezier patch in its local [0, 1]^2 parameters.
struct PatchBounds {
    double uu = 0, uv = 0, vv = 0;
};
PatchBounds patchBounds(const NurbsSurface& patch) {
    const int p = patch.degreeU, q = patch.degreeV;
    Vector3 c;
    for (const auto& pt : patch.points) c += pt.fromOrigin();
    const Point3 centre(c.vec() / double(patch.points.size()));
    double wmin = 1e300, R = 0;
    for (std::size_t k = 0; k < patch.points.size(); ++k) {
        wmin = std::min(wmin, patch.weights[k]);
        R = std::max(R, distance(patch.points[k], centre));
    }
    const auto A = [&](int i, int j) { return (patch.point(i, j) - centre) * patch.weight(i, j); };
    const auto W = [&](int i, int j) { return patch.weight(i, j); };
    double au = 0, av = 0, wu = 0, wv = 0, auu = 0, avv = 0, auv = 0, wuu = 0, wvv = 0, wuv = 0;
    for (int i = 0; i <= p; ++i)
        for (int j = 0; j <= q; ++j) {
            if (i + 1 <= p) {
                au = std::max(au, length(A(i + 1, j) - A(i, j)));
                wu = std::max(wu, std::abs(W(i + 1, j) - W(i, j)));
            }
            if (j + 1 <= q) {
                av = std::max(av, length(A(i, j + 1) - A(i, j)));
                wv = std::max(wv, std::abs(W(i, j + 1) - W(i, j)));
            }
            if (i + 2 <= p) {
                auu = std::max(auu, length(A(i + 2, j) - A(i + 1, j) * 2 + A(i, j)));
                wuu = std::max(wuu, std::abs(W(i + 2, j) - 2 * W(i + 1, j) + W(i, j)));
            }
            if (j + 2 <= q) {
                avv = std::max(avv, length(A(i, j + 2) - A(i, j + 1) * 2 + A(i, j)));
                wvv = std::max(wvv, std::abs(W(i, j + 2) - 2 * W(i, j + 1) + W(i, j)));
            }
            if (i + 1 <= p && j + 1 <= q) {
                auv = std::max(auv, length(A(i + 1, j + 1) - A(i + 1, j) - A(i, j + 1) + A(i, j)));
                wuv = std::max(wuv, std::abs(W(i + 1, j + 1) - W(i + 1, j) - W(i, j + 1) + W(i, j)));
            }
        }
    // Derivative bounds of the Bernstein forms (hodographs lie in the convex hulls of their nets).
    au *= p; wu *= p; av *= q; wv *= q;
    auu *= p * (p - 1); wuu *= p * (p - 1); avv *= q * (q - 1); wvv *= q * (q - 1);
    auv *= p * q; wuv *= p * q;
    const double su = (au + wu * R) / wmin, sv = (av + wv * R) / wmin;
    return {(auu + 2 * wu * su + wuu * R) / wmin, (auv + wuv * R + wu * sv + wv * su) / wmin, (avv + 2 * wv * sv + wvv * R) / wmin};
}

/// Whether the control rows i = a and i = b (fixed first index) coincide, or columns if @p alongV.
bool rowsCoincide(const NurbsSurface& s, bool columns, int a, int b, double eps) {
    const int count = columns ? s.countU : s.countV;
    for (int k = 0; k < count; ++k) {
        const Point3 pa = columns ? s.point(k, a) : s.point(a, k), pb = columns ? s.point(k, b) : s.point(b, k);
        if (distance(pa, pb) > eps) return false;
    }
    return true;
}
/// Whether every control point of row (or column) @p a is one point.
bool rowCollapses(const NurbsSurface& s, bool columns, int a, double eps) {
    const int count = columns ? s.countU : s.countV;
    const Point3 first = columns ? s.point(0, a) : s.point(a, 0);
    for (int k = 1; k < count; ++k)
        if (distance(columns ? s.point(k, a) : s.point(a, k), first) > eps) return false;
    return true;
}

std::array<float, 3> toFloat(const Point3& p) { return {float(p.x), float(p.y), float(p.z)}; }
std::array<float, 3> toFloat(const Vector3& p) { return {float(p.x), float(p.y), float(p.z)}; }

}  // namespace

Result<CurvePolyline> tessellateCurve(const NurbsCurve& curve, double chordalToleranceMm) {
    if (auto ok = checkNurbsCurve(curve); !ok) return Result<CurvePolyline>::failureFrom(ok);
    if (!std::isfinite(chordalToleranceMm) || !(chordalToleranceMm > 0))
        return Result<CurvePolyline>::failure("chordal_tolerance: must be a finite number above 0");
    std::vector<std::pair<double, double>> spans;
    const auto h = detail::clamp(detail::toHomogeneous(curve));
    const auto segments = detail::decompose(h, &spans);
    CurvePolyline out;
    out.parameters.push_back(spans.front().first);
    out.points.push_back(segments.front().front().projected());
    for (std::size_t s = 0; s < segments.size(); ++s) flatten(segments[s], spans[s].first, spans[s].second, chordalToleranceMm, 0, out);
    return out;
}

Result<SurfaceTessellation> tessellateSurface(const NurbsSurface& surface, const SurfaceTessellationOptions& options) {
    using R = Result<SurfaceTessellation>;
    const double tol = options.chordalToleranceMm;
    if (!std::isfinite(tol) || !(tol > 0)) return R::failure("chordal_tolerance: must be a finite number above 0");
    auto patches = decomposeBezierPatches(surface);
    if (!patches) return R::failureFrom(patches);
    auto eval = SurfaceEvaluator::create(surface);
    if (!eval) return R::failureFrom(eval);
    // Steps per span: (Muu + Muv) h² <= 4 tol and (Muv + Mvv) k² <= 4 tol give the bound <= tol.
    std::vector<int> stepsU(z(patches->spansU), 1), stepsV(z(patches->spansV), 1);
    std::vector<PatchBounds> bounds;
    for (int a = 0; a < patches->spansU; ++a)
        for (int b = 0; b < patches->spansV; ++b) {
            const PatchBounds m = patchBounds(patches->patch(a, b));
            bounds.push_back(m);
            const double nu = std::ceil(std::sqrt((m.uu + m.uv) / (4 * tol))), nv = std::ceil(std::sqrt((m.uv + m.vv) / (4 * tol)));
            if (!(nu < 1e7) || !(nv < 1e7)) return R::failure("chordal_tolerance: needs more than 10^7 steps per span");
            stepsU[z(a)] = std::max(stepsU[z(a)], static_cast<int>(nu));
            stepsV[z(b)] = std::max(stepsV[z(b)], static_cast<int>(nv));
        }
    std::vector<double> us, vs;
    for (int a = 0; a < patches->spansU; ++a)
        for (int k = 0; k < stepsU[z(a)]; ++k)
            us.push_back(patches->breaksU[z(a)] + (patches->breaksU[z(a) + 1] - patches->breaksU[z(a)]) * k / stepsU[z(a)]);
    us.push_back(patches->breaksU.back());
    for (int b = 0; b < patches->spansV; ++b)
        for (int k = 0; k < stepsV[z(b)]; ++k)
            vs.push_back(patches->breaksV[z(b)] + (patches->breaksV[z(b) + 1] - patches->breaksV[z(b)]) * k / stepsV[z(b)]);
    vs.push_back(patches->breaksV.back());
    const int I = static_cast<int>(us.size()), J = static_cast<int>(vs.size());
    if (2.0 * (I - 1) * (J - 1) > double(options.maxTriangles))
        return R::failure("chordal_tolerance: needs " + std::to_string(2.0 * (I - 1) * (J - 1)) + " triangles, over the limit of " +
                          std::to_string(options.maxTriangles));
    SurfaceTessellation out;
    out.gridU = I - 1;
    out.gridV = J - 1;
    for (int a = 0; a < patches->spansU; ++a)
        for (int b = 0; b < patches->spansV; ++b) {
            const PatchBounds& m = bounds[z(a * patches->spansV + b)];
            const double h = 1.0 / stepsU[z(a)], k = 1.0 / stepsV[z(b)];
            out.errorBoundMm = std::max(out.errorBoundMm, (m.uu * h * h + 2 * m.uv * h * k + m.vv * k * k) / 8);
        }
    // Seams and poles from the control net.
    double size = 0;
    for (const auto& p : surface.points) size = std::max(size, distance(p, surface.points.front()));
    const double eps = 1e-10 * std::max(size, 1e-300);
    out.closedU = rowsCoincide(surface, false, 0, surface.countU - 1, eps);
    out.closedV = rowsCoincide(surface, true, 0, surface.countV - 1, eps);
    const bool poleU0 = rowCollapses(surface, false, 0, eps), poleU1 = rowCollapses(surface, false, surface.countU - 1, eps);
    const bool poleV0 = rowCollapses(surface, true, 0, eps), poleV1 = rowCollapses(surface, true, surface.countV - 1, eps);
    out.poles = int(poleU0) + int(poleU1) + int(poleV0) + int(poleV1);
    // Grid vertex (i, j) -> mesh vertex: seams welded, poles collapsed.
    std::vector<uint32_t> id(z(I) * z(J), UINT32_MAX);
    std::vector<std::array<int, 2>> canonical;
    const auto key = [&](int i, int j) {
        if (out.closedU && i == I - 1) i = 0;
        if (out.closedV && j == J - 1) j = 0;
        if (poleU0 && i == 0) j = 0;
        if (poleU1 && i == I - 1) j = 0;
        if (poleV0 && j == 0) i = 0;
        if (poleV1 && j == J - 1) i = 0;
        return std::array<int, 2>{i, j};
    };
    for (int i = 0; i < I; ++i)
        for (int j = 0; j < J; ++j) {
            const auto c = key(i, j);
            uint32_t& target = id[z(c[0]) * z(J) + z(c[1])];
            if (target == UINT32_MAX) {
                target = static_cast<uint32_t>(canonical.size());
                canonical.push_back(c);
            }
            id[z(i) * z(J) + z(j)] = target;
        }
    TriangleMesh& mesh = out.mesh;
    mesh.positions.resize(canonical.size());
    mesh.normals.resize(canonical.size());
    parallelFor(
        static_cast<int64_t>(canonical.size()),
        [&](int64_t begin, int64_t end) {
            for (auto v = static_cast<std::size_t>(begin); v < static_cast<std::size_t>(end); ++v) {
                const double u = us[z(canonical[v][0])], w = vs[z(canonical[v][1])];
                mesh.positions[v] = toFloat(eval->point(u, w));
                mesh.normals[v] = toFloat(eval->normal(u, w));
            }
            return true;
        },
        {.threads = options.threads, .grain = 1024, .progress = {}});
    const auto P = [&](uint32_t v) { return Point3(mesh.positions[v][0], mesh.positions[v][1], mesh.positions[v][2]); };
    for (int i = 0; i + 1 < I; ++i)
        for (int j = 0; j + 1 < J; ++j) {
            const uint32_t a = id[z(i) * z(J) + z(j)], b = id[z(i + 1) * z(J) + z(j)], c = id[z(i + 1) * z(J) + z(j + 1)],
                           d = id[z(i) * z(J) + z(j + 1)];
            const bool acShorter = distance(P(a), P(c)) <= distance(P(b), P(d));
            const std::array<std::array<uint32_t, 3>, 2> tris =
                acShorter ? std::array<std::array<uint32_t, 3>, 2>{{{a, b, c}, {a, c, d}}} : std::array<std::array<uint32_t, 3>, 2>{{{a, b, d}, {b, c, d}}};
            for (const auto& t : tris)
                if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) mesh.triangles.push_back(t);
        }
    return out;
}

}  // namespace isolab::geom
