// bench_animation --only fluid: what the fluid solvers (plugins/animation/src/Fluid.h) cost, and our
// pressure solve side by side with Eigen's (issue 15, "Speed"; DESIGN.md, "Performance").
//
// Steps per second, medians of --runs runs (3), on 1 and 2 threads (StableFluidOptions::threads,
// FlipOptions::threads), and the 2-thread scaling ratio:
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
// and, for comparison, by Eigen's IncompleteCholesky per block: the cut blocks cost the latter
// some iterations over Eigen's single factor, which MIC(0) wins back several times over.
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

/// Steps per second, the median of @p runs runs of @p steps steps of a simulation made by @p make.
template <class Make>
double stepsPerSecond(int runs, int steps, const Make& make) {
    auto solver = make();
    if (auto ok = solver.step(0.001); !ok) fail(ok.errorText());
    const double ms = medianMs(runs, [&] {
        for (int s = 0; s < steps; ++s)
            if (auto ok = solver.step(0.001); !ok) fail(ok.errorText());
    });
    return steps / (ms / 1000);
}

void runSolvers(int runs) {
    std::printf("\nfluid: steps per second (median of %d runs), dt = 1 ms\n", runs);
    std::printf("%-34s %12s %12s %10s\n", "solver, grid", "1 thread", "2 threads", "2T / 1T");
    for (const std::array<int, 3> cells : {std::array<int, 3>{256, 256, 1}, std::array<int, 3>{64, 64, 64}}) {
        const int steps = cells[2] == 1 ? 10 : 3;
        double stable[2], flip[2];
        std::size_t particles = 0;
        for (int t = 0; t < 2; ++t) {
            stable[t] = stepsPerSecond(runs, steps, [&] {
                StableFluidOptions options;
                options.viscosity = 1e-4;
                options.threads = t + 1;
                auto solver = StableFluidSolver::create(unitGrid(cells), options);
                if (!solver) fail(solver.errorText());
                randomise(solver->grid());
                return std::move(*solver);
            });
            flip[t] = stepsPerSecond(runs, steps, [&] {
                FlipOptions options;
                options.threads = t + 1;
                auto solver = FlipSolver::create(unitGrid(cells), options);
                if (!solver) fail(solver.errorText());
                particles = solver->addLiquidBox({0, 0, 0}, {0.4, 0.8, 1});
                return std::move(*solver);
            });
        }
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
    EigenCg eigen;
    const double eigenFactorMs = medianMs(runs, [&] { eigen.compute(system.matrix); });
    if (eigen.info() != Eigen::Success) fail("Eigen's incomplete Cholesky failed");
    eigen.setTolerance(tolerance);
    eigen.setMaxIterations(maxIterations);
    Eigen::VectorXd eigenX;
    const double eigenSolveMs = medianMs(runs, [&] { eigenX = eigen.solve(rhs); });

    struct Row {
        std::string label;
        double factorMs, solveMs, residual;
        int iterations;
        Eigen::VectorXd x;
    };
    std::vector<Row> rows;
    using Factor = detail::BlockIcConjugateGradient::Factor;
    for (const Factor factor : {Factor::ModifiedIncompleteCholesky, Factor::EigenIncompleteCholesky})
        for (int t = 1; t <= 2; ++t) {
            detail::BlockIcConjugateGradient ours;
            Row row;
            row.factorMs = medianMs(runs, [&] {
                if (!ours.compute(system.matrix, t, factor)) fail("our block preconditioner failed");
            });
            detail::BlockIcConjugateGradient::Report report;
            row.solveMs = medianMs(runs, [&] {
                row.x = Eigen::VectorXd::Zero(rhs.size());
                report = ours.solve(rhs, row.x, tolerance, maxIterations, t);
            });
            if (!report.converged) fail("our CG did not converge");
            row.iterations = report.iterations;
            row.residual = trueResidual(system.matrix, row.x, rhs);
            row.label = std::string("ours, ") + std::to_string(ours.blockCount()) + (factor == Factor::ModifiedIncompleteCholesky ? " MIC(0)" : " Eigen IC") +
                        " blocks (" + std::to_string(t) + (t > 1 ? " threads)" : " thread)");
            rows.push_back(std::move(row));
        }
    std::printf("\npressure solve: the Poisson matrix of a %s random field (%lld rows), zero guess, relative residual %.0e; median of %d runs\n",
                name(cells).c_str(), static_cast<long long>(system.matrix.rows()), tolerance, runs);
    std::printf("%-44s %10s %10s %10s %12s %14s\n", "solver", "factor ms", "solve ms", "iterations", "residual", "Eigen/ours solve");
    std::printf("%-44s %10.1f %10.1f %10lld %12.2e %14s\n", "Eigen CG + IncompleteCholesky (1 thread)", eigenFactorMs, eigenSolveMs,
                static_cast<long long>(eigen.iterations()), trueResidual(system.matrix, eigenX, rhs), "1.00");
    for (const Row& row : rows)
        std::printf("%-44s %10.1f %10.1f %10d %12.2e %14.2f\n", row.label.c_str(), row.factorMs, row.solveMs, row.iterations, row.residual,
                    eigenSolveMs / row.solveMs);
    std::printf("(Eigen/ours > 1: ours is faster. The same bits on 1 and 2 threads: %s; the projection uses MIC(0).)\n",
                rows[0].x == rows[1].x && rows[2].x == rows[3].x ? "yes" : "NO");
}

}  // namespace

void runFluidBench(int runs) {
    runSolvers(runs);
    runPressurePeer(runs);
}

}  // namespace isolab::bench
