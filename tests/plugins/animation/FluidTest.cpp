// Fluid (plugins/animation/src/Fluid.h) against analytic and published truth: the projection makes
// any field divergence-free and leaves a divergence-free one alone; the lid-driven cavity at Re = 100
// against Ghia, Ghia & Shin (1982); the dam break against Martin & Moyce (1952); a tank at rest
// stays at rest; obstacles stay dry; bad input and divergence are reported and lose nothing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "Fluid.h"

using namespace isolab;
using namespace isolab::animation;
using geom::Point3;
using geom::Vector3;

namespace {

MacGrid makeGrid(std::array<int, 3> cells, double h, WallType walls = WallType::FreeSlip) {
    FluidGridSpec spec;
    spec.cells = cells;
    spec.cellSize = h;
    for (auto& w : spec.walls) w.type = walls;
    auto grid = MacGrid::create(spec);
    REQUIRE(grid);
    return std::move(*grid);
}

void randomise(MacGrid& grid, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int a = 0; a < grid.dimension(); ++a)
        for (auto& v : grid.faces(a)) v = u(rng);
    grid.enforceSolidFaces();
}

double maxSolidFaceSpeed(const MacGrid& grid) {
    double m = 0;
    for (int a = 0; a < grid.dimension(); ++a) {
        const auto d = grid.faceDims(a);
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i)
                    if (grid.isSolidFace(a, i, j, k)) m = std::max(m, std::abs(grid.face(a, i, j, k)));
    }
    return m;
}

/// Linear interpolation in a monotone table.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
    for (std::size_t i = 1; i < xs.size(); ++i)
        if (xs[i] >= x) return ys[i - 1] + (ys[i] - ys[i - 1]) * (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    return ys.back();
}

}  // namespace

TEST_CASE("fluid projection: a random field becomes divergence-free, obstacles included", "[fluid]") {
    const auto solver = GENERATE(PressureSolver::Direct, PressureSolver::ConjugateGradient);
    const bool threeD = GENERATE(false, true);
    CAPTURE(int(solver), threeD);
    MacGrid grid = threeD ? makeGrid({16, 12, 10}, 0.05) : makeGrid({48, 40, 1}, 0.02);
    // A box obstacle inside the domain.
    grid.addSolid([&](const Point3& p) {
        const double c = threeD ? 0.3 : 0.4;
        return std::max({std::abs(p.x - c) - 0.1, std::abs(p.y - c) - 0.1, threeD ? std::abs(p.z - 0.25) - 0.1 : -1.0});
    });
    randomise(grid, 7);
    PressureProjector projector;
    ProjectionOptions options;
    options.solver = solver;
    auto report = projector.project(grid, 0.01, options);
    REQUIRE(report);
    CAPTURE(report->maxDivergenceBefore, report->maxDivergenceAfter, report->iterations);
    CHECK(report->maxDivergenceBefore > 10);  // 1/s: the random field is far from divergence-free
    CHECK(report->maxDivergenceAfter < 1e-6 * report->maxDivergenceBefore);
    CHECK(grid.maxAbsDivergence() == report->maxDivergenceAfter);
    CHECK(maxSolidFaceSpeed(grid) == 0);
    // A second projection reuses the factorisation and changes nothing more.
    const auto before = grid.faces(0);
    auto again = projector.project(grid, 0.01, options);
    REQUIRE(again);
    CHECK(again->reusedFactorisation);
    double change = 0;
    for (std::size_t f = 0; f < before.size(); ++f) change = std::max(change, std::abs(before[f] - grid.faces(0)[f]));
    CHECK(change < 1e-6);
}

TEST_CASE("fluid projection: a divergence-free field is left unchanged", "[fluid]") {
    // u = ∂ψ/∂y, v = −∂ψ/∂x by differences of a stream function on the cell corners: the discrete
    // divergence is zero to rounding, and ψ = 0 on the walls makes the wall fluxes zero.
    const bool threeD = GENERATE(false, true);
    CAPTURE(threeD);
    const int n = 32;
    const double h = 1.0 / n;
    MacGrid grid = makeGrid({n, n, threeD ? 6 : 1}, h);
    auto psi = [&](int i, int j) {
        const double x = i * h, y = j * h;
        return std::pow(std::sin(std::numbers::pi * x) * std::sin(std::numbers::pi * y), 2) * (1 + x * y);
    };
    for (int k = 0; k < grid.nz(); ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i <= n; ++i) grid.face(0, i, j, k) = (psi(i, j + 1) - psi(i, j)) / h;
    for (int k = 0; k < grid.nz(); ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i < n; ++i) grid.face(1, i, j, k) = -(psi(i + 1, j) - psi(i, j)) / h;
    const MacGrid before = grid;
    REQUIRE(grid.maxAbsDivergence() < 1e-10);
    PressureProjector projector;
    auto report = projector.project(grid, 0.01, {});
    REQUIRE(report);
    double change = 0, largest = 0;
    for (int a = 0; a < 2; ++a)
        for (std::size_t f = 0; f < grid.faces(a).size(); ++f) {
            change = std::max(change, std::abs(grid.faces(a)[f] - before.faces(a)[f]));
            largest = std::max(largest, std::abs(before.faces(a)[f]));
        }
    CAPTURE(change, largest);
    CHECK(largest > 1);
    CHECK(change < 1e-8);
}

TEST_CASE("stable fluids: lid-driven cavity at Re = 100 matches Ghia, Ghia & Shin (1982)", "[fluid]") {
    // Ghia, U., Ghia, K. N. & Shin, C. T. (1982), "High-Re solutions for incompressible flow using
    // the Navier-Stokes equations and a multigrid method", J. Comput. Phys. 48, 387-411.
    // Table I: u along the vertical line through the geometric centre, Re = 100.
    const std::vector<double> ghiaY{1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
                                    0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547, 0.0000};
    const std::vector<double> ghiaU{1.00000,  0.84123,  0.78871,  0.73722,  0.68717,  0.23151,  0.00332,  -0.13641, -0.20581,
                                    -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717, 0.00000};
    // Table II: v along the horizontal line through the geometric centre, Re = 100.
    const std::vector<double> ghiaX{1.0000, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000,
                                    0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625, 0.0000};
    const std::vector<double> ghiaV{0.00000,  -0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533, 0.05454,
                                    0.17527,  0.17507,  0.16077,  0.12317,  0.10890,  0.10091,  0.09233,  0.00000};

    // A unit square, lid speed 1 m/s, ν = 0.01 m²/s: Re = U L / ν = 100; viscosity explicit
    // (two sub-cycles a step here) or implicit (one CG solve per component).
    const auto viscosity = GENERATE(ViscosityScheme::Explicit, ViscosityScheme::Implicit);
    CAPTURE(int(viscosity));
    const int n = 64;
    FluidGridSpec spec;
    spec.cells = {n, n, 1};
    spec.cellSize = 1.0 / n;
    for (auto& w : spec.walls) w.type = WallType::NoSlip;
    spec.walls[std::size_t(Wall::YMax)].velocity = {1, 0, 0};
    auto grid = MacGrid::create(spec);
    REQUIRE(grid);
    StableFluidOptions options;
    options.viscosity = 0.01;
    options.gravity = {0, 0, 0};
    options.advection = AdvectionScheme::MacCormack;
    options.viscosityScheme = viscosity;
    auto solver = StableFluidSolver::create(std::move(*grid), options);
    REQUIRE(solver);
    const double dt = 0.01;
    // March to steady state: stop when the velocity changes by less than 1e-5 m/s per second.
    std::vector<double> previous = solver->grid().faces(0);
    double rate = 1;
    while (solver->time() < 40 && rate > 1e-4) {
        for (int s = 0; s < 200; ++s) REQUIRE(solver->step(dt));
        double change = 0;
        for (std::size_t f = 0; f < previous.size(); ++f) change = std::max(change, std::abs(previous[f] - solver->grid().faces(0)[f]));
        rate = change / (200 * dt);
        previous = solver->grid().faces(0);
    }
    CAPTURE(solver->time(), rate);
    CHECK(rate < 1e-3);
    CHECK(solver->grid().maxAbsDivergence() < 1e-8);

    double maxErrorU = 0, maxErrorV = 0;
    for (std::size_t i = 0; i < ghiaY.size(); ++i) {
        const double u = solver->grid().velocityAt({0.5, ghiaY[i], 0.5 / n}).x;
        maxErrorU = std::max(maxErrorU, std::abs(u - ghiaU[i]));
    }
    for (std::size_t i = 0; i < ghiaX.size(); ++i) {
        const double v = solver->grid().velocityAt({ghiaX[i], 0.5, 0.5 / n}).y;
        maxErrorV = std::max(maxErrorV, std::abs(v - ghiaV[i]));
    }
    CAPTURE(maxErrorU, maxErrorV);
    WARN("cavity Re=100, " << (viscosity == ViscosityScheme::Implicit ? "implicit" : "explicit") << " viscosity, " << n << "^2, t = " << solver->time() << " s: max |u - Ghia| = " << maxErrorU << ", max |v - Ghia| = " << maxErrorV);
    CHECK(maxErrorU < 0.02);
    CHECK(maxErrorV < 0.02);
}

namespace {

struct DamBreak {
    double a = 0.1;  // m: column width; height 2a (Martin & Moyce's n² = 2)
    int cellsPerA = 20;
    std::vector<double> T, Z;  // T = t sqrt(2g/a), Z = x/a of the surge front
    std::size_t particles0 = 0, particlesEnd = 0;
    std::size_t cells0 = 0;
    std::vector<std::size_t> cells;
    bool everInSolid = false;
    double maxSolidFace = 0;
};

DamBreak runDamBreak(double untilT, bool obstacle) {
    DamBreak run;
    const double g = 9.81;
    const double h = run.a / run.cellsPerA;
    FluidGridSpec spec;
    spec.cells = {5 * run.cellsPerA, 3 * run.cellsPerA, 1};
    spec.cellSize = h;
    for (auto& w : spec.walls) w.type = WallType::FreeSlip;
    spec.walls[std::size_t(Wall::YMin)].type = WallType::NoSlip;
    auto grid = MacGrid::create(spec);
    REQUIRE(grid);
    // The obstacle: a block from the floor to the top of the tank at x = 2.3a .. 2.7a.
    if (obstacle) grid->addSolid([&](const Point3& p) { return std::abs(p.x - 2.5 * run.a) - 0.2 * run.a; });
    FlipOptions options;
    options.gravity = {0, -g, 0};
    auto solver = FlipSolver::create(std::move(*grid), options);
    REQUIRE(solver);
    run.particles0 = solver->addLiquidBox({0, 0, 0}, {run.a, 2 * run.a, 1});
    run.cells0 = solver->liquidCellCount();
    const double tau = std::sqrt(run.a / (2 * g));
    const double dt = 0.002;
    while (solver->time() < untilT * tau) {
        REQUIRE(solver->step(dt));
        double front = 0;
        for (const auto& p : solver->positions()) front = std::max(front, p.x);
        run.T.push_back(solver->time() / tau);
        run.Z.push_back(front / run.a);
        run.cells.push_back(solver->liquidCellCount());
        if (obstacle) {
            for (const auto& p : solver->positions()) {
                const auto gp = solver->grid().toGrid(p);
                if (solver->grid().cellType(int(gp[0]), int(gp[1]), 0) == CellType::Solid) run.everInSolid = true;
            }
            run.maxSolidFace = std::max(run.maxSolidFace, maxSolidFaceSpeed(solver->grid()));
        }
    }
    run.particlesEnd = solver->positions().size();
    return run;
}

}  // namespace

TEST_CASE("FLIP: the dam break's surge front follows Martin & Moyce (1952)", "[fluid]") {
    // Martin, J. C. & Moyce, W. J. (1952), "Part IV. An experimental study of the collapse of liquid
    // columns on a rigid horizontal plane", Phil. Trans. R. Soc. Lond. A 244, 312-324: Fig. 3, n² = 2,
    // a = 2.25 in; front Z = x/a against T = t sqrt(2g/a), read off the figure.
    const std::vector<double> mmT{0.832, 1.219, 1.997, 2.547, 3.345};
    const std::vector<double> mmZ{1.217, 1.474, 2.292, 2.995, 4.134};
    // The simulated front leads the measured one (by 8-15 % here at 20 cells per a; 10-17 % at 30):
    // the experiment's release was not instantaneous, as other solvers also find. The floor is
    // no-slip, the other walls free-slip.
    const DamBreak run = runDamBreak(3.4, false);
    double worst = 0;
    for (std::size_t i = 0; i < mmT.size(); ++i) {
        const double z = interpolate(run.T, run.Z, mmT[i]);
        const double relative = (z - mmZ[i]) / mmZ[i];
        WARN("dam break T = " << mmT[i] << ": Z = " << z << " (Martin & Moyce " << mmZ[i] << ", " << 100 * relative << " %)");
        CHECK(std::abs(relative) < 0.15);
        worst = std::max(worst, std::abs(relative));
    }
    CAPTURE(worst);
    // Mass: the particles are the liquid.
    CHECK(run.particlesEnd == run.particles0);
    // Volume: the liquid cells, while the column is still a column and not yet a film (T <= 1.5).
    const double cells = double(run.cells[std::size_t(std::lower_bound(run.T.begin(), run.T.end(), 1.5) - run.T.begin())]);
    CAPTURE(run.cells0, cells);
    CHECK(std::abs(cells - double(run.cells0)) < 0.05 * double(run.cells0));
}

TEST_CASE("FLIP: an obstacle in the dam break stays dry and impermeable", "[fluid]") {
    const DamBreak run = runDamBreak(2.5, true);
    CHECK_FALSE(run.everInSolid);
    CHECK(run.maxSolidFace == 0);
    CHECK(run.particlesEnd == run.particles0);
    // The front reaches the block (at x = 2.3a by T ≈ 2) and stops there.
    CHECK(run.Z.back() > 2.25);
    CHECK(run.Z.back() <= 2.3);
}

TEST_CASE("FLIP: a hydrostatic tank stays at rest", "[fluid]") {
    const bool threeD = GENERATE(false, true);
    CAPTURE(threeD);
    const int n = threeD ? 12 : 32;
    const double h = 0.01;
    MacGrid grid = makeGrid({n, n, threeD ? n : 1}, h);
    auto solver = FlipSolver::create(std::move(grid), {});
    REQUIRE(solver);
    const std::size_t seeded = solver->addLiquidBox({0, 0, 0}, {n * h, n * h / 2, n * h});
    REQUIRE(seeded > 0);
    const std::size_t cells0 = solver->liquidCellCount();
    CHECK(cells0 == std::size_t(n * n / 2 * (threeD ? n : 1)));
    double maxSpeed = 0;
    for (int s = 0; s < 50; ++s) {
        REQUIRE(solver->step(0.01));
        for (const auto& v : solver->velocities()) maxSpeed = std::max(maxSpeed, geom::length(v));
    }
    CAPTURE(maxSpeed);
    // Free fall would reach g t = 4.9 m/s; the tank at rest stays under 1 mm/s.
    CHECK(maxSpeed < 1e-3);
    CHECK(solver->liquidCellCount() == cells0);
    CHECK(solver->positions().size() == seeded);
}

TEST_CASE("FLIP: the particle splat is 1 inside the liquid, 0 outside, 0.5 at the surface", "[fluid]") {
    const double h = 0.01;
    MacGrid grid = makeGrid({40, 40, 1}, h);
    auto solver = FlipSolver::create(std::move(grid), {});
    REQUIRE(solver);
    solver->addLiquidBox({0.1, 0.1, 0}, {0.3, 0.25, 1});
    auto density = particleDensityGrid(*solver);
    REQUIRE(density);
    const FluidScalarGrid& d = *density;
    CHECK(d.dims[2] == 1);
    CHECK(d.spacing == Approx(h / 2));
    auto valueAt = [&](double x, double y) {
        const int i = int(std::lround((x - d.origin.x) / d.spacing)), j = int(std::lround((y - d.origin.y) / d.spacing));
        return double(d.values[std::size_t(i) + std::size_t(d.dims[0]) * std::size_t(j)]);
    };
    CHECK(valueAt(0.2, 0.175) == Approx(1).margin(0.15));
    CHECK(valueAt(0.35, 0.175) == 0);
    // The 0.5 crossing along y = 0.175 lies within one cell of the box's right side x = 0.3.
    double crossing = 0;
    for (double x = 0.2; x < 0.4; x += d.spacing)
        if (valueAt(x, 0.175) >= d.isoLevel && valueAt(x + d.spacing, 0.175) < d.isoLevel) crossing = x + d.spacing / 2;
    CHECK(crossing == Approx(0.3).margin(h));
}

TEST_CASE("fluid: bad input is refused with a clear message", "[fluid]") {
    FluidGridSpec spec;
    spec.cellSize = 0;
    auto r = MacGrid::create(spec);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.errorText(), Catch::Contains("cell size"));
    spec.cellSize = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(MacGrid::create(spec));
    spec.cellSize = -1;
    CHECK_FALSE(MacGrid::create(spec));
    spec.cellSize = 0.01;
    spec.cells = {0, 10, 1};
    CHECK_THAT(MacGrid::create(spec).errorText(), Catch::Contains("cell counts"));
    spec.cells = {4096, 4096, 4096};
    spec.memoryBudgetBytes = std::size_t(1) << 30;
    auto big = MacGrid::create(spec);
    REQUIRE_FALSE(big);
    CHECK_THAT(big.errorText(), Catch::Contains("over the budget of 1.0 GiB"));

    MacGrid grid = makeGrid({8, 8, 1}, 0.1);
    StableFluidOptions options;
    options.viscosity = -1;
    auto negative = StableFluidSolver::create(grid, options);
    REQUIRE_FALSE(negative);
    CHECK_THAT(negative.errorText(), Catch::Contains("viscosity"));
    options.viscosity = 0;
    options.density = 0;
    CHECK_FALSE(StableFluidSolver::create(grid, options));
    FlipOptions flip;
    flip.flipRatio = 1.5;
    CHECK_FALSE(FlipSolver::create(grid, flip));

    auto solver = StableFluidSolver::create(grid, {});
    REQUIRE(solver);
    for (double dt : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        CAPTURE(dt);
        const Status s = solver->step(dt);
        REQUIRE_FALSE(s);
        CHECK_THAT(s.errorText(), Catch::Contains("time step must be positive"));
    }
    CHECK(solver->stepCount() == 0);
    MacGrid masked = makeGrid({8, 8, 1}, 0.1);
    const Status mask = masked.setSolidMask(std::vector<std::uint8_t>(3, 0));
    REQUIRE_FALSE(mask);
    CHECK_THAT(mask.errorText(), Catch::Contains("solid mask has 3 entries, the grid 64 cells"));
}

TEST_CASE("fluid: divergence stops the step, says so, and keeps the last good state", "[fluid]") {
    SECTION("a CFL number over the limit without substeps") {
        MacGrid grid = makeGrid({16, 16, 1}, 0.01);
        StableFluidOptions options;
        options.limits.adaptiveSubsteps = false;
        auto solver = StableFluidSolver::create(std::move(grid), options);
        REQUIRE(solver);
        REQUIRE(solver->step(0.001));
        solver->grid().face(0, 8, 8, 0) = 1e3;  // 1 km/s: CFL 100 at dt = 1 ms
        const auto before = solver->grid().faces(0);
        const Status s = solver->step(0.001);
        REQUIRE_FALSE(s);
        CHECK_THAT(s.errorText(), Catch::Contains("the fluid diverged at step 1, t = 0.001 s") && Catch::Contains("CFL") &&
                                      Catch::Contains("reduce the time step"));
        CHECK(solver->grid().faces(0) == before);
        CHECK(solver->stepCount() == 1);
        CHECK(solver->time() == Approx(0.001));
    }
    SECTION("an explosive body force within a step") {
        // A drop in air under 10^9 m/s²: the first substep's velocity is far over the CFL limit.
        MacGrid grid = makeGrid({16, 16, 1}, 0.01);
        FlipOptions options;
        options.gravity = {0, -1e9, 0};
        auto solver = FlipSolver::create(std::move(grid), options);
        REQUIRE(solver);
        solver->addLiquidBox({0.04, 0.08, 0}, {0.08, 0.12, 1});
        const auto positions = solver->positions();
        const Status s = solver->step(0.01);
        REQUIRE_FALSE(s);
        CHECK_THAT(s.errorText(), Catch::Contains("the fluid diverged at step 0, t = 0 s") && Catch::Contains("CFL") &&
                                      Catch::Contains("reduce the time step"));
        CHECK(solver->positions() == positions);
        CHECK(solver->time() == 0);
    }
    SECTION("a non-finite particle velocity") {
        MacGrid grid = makeGrid({16, 16, 1}, 0.01);
        auto solver = FlipSolver::create(std::move(grid), {});
        REQUIRE(solver);
        solver->addLiquidBox({0, 0, 0}, {0.08, 0.08, 1});
        REQUIRE(solver->step(0.005));
        const auto positions = solver->positions();
        solver->velocities()[3].x = std::numeric_limits<double>::quiet_NaN();
        const Status s = solver->step(0.005);
        REQUIRE_FALSE(s);
        CHECK_THAT(s.errorText(), Catch::Contains("diverged at step 1") && Catch::Contains("non-finite"));
        CHECK(solver->positions() == positions);
    }
}

namespace {

/// A stable-fluids run on @p threads workers: a random start, dye, an obstacle, viscosity.
StableFluidSolver stableRun(std::array<int, 3> cells, PressureSolver pressure, int threads, int steps, double dt = 0.02,
                            ViscosityScheme viscosity = ViscosityScheme::Explicit) {
    MacGrid grid = makeGrid(cells, 1.0 / cells[0], WallType::NoSlip);
    grid.addSolid([&](const Point3& p) { return std::hypot(p.x - 0.3, p.y - 0.4) - 0.1; });
    StableFluidOptions options;
    options.viscosity = 1e-3;
    options.gravity = {0, -1, 0};
    options.projection.solver = pressure;
    options.threads = threads;
    options.viscosityScheme = viscosity;
    auto solver = StableFluidSolver::create(std::move(grid), options);
    REQUIRE(solver);
    randomise(solver->grid(), 11);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    for (auto& d : solver->dye()) d = u(rng);
    for (int s = 0; s < steps; ++s) REQUIRE(solver->step(dt));
    return std::move(*solver);
}

}  // namespace

TEST_CASE("fluid threads: 1 and 2 threads give the same bits", "[fluid]") {
    SECTION("stable fluids, 2D, MacCormack, CG over two preconditioner blocks") {
        // 256 x 256 = 65536 rows: two incomplete Cholesky blocks, 16 chunks per dot product.
        const auto one = stableRun({256, 256, 1}, PressureSolver::ConjugateGradient, 1, 2, 0.002);
        const auto two = stableRun({256, 256, 1}, PressureSolver::ConjugateGradient, 2, 2, 0.002);
        REQUIRE(one.lastProjection().iterations > 5);
        CHECK(one.lastProjection().iterations == two.lastProjection().iterations);
        for (int a = 0; a < 2; ++a) CHECK(one.grid().faces(a) == two.grid().faces(a));
        CHECK(one.dye() == two.dye());
        CHECK(one.pressure() == two.pressure());
        CHECK(one.grid().maxFaceSpeed() > 0.1);  // the flow is alive: the comparison is not of zeros
    }
    SECTION("stable fluids, 2D, the direct solver") {
        const auto one = stableRun({96, 80, 1}, PressureSolver::Direct, 1, 4);
        const auto two = stableRun({96, 80, 1}, PressureSolver::Direct, 2, 4);
        for (int a = 0; a < 2; ++a) CHECK(one.grid().faces(a) == two.grid().faces(a));
        CHECK(one.dye() == two.dye());
    }
    SECTION("stable fluids, 3D, explicit and implicit viscosity") {
        const auto viscosity = GENERATE(ViscosityScheme::Explicit, ViscosityScheme::Implicit);
        CAPTURE(int(viscosity));
        const auto one = stableRun({24, 20, 18}, PressureSolver::Auto, 1, 4, 0.02, viscosity);
        const auto two = stableRun({24, 20, 18}, PressureSolver::Auto, 2, 4, 0.02, viscosity);
        REQUIRE(one.lastProjection().iterations > 5);
        for (int a = 0; a < 3; ++a) CHECK(one.grid().faces(a) == two.grid().faces(a));
        CHECK(one.dye() == two.dye());
        CHECK(one.pressure() == two.pressure());
    }
    SECTION("FLIP, 2D and 3D dam breaks") {
        const bool threeD = GENERATE(false, true);
        CAPTURE(threeD);
        auto run = [&](int threads) {
            MacGrid grid = makeGrid(threeD ? std::array<int, 3>{24, 20, 16} : std::array<int, 3>{80, 64, 1}, 0.01);
            FlipOptions options;
            options.threads = threads;
            auto solver = FlipSolver::create(std::move(grid), options);
            REQUIRE(solver);
            solver->addLiquidBox({0, 0, 0}, {0.1, 0.15, 0.1});
            for (int s = 0; s < 15; ++s) REQUIRE(solver->step(0.005));
            return std::move(*solver);
        };
        const auto one = run(1), two = run(2);
        CHECK(one.positions() == two.positions());
        CHECK(one.velocities() == two.velocities());
        for (int a = 0; a < one.grid().dimension(); ++a) CHECK(one.grid().faces(a) == two.grid().faces(a));
        double fastest = 0;
        for (const auto& v : one.velocities()) fastest = std::max(fastest, geom::length(v));
        CHECK(fastest > 0.3);  // falling: about g t = 0.7 m/s
    }
}
