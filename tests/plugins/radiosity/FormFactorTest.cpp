// Form factors (FormFactors.h) against analytic truth: Howell's catalogue (parallel and
// perpendicular unit squares, coaxial discs) for every method; the closed forms of a differential
// area to a disc and to rectangles; reciprocity; closure inside a cube; occlusion by a blocker,
// against the exact visible part of the target; the back-facing and behind cases.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "FormFactors.h"
#include "Visibility.h"

using namespace isolab::radiosity;

namespace {

constexpr double kPi = std::numbers::pi;

/// origin, origin + a, origin + a + b, origin + b: counter-clockwise seen from the side a x b points to.
std::vector<Point3> parallelogram(const Point3& origin, const Vector3& a, const Vector3& b) {
    return {origin, origin + a, origin + a + b, origin + b};
}

/// The fan triangles of a convex polygon.
std::vector<Triangle> fanOf(const std::vector<Point3>& polygon) {
    std::vector<Triangle> triangles;
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
    return triangles;
}

double polygonArea(const std::vector<Point3>& polygon) {
    double area = 0;
    for (const Triangle& t : fanOf(polygon)) area += t.area();
    return area;
}

/// A regular polygon of @p sides standing for the disc of radius @p radius about the z axis at
/// height @p height, facing +z (@p up) or -z. Its circumradius R makes its area equal the disc's:
/// (sides / 2) R^2 sin(2 pi / sides) = pi radius^2.
std::vector<Point3> discPolygon(double radius, double height, int sides, bool up) {
    const double circumradius = radius * std::sqrt(2 * kPi / (sides * std::sin(2 * kPi / sides)));
    std::vector<Point3> corners;
    for (int k = 0; k < sides; ++k) {
        const double angle = (up ? 1 : -1) * 2 * kPi * k / sides;
        corners.push_back({circumradius * std::cos(angle), circumradius * std::sin(angle), height});
    }
    return corners;
}

/// A rigid motion (a rotation about an oblique axis, then a translation), to show that nothing
/// depends on the axes.
struct Motion {
    Vector3 axis = normalized(Vector3{0.3, -0.5, 0.8});
    double angle = 1.1;
    Vector3 shift{2.5, -1.0, 0.75};
    Vector3 rotate(const Vector3& v) const {
        // Rodrigues' formula.
        return v * std::cos(angle) + cross(axis, v) * std::sin(angle) + axis * (dot(axis, v) * (1 - std::cos(angle)));
    }
    Point3 operator()(const Point3& p) const { return Point3::origin() + rotate(p.fromOrigin()) + shift; }
    std::vector<Point3> operator()(std::vector<Point3> polygon) const {
        for (Point3& p : polygon) p = (*this)(p);
        return polygon;
    }
};

/// Differential area at a corner below a parallel a x b rectangle at distance c (Howell B-2).
double cornerUnderRectangle(double a, double b, double c) {
    const double x = a / c, y = b / c;
    return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) + y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
           (2 * kPi);
}

/// Differential area to a perpendicular rectangle of height a (normal to the element's plane) and
/// width b, at distance c, the element facing the rectangle's bottom corner (Howell B-3).
double elementToPerpendicularRectangle(double a, double b, double c) {
    const double x = a / b, y = c / b, r = std::sqrt(x * x + y * y);
    return (std::atan(1 / y) - y / r * std::atan(1 / r)) / (2 * kPi);
}

/// The inside faces of the unit cube, each cut into n x n squares (24 patches for n = 2).
std::vector<std::vector<Point3>> cubeInside(int n) {
    std::vector<std::vector<Point3>> patches;
    const double s = 1.0 / n;
    // (origin, a, b) with a x b pointing into the cube.
    const struct { Point3 origin; Vector3 a, b; } faces[6] = {
        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}},  // floor, ceiling
        {{0, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}},  // x = 0, x = 1
        {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},  // y = 0, y = 1
    };
    for (const auto& f : faces)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) patches.push_back(parallelogram(f.origin + f.a * (i * s) + f.b * (j * s), f.a * s, f.b * s));
    return patches;
}

AreaFormFactorOptions optionsFor(FormFactorMethod method, int receiverSamples) {
    AreaFormFactorOptions options;
    options.method = method;
    options.receiverSamples = receiverSamples;
    options.sourceSamples = 4096;  // Wallace's discs must be small beside the receiver points' distance to a shared edge
    options.hemicubeResolution = 256;
    return options;
}

}  // namespace

// ---- Howell's catalogue, every method -------------------------------------------------------

TEST_CASE("areaToArea: Howell's catalogue within 1 % for every method", "[radiosity][form-factors]") {
    struct Case {
        const char* name;
        std::vector<Point3> from, to;
        double truth;
        int receiverSamples;
    };
    const std::vector<Case> cases = {
        {"parallel unit squares one apart (Howell C-11)", parallelogram({0, 0, 0}, {1, 0, 0}, {0, 1, 0}),
         parallelogram({0, 0, 1}, {0, 1, 0}, {1, 0, 0}), 0.199825, 36},
        {"unit squares sharing an edge at 90 degrees (Howell C-14)", parallelogram({0, 0, 0}, {1, 0, 0}, {0, 1, 0}),
         parallelogram({0, 0, 0}, {0, 1, 0}, {0, 0, 1}), 0.200044, 36},
        // 512-gons of the discs' area: (3 - sqrt 5) / 2 for R = r / h = 1.
        {"coaxial discs of radius r a distance r apart (Howell C-41)", discPolygon(1, 0, 512, true), discPolygon(1, 1, 512, false),
         0.381966, 64},
    };
    const auto method = GENERATE(FormFactorMethod::Analytic, FormFactorMethod::RayCast, FormFactorMethod::Hemicube);
    const auto index = GENERATE(0, 1, 2);
    const Case& c = cases[static_cast<std::size_t>(index)];
    CAPTURE(formFactorMethodName(method), c.name);
    CHECK(polygonArea(c.from) == Approx(polygonArea(c.to)));
    const double f = areaToArea(c.from, c.to, optionsFor(method, c.receiverSamples));
    CHECK(f == Approx(c.truth).epsilon(0.01));
    // The analytic integrand is smooth on the squares: the Gauss points get it much closer.
    if (method == FormFactorMethod::Analytic && index < 2) CHECK(f == Approx(c.truth).epsilon(2e-4));
}

TEST_CASE("areaToArea: the disc polygons keep the discs' area", "[radiosity][form-factors]") {
    CHECK(polygonArea(discPolygon(1, 0, 512, true)) == Approx(kPi).epsilon(1e-12));
}

TEST_CASE("formFactorMethodName: the three methods", "[radiosity][form-factors]") {
    CHECK(std::string(formFactorMethodName(FormFactorMethod::Analytic)) == "analytic");
    CHECK(std::string(formFactorMethodName(FormFactorMethod::RayCast)) == "ray-cast");
    CHECK(std::string(formFactorMethodName(FormFactorMethod::Hemicube)) == "hemicube");
}

// ---- pointToPolygon against closed forms -----------------------------------------------------

TEST_CASE("pointToPolygon: point under a coaxial disc gives r^2 / (h^2 + r^2)", "[radiosity][form-factors]") {
    const auto [radius, height] = GENERATE(std::pair{1.0, 1.0}, std::pair{0.8, 1.1}, std::pair{2.0, 0.5}, std::pair{0.1, 3.0});
    const bool moved = GENERATE(false, true);
    CAPTURE(radius, height, moved);
    const Motion motion;
    // 4096 sides of the disc's area: the polygon's own deviation from the disc is below 1e-9.
    std::vector<Point3> disc = discPolygon(radius, height, 4096, false);
    Point3 p{0, 0, 0};
    Vector3 n{0, 0, 1};
    if (moved) disc = motion(disc), p = motion(p), n = motion.rotate(n);
    CHECK(pointToPolygon(p, n, disc) == Approx(radius * radius / (height * height + radius * radius)).margin(1e-6).epsilon(0));
}

TEST_CASE("pointToPolygon: point at the corner below a parallel rectangle matches Howell B-2", "[radiosity][form-factors]") {
    const auto [a, b, c] = GENERATE(std::tuple{1.0, 1.0, 1.0}, std::tuple{1.3, 0.7, 0.9}, std::tuple{5.0, 0.2, 0.3}, std::tuple{0.1, 0.1, 4.0});
    const bool moved = GENERATE(false, true);
    CAPTURE(a, b, c, moved);
    const Motion motion;
    std::vector<Point3> rectangle = parallelogram({0, 0, c}, {0, b, 0}, {a, 0, 0});  // facing -z
    Point3 p{0, 0, 0};
    Vector3 n{0, 0, 1};
    if (moved) rectangle = motion(rectangle), p = motion(p), n = motion.rotate(n);
    CHECK(pointToPolygon(p, n, rectangle) == Approx(cornerUnderRectangle(a, b, c)).margin(1e-9).epsilon(0));
}

TEST_CASE("pointToPolygon: the part behind the receiver's tangent plane is clipped away", "[radiosity][form-factors]") {
    // A rectangle perpendicular to the receiver's plane reaching below it by 'below': only the
    // part above counts (Howell B-3 for the height above), a wrong clip adds or subtracts the rest.
    const auto [a, b, c] = GENERATE(std::tuple{1.0, 1.0, 1.0}, std::tuple{0.7, 1.3, 0.4});
    const double below = GENERATE(0.0, 0.5, 3.0);
    CAPTURE(a, b, c, below);
    const auto rectangle = parallelogram({c, 0, -below}, {0, 0, a + below}, {0, b, 0});  // in x = c, facing -x
    CHECK(pointToPolygon({0, 0, 0}, {0, 0, 1}, rectangle) == Approx(elementToPerpendicularRectangle(a, b, c)).margin(1e-9).epsilon(0));
}

TEST_CASE("pointToPolygon: a concave polygon equals the sum of its convex parts", "[radiosity][form-factors]") {
    // An L-shaped hexagon facing -z above the point, cut by the tangent plane of a tilted normal.
    const std::vector<Point3> l = {{0, 0, 1}, {0, 2, 1}, {1, 2, 1}, {1, 1, 1}, {2, 1, 1}, {2, 0, 1}};
    const auto partA = parallelogram({0, 0, 1}, {0, 2, 0}, {1, 0, 0}), partB = parallelogram({1, 0, 1}, {0, 1, 0}, {1, 0, 0});
    for (const Vector3& n : {Vector3{0, 0, 1}, normalized(Vector3{0.9, -0.4, 0.3}), normalized(Vector3{-1, -1, 0.2})}) {
        const Point3 p{0.4, 0.6, 0.2};
        CAPTURE(n.x, n.y, n.z);
        CHECK(pointToPolygon(p, n, l) == Approx(pointToPolygon(p, n, partA) + pointToPolygon(p, n, partB)).margin(1e-12));
    }
}

// ---- reciprocity and closure ------------------------------------------------------------------

TEST_CASE("areaToArea: reciprocity A_i F_ij = A_j F_ji for unequal, non-parallel rectangles", "[radiosity][form-factors]") {
    const auto floor = parallelogram({0, 0, 0}, {2, 0, 0}, {0, 1, 0});            // 2 x 1, facing +z
    const auto tilted = parallelogram({0.5, -0.3, 1.0}, {0, 1.5, 0}, {1, 0, 0.4});  // 1.077 x 1.5, facing down and sideways
    const double areaI = polygonArea(floor), areaJ = polygonArea(tilted);
    REQUIRE(std::abs(areaI - areaJ) > 0.3);
    auto options = optionsFor(FormFactorMethod::Analytic, 400);
    const double fij = areaToArea(floor, tilted, options), fji = areaToArea(tilted, floor, options);
    CAPTURE(fij, fji);
    REQUIRE(fij > 0.05);
    CHECK(areaI * fij == Approx(areaJ * fji).epsilon(1e-3));
    // The hemicube, within its own accuracy.
    options.method = FormFactorMethod::Hemicube;
    options.receiverSamples = 36;
    CHECK(areaI * areaToArea(floor, tilted, options) == Approx(areaJ * areaToArea(tilted, floor, options)).epsilon(1e-2));
}

TEST_CASE("areaToArea: rows sum to 1 inside a closed cube", "[radiosity][form-factors]") {
    const auto patches = cubeInside(2);
    REQUIRE(patches.size() == 24);
    const auto rowSum = [&](std::size_t i, const AreaFormFactorOptions& options) {
        double sum = 0;
        for (const auto& to : patches) sum += areaToArea(patches[i], to, options);
        return sum;
    };
    SECTION("analytic, every row") {
        const auto options = optionsFor(FormFactorMethod::Analytic, 16);
        for (std::size_t i = 0; i < patches.size(); ++i) {
            CAPTURE(i);
            CHECK(rowSum(i, options) == Approx(1).margin(1e-3));
        }
    }
    SECTION("hemicube and ray cast, a floor patch and a wall patch") {
        auto hemicube = optionsFor(FormFactorMethod::Hemicube, 16);
        hemicube.hemicubeResolution = 64;  // its delta form factors sum to 1 + 1.3e-4
        auto rayCast = optionsFor(FormFactorMethod::RayCast, 16);
        rayCast.sourceSamples = 1024;
        for (const std::size_t i : {std::size_t{0}, std::size_t{11}}) {
            CAPTURE(i);
            CHECK(rowSum(i, hemicube) == Approx(1).margin(1e-3));
            CHECK(rowSum(i, rayCast) == Approx(1).margin(1e-2));
        }
    }
}

TEST_CASE("pointToPolygon and Hemicube: an interior point sees the whole cube", "[radiosity][form-factors]") {
    const auto patches = cubeInside(2);
    std::vector<Triangle> triangles;
    for (const auto& patch : patches)
        for (const Triangle& t : fanOf(patch)) triangles.push_back(t);
    const Hemicube hemicube(256);
    std::vector<double> out;
    const Point3 points[] = {{0.5, 0.5, 0.5}, {0.1, 0.8, 0.3}, {0.97, 0.02, 0.5}};
    const Vector3 normals[] = {{0, 0, 1}, normalized(Vector3{1, 1, 1}), normalized(Vector3{-0.2, 0.7, -0.6}), {1, 0, 0}};
    for (const Point3& p : points)
        for (const Vector3& n : normals) {
            CAPTURE(p.x, p.y, p.z, n.x, n.y, n.z);
            double analytic = 0;
            for (const auto& patch : patches) analytic += pointToPolygon(p, n, patch);
            CHECK(analytic == Approx(1).margin(1e-9));
            // No gaps or overlaps between the triangles' rasters: only the delta form factors'
            // own sum (1 + 8.3e-6 at 256) differs from 1.
            hemicube.formFactors(p, n, triangles, out, -1, 7);
            double sum = 0;
            for (double f : out) sum += f;
            CHECK(sum == Approx(1).margin(2e-5));
        }
}

// ---- the hemicube and the ray cast at a point ---------------------------------------------------

TEST_CASE("Hemicube: point to polygon matches the analytic value, triangles crossing behind the point included", "[radiosity][form-factors]") {
    struct Case {
        const char* name;
        std::vector<Point3> polygon;
    };
    const std::vector<Case> cases = {
        {"small square overhead", parallelogram({-0.2, -0.1, 1}, {0, 0.3, 0}, {0.4, 0, 0})},
        {"wide ceiling over every face, behind each side's eye", parallelogram({-3, -3, 1}, {0, 6, 0}, {6, 0, 0})},
        {"wall through the tangent plane", parallelogram({0.6, -2, -1}, {0, 0, 3}, {0, 4, 0})},
        {"far oblique parallelogram", parallelogram({2, 0.5, 2}, {-0.5, -1.2, 0.6}, {-1.5, 1.0, 0.5})},
    };
    const auto seed = GENERATE(0u, 1u, 2u);
    for (const Case& c : cases) {
        CAPTURE(c.name, seed);
        const Point3 p{0, 0, 0};
        const Vector3 n{0, 0, 1};
        const double truth = pointToPolygon(p, n, c.polygon);
        REQUIRE(truth > 0.005);
        std::vector<double> out;
        Hemicube(256).formFactors(p, n, fanOf(c.polygon), out, -1, seed);
        double sum = 0;
        for (double f : out) sum += f;
        CHECK(sum == Approx(truth).epsilon(0.01).margin(2e-4));
    }
}

TEST_CASE("pointToTriangleRayCast: converges to the analytic value, and is repeatable per seed", "[radiosity][form-factors]") {
    const Triangle front{{-0.5, -0.2, 1.5}, {0.7, 0.9, 1.2}, {0.6, -0.8, 1.0}};  // oblique, facing the point below
    const Point3 corners[] = {front.a, front.b, front.c};
    const Point3 p{0.1, 0.0, 0.0};
    const Vector3 n = normalized(Vector3{0.2, 0.1, 1});
    const double truth = pointToPolygon(p, n, corners);
    REQUIRE(truth > 0.05);
    const int samples = GENERATE(1, 7, 64, 1000);
    double mean = 0;
    constexpr int kSeeds = 64;
    for (int seed = 0; seed < kSeeds; ++seed) mean += pointToTriangleRayCast(p, n, front, samples, nullptr, static_cast<std::uint64_t>(seed));
    mean /= kSeeds;
    // Wallace's disc term dA / (pi r^2 + dA) makes each sample low by at most dA / (pi d^2)
    // relative, d the distance from p to the triangle's plane; beyond that only noise remains.
    const double d = dot(front.normal(), p - front.a), bias = front.area() / samples / (kPi * d * d);
    CAPTURE(samples, truth, mean, bias);
    CHECK(mean <= truth * 1.005);
    CHECK(mean >= truth * (1 - bias - 0.005));
    if (samples >= 64) CHECK(mean == Approx(truth).epsilon(0.01));
    CHECK(pointToTriangleRayCast(p, n, front, samples, nullptr, 5) == pointToTriangleRayCast(p, n, front, samples, nullptr, 5));
    if (samples > 1) CHECK(pointToTriangleRayCast(p, n, front, samples, nullptr, 5) != pointToTriangleRayCast(p, n, front, samples, nullptr, 6));
}

// ---- occlusion -------------------------------------------------------------------------------

namespace {

/// The floor square [0, 1]^2 at z = 0 facing up, the target square above it at z = 1 facing down,
/// and a blocker square of side 'side' centred at (0.5, 0.5, 0.5).
struct Occlusion {
    std::vector<Point3> floor = parallelogram({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    std::vector<Point3> target = parallelogram({0, 0, 1}, {0, 1, 0}, {1, 0, 0});
    std::vector<Point3> blocker;
    double lo, hi;  // the blocker's extent in x and y
    explicit Occlusion(double side, bool blockerFacesFloor) : lo(0.5 - side / 2), hi(0.5 + side / 2) {
        blocker = blockerFacesFloor ? parallelogram({lo, lo, 0.5}, {0, side, 0}, {side, 0, 0})
                                    : parallelogram({lo, lo, 0.5}, {side, 0, 0}, {0, side, 0});
    }
    /// The exact visible form factor from p on the floor: the target less the blocker's shadow on
    /// the target's plane (the blocker scaled by 2 about p), which subtends the same solid angle.
    double visible(const Point3& p) const {
        const double x0 = std::max(0.0, 2 * lo - p.x), x1 = std::min(1.0, 2 * hi - p.x);
        const double y0 = std::max(0.0, 2 * lo - p.y), y1 = std::min(1.0, 2 * hi - p.y);
        const double all = pointToPolygon(p, {0, 0, 1}, target);
        if (x0 >= x1 || y0 >= y1) return all;
        return all - pointToPolygon(p, {0, 0, 1}, parallelogram({x0, y0, 1}, {0, y1 - y0, 0}, {x1 - x0, 0, 0}));
    }
};

/// The midpoints of an m x m grid on the floor square, each standing for 1 / m^2 of it.
std::vector<Point3> floorPoints(int m) {
    std::vector<Point3> points;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) points.push_back({(i + 0.5) / m, (j + 0.5) / m, 0});
    return points;
}

}  // namespace

TEST_CASE("Occlusion: a blocker halfway cuts the ray cast and the hemicube to the exact visible part", "[radiosity][form-factors]") {
    const bool facesFloor = GENERATE(true, false);  // the hemicube must treat a back face as opaque too
    CAPTURE(facesFloor);
    const Occlusion scene(0.5, facesFloor);
    std::vector<Triangle> all = fanOf(scene.target);
    for (const Triangle& t : fanOf(scene.blocker)) all.push_back(t);
    const Visibility visibility(all);
    const Hemicube hemicube(256);

    double truth = 0, unoccluded = 0, rayCast = 0, hemi = 0;
    const auto points = floorPoints(8);
    std::vector<double> out;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const Point3& p = points[k];
        truth += scene.visible(p);
        unoccluded += pointToPolygon(p, {0, 0, 1}, scene.target);
        for (std::size_t t = 0; t < 2; ++t) rayCast += pointToTriangleRayCast(p, {0, 0, 1}, all[t], 1024, &visibility, k * 2 + t);
        hemicube.formFactors(p, {0, 0, 1}, all, out, -1, k);
        hemi += out[0] + out[1];
        CHECK(out[2] + out[3] == (facesFloor ? Approx(pointToPolygon(p, {0, 0, 1}, scene.blocker)).epsilon(0.02) : Approx(0)));
    }
    CAPTURE(truth, unoccluded, rayCast, hemi);
    REQUIRE(truth < 0.7 * unoccluded);  // the blocker hides a good part of the target
    CHECK(rayCast == Approx(truth).epsilon(0.02));
    CHECK(hemi == Approx(truth).epsilon(0.02));

    // Through areaToArea, the ray cast takes the same visibility.
    auto options = optionsFor(FormFactorMethod::RayCast, 36);
    options.sourceSamples = 1024;
    options.visibility = &visibility;
    const double occluded = areaToArea(scene.floor, scene.target, options);
    options.visibility = nullptr;
    CHECK(occluded < 0.7 * areaToArea(scene.floor, scene.target, options));
    double fine = 0;
    for (const Point3& p : floorPoints(64)) fine += scene.visible(p);
    CHECK(occluded == Approx(fine / (64 * 64)).epsilon(0.02));
}

TEST_CASE("Occlusion: a blocker covering the whole view leaves nothing", "[radiosity][form-factors]") {
    const bool facesFloor = GENERATE(true, false);
    CAPTURE(facesFloor);
    const Occlusion scene(20, facesFloor);
    std::vector<Triangle> all = fanOf(scene.target);
    for (const Triangle& t : fanOf(scene.blocker)) all.push_back(t);
    const Visibility visibility(all);
    std::vector<double> out;
    for (const Point3& p : floorPoints(4)) {
        CHECK(pointToTriangleRayCast(p, {0, 0, 1}, all[0], 256, &visibility, 1) == 0);
        CHECK(pointToTriangleRayCast(p, {0, 0, 1}, all[1], 256, &visibility, 2) == 0);
        Hemicube(128).formFactors(p, {0, 0, 1}, all, out);
        CHECK(out[0] + out[1] == 0);
    }
}

// ---- back-facing and behind ------------------------------------------------------------------

TEST_CASE("Form factors: back-facing and behind cases give 0", "[radiosity][form-factors]") {
    const Point3 p{0, 0, 0};
    const Vector3 up{0, 0, 1};
    const auto facingDown = parallelogram({-1, -1, 1}, {0, 2, 0}, {2, 0, 0});  // above p, facing it
    const auto facingUp = parallelogram({-1, -1, 1}, {2, 0, 0}, {0, 2, 0});    // above p, its back to p
    const auto belowFacingUp = parallelogram({-1, -1, -1}, {2, 0, 0}, {0, 2, 0});  // facing p, behind p's tangent plane
    REQUIRE(pointToPolygon(p, up, facingDown) > 0.1);
    const Hemicube hemicube(64);
    std::vector<double> out;

    SECTION("pointToPolygon") {
        CHECK(pointToPolygon(p, up, facingUp) == 0);
        CHECK(pointToPolygon(p, up, belowFacingUp) == 0);
        CHECK(pointToPolygon(p, -up, facingDown) == 0);        // the receiver turned away
        CHECK(pointToPolygon({0, 0, 1}, up, facingDown) == 0);  // on the polygon's plane
        CHECK(pointToPolygon(p, up, std::vector<Point3>{{0, 0, 1}, {1, 0, 1}}) == 0);
    }
    SECTION("pointToTriangleRayCast") {
        for (const auto* polygon : {&facingUp, &belowFacingUp})
            for (const Triangle& t : fanOf(*polygon)) CHECK(pointToTriangleRayCast(p, up, t, 64, nullptr, 3) == 0);
        for (const Triangle& t : fanOf(facingDown)) CHECK(pointToTriangleRayCast(p, -up, t, 64, nullptr, 3) == 0);
    }
    SECTION("Hemicube") {
        for (const auto* polygon : {&facingUp, &belowFacingUp}) {
            hemicube.formFactors(p, up, fanOf(*polygon), out);
            CHECK(out == std::vector<double>{0, 0});
        }
        hemicube.formFactors(p, -up, fanOf(facingDown), out);
        CHECK(out == std::vector<double>{0, 0});
        // The receiver's own triangle, left out by its index.
        hemicube.formFactors(p, up, fanOf(facingDown), out, 1);
        CHECK(out[0] > 0.05);
        CHECK(out[1] == 0);
        // A front face behind a back face is hidden by it.
        // The far square's visible part is the ring outside the near one's shadow ([-2, 2]^2 at
        // z = 2, the same solid angle as the near square).
        const auto far = parallelogram({-3, -3, 2}, {0, 6, 0}, {6, 0, 0});
        std::vector<Triangle> both = fanOf(far);
        for (const Triangle& t : fanOf(facingUp)) both.push_back(t);
        hemicube.formFactors(p, up, both, out);
        CHECK(out[0] + out[1] == Approx(pointToPolygon(p, up, far) - pointToPolygon(p, up, facingDown)).epsilon(0.01));
        CHECK(out[2] + out[3] == 0);
    }
    SECTION("areaToArea, patches back to back") {
        const auto top = parallelogram({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
        const auto under = parallelogram({0, 0, -1}, {1, 0, 0}, {0, 1, 0});  // below, facing up at top's back
        for (const auto method : {FormFactorMethod::Analytic, FormFactorMethod::RayCast, FormFactorMethod::Hemicube}) {
            CAPTURE(formFactorMethodName(method));
            const auto options = optionsFor(method, 16);
            CHECK(areaToArea(top, under, options) == 0);
            CHECK(areaToArea(under, top, options) == 0);
        }
    }
}
