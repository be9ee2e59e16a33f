#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "ConvergenceChecks.h"
#include "isolab/geom/Curve.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/Sweep.h"

using namespace isolab::geom;

namespace {

double ngonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2 * kPi / n); }

void checkWatertight(const TriangleMesh& m) {
    const MeshTopology topo = analyseTopology(m);
    CHECK(topo.watertight());
    CHECK(topo.manifold());
    CHECK(topo.isolatedVertices == 0);
    CHECK(enclosedVolumeMm3(m) > 0);
}

CrossSection square(double half) {
    return {{{-half, -half}, {half, -half}, {half, half}, {-half, half}}, true};
}

std::vector<Point2> circleProfile(double centreR, double radius, int n) {
    std::vector<Point2> p;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * kPi * i / n;
        p.push_back({centreR + radius * std::cos(a), radius * std::sin(a)});
    }
    return p;
}

}  // namespace

TEST_CASE("sweep: a circle along a straight path has volume pi r^2 L", "[libgeom][sweep]") {
    const double r = 1.5, L = 10;
    const PolylineCurve path({{1, 2, 3}, Point3{1, 2, 3} + normalized(Vector3{1, 1, 1}) * L});
    double previousError = 1e9;
    for (const int n : {16, 32, 64, 128}) {
        const auto tube = sweep(circleSection(r, n), path, {.pathSamples = 5});
        REQUIRE(tube);
        checkWatertight(*tube);
        const double v = enclosedVolumeMm3(*tube);
        CHECK(v == Approx(ngonArea(r, n) * L).epsilon(1e-5));  // the n-gon prism, exactly
        const double error = std::abs(v - kPi * r * r * L);
        CHECK(error < previousError / 3.5);
        previousError = error;
    }
    CHECK(previousError / (kPi * r * r * L) < 5e-4);
}

TEST_CASE("sweep: mitred polyline corners keep the volume area x centreline length", "[libgeom][sweep]") {
    // A bent prism cut by the bisector plane at each corner: each piece is an obliquely cut prism
    // of volume area × axis length, so the total is exact for any turn.
    const PolylineCurve path({{0, 0, 0}, {10, 0, 0}, {10, 8, 0}, {10, 8, 12}, {3, 1, 14}});
    const double length = 10 + 8 + 12 + std::sqrt(49 + 49 + 4.0);
    const auto tube = sweep(square(1), path);
    REQUIRE(tube);
    checkWatertight(*tube);
    CHECK(enclosedVolumeMm3(*tube) == Approx(4 * length).epsilon(1e-5));
    SweepOptions noMitre;
    noMitre.mitreCorners = false;
    const auto pinched = sweep(square(1), path, noMitre);
    REQUIRE(pinched);
    CHECK(enclosedVolumeMm3(*pinched) < 4 * length * 0.99);
}

TEST_CASE("rotationMinimisingFrames: no spin on a planar curve, no flip on a helix", "[libgeom][sweep]") {
    std::vector<Point3> points;
    std::vector<Vector3> tangents;
    for (int i = 0; i <= 200; ++i) {
        const double a = 3 * kPi * i / 200;  // one and a half turns of a planar spiral
        const double rr = 5 + a;
        points.push_back({rr * std::cos(a), rr * std::sin(a), 0});
        tangents.push_back(normalized(Vector3{std::cos(a) - rr * std::sin(a), std::sin(a) + rr * std::cos(a), 0}));
    }
    // In a plane the RMF is the constant binormal: u starting on +z must stay there.
    const auto planar = rotationMinimisingFrames(points, tangents, {0, 0, 1}, false);
    for (const auto& f : planar) {
        CHECK(f.u.z == Approx(1).epsilon(1e-9));
        CHECK(length(cross(f.u, f.v) - f.tangent) < 1e-9);
    }
    points.clear();
    tangents.clear();
    const double radius = 4, pitch = 3;
    for (int i = 0; i <= 400; ++i) {
        const double a = 6 * kPi * i / 400;
        points.push_back({radius * std::cos(a), radius * std::sin(a), pitch * a});
        tangents.push_back(normalized(Vector3{-radius * std::sin(a), radius * std::cos(a), pitch}));
    }
    const auto helix = rotationMinimisingFrames(points, tangents, {}, false);
    for (std::size_t i = 1; i < helix.size(); ++i) {
        CHECK(dot(helix[i].u, helix[i - 1].u) > 0.99);
        CHECK(std::abs(dot(helix[i].u, helix[i].tangent)) < 1e-9);
    }
    // Against the analytic RMF of the helix: relative to the Frenet frame (N, B) it turns by
    // θ(s) = θ₀ − τ s, torsion τ = c / (r² + c²), arc length s = a √(r² + c²).
    const double tau = pitch / (radius * radius + pitch * pitch), speed = std::sqrt(radius * radius + pitch * pitch);
    double theta0 = 0, unwrapped = 0, previous = 0;
    for (std::size_t i = 0; i < helix.size(); ++i) {
        const double a = 6 * kPi * static_cast<double>(i) / 400;
        const Vector3 normal{-std::cos(a), -std::sin(a), 0};
        const Vector3 binormal = cross(helix[i].tangent, normal);
        const double theta = std::atan2(dot(helix[i].u, binormal), dot(helix[i].u, normal));
        if (i == 0) {
            theta0 = previous = unwrapped = theta;
            continue;
        }
        double d = theta - previous;
        while (d > kPi) d -= 2 * kPi;
        while (d < -kPi) d += 2 * kPi;
        unwrapped += d;
        previous = theta;
        CHECK(std::abs(unwrapped - (theta0 - tau * speed * a)) < 1e-3);
    }
}

TEST_CASE("sweep: a circle along a closed circular path is the torus", "[libgeom][sweep]") {
    const double R = 6, r = 1;
    std::vector<Point3> ring;
    const int m = 128;
    for (int i = 0; i < m; ++i) ring.push_back({R * std::cos(2 * kPi * i / m), R * std::sin(2 * kPi * i / m), 0});
    const auto t = sweep(circleSection(r, 48), PolylineCurve(ring, true));
    REQUIRE(t);
    checkWatertight(*t);
    CHECK(analyseTopology(*t).eulerCharacteristic == 0);
    CHECK(enclosedVolumeMm3(*t) == Approx(2 * kPi * kPi * R * r * r).epsilon(3e-3));
}

TEST_CASE("extrude: twist and scale as in Figures 25 and 26", "[libgeom][sweep]") {
    const auto twisted = extrude(square(1), {.height = 5, .segments = 20, .twistRadians = kPi / 2});
    REQUIRE(twisted);
    checkWatertight(*twisted);
    // The top square is turned by 90°: its corners map onto each other, positions (±1, ±1, 5).
    for (const auto& p : twisted->positions)
        if (p[2] > 4.999) CHECK(std::abs(p[0]) == Approx(1).epsilon(1e-5));
    // The first vertex (−1, −1) turns to (1, −1) at the top.
    const auto& top0 = twisted->positions[20 * 4];
    CHECK(top0[0] == Approx(1).epsilon(1e-5));
    CHECK(top0[1] == Approx(-1).epsilon(1e-5));
    const auto frustum = extrude(square(1), {.height = 3, .segments = 1, .endScale = 0.5});
    REQUIRE(frustum);
    checkWatertight(*frustum);
    CHECK(enclosedVolumeMm3(*frustum) == Approx(3.0 / 3 * (4 + 2 + 1)).epsilon(1e-5));
    // A non-convex section (a star) is capped by ear clipping.
    CrossSection star;
    for (int i = 0; i < 10; ++i) {
        const double a = 2 * kPi * i / 10, rr = i % 2 ? 0.4 : 1.0;
        star.points.push_back({rr * std::cos(a), rr * std::sin(a)});
    }
    const auto prism = extrude(star, {.height = 2});
    REQUIRE(prism);
    checkWatertight(*prism);
    CHECK(enclosedVolumeMm3(*prism) == Approx(2 * 10 * 0.5 * 0.4 * std::sin(2 * kPi / 10)).epsilon(1e-5));
}

TEST_CASE("revolve: the torus by revolution converges quadratically to 2 pi^2 R r^2 and 4 pi^2 R r", "[libgeom][sweep]") {
    const double R = 4, r = 1.5;
    const double volume = 2 * kPi * kPi * R * r * r, area = 4 * kPi * kPi * R * r;
    std::vector<double> ev, ea;
    for (const int n : {16, 32, 64, 128}) {
        const auto t = revolve({.profile = circleProfile(R, r, n), .closedProfile = true, .segments = 2 * n});
        REQUIRE(t);
        checkWatertight(*t);
        ev.push_back(std::abs(enclosedVolumeMm3(*t) - volume) / volume);
        ea.push_back(std::abs(surfaceAreaMm2(*t) - area) / area);
    }
    test::checkQuadraticConvergence(ev, ea, 0.12);
}

TEST_CASE("revolve: poles on the axis and capped ends give watertight solids", "[libgeom][sweep]") {
    // A semicircle from the south to the north pole: the sphere.
    std::vector<Point2> half;
    for (int i = 0; i <= 32; ++i) {
        const double a = -kPi / 2 + kPi * i / 32;
        half.push_back({i == 0 || i == 32 ? 0.0 : 2 * std::cos(a), 2 * std::sin(a)});
    }
    const auto sphere = revolve({.profile = half, .segments = 64});
    REQUIRE(sphere);
    checkWatertight(*sphere);
    CHECK(enclosedVolumeMm3(*sphere) == Approx(4.0 / 3 * kPi * 8).epsilon(5e-3));
    // Profile given top-down: reversed (with a warning) and still outward.
    std::vector<Point2> reversed(half.rbegin(), half.rend());
    const auto again = revolve({.profile = reversed, .segments = 64});
    REQUIRE(again);
    CHECK(!again.diagnostics().empty());
    CHECK(enclosedVolumeMm3(*again) == Approx(enclosedVolumeMm3(*sphere)));
    // A vertical segment off the axis with caps: the cylinder (a vase profile in general).
    const auto cyl = revolve({.profile = {{1, 0}, {1.5, 1}, {1, 2}}, .segments = 40});
    REQUIRE(cyl);
    checkWatertight(*cyl);
    const auto open = revolve({.profile = {{1, 0}, {1, 2}}, .segments = 40, .capped = false});
    REQUIRE(open);
    CHECK(analyseTopology(*open).boundaryEdges == 80);
    const auto part = revolve({.profile = half, .angleRadians = kPi, .segments = 16});
    REQUIRE(part);
    CHECK(analyseTopology(*part).boundaryEdges > 0);
    CHECK(analyseTopology(*part).misorientedEdges == 0);
}

TEST_CASE("sweep: degenerate paths and sections are rejected with the index", "[libgeom][sweep]") {
    const CrossSection circle = circleSection(0.5, 16);
    SECTION("zero-length segment") {
        const auto r = sweep(circle, PolylineCurve({{0, 0, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 2}}));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("path vertex 2") && Catch::Contains("zero-length"));
    }
    SECTION("zero-length path") {
        const auto r = sweep(circle, PolylineCurve({{1, 1, 1}, {1, 1, 1}}));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("zero-length"));
    }
    SECTION("cusp: a 180 degree turn") {
        const auto r = sweep(circle, PolylineCurve({{0, 0, 0}, {0, 0, 5}, {0, 0, 2}}));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("path vertex 1") && Catch::Contains("cusp"));
    }
    SECTION("a bend too tight for the section") {
        const auto r = sweep(circleSection(2, 16), PolylineCurve({{0, 0, 0}, {0, 0, 5}, {1, 0, 5}, {1, 0, 9}}));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("bends too tightly"));
    }
    SECTION("self-intersecting section (a bow tie)") {
        const CrossSection bowTie{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}, true};
        const auto r = sweep(bowTie, PolylineCurve({{0, 0, 0}, {0, 0, 1}}));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("section edge 2") && Catch::Contains("intersect"));
    }
    SECTION("repeated section point") {
        const CrossSection dup{{{0, 0}, {1, 0}, {1, 0}, {0, 1}}, true};
        const auto r = sweep(dup, PolylineCurve({{0, 0, 0}, {0, 0, 1}}));
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("section edge 1"));
    }
    SECTION("profile crossing the axis") {
        const auto r = revolve({.profile = {{0, 0}, {1, 1}, {-0.5, 2}}});
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("profile point 2"));
    }
    SECTION("closed profile touching the axis") {
        const auto r = revolve({.profile = {{0, 0}, {1, 0}, {1, 1}}, .closedProfile = true});
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("profile point 0"));
    }
    SECTION("non-positive extrusion height") {
        CHECK_FALSE(extrude(circle, {.height = 0}));
    }
}

namespace {

/// A smooth curve through the Curve interface (as the spline plugin's NURBS will be): a helix of
/// radius a and pitch c per radian, t in [0, turns·2π]; arc length t·√(a² + c²).
class Helix final : public Curve {
public:
    Helix(double a, double c, double turns) : m_a(a), m_c(c), m_end(turns * 2 * kPi) {}
    double tMin() const override { return 0; }
    double tMax() const override { return m_end; }
    Point3 evaluate(double t) const override { return {m_a * std::cos(t), m_a * std::sin(t), m_c * t}; }
    Vector3 tangent(double t) const override { return {-m_a * std::sin(t), m_a * std::cos(t), m_c}; }
    double length() const { return m_end * std::sqrt(m_a * m_a + m_c * m_c); }

private:
    double m_a, m_c, m_end;
};

}  // namespace

TEST_CASE("sweep: a smooth Curve path (a helix) gives area x arc length, without flips", "[libgeom][sweep]") {
    const Helix helix(5, 1.5, 2);
    const double r = 1;
    const int n = 32;
    const auto tube = sweep(circleSection(r, n), helix, {.pathSamples = 800});
    REQUIRE(tube);
    checkWatertight(*tube);
    // Pappus for tubes: volume = section area × centreline length when the section stays normal to
    // the path (and the tube does not overlap itself); the chords shorten the path slightly.
    CHECK(enclosedVolumeMm3(*tube) == Approx(ngonArea(r, n) * helix.length()).epsilon(2e-3));
    // No flips: the section's first vertex moves smoothly from ring to ring.
    for (std::size_t i = 1; i < 800; ++i) {
        const auto& p = tube->positions[i * n];
        const auto& q = tube->positions[(i - 1) * n];
        CHECK(std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) < 0.2);
    }
    // A bend tighter than the section: a helix of radius 0.5 cannot carry a tube of radius 1.
    const auto tight = sweep(circleSection(r, n), Helix(0.5, 0.1, 1), {.pathSamples = 400});
    REQUIRE_FALSE(tight);
    CHECK_THAT(tight.errorText(), Catch::Contains("bends too tightly") && Catch::Contains("path sample"));
}
