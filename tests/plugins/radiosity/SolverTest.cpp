// The radiosity solvers against analytic truth and each other: the furnace (a closed box of
// uniform reflectance and emission converges to B = E / (1 - rho)), every iterative solver to the
// direct (LU) solution of the same small system, point sources by the inverse square law, and
// clear failures (no emitter, cancel, memory budget).
#include <catch2/catch.hpp>

#include <cmath>

#include "CornellBox.h"
#include "RadiosityModel.h"
#include "Solver.h"
#include "RadiosityTestSupport.h"
#include "Visibility.h"
#include "isolab/geom/Primitives.h"

using namespace isolab;
using namespace isolab::radiosity;

namespace {


double maxRelativeError(const std::vector<Rgb>& b, const Rgb& truth) {
    double worst = 0;
    for (const Rgb& v : b)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(v[c] - truth[c]) / truth[c]);
    return worst;
}

/// sum_i A_i |a_i - b_i| / sum_i A_i |b_i| (luminance): the power-weighted relative difference.
double relativeDifference(const Model& model, const std::vector<Rgb>& a, const std::vector<Rgb>& b) {
    double diff = 0, norm = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        diff += std::abs(luminance(a[i]) - luminance(b[i])) * model.elements[i].area;
        norm += std::abs(luminance(b[i])) * model.elements[i].area;
    }
    return diff / norm;
}

}  // namespace

TEST_CASE("The furnace: a closed box of uniform reflectance and emission converges to E over 1 - rho", "[radiosity][solver]") {
    const Rgb rho{0.5, 0.3, 0.7}, e{1, 2, 0.5};
    const Rgb truth{e.r / (1 - rho.r), e.g / (1 - rho.g), e.b / (1 - rho.b)};
    auto model = buildModel({test::insideBox(1, rho, e)}, {}, {.maxElementSize = 0.26});
    REQUIRE(model);
    Visibility visibility(*model);
    const auto method = GENERATE(SolverMethod::Jacobi, SolverMethod::GaussSeidel, SolverMethod::Southwell, SolverMethod::Progressive,
                                 SolverMethod::Direct);
    const auto ff = GENERATE(FormFactorMethod::RayCast, FormFactorMethod::Hemicube, FormFactorMethod::Analytic);
    SolveOptions options;
    options.method = method;
    options.formFactors = ff;
    options.tolerance = 1e-4;
    options.raySamples = 16;
    options.hemicubeResolution = 256;
    options.ambient = false;
    auto solution = solve(*model, visibility, options);
    INFO(solverMethodName(method) << " with " << formFactorMethodName(ff) << " form factors, " << model->size() << " elements");
    REQUIRE(solution);
    CHECK(solution->converged);
    // The point-to-area form factors of adjacent elements are the approximation: their rows sum
    // to 1 within about 1 % (FormFactorTest's closure), which bounds the error at rho/(1 - rho) of it.
    CHECK(maxRelativeError(solution->radiosity, truth) < 0.03);
}

TEST_CASE("Every iterative solver converges to the direct solution of the same system", "[radiosity][solver]") {
    auto model = buildModel(cornellBox({.closedFront = true}), {}, {.maxElementSize = 140});
    REQUIRE(model);
    Visibility visibility(*model);
    SolveOptions options;
    options.formFactors = FormFactorMethod::RayCast;
    options.tolerance = 1e-6;
    options.ambient = false;
    options.method = SolverMethod::Direct;
    auto direct = solve(*model, visibility, options);
    REQUIRE(direct);
    CHECK(direct->residual < 1e-9);
    const auto method = GENERATE(SolverMethod::Jacobi, SolverMethod::GaussSeidel, SolverMethod::Southwell, SolverMethod::Progressive);
    options.method = method;
    options.maxIterations = 1000000;
    auto iterative = solve(*model, visibility, options);
    INFO(solverMethodName(method) << ", " << model->size() << " elements");
    REQUIRE(iterative);
    CHECK(iterative->converged);
    CHECK(relativeDifference(*model, iterative->radiosity, direct->radiosity) < 1e-4);
    // Residuals fall (Gauss-Seidel and Jacobi: every sweep).
    if (method == SolverMethod::Jacobi || method == SolverMethod::GaussSeidel)
        for (std::size_t k = 1; k < iterative->residuals.size(); ++k) CHECK(iterative->residuals[k] <= iterative->residuals[k - 1] * (1 + 1e-9));
}

TEST_CASE("Substructured progressive refinement: patches shoot, elements receive, close to the element solution in a few shots per patch", "[radiosity][solver]") {
    // The closed Cornell box in 3672 elements of 34 patches; the reference is the element system's
    // Gauss-Seidel solution. A patch shoots its elements' average (Cohen et al. 1986), so the
    // detail of its radiosity (the floor bright under the light, dark in the corners) is lost
    // from the second bounce on, while the light's own shot is exact: 5.7 % measured.
    auto model = buildModel(cornellBox({.closedFront = true}), {}, {.maxElementSize = 60});
    REQUIRE(model);
    Visibility visibility(*model);
    SolveOptions options;
    options.method = SolverMethod::GaussSeidel;
    options.tolerance = 1e-4;
    options.ambient = false;
    auto reference = solve(*model, visibility, options);
    REQUIRE(reference);
    options.method = SolverMethod::Progressive;
    options.substructure = true;
    options.tolerance = 1e-3;
    auto patches = solve(*model, visibility, options);
    REQUIRE(patches);
    std::size_t patchCount = 0;
    for (const Surface& s : model->surfaces) patchCount += s.mesh.triangles.size();
    const double difference = relativeDifference(*model, patches->radiosity, reference->radiosity);
    CAPTURE(model->size(), patchCount, patches->iterations, patches->residual, difference);
    CHECK(patches->converged);
    CHECK(patches->iterations < 20 * static_cast<int>(patchCount));
    CHECK(difference < 0.08);
    // The furnace: uniform patches shoot exactly what their elements hold.
    const Rgb rho{0.5, 0.3, 0.7}, e{1, 2, 0.5};
    auto box = buildModel({test::insideBox(1, rho, e)}, {}, {.maxElementSize = 0.13});
    REQUIRE(box);
    Visibility boxVisibility(*box);
    options.tolerance = 1e-4;
    options.raySamples = 16;
    auto furnace = solve(*box, boxVisibility, options);
    REQUIRE(furnace);
    CHECK(furnace->converged);
    CHECK(maxRelativeError(furnace->radiosity, {e.r / (1 - rho.r), e.g / (1 - rho.g), e.b / (1 - rho.b)}) < 0.03);
}

TEST_CASE("Gauss-Seidel needs fewer sweeps than Jacobi", "[radiosity][solver]") {
    auto model = buildModel(cornellBox({.closedFront = true}), {}, {.maxElementSize = 200});
    REQUIRE(model);
    Visibility visibility(*model);
    SolveOptions options;
    options.tolerance = 1e-5;
    options.method = SolverMethod::Jacobi;
    auto jacobi = solve(*model, visibility, options);
    options.method = SolverMethod::GaussSeidel;
    auto seidel = solve(*model, visibility, options);
    REQUIRE(jacobi);
    REQUIRE(seidel);
    CHECK(seidel->iterations < jacobi->iterations);
}

TEST_CASE("Progressive refinement's ambient term brings the early display close to the converged one", "[radiosity][solver]") {
    auto model = buildModel(cornellBox({.closedFront = true}), {}, {.maxElementSize = 120});
    REQUIRE(model);
    Visibility visibility(*model);
    SolveOptions options;
    options.method = SolverMethod::Progressive;
    options.tolerance = 1e-5;
    auto converged = solve(*model, visibility, options);
    REQUIRE(converged);
    options.tolerance = 0.3;
    auto early = solve(*model, visibility, options);
    REQUIRE(early);
    std::vector<Rgb> withAmbient, without, final;
    for (std::size_t e = 0; e < model->size(); ++e) {
        withAmbient.push_back(early->displayed(e, *model));
        without.push_back(early->radiosity[e]);
        final.push_back(converged->displayed(e, *model));
    }
    CHECK(luminance(early->ambient) > 0);
    CHECK(relativeDifference(*model, withAmbient, final) < relativeDifference(*model, without, final));
}

TEST_CASE("A point source lights a floor by the inverse square law and casts shadows", "[radiosity][solver]") {
    Surface floor;
    floor.name = "floor";
    floor.reflectance = {0.5, 0.5, 0.5};
    floor.mesh.positions = {{-1000, -1000, 0}, {1000, -1000, 0}, {1000, 1000, 0}, {-1000, 1000, 0}};
    floor.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    PointSource light;
    light.position = {0, 0, 1000};
    light.irradiance = {1, 1, 1};
    auto model = buildModel({floor}, {light}, {.maxElementSize = 100});
    REQUIRE(model);
    Visibility visibility(*model);
    // At the foot: the irradiance at 1000 mm; at (1000, 0): cos 45 / 2.
    CHECK(directIrradiance(*model, visibility, {0, 0, 0}, {0, 0, 1}).r == Approx(1.0));
    CHECK(directIrradiance(*model, visibility, {1000, 0, 0}, {0, 0, 1}).r == Approx(std::sqrt(0.5) / 2));
    CHECK(directIrradiance(*model, visibility, {0, 0, 0}, {0, 0, -1}).r == 0);  // facing away
    SolveOptions options;
    options.method = SolverMethod::GaussSeidel;
    auto solution = solve(*model, visibility, options);
    REQUIRE(solution);
    // A flat floor sees nothing of itself: B = rho H exactly.
    for (std::size_t e = 0; e < model->size(); ++e) {
        const Point3& c = model->elements[e].centre;
        const double r2 = c.x * c.x + c.y * c.y + 1e6;
        CHECK(solution->radiosity[e].r == Approx(0.5 * 1e6 / r2 * (1000 / std::sqrt(r2))).epsilon(1e-9));
    }
    // A blocker between the light and the floor's centre casts a shadow there.
    Surface blocker;
    blocker.name = "blocker";
    blocker.mesh.positions = {{-100, -100, 500}, {100, -100, 500}, {100, 100, 500}, {-100, 100, 500}};
    blocker.mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
    auto shadowed = buildModel({floor, blocker}, {light}, {.maxElementSize = 100});
    REQUIRE(shadowed);
    Visibility v2(*shadowed);
    CHECK(directIrradiance(*shadowed, v2, {0, 0, 0}, {0, 0, 1}).r == 0);
    CHECK(directIrradiance(*shadowed, v2, {800, 0, 0}, {0, 0, 1}).r > 0);
}

TEST_CASE("A scene without light, a cancelled solve and a matrix beyond the budget fail clearly", "[radiosity][solver][bad-input]") {
    auto dark = buildModel({test::insideBox(1, {0.5, 0.5, 0.5}, {0, 0, 0})}, {}, {.maxElementSize = 0.5});
    REQUIRE(dark);
    Visibility visibility(*dark);
    for (auto method : {SolverMethod::Progressive, SolverMethod::GaussSeidel, SolverMethod::Hierarchical}) {
        SolveOptions options;
        options.method = method;
        auto r = solve(*dark, visibility, options);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains("emits"));
    }
    auto lit = buildModel({test::insideBox(1, {0.5, 0.5, 0.5}, {1, 1, 1})}, {}, {.maxElementSize = 0.2});
    REQUIRE(lit);
    Visibility v2(*lit);
    SolveOptions options;
    options.method = SolverMethod::Progressive;
    options.tolerance = 1e-6;
    options.progress = [](double, double) { return false; };
    auto cancelled = solve(*lit, v2, options);
    REQUIRE_FALSE(cancelled);
    CHECK_THAT(cancelled.errorText(), Catch::Contains("cancelled"));
    options.progress = {};
    options.method = SolverMethod::Jacobi;
    options.memoryBudgetBytes = 1000;
    auto big = solve(*lit, v2, options);
    REQUIRE_FALSE(big);
    CHECK_THAT(big.errorText(), Catch::Contains("matrix") && Catch::Contains("budget"));
}

TEST_CASE("Adaptive subdivision refines where the radiosity changes fast: at the shadow's edge", "[radiosity][solver][adaptive]") {
    Surface floor;
    floor.name = "floor";
    floor.reflectance = {0.5, 0.5, 0.5};
    floor.mesh.positions = {{-1000, -1000, 0}, {1000, -1000, 0}, {1000, 1000, 0}, {-1000, 1000, 0}};
    floor.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    Surface blocker;
    blocker.name = "blocker";
    blocker.mesh.positions = {{-300, -300, 500}, {300, -300, 500}, {300, 300, 500}, {-300, 300, 500}};
    blocker.mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
    PointSource light;
    light.position = {0, 0, 1000};
    auto model = buildModel({floor, blocker}, {light}, {.maxElementSize = 250});
    REQUIRE(model);
    const std::size_t before = model->size();
    SolveOptions options;
    options.method = SolverMethod::GaussSeidel;
    auto solution = solveAdaptive(*model, options, 3, 0.25);
    REQUIRE(solution);
    CHECK(model->size() > before);
    // The shadow of the blocker's edge x = 300 at height 500 from a light at 1000 falls at x = 600:
    // the floor's smallest elements lie along it, the largest far from it.
    double nearEdge = 1e300, far = 0;
    for (const Element& e : model->elements) {
        if (model->surfaces[e.surface].name != "floor") continue;
        const double d = std::min(std::abs(std::max(std::abs(e.centre.x), std::abs(e.centre.y)) - 600), 1e9);
        if (d < 80) nearEdge = std::min(nearEdge, e.area);
        if (d > 300 && std::max(std::abs(e.centre.x), std::abs(e.centre.y)) < 250) far = std::max(far, e.area);
    }
    CHECK(nearEdge * 4 <= far);
}
