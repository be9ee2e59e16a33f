// Hierarchical radiosity (Hanrahan, Salzman and Aupperle 1991): the furnace's analytic radiosity,
// the closed Cornell box's energy balance, colour bleeding and shadows, links growing well below
// quadratically with the leaves, agreement with a brute-force element-level solve, cancellation
// and the memory budget.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "CornellBox.h"
#include "FormFactors.h"
#include "Hierarchical.h"
#include "RadiosityModel.h"
#include "Solver.h"
#include "RadiosityTestSupport.h"
#include "Visibility.h"
#include "isolab/geom/Parallel.h"
#include "isolab/geom/Primitives.h"

using namespace isolab;
using namespace isolab::radiosity;

namespace {


/// A square of side @p size about @p centre in the plane z = centre.z, facing +z (@p up) or -z.
Surface square(const char* name, const Point3& centre, double size, bool up, Rgb rho, Rgb emission = {}) {
    Surface s;
    s.name = name;
    s.reflectance = rho;
    s.emission = emission;
    const auto h = static_cast<float>(size / 2);
    const auto x = static_cast<float>(centre.x), y = static_cast<float>(centre.y), z = static_cast<float>(centre.z);
    s.mesh.positions = {{x - h, y - h, z}, {x + h, y - h, z}, {x + h, y + h, z}, {x - h, y + h, z}};
    s.mesh.triangles = up ? std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}}
                          : std::vector<std::array<std::uint32_t, 3>>{{0, 2, 1}, {0, 3, 2}};
    return s;
}

Model modelOf(std::vector<Surface> surfaces, double maxElementSize, std::vector<PointSource> sources = {}) {
    auto model = buildModel(std::move(surfaces), std::move(sources), {.maxElementSize = maxElementSize});
    REQUIRE(model);
    return std::move(*model);
}

SolveOptions hierarchical(double bfEpsilon, double tolerance, double minArea = 0) {
    SolveOptions o;
    o.tolerance = tolerance;
    o.bfEpsilon = bfEpsilon;
    o.minArea = minArea;
    o.threads = 2;
    return o;
}

std::uint32_t surfaceIndex(const Model& model, const std::string& name) {
    for (std::size_t s = 0; s < model.surfaces.size(); ++s)
        if (model.surfaces[s].name == name) return static_cast<std::uint32_t>(s);
    FAIL("no surface " << name);
    return 0;
}

/// A direction about @p n, cosine-distributed, from two uniform numbers.
Vector3 cosineDirection(const Vector3& n, double u1, double u2) {
    const Vector3 t = anyPerpendicular(n), b = cross(n, t);
    const double phi = 2 * std::numbers::pi * u1, s = std::sqrt(u2);
    return t * (std::cos(phi) * s) + b * (std::sin(phi) * s) + n * std::sqrt(1 - u2);
}

Point3 uniformPoint(const Triangle& t, double u, double v) {
    if (u + v > 1) u = 1 - u, v = 1 - v;
    return t.at(u, v);
}

/// Inside the convex polygon @p corners (x, z on the floor, either winding) by at least @p margin.
bool insideBy(double x, double z, const std::vector<std::array<double, 2>>& corners, double margin) {
    int sign = 0;
    for (std::size_t k = 0; k < corners.size(); ++k) {
        const auto& a = corners[k];
        const auto& b = corners[(k + 1) % corners.size()];
        const double ex = b[0] - a[0], ez = b[1] - a[1];
        const double side = (ex * (z - a[1]) - ez * (x - a[0])) / std::hypot(ex, ez);
        const int s = side > 0 ? 1 : -1;
        if (sign == 0) sign = s;
        if (s != sign || std::abs(side) < margin) return false;
    }
    return true;
}

/// The brute-force reference: the dense element-to-element form factors F_ij (receiver i, source
/// j) by the links' estimate, made independently here: apart, Wallace's point-to-disc estimate
/// A_j cos_i cos_j / (pi r^2 + A_j) between the centres; near (within three element sizes), the
/// analytic point-to-triangle value averaged over four points of i; times the visible fraction of
/// @p rays random point pairs.
std::vector<double> denseFormFactors(const Model& model, const Visibility& visibility, int rays) {
    const std::size_t n = model.size();
    std::vector<double> f(n * n, 0.0);
    geom::parallelFor(static_cast<std::int64_t>(n), [&](std::int64_t begin, std::int64_t end) {
        for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
            std::mt19937_64 random(1000 + i);
            std::uniform_real_distribution<double> uniform(0, 1);
            const Element& ei = model.elements[i];
            const Triangle ti = model.triangle(i);
            for (std::size_t j = 0; j < n; ++j) {
                const Element& ej = model.elements[j];
                const Triangle tj = model.triangle(j);
                const Vector3 d = ej.centre - ei.centre;
                const double r2 = dot(d, d);
                if (i == j || !(r2 > 0)) continue;
                double unoccluded = 0;
                if (r2 > 9 * (ei.area + ej.area)) {
                    const double ci = dot(ei.normal, d) / std::sqrt(r2), cj = -dot(ej.normal, d) / std::sqrt(r2);
                    if (ci > 0 && cj > 0) unoccluded = ej.area * ci * cj / (std::numbers::pi * r2 + ej.area);
                } else {
                    const Point3 corners[3] = {tj.a, tj.b, tj.c};
                    const Point3 points[4] = {ti.at(1.0 / 6, 1.0 / 6), ti.at(2.0 / 3, 1.0 / 6), ti.at(1.0 / 6, 2.0 / 3), ei.centre};
                    for (const Point3& x : points) unoccluded += pointToPolygon(x, ei.normal, corners) / 4;
                }
                if (!(unoccluded > 0)) continue;
                int seen = 0;
                for (int s = 0; s < rays; ++s)
                    if (visibility.visible(uniformPoint(ti, uniform(random), uniform(random)), uniformPoint(tj, uniform(random), uniform(random))))
                        ++seen;
                f[i * n + j] = unoccluded * seen / rays;
            }
        }
        return true;
    }, {.threads = 2, .grain = 8, .progress = {}});
    return f;
}

/// Gauss-Seidel on B_i = E'_i + rho_i sum_j F_ij B_j until no B changes by 1e-9 of the largest.
std::vector<Rgb> gaussSeidel(const Model& model, const std::vector<double>& f, const std::vector<Rgb>& source) {
    const std::size_t n = model.size();
    std::vector<Rgb> b = source;
    for (int sweep = 0; sweep < 10000; ++sweep) {
        double change = 0, largest = 0;
        for (std::size_t i = 0; i < n; ++i) {
            Rgb h;
            for (std::size_t j = 0; j < n; ++j) h += b[j] * f[i * n + j];
            const Rgb next = source[i] + model.reflectance(i) * h;
            change = std::max(change, absolute(next - b[i]).maxComponent());
            largest = std::max(largest, next.maxComponent());
            b[i] = next;
        }
        if (change <= 1e-9 * largest) break;
    }
    return b;
}

}  // namespace

TEST_CASE("solveHierarchical: the furnace converges to B = E / (1 - rho) everywhere", "[radiosity][hierarchical]") {
    // A closed box of one material: the true form factors of every point sum to 1, so
    // B = E + rho B. A leaf gathers the irradiance of the nodes its links hang on, averaged over
    // each of them, so its own form factors sum to 1 only up to their variation across those
    // nodes, which the BF threshold bounds: at bfEpsilon 0.003 (no link brings more than 0.3 % of
    // the mean radiosity, down to 8000 mm^2) by about 3 % (2.6 % measured). B moves by
    // rho / (1 - rho) times that: 5 % rho / (1 - rho) per element (2.1 % at rho 0.3).
    // The area mean is the energy balance: the estimates' bias alone, within 1 %.
    const double rho = GENERATE(0.3, 0.5);
    CAPTURE(rho);
    const Model model = modelOf({test::insideBox(1000, {rho, rho, rho}, {1, 1, 1})}, 250);
    const Visibility visibility(model);
    auto solution = solveHierarchical(model, visibility, hierarchical(0.003, 1e-4, 8000));
    REQUIRE(solution);
    CHECK(solution->converged);
    CHECK(solution->method == "hierarchical");
    const double truth = 1 / (1 - rho);
    double worst = 0, weighted = 0, area = 0;
    for (std::size_t e = 0; e < model.size(); ++e) {
        const double error = solution->radiosity[e].g / truth - 1;
        worst = std::max(worst, std::abs(error));
        weighted += model.elements[e].area * error;
        area += model.elements[e].area;
    }
    CAPTURE(solution->leaves, solution->links, solution->iterations, worst, weighted / area);
    CHECK(worst < 0.05 * rho / (1 - rho));
    CHECK(std::abs(weighted / area) < 0.01);
    CHECK(solution->residual <= 1e-4);
    CHECK(solution->residuals.size() == static_cast<std::size_t>(solution->iterations));
    CHECK(solution->leaves > model.size());
    CHECK(solution->leafTriangles.size() == solution->leaves);
    CHECK(solution->leafSurfaces.size() == solution->leaves);
    CHECK(solution->leafRadiosity.size() == solution->leaves);
    CHECK(solution->formFactors >= solution->links);
    double leafArea = 0;
    for (const Triangle& t : solution->leafTriangles) leafArea += t.area();
    CHECK(leafArea == Approx(area).epsilon(1e-9));
}

TEST_CASE("solveHierarchical: the closed Cornell box balances its energy, bleeds its colours and keeps its shadows", "[radiosity][hierarchical]") {
    const Model model = modelOf(cornellBox({.closedFront = true}), 60);
    const Visibility visibility(model);
    auto solution = solveHierarchical(model, visibility, hierarchical(0.05, 1e-3));
    REQUIRE(solution);
    CHECK(solution->converged);
    const Solution& s = *solution;
    CAPTURE(model.size(), s.leaves, s.links, s.iterations, s.residual, s.seconds);

    // Absorbed on the leaves, A (1 - rho) H with rho H = B - E. The black front absorbs its whole
    // irradiance, estimated by cosine-distributed rays from its elements against the leaves (Monte
    // Carlo, independent of the links; a leaf hit from behind is black).
    Rgb absorbed;
    for (std::size_t l = 0; l < s.leaves; ++l) {
        const Surface& surface = model.surfaces[s.leafSurfaces[l]];
        for (int c = 0; c < 3; ++c)
            if (surface.reflectance[c] > 0)
                absorbed[c] += s.leafTriangles[l].area() * (1 - surface.reflectance[c]) / surface.reflectance[c] *
                               (s.leafRadiosity[l][c] - surface.emission[c]);
    }
    const Visibility leaves(s.leafTriangles);
    const std::uint32_t front = surfaceIndex(model, "front (black)");
    std::mt19937_64 random(3);
    std::uniform_real_distribution<double> uniform(0, 1);
    Rgb frontAbsorbed;
    for (std::size_t e = 0; e < model.size(); ++e) {
        const Element& el = model.elements[e];
        if (el.surface != front) continue;
        constexpr int kRays = 1024;
        Rgb h;
        for (int r = 0; r < kRays; ++r) {
            const Point3 from = uniformPoint(model.triangle(e), uniform(random), uniform(random));
            const Vector3 dir = cosineDirection(el.normal, uniform(random), uniform(random));
            const auto hit = leaves.intersect({from, dir}, 1e-6);
            if (hit && dot(s.leafTriangles[hit->element].normal(), dir) < 0) h += s.leafRadiosity[hit->element];
        }
        frontAbsorbed += h * (el.area / kRays);
    }
    absorbed += frontAbsorbed;
    const Rgb emitted = model.emittedPower();
    CAPTURE(emitted.r, emitted.g, emitted.b, absorbed.r, absorbed.g, absorbed.b, frontAbsorbed.g);
    for (int c = 0; c < 3; ++c) CHECK(absorbed[c] == Approx(emitted[c]).epsilon(0.01));

    // Colour bleeding: the red wall over the green one, channel by channel, as their reflectances.
    const auto meanOf = [&](const std::string& name) {
        const std::uint32_t index = surfaceIndex(model, name);
        Rgb sum;
        double area = 0;
        for (std::size_t e = 0; e < model.size(); ++e)
            if (model.elements[e].surface == index) sum += s.radiosity[e] * model.elements[e].area, area += model.elements[e].area;
        return sum / area;
    };
    const Rgb red = meanOf("left wall (red)"), green = meanOf("right wall (green)");
    CAPTURE(red.r, red.g, red.b, green.r, green.g, green.b);
    CHECK(red.r / green.r > 1);
    CHECK(red.g / green.g < 1);

    // No light leaks under the blocks: floor elements 20 mm inside their footprints stay dark.
    const std::vector<std::array<double, 2>> shortBlock{{130, 65}, {82, 225}, {240, 272}, {290, 114}};
    const std::vector<std::array<double, 2>> tallBlock{{423, 247}, {265, 296}, {314, 456}, {472, 406}};
    const std::uint32_t floor = surfaceIndex(model, "floor");
    double floorMean = 0, floorArea = 0, brightestUnder = 0;
    std::size_t under = 0;
    for (std::size_t e = 0; e < model.size(); ++e) {
        const Element& el = model.elements[e];
        if (el.surface != floor) continue;
        floorMean += luminance(s.radiosity[e]) * el.area;
        floorArea += el.area;
        if (insideBy(el.centre.x, el.centre.z, shortBlock, 20) || insideBy(el.centre.x, el.centre.z, tallBlock, 20)) {
            ++under;
            brightestUnder = std::max(brightestUnder, luminance(s.radiosity[e]));
        }
    }
    floorMean /= floorArea;
    CAPTURE(under, brightestUnder, floorMean);
    CHECK(under > 20);
    CHECK(brightestUnder < 0.01 * floorMean);
}

TEST_CASE("solveHierarchical: links grow well below quadratically with the leaves", "[radiosity][hierarchical]") {
    // HSA's point: with BF refinement at a fixed threshold, the leaves follow minArea where light
    // arrives strongly and the links follow the leaves about linearly, where an element-level
    // solve needs n^2 form factors.
    const Model model = modelOf(cornellBox(), 100);
    const Visibility visibility(model);
    std::vector<double> leaves, links;
    for (const double minArea : {2000.0, 500.0, 125.0}) {
        auto solution = solveHierarchical(model, visibility, hierarchical(0.1, 1e-2, minArea));
        REQUIRE(solution);
        leaves.push_back(static_cast<double>(solution->leaves));
        links.push_back(static_cast<double>(solution->links));
    }
    // The growth exponent from the coarsest to the finest setting (measured 0.87: 2846, 11006 and
    // 43121 leaves with 13, 12 and 9 links each).
    const double exponent = std::log(links.back() / links.front()) / std::log(leaves.back() / leaves.front());
    CAPTURE(leaves, links, exponent);
    CHECK(leaves.back() > 4 * leaves.front());
    CHECK(exponent < 1.5);
    CHECK(links.back() < 0.05 * leaves.back() * leaves.back());
}

TEST_CASE("solveHierarchical: agrees with a brute-force element-level solve", "[radiosity][hierarchical]") {
    // A closed room lit by an emitting square under its ceiling and a point source, a floating
    // plate casting shadows; the reference solves the dense element system (same form factor
    // estimate, 32 rays per pair) by Gauss-Seidel. The hierarchy at the default threshold; each
    // element gathers through the links of the nodes that hold its centre.
    PointSource lamp;
    lamp.position = {-200, 150, 250};
    lamp.irradiance = {0.3, 0.3, 0.3};
    const Model model = modelOf({test::insideBox(800, {0.6, 0.55, 0.5}, {0, 0, 0}), square("lamp", {100, 0, 399}, 200, false, {0.5, 0.5, 0.5}, {1, 1, 1}),
                                 square("plate top", {0, 0, 0}, 300, true, {0.7, 0.7, 0.7}), square("plate bottom", {0, 0, -0.5}, 300, false, {0.7, 0.7, 0.7})},
                                150, {lamp});
    const Visibility visibility(model);
    CAPTURE(model.size());
    const std::vector<Rgb> reference = gaussSeidel(model, denseFormFactors(model, visibility, 32), sourceTerm(model, visibility, 2));
    auto solution = solveHierarchical(model, visibility, hierarchical(0.1, 1e-4));
    REQUIRE(solution);
    double difference = 0, total = 0;
    for (std::size_t e = 0; e < model.size(); ++e) {
        difference += model.elements[e].area * std::abs(luminance(solution->radiosity[e]) - luminance(reference[e]));
        total += model.elements[e].area * luminance(reference[e]);
    }
    CAPTURE(solution->leaves, solution->links, difference / total);
    // The mean relative difference, weighted by power (so that shadowed elements near 0 count as
    // much as they matter).
    CHECK(difference / total < 0.03);  // 1.5 % measured
}

TEST_CASE("solveHierarchical: a cancelled solve and a hierarchy beyond the budget fail clearly", "[radiosity][hierarchical][bad-input]") {
    const Model model = modelOf(cornellBox(), 100);
    const Visibility visibility(model);
    SolveOptions options = hierarchical(1e-4, 1e-3);
    int calls = 0;
    options.progress = [&](double, double) { return ++calls < 3; };
    auto cancelled = solveHierarchical(model, visibility, options);
    REQUIRE_FALSE(cancelled);
    CHECK_THAT(cancelled.errorText(), Catch::Contains("cancelled"));
    CHECK(calls == 3);

    options.progress = {};
    options.memoryBudgetBytes = 200 << 10;
    auto big = solveHierarchical(model, visibility, options);
    REQUIRE_FALSE(big);
    CHECK_THAT(big.errorText(), Catch::Contains("estimated") && Catch::Contains("KiB") && Catch::Contains("links") &&
                                    Catch::Contains("beyond the memory budget"));

    auto dark = modelOf({test::insideBox(100, {0.5, 0.5, 0.5}, {0, 0, 0})}, 0);
    const Visibility darkVisibility(dark);
    auto nothing = solveHierarchical(dark, darkVisibility, hierarchical(1e-4, 1e-3));
    REQUIRE_FALSE(nothing);
    CHECK_THAT(nothing.errorText(), Catch::Contains("emits"));
}
