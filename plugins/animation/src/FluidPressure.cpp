// Pressure projection on the MAC grid (Bridson & Müller-Fischer 2007, section 4): the discrete
// Poisson equation over Fluid cells with Neumann conditions at solid faces and p = 0 in Air cells
// (the ghost-fluid free surface of order one), solved by Eigen's SimplicialLDLT (factorised once per
// set of cell labels) or by ConjugateGradient with IncompleteCholesky.
#include "Fluid.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>

namespace isolab::animation {

using SparseMatrix = Eigen::SparseMatrix<double>;

struct PressureProjector::Impl {
    std::vector<CellType> labels;     // the labels the matrix was built for
    std::array<int, 3> dims{0, 0, 0};
    bool direct = false;
    std::vector<int> rowOfCell;       // -1 outside Fluid cells
    std::vector<std::size_t> cellOfRow;
    std::vector<int> componentOfRow;  // closed components (no Air neighbour) have their rhs mean removed
    std::vector<int> closedComponents;
    int componentCount = 0;
    SparseMatrix matrix;
    std::unique_ptr<Eigen::SimplicialLDLT<SparseMatrix>> ldlt;
    std::unique_ptr<Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>> cg;
    std::vector<double> phiOfCell;    // the last solution, per cell, to warm-start CG

    bool build(const MacGrid& grid, bool useDirect, std::string& error);
};

namespace {

constexpr std::array<std::array<int, 3>, 6> neighbourSteps{{{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}}};

}  // namespace

bool PressureProjector::Impl::build(const MacGrid& grid, bool useDirect, std::string& error) {
    const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
    const int neighbours = 2 * grid.dimension();
    labels = grid.cellTypes();
    dims = {nx, ny, nz};
    direct = useDirect;
    rowOfCell.assign(grid.cellCount(), -1);
    cellOfRow.clear();
    for (std::size_t c = 0; c < labels.size(); ++c)
        if (labels[c] == CellType::Fluid) {
            rowOfCell[c] = int(cellOfRow.size());
            cellOfRow.push_back(c);
        }
    const int rows = int(cellOfRow.size());
    auto cellIjk = [&](std::size_t c) {
        return std::array<int, 3>{int(c % std::size_t(nx)), int((c / std::size_t(nx)) % std::size_t(ny)), int(c / (std::size_t(nx) * std::size_t(ny)))};
    };

    // Connected components of Fluid cells; a component without an Air neighbour is closed (pure
    // Neumann: the pressure is fixed up to a constant, which the pinned first cell removes).
    componentOfRow.assign(std::size_t(rows), -1);
    closedComponents.clear();
    componentCount = 0;
    std::vector<int> stack;
    std::vector<int> pinnedRows;
    for (int r0 = 0; r0 < rows; ++r0) {
        if (componentOfRow[std::size_t(r0)] >= 0) continue;
        const int comp = componentCount++;
        bool open = false;
        componentOfRow[std::size_t(r0)] = comp;
        stack.assign(1, r0);
        while (!stack.empty()) {
            const int r = stack.back();
            stack.pop_back();
            const auto ijk = cellIjk(cellOfRow[std::size_t(r)]);
            for (int n = 0; n < neighbours; ++n) {
                const int i = ijk[0] + neighbourSteps[std::size_t(n)][0], j = ijk[1] + neighbourSteps[std::size_t(n)][1],
                          k = ijk[2] + neighbourSteps[std::size_t(n)][2];
                if (grid.isSolid(i, j, k)) continue;
                const std::size_t c = grid.cellIndex(i, j, k);
                if (labels[c] == CellType::Air) { open = true; continue; }
                const int rn = rowOfCell[c];
                if (componentOfRow[std::size_t(rn)] < 0) {
                    componentOfRow[std::size_t(rn)] = comp;
                    stack.push_back(rn);
                }
            }
        }
        closedComponents.push_back(open ? 0 : 1);
        if (!open) pinnedRows.push_back(r0);
    }

    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(std::size_t(rows) * std::size_t(neighbours + 1));
    for (int r = 0; r < rows; ++r) {
        const auto ijk = cellIjk(cellOfRow[std::size_t(r)]);
        double diagonal = 0;
        for (int n = 0; n < neighbours; ++n) {
            const int i = ijk[0] + neighbourSteps[std::size_t(n)][0], j = ijk[1] + neighbourSteps[std::size_t(n)][1],
                      k = ijk[2] + neighbourSteps[std::size_t(n)][2];
            if (grid.isSolid(i, j, k)) continue;
            diagonal += 1;
            const int rn = rowOfCell[grid.cellIndex(i, j, k)];
            if (rn >= 0) triplets.emplace_back(r, rn, -1.0);
        }
        triplets.emplace_back(r, r, diagonal);
    }
    for (int r : pinnedRows) triplets.emplace_back(r, r, 1.0);
    matrix.resize(rows, rows);
    matrix.setFromTriplets(triplets.begin(), triplets.end());
    matrix.makeCompressed();

    ldlt.reset();
    cg.reset();
    if (rows == 0) return true;
    if (direct) {
        ldlt = std::make_unique<Eigen::SimplicialLDLT<SparseMatrix>>();
        ldlt->compute(matrix);
        if (ldlt->info() != Eigen::Success) {
            error = "fluid: the pressure matrix could not be factorised";
            return false;
        }
    } else {
        cg = std::make_unique<Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>>();
        cg->compute(matrix);
        if (cg->info() != Eigen::Success) {
            error = "fluid: the incomplete Cholesky preconditioner failed";
            return false;
        }
    }
    return true;
}

PressureProjector::PressureProjector() : m_impl(std::make_unique<Impl>()) {}
PressureProjector::PressureProjector(PressureProjector&&) noexcept = default;
PressureProjector& PressureProjector::operator=(PressureProjector&&) noexcept = default;
PressureProjector::~PressureProjector() = default;

Result<ProjectionReport> PressureProjector::project(MacGrid& grid, double dt, const ProjectionOptions& options) {
    if (!(dt > 0) || !std::isfinite(dt))
        return Result<ProjectionReport>::failure("fluid: the time step must be positive and finite, got " + std::to_string(dt) + " s");
    if (!(options.density > 0) || !std::isfinite(options.density))
        return Result<ProjectionReport>::failure("fluid: the density must be positive and finite");
    if (!(options.tolerance > 0) || options.maxIterations < 1)
        return Result<ProjectionReport>::failure("fluid: the solver tolerance must be positive and maxIterations >= 1");

    Impl& im = *m_impl;
    ProjectionReport report;
    grid.enforceSolidFaces();
    report.maxDivergenceBefore = grid.maxAbsDivergence();

    const bool useDirect = options.solver == PressureSolver::Direct || (options.solver == PressureSolver::Auto && grid.is2D());
    const std::array<int, 3> dims{grid.nx(), grid.ny(), grid.nz()};
    if (im.labels == grid.cellTypes() && im.dims == dims && im.direct == useDirect && (im.ldlt || im.cg || im.cellOfRow.empty())) {
        report.reusedFactorisation = true;
    } else {
        std::string error;
        if (!im.build(grid, useDirect, error)) {
            im.labels.clear();
            return Result<ProjectionReport>::failure(error);
        }
    }
    if (im.phiOfCell.size() != grid.cellCount()) im.phiOfCell.assign(grid.cellCount(), 0.0);

    const double h = grid.cellSize();
    const int rows = int(im.cellOfRow.size());
    // φ = Δt p / ρ; u_new = u* − ∇φ on every face next to a Fluid cell; Σ over a cell's faces of the
    // new flux is zero ⇔ Σ_nb (φ_c − φ_nb) = −h Σ (u*_out) = −h² ∇·u*.
    Eigen::VectorXd rhs(rows), phi(rows);
    for (int r = 0; r < rows; ++r) {
        const std::size_t c = im.cellOfRow[std::size_t(r)];
        const int i = int(c % std::size_t(grid.nx())), j = int((c / std::size_t(grid.nx())) % std::size_t(grid.ny())),
                  k = int(c / (std::size_t(grid.nx()) * std::size_t(grid.ny())));
        rhs[r] = -h * h * grid.divergence(i, j, k);
        phi[r] = im.phiOfCell[c];
    }
    if (rows > 0) {
        std::vector<double> sum(std::size_t(im.componentCount), 0.0);
        std::vector<int> count(std::size_t(im.componentCount), 0);
        for (int r = 0; r < rows; ++r) {
            sum[std::size_t(im.componentOfRow[std::size_t(r)])] += rhs[r];
            count[std::size_t(im.componentOfRow[std::size_t(r)])] += 1;
        }
        for (int r = 0; r < rows; ++r) {
            const int comp = im.componentOfRow[std::size_t(r)];
            if (im.closedComponents[std::size_t(comp)]) rhs[r] -= sum[std::size_t(comp)] / count[std::size_t(comp)];
        }
        if (im.direct) {
            phi = im.ldlt->solve(rhs);
            report.residual = rhs.norm() > 0 ? (im.matrix * phi - rhs).norm() / rhs.norm() : 0;
        } else {
            im.cg->setTolerance(options.tolerance);
            im.cg->setMaxIterations(options.maxIterations);
            phi = im.cg->solveWithGuess(rhs, phi);
            report.iterations = int(im.cg->iterations());
            report.residual = im.cg->error();
            if (im.cg->info() != Eigen::Success && !(report.residual <= 10 * options.tolerance))
                return Result<ProjectionReport>::failure("fluid: the pressure solve did not converge (relative residual " +
                                                         std::to_string(report.residual) + " after " + std::to_string(report.iterations) +
                                                         " iterations)");
        }
        if (!phi.allFinite()) return Result<ProjectionReport>::failure("fluid: the pressure solve gave non-finite values");
    }

    std::fill(im.phiOfCell.begin(), im.phiOfCell.end(), 0.0);
    for (int r = 0; r < rows; ++r) im.phiOfCell[im.cellOfRow[std::size_t(r)]] = phi[r];

    grid.forEachOpenFace([&](int a, int i, int j, int k, std::size_t fi) {
        if (!grid.touchesFluid(a, i, j, k)) return;
        std::array<int, 3> lo{i, j, k};
        lo[a] -= 1;
        grid.faces(a)[fi] -= (im.phiOfCell[grid.cellIndex(i, j, k)] - im.phiOfCell[grid.cellIndex(lo[0], lo[1], lo[2])]) / h;
    });
    m_pressure.resize(grid.cellCount());
    const double scale = options.density / dt;
    for (std::size_t c = 0; c < m_pressure.size(); ++c) m_pressure[c] = im.phiOfCell[c] * scale;
    report.maxDivergenceAfter = grid.maxAbsDivergence();
    return report;
}

}  // namespace isolab::animation
