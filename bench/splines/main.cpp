// bench_splines (issue 12): what NURBS evaluation and tessellation cost.
//   - points and first partials of a degree-3 rational surface of 32 x 32 control points at 10^6
//     (u, v) pairs, batch API, 1 and 2 threads,
//   - adaptive tessellation of the exact NURBS torus (R = 3, r = 1) at 1e-4 relative chordal error.
// Medians of several runs, alternating ours and the peer's; JSON on stdout (DESIGN.md,
// "Performance"). The peer is Open CASCADE 7.6 on one thread (plugins/splines OcctPeer.h):
// Geom_BSplineSurface::D1 at the same pairs, and BRepMesh_IncrementalMesh of the torus face at the
// same linear deflection (its angular deflection 0.5 rad, OCCT's default). "occt_over_ours" > 1:
// we are faster.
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
#include "BenchTiming.h"
#include "isolab/splines/OcctPeer.h"

using namespace isolab::geom;

namespace {

using isolab::bench::medianMs;
using isolab::bench::median;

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

void printRow(const char* name, double ours, std::optional<double> peer, const char* extra, bool last) {
    std::printf("    {\"work\": \"%s\", \"ours_ms\": %.3f, \"occt_ms\": ", name, ours);
    if (peer) std::printf("%.3f, \"occt_over_ours\": %.3f", *peer, *peer / ours);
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
    std::vector<double> us(uv.size()), vs(uv.size());
    for (std::size_t k = 0; k < uv.size(); ++k) {
        us[k] = uv[k][0];
        vs[k] = uv[k][1];
    }
    std::vector<Point3> peerPoints;
    std::vector<Vector3> peerDu, peerDv;
    const NurbsSurface benched = benchSurface();
    std::vector<double> oneRuns, peerRuns;
    for (int r = 0; r < runs; ++r) {  // alternating, so both see the same machine load
        oneRuns.push_back(medianMs(1, [&] { surface->evaluate(uv, out, 1); }));
        peerRuns.push_back(medianMs(1, [&] { isolab::splines::occtSurfaceD1(benched, us, vs, peerPoints, peerDu, peerDv); }));
    }
    const double one = median(oneRuns), peerD1 = median(peerRuns);
    double worst = 0;  // agreement with the peer
    for (std::size_t k = 0; k < out.size(); k += 97)
        worst = std::max({worst, length(out[k].point - peerPoints[k]), length(out[k].du - peerDu[k]), length(out[k].dv - peerDv[k])});
    const double two = medianMs(runs, [&] { surface->evaluate(uv, out, 2); });
    double checksum = 0;
    for (std::size_t k = 0; k < out.size(); k += 1000) checksum += out[k].point.z + out[k].du.x;

    const auto torus = nurbsTorus({0, 0, 0}, {0, 0, 1}, 3, 1);
    const double tol = 1e-4 * (3 + 1);  // relative to the torus' outer radius
    SurfaceTessellation mesh;
    const double tess = medianMs(runs, [&] { mesh = *tessellateSurface(*torus, {.chordalToleranceMm = tol, .maxTriangles = 50'000'000, .threads = 1}); });
    const double tess2 = medianMs(runs, [&] { mesh = *tessellateSurface(*torus, {.chordalToleranceMm = tol, .maxTriangles = 50'000'000, .threads = 2}); });
    std::size_t peerTriangles = 0;
    const double peerTess = medianMs(runs, [&] { peerTriangles = isolab::splines::occtMeshTriangles(*torus, tol); });

    std::printf("{\n  \"bench\": \"splines\",\n  \"runs\": %d,\n  \"rows\": [\n", runs);
    char extra[256];
    std::snprintf(extra, sizeof extra, ", \"points\": %zu, \"threads\": 1, \"ns_per_point\": %.1f, \"max_difference_from_occt\": %.3g, \"checksum\": %.6f",
                  uv.size(), one * 1e6 / double(uv.size()), worst, checksum);
    printRow("surface_d1_32x32_deg3_1e6", one, peerD1, extra, false);
    std::snprintf(extra, sizeof extra, ", \"points\": %zu, \"threads\": 2, \"ns_per_point\": %.1f", uv.size(), two * 1e6 / double(uv.size()));
    printRow("surface_d1_32x32_deg3_1e6_2threads", two, peerD1, extra, false);
    std::snprintf(extra, sizeof extra, ", \"tolerance_mm\": %g, \"triangles\": %zu, \"bound_mm\": %g, \"occt_triangles\": %zu, \"threads\": 1", tol,
                  mesh.mesh.triangleCount(), mesh.errorBoundMm, peerTriangles);
    printRow("torus_tessellation_1e-4", tess, peerTess, extra, false);
    std::snprintf(extra, sizeof extra, ", \"threads\": 2");
    printRow("torus_tessellation_1e-4_2threads", tess2, peerTess, extra, true);
    std::printf("  ]\n}\n");
    return 0;
}
