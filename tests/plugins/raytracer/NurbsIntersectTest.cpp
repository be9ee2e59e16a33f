// NurbsShape (exact ray/NURBS intersection) against analytic truth: libgeom's exact NURBS sphere
// and torus ray-cast by random rays against the ray/sphere quadratic and the ray tracer's torus
// quartic (hits, t, points, normals, misses; disagreements only in a tiny band at the
// silhouette), a bicubic Bezier patch against its tessellation at a tight bound and against
// libgeom's closest point, shadows and the all-crossings list.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "MeshShape.h"
#include "NurbsShape.h"
#include "Primitives.h"
#include "Renderer.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/SplineQuery.h"
#include "isolab/geom/SplineTessellate.h"

using namespace isolab;
using namespace isolab::raytracer;

namespace {

std::shared_ptr<const NurbsShape> makeShape(const geom::NurbsSurface& s) {
    auto shape = NurbsShape::create(s, "test");
    INFO(shape.errorText());
    REQUIRE(shape);
    return *shape;
}

Vector3 randomUnit(std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    for (;;) {
        const Vector3 v{g(rng), g(rng), g(rng)};
        if (length(v) > 1e-3) return normalized(v);
    }
}

/// Agreement figures of a shape against its analytic truth over a set of rays.
struct Tally {
    int rays = 0, hits = 0, bandMismatches = 0, otherMismatches = 0;
    double tError = 0, pointError = 0, normalError = 0;  ///< relative to the scale, largest
    double widestBand = 0;  ///< of the band mismatches, the farthest from tangency (relative)
    void report(const char* what) const {
        WARN(what << ": " << rays << " rays, " << hits << " hits; max rel. t error " << tError << ", point " << pointError << ", normal "
                  << normalError << "; silhouette-band mismatches " << bandMismatches << " (within "
                  << widestBand << " of tangency), others " << otherMismatches);
    }
    /// The analytic agreement: errors at the rounding level (1e-9 of the scale, with room), no
    /// mismatch but at most @p band ones in the silhouette band.
    void check(int band) const {
        CHECK(hits > 8000);
        CHECK(tError < 1e-9);
        CHECK(pointError < 1e-9);
        CHECK(normalError < 1e-9);
        CHECK(otherMismatches == 0);
        CHECK(bandMismatches <= band);
    }
};

}  // namespace

TEST_CASE("nurbs shape: a NURBS sphere hits where the analytic sphere does", "[raytracer][nurbs]") {
    const Point3 c{1.5, -2, 0.7};
    const double r = 3;
    const auto sphere = geom::nurbsSphere(c, r);
    REQUIRE(sphere);
    const auto shape = makeShape(*sphere);
    CHECK(shape->patchCount() == 8);  // 4 quarter turns x 2 half meridians
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> uni(-1, 1);
    Tally tally;
    for (int k = 0; k < 20000; ++k) {
        // Origins outside (10 away) aimed at a box a little larger than the sphere; every 10th
        // ray starts inside the sphere.
        const bool inside = k % 10 == 0;
        const Point3 o = inside ? c + randomUnit(rng) * (r * 0.9 * std::abs(uni(rng))) : c + randomUnit(rng) * 10.0;
        const Point3 aim = c + Vector3{uni(rng), uni(rng), uni(rng)} * (1.2 * r);
        const Vector3 d = (aim - o) * (0.5 + std::abs(uni(rng)));  // not unit: t is in units of |D|
        const Ray ray{o, d};
        // Analytic: |O + tD − c|² = r².
        const Vector3 oc = o - c;
        double t0 = 0, t1 = 0;
        const int n = solveQuadratic(dot(d, d), 2 * dot(oc, d), dot(oc, oc) - r * r, t0, t1);
        std::optional<double> truth;
        if (n == 2) truth = t0 > 0 ? t0 : t1 > 0 ? std::optional<double>(t1) : std::nullopt;
        const auto hit = shape->hit(ray, 0);
        ++tally.rays;
        if (hit.has_value() != truth.has_value()) {
            // The impact parameter against r: a ray that misses or hits by a hair is at the silhouette.
            const double impact = length(cross(oc, d)) / length(d);
            if (std::abs(impact - r) < 1e-6 * r) {
                ++tally.bandMismatches;
                tally.widestBand = std::max(tally.widestBand, std::abs(impact - r) / r);
            } else {
                ++tally.otherMismatches;
            }
            continue;
        }
        if (!hit) continue;
        ++tally.hits;
        tally.tError = std::max(tally.tError, std::abs(hit->t - *truth) * length(d) / r);
        tally.pointError = std::max(tally.pointError, std::abs(length(hit->point - c) - r) / r);
        tally.pointError = std::max(tally.pointError, length(hit->point - ray.at(*truth)) / r);
        const Vector3 analytic = (ray.at(*truth) - c) / r;
        tally.normalError = std::max(tally.normalError, length(hit->normal.toVector() - analytic));
        // The parameters are the surface's: S(u, v) is the hit point.
        const auto at = geom::surfacePoint(*sphere, hit->u, hit->v);
        REQUIRE(at);
        tally.pointError = std::max(tally.pointError, length(*at - hit->point) / r);
    }
    tally.report("NURBS sphere");
    tally.check(2);
}

TEST_CASE("nurbs shape: rays at the poles and along the seam of a sphere", "[raytracer][nurbs]") {
    const double r = 2;
    const auto sphere = geom::nurbsSphere({0, 0, 0}, r);
    REQUIRE(sphere);
    const auto shape = makeShape(*sphere);
    // Straight down onto the north pole (a collapsed row: the normal is the evaluator's limit).
    for (const double sign : {1.0, -1.0}) {
        const auto hit = shape->hit(Ray{{0, 0, 5 * sign}, {0, 0, -sign}}, 0);
        REQUIRE(hit);
        CHECK(hit->t == Approx(5 - r).epsilon(1e-12));
        CHECK(hit->normal.z == Approx(sign).margin(1e-6));
    }
    // The seam (u = 0 = 1) lies in the half-plane y = 0, x > 0: rays across it at many heights.
    for (int k = -9; k <= 9; ++k) {
        const double z = 0.2 * k;
        const auto hit = shape->hit(Ray{{5, 0, z}, {-1, 0, 0}}, 0);
        REQUIRE(hit);
        CHECK(hit->t == Approx(5 - std::sqrt(r * r - z * z)).epsilon(1e-12));
        CHECK(hit->normal.x == Approx(std::sqrt(r * r - z * z) / r).margin(1e-9));
    }
    // Every crossing, entering then leaving (the seam is not counted twice).
    std::vector<Crossing> all;
    shape->intersectAll(Ray{{5, 0, 0.3}, {-1, 0, 0}}, 0, all);
    REQUIRE(all.size() == 2);
    CHECK(all[0].entering);
    CHECK_FALSE(all[1].entering);
    CHECK(all[1].t == Approx(5 + std::sqrt(r * r - 0.09)).epsilon(1e-12));
    // Shadows: a ray through the sphere is blocked, one beside it is not.
    RenderScene scene;
    scene.add(shape, nullptr);
    scene.prepare();
    CHECK(scene.occluded(Ray{{0, 0, -5}, {0, 0.1, 1}, 20}, 1e-9));
    CHECK_FALSE(scene.occluded(Ray{{0, 0, -5}, {0, 1, 1}, 20}, 1e-9));
    CHECK_FALSE(scene.occluded(Ray{{0, 0, -5}, {0, 0, 1}, 2.5}, 1e-9));  // ends before the sphere
    const auto back = scene.intersect(Ray{{0, 0, 0}, {1, 0, 0}}, 1e-9);  // from the centre: the inside
    REQUIRE(back);
    CHECK(back->t == Approx(r).epsilon(1e-12));
    CHECK_FALSE(back->entering);
}

TEST_CASE("nurbs shape: a NURBS torus hits where the torus quartic does, through the hole too", "[raytracer][nurbs]") {
    const double R = 3, rr = 1;
    const auto torus = geom::nurbsTorus({0, 0, 0}, {0, 0, 1}, R, rr);
    REQUIRE(torus);
    const auto shape = makeShape(*torus);
    const Torus analytic(R, rr);
    // The smallest of sqrt((ρ − R)² + z²) − r along the ray: near 0 at the silhouette.
    const auto grazing = [&](const Ray& ray) {
        double best = kInfinity;
        const double len = length(ray.direction);
        for (int k = 0; k <= 40000; ++k) {
            const Point3 p = ray.at(k * 30.0 / 40000 / len);
            best = std::min(best, std::abs(std::hypot(std::hypot(p.x, p.y) - R, p.z) - rr));
        }
        return best;
    };
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> uni(-1, 1);
    Tally tally;
    int throughHole = 0;
    for (int k = 0; k < 20000; ++k) {
        Ray ray;
        if (k % 8 == 0) {
            // Through the hole: near the axis, steep, which must miss unless it clips the tube.
            ray = Ray{{0.8 * uni(rng), 0.8 * uni(rng), 8}, Vector3{0.15 * uni(rng), 0.15 * uni(rng), -1}};
        } else {
            const Point3 o = Point3{0, 0, 0} + randomUnit(rng) * 12.0;
            const Point3 aim{(R + rr) * 1.1 * uni(rng), (R + rr) * 1.1 * uni(rng), 1.3 * rr * uni(rng)};
            ray = Ray{o, aim - o};
        }
        const auto truth = analytic.intersectFirst(ray, 0);
        const auto hit = shape->hit(ray, 0);
        ++tally.rays;
        if (k % 8 == 0 && !truth) ++throughHole;
        // A grazing ray may cross the tube twice within a hair: the exact hits of that pair can be
        // missed (the next crossing is then found), as the quartic misses a double root.
        if (hit.has_value() != truth.has_value() || (hit && std::abs(hit->t - truth->t) * length(ray.direction) > 1e-6 * rr)) {
            const double g = grazing(ray);
            if (g < 1e-4 * rr) {
                ++tally.bandMismatches;
                tally.widestBand = std::max(tally.widestBand, g / rr);
            } else {
                ++tally.otherMismatches;
            }
            continue;
        }
        if (!hit) continue;
        ++tally.hits;
        const Point3 p = ray.at(truth->t);
        tally.tError = std::max(tally.tError, std::abs(hit->t - truth->t) * length(ray.direction) / (R + rr));
        tally.pointError = std::max(tally.pointError, std::abs(std::hypot(std::hypot(hit->point.x, hit->point.y) - R, hit->point.z) - rr) / (R + rr));
        tally.pointError = std::max(tally.pointError, length(hit->point - p) / (R + rr));
        tally.normalError = std::max(tally.normalError, length(hit->normal.toVector() - truth->normal.toVector()));
    }
    tally.report("NURBS torus");
    WARN(throughHole << " rays through the hole missed both");
    CHECK(throughHole > 1000);
    tally.check(4);
}

TEST_CASE("nurbs shape: a bicubic Bezier patch hits within its tessellation's bound, on the surface", "[raytracer][nurbs]") {
    // A wavy 4 x 4 net over [0, 30]², one bicubic Bezier patch (clamped knots), weights 1.
    geom::NurbsSurface s;
    s.degreeU = s.degreeV = 3;
    s.countU = s.countV = 4;
    s.knotsU = s.knotsV = {0, 0, 0, 0, 1, 1, 1, 1};
    const double height[4][4] = {{0, 3, -2, 1}, {4, -6, 8, 0}, {-3, 9, -5, 2}, {1, -2, 3, 6}};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) s.points.push_back({10.0 * i, 10.0 * j, height[i][j]});
    s.weights.assign(16, 1.0);
    const auto shape = makeShape(s);
    geom::SurfaceTessellationOptions options;
    options.chordalToleranceMm = 1e-4;
    const auto tess = geom::tessellateSurface(s, options);
    REQUIRE(tess);
    const double bound = tess->errorBoundMm;
    const MeshShape mesh(tess->mesh);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> at(1.5, 28.5), tilt(-0.3, 0.3);
    int hits = 0;
    double worstSeparation = 0, worstOnSurface = 0;
    for (int k = 0; k < 3000; ++k) {
        const Vector3 d{tilt(rng), tilt(rng), -1};
        const Point3 target{at(rng), at(rng), 0};
        const Ray ray{target - d * 20.0, d};
        const auto exact = shape->hit(ray, 0);
        const auto approx = mesh.intersectFirst(ray, 0);
        REQUIRE(exact.has_value() == approx.has_value());
        if (!exact) continue;
        ++hits;
        // Along the ray the mesh lies within bound / |cos| of the surface.
        const double cosine = std::abs(dot(exact->normal.toVector(), normalized(d)));
        worstSeparation = std::max(worstSeparation, std::abs(exact->t - approx->t) * length(d) * cosine / bound);
        const auto closest = geom::closestPointOnSurface(s, exact->point);
        REQUIRE(closest);
        worstOnSurface = std::max(worstOnSurface, closest->distanceMm);
    }
    WARN("bicubic patch: " << hits << " hits; tessellation bound " << bound << " mm; largest |t - t_mesh| cos / bound "
                           << worstSeparation << "; largest distance of an exact hit from the surface " << worstOnSurface << " mm");
    CHECK(hits == 3000);
    CHECK(worstSeparation <= 1.05);
    CHECK(worstSeparation > 0.01);  // the mesh is not the surface: the comparison can fail
    CHECK(worstOnSurface < 1e-9);
}

TEST_CASE("nurbs shape: bad surfaces are refused naming the field", "[raytracer][nurbs]") {
    const auto sphere = geom::nurbsSphere({0, 0, 0}, 1);
    REQUIRE(sphere);
    geom::NurbsSurface bad = *sphere;
    bad.knotsU[4] = bad.knotsU[3] - 0.5;
    const auto r = NurbsShape::create(bad, "surface 'S' (node 9)");
    REQUIRE_FALSE(r);
    CHECK_THAT(r.errorText(), Catch::Contains("knots_u") && Catch::Contains("node 9"));
}
