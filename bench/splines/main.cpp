// bench_splines (issue 12): what NURBS evaluation and tessellation cost.
//   - points and first partials of a degree-3 rational surface of 32 x 32 control points at 10^6
//     (u, v) pairs, batch API, 1 and 2 threads,
//   - adaptive tessellation of the exact NURBS torus (R = 3, r = 1) at 1e-4 relative chordal error.
// Medians of several runs; JSON on stdout (DESIGN.md, "Performance"). The peer column (Open
// CASCADE: BSplSurface D1 and BRepMesh) goes in occtPeer(), null until OCCT is a dependency.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/SplineTessellate.h"

using namespace isolab::geom;

namespace {

double medianMs(int runs, const std::function<void()>& work) {
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        work();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

NurbsSurface benchSurface() {
    NurbsSurface s;
    s.degreeU = s.degreeV = 3;
    s.countU = s.countV = 32;
    s.knotsU = s.knotsV = clampedUniformKnots(32, 3);
    for (int i = 0; i < 32; ++i)
        for (int j = 0; j < 32; ++j) {
            s.points.push_back({double(i), double(j), std::sin(0.4 * i) * std::cos(0.3 * j)});
            s.weights.push_back(1.0 + 0.5 * std::sin(0.7 * i + 1.1 * j));
        }
    return s;
}

/// The peer's time for the same work, ms: Open CASCADE (Geom_BSplineSurface::D1, BRepMesh) when
/// it is built in; nullopt until then.
std::optional<double> occtPeer(const char* /*work*/) { return std::nullopt; }

void printRow(const char* name, double ours, const char* extra, bool last) {
    const auto peer = occtPeer(name);
    std::printf("    {\"work\": \"%s\", \"ours_ms\": %.3f, \"occt_ms\": ", name, ours);
    if (peer) std::printf("%.3f, \"ratio\": %.3f", *peer, ours / *peer);
    else std::printf("null");
    std::printf("%s}%s\n", extra, last ? "" : ",");
}

}  // namespace

int main() {
    const int runs = 5;
    const auto surface = SurfaceEvaluator::create(benchSurface());
    std::vector<SurfaceParameter> uv(1'000'000);
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> unit(0, 1);
    for (auto& p : uv) p = {unit(rng), unit(rng)};
    std::vector<SurfacePoint> out(uv.size());
    const double one = medianMs(runs, [&] { surface->evaluate(uv, out, 1); });
    const double two = medianMs(runs, [&] { surface->evaluate(uv, out, 2); });
    double checksum = 0;
    for (std::size_t k = 0; k < out.size(); k += 1000) checksum += out[k].point.z + out[k].du.x;

    const auto torus = nurbsTorus({0, 0, 0}, {0, 0, 1}, 3, 1);
    const double tol = 1e-4 * (3 + 1);  // relative to the torus' outer radius
    SurfaceTessellation mesh;
    const double tess = medianMs(runs, [&] { mesh = *tessellateSurface(*torus, {.chordalToleranceMm = tol, .maxTriangles = 50'000'000, .threads = 1}); });
    const double tess2 = medianMs(runs, [&] { mesh = *tessellateSurface(*torus, {.chordalToleranceMm = tol, .maxTriangles = 50'000'000, .threads = 2}); });

    std::printf("{\n  \"bench\": \"splines\",\n  \"runs\": %d,\n  \"rows\": [\n", runs);
    char extra[256];
    std::snprintf(extra, sizeof extra, ", \"points\": %zu, \"threads\": 1, \"ns_per_point\": %.1f, \"checksum\": %.6f", uv.size(), one * 1e6 / double(uv.size()), checksum);
    printRow("surface_d1_32x32_deg3_1e6", one, extra, false);
    std::snprintf(extra, sizeof extra, ", \"points\": %zu, \"threads\": 2, \"ns_per_point\": %.1f", uv.size(), two * 1e6 / double(uv.size()));
    printRow("surface_d1_32x32_deg3_1e6_2threads", two, extra, false);
    std::snprintf(extra, sizeof extra, ", \"tolerance_mm\": %g, \"triangles\": %zu, \"bound_mm\": %g, \"threads\": 1", tol, mesh.mesh.triangleCount(), mesh.errorBoundMm);
    printRow("torus_tessellation_1e-4", tess, extra, false);
    std::snprintf(extra, sizeof extra, ", \"threads\": 2");
    printRow("torus_tessellation_1e-4_2threads", tess2, extra, true);
    std::printf("  ]\n}\n");
    return 0;
}
