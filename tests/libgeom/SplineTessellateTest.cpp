// SplineTessellate.h: measured chordal error below the bound, watertight sphere and torus,
// adaptivity (a flat patch is 2 triangles), curve polylines within the bound both ways.
#include <catch2/catch.hpp>

#include <cmath>

#include "SplineTestSupport.h"
#include "isolab/geom/ManifoldValidator.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/SplineQuery.h"
#include "isolab/geom/SplineTessellate.h"

using namespace isolab;
using namespace isolab::geom;

namespace {

Point3 vertex(const TriangleMesh& m, uint32_t v) { return {m.positions[v][0], m.positions[v][1], m.positions[v][2]}; }

double triangleDistance(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
    const Vector3 ab = b - a, ac = c - a, n = cross(ab, ac);
    const double n2 = dot(n, n);
    if (n2 > 0) {
        const Point3 q = p - n * (dot(p - a, n) / n2);
        const double u = dot(cross(b - q, c - q), n) / n2, v = dot(cross(c - q, a - q), n) / n2;
        if (u >= 0 && v >= 0 && u + v <= 1) return distance(p, q);
    }
    const auto seg = [&](const Point3& x, const Point3& y) {
        const Vector3 d = y - x;
        const double t = std::clamp(dot(p - x, d) / std::max(dot(d, d), 1e-300), 0.0, 1.0);
        return distance(p, x + d * t);
    };
    return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

double distanceToMesh(const Point3& p, const TriangleMesh& m) {
    double best = 1e300;
    for (const auto& t : m.triangles) best = std::min(best, triangleDistance(p, vertex(m, t[0]), vertex(m, t[1]), vertex(m, t[2])));
    return best;
}

/// Surface -> mesh over a 25 x 25 sample grid, and mesh -> surface at centroids and edge midpoints.
std::pair<double, double> chordalError(const NurbsSurface& s, const TriangleMesh& m) {
    const auto e = SurfaceEvaluator::create(s);
    double toMesh = 0, toSurface = 0;
    for (int i = 0; i <= 24; ++i)
        for (int j = 0; j <= 24; ++j)
            toMesh = std::max(toMesh, distanceToMesh(e->point(e->uMin() + (e->uMax() - e->uMin()) * (i + 0.37) / 25.4,
                                                              e->vMin() + (e->vMax() - e->vMin()) * (j + 0.61) / 25.6),
                                                     m));
    for (std::size_t t = 0; t < m.triangles.size(); t += 5) {
        const Point3 a = vertex(m, m.triangles[t][0]), b = vertex(m, m.triangles[t][1]), c = vertex(m, m.triangles[t][2]);
        for (const Point3& q : {Point3((a.vec() + b.vec() + c.vec()) / 3.0), lerp(a, b, 0.5), lerp(b, c, 0.5)})
            toSurface = std::max(toSurface, closestPointOnSurface(s, q)->distanceMm);
    }
    return {toMesh, toSurface};
}

}  // namespace

TEST_CASE("tessellate curve: the polyline is within the bound of the curve both ways", "[nurbs]") {
    for (const NurbsCurve& c : {*nurbsCircle({0, 0, 0}, 2), isolab::geom::test::wavyRationalCubic()}) {
        for (double tol : {1e-2, 1e-4}) {
            const auto poly = tessellateCurve(c, tol);
            REQUIRE(poly);
            const auto e = CurveEvaluator::create(c);
            double worst = 0, back = 0;
            for (std::size_t k = 0; k + 1 < poly->points.size(); ++k) {
                const Point3 a = poly->points[k], b = poly->points[k + 1];
                CHECK(distance(a, e->point(poly->parameters[k])) < 1e-12);
                for (int s = 1; s < 16; ++s) {
                    const double u = poly->parameters[k] + (poly->parameters[k + 1] - poly->parameters[k]) * s / 16;
                    const Point3 p = e->point(u);
                    const Vector3 d = b - a;
                    const double t = std::clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0);
                    worst = std::max(worst, distance(p, a + d * t));
                    back = std::max(back, closestPointOnCurve(c, lerp(a, b, s / 16.0))->distanceMm);
                }
            }
            CAPTURE(tol, worst, back, poly->points.size());
            CHECK(worst <= tol);
            CHECK(back <= tol);
        }
    }
    CHECK_FALSE(tessellateCurve(*nurbsCircle({0, 0, 0}, 1), 0));
}

TEST_CASE("tessellate surface: sphere and torus are closed manifolds within the bound", "[nurbs]") {
    const auto sphere = *nurbsSphere({0, 0, 0}, 1);
    const auto torus = *nurbsTorus({0, 0, 0}, {0, 0, 1}, 3, 1);
    for (const auto& [s, volume] : {std::pair{sphere, 4.0 / 3 * kPi}, std::pair{torus, 2 * kPi * kPi * 3}}) {
        for (double tol : {2e-2, 5e-3}) {
            const auto t = tessellateSurface(s, {.chordalToleranceMm = tol, .maxTriangles = 20'000'000, .threads = 2});
            REQUIRE(t);
            CAPTURE(tol, t->mesh.triangleCount(), t->errorBoundMm);
            CHECK(t->errorBoundMm <= tol);
            const ManifoldReport report = validateManifold(t->mesh);
            CHECK(report.closed());
            const MeshTopology topo = analyseTopology(t->mesh);
            CHECK(topo.watertight());
            CHECK(topo.eulerCharacteristic == (volume < 10 ? 2 : 0));
            CHECK(enclosedVolumeMm3(t->mesh) == Approx(volume).epsilon(2 * tol));
            CHECK(enclosedVolumeMm3(t->mesh) < volume);  // inscribed-ish: outward orientation, positive volume
            const auto [toMesh, toSurface] = chordalError(s, t->mesh);
            CAPTURE(toMesh, toSurface);
            CHECK(toMesh <= tol);
            CHECK(toSurface <= tol);
            for (std::size_t v = 0; v < t->mesh.vertexCount(); v += 7) {
                const Point3 p = vertex(t->mesh, static_cast<uint32_t>(v));
                const Vector3 radial = volume < 10 ? p - Point3{0, 0, 0} : p - Point3(3 * p.x / std::hypot(p.x, p.y), 3 * p.y / std::hypot(p.x, p.y), 0);
                const Vector3 n{t->mesh.normals[v][0], t->mesh.normals[v][1], t->mesh.normals[v][2]};
                CHECK(dot(n, normalized(radial)) > 0.9999);
            }
        }
    }
}

TEST_CASE("tessellate surface: adaptive, 2 triangles for a flat patch, counts grow as 1/tolerance", "[nurbs]") {
    NurbsSurface flat;
    flat.degreeU = flat.degreeV = 1;
    flat.countU = flat.countV = 2;
    flat.knotsU = flat.knotsV = {0, 0, 1, 1};
    flat.points = {{0, 0, 0}, {0, 5, 0}, {5, 0, 0}, {5, 5, 0}};
    flat.weights = {1, 1, 1, 1};
    CHECK(tessellateSurface(flat, {.chordalToleranceMm = 1e-6, .maxTriangles = 100, .threads = 1})->mesh.triangleCount() == 2);
    // A plane as a bicubic with 4 x 4 spans is still 2 triangles per span cell: 1 step per span.
    const auto torus = *nurbsTorus({0, 0, 0}, {0, 0, 1}, 3, 1);
    const auto a = tessellateSurface(torus, {.chordalToleranceMm = 1e-3, .maxTriangles = 20'000'000, .threads = 1});
    const auto b = tessellateSurface(torus, {.chordalToleranceMm = 2.5e-4, .maxTriangles = 20'000'000, .threads = 1});
    const double ratio = double(b->mesh.triangleCount()) / double(a->mesh.triangleCount());
    CAPTURE(a->mesh.triangleCount(), b->mesh.triangleCount());
    CHECK(ratio > 3);
    CHECK(ratio < 5);
    // Adaptive across spans: a surface flat in one half has fewer steps there.
    const auto cyl = *nurbsCylinder({0, 0, 0}, {0, 0, 1}, 1, 10);
    const auto c = tessellateSurface(cyl, {.chordalToleranceMm = 1e-3, .maxTriangles = 20'000'000, .threads = 1});
    CHECK(c->gridV < c->gridU);  // straight along the axis (the rational bound is not tight there: not 1)
    CHECK(c->gridU > 20);
    CHECK_FALSE(tessellateSurface(torus, {.chordalToleranceMm = -1, .maxTriangles = 1, .threads = 1}));
    CHECK_FALSE(tessellateSurface(torus, {.chordalToleranceMm = 1e-9, .maxTriangles = 1000, .threads = 1}));
}
