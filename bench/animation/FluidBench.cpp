// bench_animation --only fluid: what the fluid solvers (plugins/animation/src/Fluid.h) cost, and our
// pressure solve side by side with Eigen's (issue 15, "Speed"; DESIGN.md, "Performance").
//
// Steps per second, medians of --runs runs (3), on 1 and 2 threads (StableFluidOptions::threads,
// FlipOptions::threads) in alternating runs (a change of the shared machine's load falls on both),
// and the 2-thread scaling ratio:
//   - stable fluids (MacCormack advection, viscosity 1e-4 m²/s, gravity, the default pressure
//     solver: LDLT in 2D, our CG in 3D) on a unit square of 256 x 256 cells and a unit cube of
//     64 x 64 x 64, free-slip walls, from a random velocity (uniform in [-1, 1] m/s per face, made
//     divergence-free by a first step, not timed); dt = 1 ms (CFL 0.26 in 2D: one substep);
//   - FLIP on the same grids, a column of liquid [0, 0.4] x [0, 0.8] (x [0, 1]) m falling from rest,
//     2 x 2 (x 2) particles per cell; dt = 1 ms. A run is 10 steps in 2D, 3 in 3D, continuing the
//     same simulation (the first step, which factorises, is not timed).
//
// The peer: Eigen 3.4's ConjugateGradient<SparseMatrix<double>, Lower | Upper,
// IncompleteCholesky<double, Lower, NaturalOrdering<int>>> (what the projection used before it had
// threads) on the very same Poisson matrix and right-hand side as ours (detail::assemblePoisson and
// detail::poissonRightHandSide of the 64³ random field), both from a zero guess to the relative
// residual 1e-8; the table gives the factorisation and the solve separately, the iterations, and
// the true residual |b - Ax| / |b| each reached. Eigen is built without OpenMP here, so it runs on
// one thread; ours on 1 and 2, preconditioned by block-Jacobi MIC(0) (what the projection uses)
// and, for comparison, by Eigen's IncompleteCholesky per block (the cut blocks cost iterations
// over Eigen's single factor; MIC(0) wins some back and is one number a row). Each run times every
// solver in turn.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <Eigen/IterativeLinearSolvers>

#include "BenchTiming.h"
#include "Fluid.h"
#include "FluidPoisson.h"

using namespace isolab;
using namespace isolab::animation;

namespace isolab::bench {

namespace {

[[noreturn]] void fail(const std::string& what) {
    std::fprintf(stderr, "bench_animation: %s\n", what.c_str());
    std::exit(1);
}

MacGrid unitGrid(const std::array<int, 3>& cells) {
    FluidGridSpec spec;
    spec.cells = cells;
    spec.cellSize = 1.0 / cells[0];
    auto grid = MacGrid::create(spec);
    if (!grid) fail(grid.errorText());
    return std::move(*grid);
}

void randomise(MacGrid& grid) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int a = 0; a < grid.dimension(); ++a)
        for (auto& v : grid.faces(a)) v = u(rng);
    grid.enforceSolidFaces();
}

std::string name(const std::array<int, 3>& c) {
    return c[2] == 1 ? std::to_string(c[0]) + "x" + std::to_string(c[1]) : std::to_string(c[0]) + "x" + std::to_string(c[1]) + "x" + std::to_string(c[2]);
}

/// Steps per second on 1 and 2 threads, the medians of @p runs runs of @p steps steps of the
/// simulations made by @p make(threads); the runs alternate 1 and 2 threads, so that a change in
/// the machine's load falls on both.
template <class Make>
std::array<double, 2> stepsPerSecond(int runs, int steps, const Make& make) {
    auto one = make(1), two = make(2);
    std::array<std::vector<double>, 2> rates;
    for (auto* solver : {&one, &two})
        if (auto ok = solver->step(0.001); !ok) fail(ok.errorText());  // factorises
    for (int r = 0; r < runs; ++r)
        for (int t = 0; t < 2; ++t) {
            auto& solver = t == 0 ? one : two;
            const auto t0 = std::chrono::steady_clock::now();
            for (int s = 0; s < steps; ++s)
                if (auto ok = solver.step(0.001); !ok) fail(ok.errorText());
            rates[std::size_t(t)].push_back(steps / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
    return {median(rates[0]), median(rates[1])};
}

void runSolvers(int runs) {
    std::printf("\nfluid: steps per second (median of %d runs, 1 and 2 threads alternating), dt = 1 ms\n", runs);
    std::printf("%-34s %12s %12s %10s\n", "solver, grid", "1 thread", "2 threads", "2T / 1T");
    for (const std::array<int, 3> cells : {std::array<int, 3>{256, 256, 1}, std::array<int, 3>{64, 64, 64}}) {
        const int steps = cells[2] == 1 ? 10 : 3;
        std::size_t particles = 0;
        const auto stable = stepsPerSecond(runs, steps, [&](int threads) {
            StableFluidOptions options;
            options.viscosity = 1e-4;
            options.threads = threads;
            auto solver = StableFluidSolver::create(unitGrid(cells), options);
            if (!solver) fail(solver.errorText());
            randomise(solver->grid());
            return std::move(*solver);
        });
        const auto flip = stepsPerSecond(runs, steps, [&](int threads) {
            FlipOptions options;
            options.threads = threads;
            auto solver = FlipSolver::create(unitGrid(cells), options);
            if (!solver) fail(solver.errorText());
            particles = solver->addLiquidBox({0, 0, 0}, {0.4, 0.8, 1});
            return std::move(*solver);
        });
        const std::string pressure = cells[2] == 1 ? "LDLT" : "CG";
        std::printf("%-34s %12.2f %12.2f %10.2f\n", ("stable fluids " + name(cells) + " (" + pressure + ")").c_str(), stable[0], stable[1], stable[1] / stable[0]);
        std::printf("%-34s %12.2f %12.2f %10.2f\n", ("FLIP " + name(cells) + " (" + std::to_string(particles) + " particles)").c_str(), flip[0], flip[1],
                    flip[1] / flip[0]);
    }
}

double trueResidual(const detail::SparseMatrix& a, const Eigen::VectorXd& x, const Eigen::VectorXd& b) { return (b - a * x).norm() / b.norm(); }

void runPressurePeer(int runs) {
    const std::array<int, 3> cells{64, 64, 64};
    MacGrid grid = unitGrid(cells);
    randomise(grid);
    detail::PoissonSystem system;
    detail::assemblePoisson(grid, system);
    Eigen::VectorXd rhs;
    detail::poissonRightHandSide(grid, system, rhs, 1);
    const double tolerance = 1e-8;
    const int maxIterations = 2000;

    using EigenCg = Eigen::ConjugateGradient<detail::SparseMatrix, Eigen::Lower | Eigen::Upper,
                                             Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>;
    using Factor = detail::BlockIcConjugateGradient::Factor;
    struct Row {
        std::string label;
        std::vector<double> factorMs, solveMs;
        int iterations = 0;
        Eigen::VectorXd x;
    };
    // Row 0 is Eigen's; then ours by preconditioner and threads. Each run times every row in turn.
    EigenCg eigen;
    eigen.setTolerance(tolerance);
    eigen.setMaxIterations(maxIterations);
    std::vector<detail::BlockIcConjugateGradient> ours(4);
    const Factor factors[4] = {Factor::ModifiedIncompleteCholesky, Factor::ModifiedIncompleteCholesky, Factor::EigenIncompleteCholesky, Factor::EigenIncompleteCholesky};
    std::vector<Row> rows(5);
    for (int r = 0; r < runs; ++r)
        for (std::size_t k = 0; k < rows.size(); ++k) {
            Row& row = rows[k];
            const int threads = k == 0 ? 1 : 1 + int((k - 1) % 2);
            auto t0 = std::chrono::steady_clock::now();
            if (k == 0) {
                eigen.compute(system.matrix);
                if (eigen.info() != Eigen::Success) fail("Eigen's incomplete Cholesky failed");
            } else if (!ours[k - 1].compute(system.matrix, threads, factors[k - 1])) {
                fail("our block preconditioner failed");
            }
            row.factorMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
            t0 = std::chrono::steady_clock::now();
            if (k == 0) {
                row.x = eigen.solve(rhs);
                row.iterations = int(eigen.iterations());
            } else {
                row.x = Eigen::VectorXd::Zero(rhs.size());
                const auto report = ours[k - 1].solve(rhs, row.x, tolerance, maxIterations, threads);
                if (!report.converged) fail("our CG did not converge");
                row.iterations = report.iterations;
            }
            row.solveMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
            row.label = k == 0 ? std::string("Eigen CG + IncompleteCholesky (1 thread)")
                               : std::string("ours, ") + std::to_string(ours[k - 1].blockCount()) +
                                     (factors[k - 1] == Factor::ModifiedIncompleteCholesky ? " MIC(0)" : " Eigen IC") + " blocks (" + std::to_string(threads) +
                                     (threads > 1 ? " threads)" : " thread)");
        }
    std::printf("\npressure solve: the Poisson matrix of a %s random field (%lld rows), zero guess, relative residual %.0e; median of %d runs\n",
                name(cells).c_str(), static_cast<long long>(system.matrix.rows()), tolerance, runs);
    std::printf("%-44s %10s %10s %10s %12s %14s\n", "solver", "factor ms", "solve ms", "iterations", "residual", "Eigen/ours solve");
    const double eigenSolveMs = median(rows[0].solveMs);
    for (const Row& row : rows)
        std::printf("%-44s %10.1f %10.1f %10d %12.2e %14.2f\n", row.label.c_str(), median(row.factorMs), median(row.solveMs), row.iterations,
                    trueResidual(system.matrix, row.x, rhs), eigenSolveMs / median(row.solveMs));
    std::printf("(Eigen/ours > 1: ours is faster. The same bits on 1 and 2 threads: %s; the projection uses MIC(0).)\n",
                rows[1].x == rows[2].x && rows[3].x == rows[4].x ? "yes" : "NO");
}

}  // namespace

void runFluidBench(int runs) {
    runSolvers(runs);
    runPressurePeer(runs);
}

}  // namespace isolab::bench
