// Pressure projection on the MAC grid (Bridson & Müller-Fischer 2007, section 4): the discrete
// Poisson equation over Fluid cells with Neumann conditions at solid faces and p = 0 in Air cells
// (the ghost-fluid free surface of order one), solved by Eigen's SimplicialLDLT (factorised once per
// set of cell labels, serial) or by our conjugate gradients with a block-Jacobi incomplete Cholesky
// preconditioner on geom::parallelFor (FluidPoisson.h).
#include "FluidPoisson.h"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>

#include "FluidParallel.h"

namespace isolab::animation {

using detail::SparseMatrix;

struct PressureProjector::Impl {
    std::vector<CellType> labels;     // the labels the matrix was built for
    std::array<int, 3> dims{0, 0, 0};
    bool direct = false;
    detail::PoissonSystem system;
    std::unique_ptr<Eigen::SimplicialLDLT<SparseMatrix>> ldlt;
    std::unique_ptr<detail::BlockIcConjugateGradient> cg;
    std::vector<double> phiOfCell;    // the last solution, per cell, to warm-start CG

    bool build(const MacGrid& grid, bool useDirect, int threads, std::string& error);
};

namespace {

constexpr std::array<std::array<int, 3>, 6> neighbourSteps{{{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}}};

/// Rows per preconditioner block at least, and blocks at most: a block's triangular solves are
/// serial, so there must be a few for the workers, but each cut drops couplings and costs CG
/// iterations. Fixed by the matrix size alone, so the iterates do not depend on the thread count.
constexpr Eigen::Index kMinBlockRows = 32768;
constexpr Eigen::Index kMaxBlocks = 16;

}  // namespace

namespace detail {

void assemblePoisson(const MacGrid& grid, PoissonSystem& system) {
    const int nx = grid.nx(), ny = grid.ny();
    const int neighbours = 2 * grid.dimension();
    const auto& labels = grid.cellTypes();
    system.rowOfCell.assign(grid.cellCount(), -1);
    system.cellOfRow.clear();
    for (std::size_t c = 0; c < labels.size(); ++c)
        if (labels[c] == CellType::Fluid) {
            system.rowOfCell[c] = int(system.cellOfRow.size());
            system.cellOfRow.push_back(c);
        }
    const int rows = int(system.cellOfRow.size());
    auto cellIjk = [&](std::size_t c) {
        return std::array<int, 3>{int(c % std::size_t(nx)), int((c / std::size_t(nx)) % std::size_t(ny)), int(c / (std::size_t(nx) * std::size_t(ny)))};
    };

    // Connected components of Fluid cells; a component without an Air neighbour is closed (pure
    // Neumann: the pressure is fixed up to a constant, which the pinned first cell removes).
    system.componentOfRow.assign(std::size_t(rows), -1);
    system.closedComponent.clear();
    system.componentCount = 0;
    std::vector<int> stack;
    std::vector<int> pinnedRows;
    for (int r0 = 0; r0 < rows; ++r0) {
        if (system.componentOfRow[std::size_t(r0)] >= 0) continue;
        const int comp = system.componentCount++;
        bool open = false;
        system.componentOfRow[std::size_t(r0)] = comp;
        stack.assign(1, r0);
        while (!stack.empty()) {
            const int r = stack.back();
            stack.pop_back();
            const auto ijk = cellIjk(system.cellOfRow[std::size_t(r)]);
            for (int n = 0; n < neighbours; ++n) {
                const int i = ijk[0] + neighbourSteps[std::size_t(n)][0], j = ijk[1] + neighbourSteps[std::size_t(n)][1],
                          k = ijk[2] + neighbourSteps[std::size_t(n)][2];
                if (grid.isSolid(i, j, k)) continue;
                const std::size_t c = grid.cellIndex(i, j, k);
                if (labels[c] == CellType::Air) { open = true; continue; }
                const int rn = system.rowOfCell[c];
                if (system.componentOfRow[std::size_t(rn)] < 0) {
                    system.componentOfRow[std::size_t(rn)] = comp;
                    stack.push_back(rn);
                }
            }
        }
        system.closedComponent.push_back(open ? 0 : 1);
        if (!open) pinnedRows.push_back(r0);
    }

    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(std::size_t(rows) * std::size_t(neighbours + 1));
    for (int r = 0; r < rows; ++r) {
        const auto ijk = cellIjk(system.cellOfRow[std::size_t(r)]);
        double diagonal = 0;
        for (int n = 0; n < neighbours; ++n) {
            const int i = ijk[0] + neighbourSteps[std::size_t(n)][0], j = ijk[1] + neighbourSteps[std::size_t(n)][1],
                      k = ijk[2] + neighbourSteps[std::size_t(n)][2];
            if (grid.isSolid(i, j, k)) continue;
            diagonal += 1;
            const int rn = system.rowOfCell[grid.cellIndex(i, j, k)];
            if (rn >= 0) triplets.emplace_back(r, rn, -1.0);
        }
        triplets.emplace_back(r, r, diagonal);
    }
    for (int r : pinnedRows) triplets.emplace_back(r, r, 1.0);
    system.matrix.resize(rows, rows);
    system.matrix.setFromTriplets(triplets.begin(), triplets.end());
    system.matrix.makeCompressed();
}

void poissonRightHandSide(const MacGrid& grid, const PoissonSystem& system, Eigen::VectorXd& rhs, int threads) {
    const double h = grid.cellSize();
    const Eigen::Index rows = Eigen::Index(system.cellOfRow.size());
    rhs.resize(rows);
    const std::size_t nx = std::size_t(grid.nx()), ny = std::size_t(grid.ny());
    // φ = Δt p / ρ; u_new = u* − ∇φ on every face next to a Fluid cell; Σ over a cell's faces of the
    // new flux is zero ⇔ Σ_nb (φ_c − φ_nb) = −h Σ (u*_out) = −h² ∇·u*.
    forEachChunk(threads, rows, [&](std::int64_t b, std::int64_t e) {
        for (std::int64_t r = b; r < e; ++r) {
            const std::size_t c = system.cellOfRow[std::size_t(r)];
            rhs[r] = -h * h * grid.divergence(int(c % nx), int((c / nx) % ny), int(c / (nx * ny)));
        }
    });
    // One pass in row order: the component sums are the same on any number of threads.
    std::vector<double> sum(std::size_t(system.componentCount), 0.0);
    std::vector<int> count(std::size_t(system.componentCount), 0);
    for (Eigen::Index r = 0; r < rows; ++r) {
        sum[std::size_t(system.componentOfRow[std::size_t(r)])] += rhs[r];
        count[std::size_t(system.componentOfRow[std::size_t(r)])] += 1;
    }
    for (Eigen::Index r = 0; r < rows; ++r) {
        const int comp = system.componentOfRow[std::size_t(r)];
        if (system.closedComponent[std::size_t(comp)]) rhs[r] -= sum[std::size_t(comp)] / count[std::size_t(comp)];
    }
}

BlockIcConjugateGradient::BlockIcConjugateGradient() = default;
BlockIcConjugateGradient::~BlockIcConjugateGradient() = default;
BlockIcConjugateGradient::BlockIcConjugateGradient(BlockIcConjugateGradient&&) noexcept = default;
BlockIcConjugateGradient& BlockIcConjugateGradient::operator=(BlockIcConjugateGradient&&) noexcept = default;

bool BlockIcConjugateGradient::compute(const SparseMatrix& matrix, int threads, Factor factor) {
    m_matrix = &matrix;
    m_factor = factor;
    m_blocks.clear();
    const Eigen::Index rows = matrix.rows();
    const Eigen::Index count = std::clamp<Eigen::Index>(rows / kMinBlockRows, 1, kMaxBlocks);
    m_blocks.resize(std::size_t(count));
    for (Eigen::Index b = 0; b < count; ++b) {
        m_blocks[std::size_t(b)].begin = rows * b / count;
        m_blocks[std::size_t(b)].size = rows * (b + 1) / count - rows * b / count;
    }
    m_precon.assign(factor == Factor::ModifiedIncompleteCholesky ? std::size_t(rows) : 0, 0.0);
    std::vector<std::uint8_t> ok(m_blocks.size(), 0);
    // The factorisations are independent: one block a task (the block bounds do not depend on it).
    forEachChunk(threads, std::int64_t(m_blocks.size()), [&](std::int64_t b0, std::int64_t b1) {
        for (std::int64_t b = b0; b < b1; ++b) {
            Block& block = m_blocks[std::size_t(b)];
            if (factor == Factor::ModifiedIncompleteCholesky) {
                ok[std::size_t(b)] = factorMic(block);
                continue;
            }
            const SparseMatrix sub = matrix.block(block.begin, block.begin, block.size, block.size);
            block.eigen = std::make_unique<EigenFactor>();
            block.eigen->compute(sub);
            ok[std::size_t(b)] = block.eigen->info() == Eigen::Success;
        }
    }, 1);
    if (!std::all_of(ok.begin(), ok.end(), [](std::uint8_t v) { return v != 0; })) return false;
    if (factor == Factor::ModifiedIncompleteCholesky) {
        m_lowerStart.assign(std::size_t(rows) + 1, 0);
        m_upperStart.assign(std::size_t(rows) + 1, 0);
        m_lowerIndex.clear(), m_upperIndex.clear(), m_lowerValue.clear(), m_upperValue.clear();
        for (const Block& block : m_blocks)
            for (Eigen::Index r = block.begin; r < block.begin + block.size; ++r) {
                for (SparseMatrix::InnerIterator it(matrix, r); it; ++it) {
                    const Eigen::Index c = it.index();
                    if (c < r && c >= block.begin) {
                        m_lowerIndex.push_back(int(c));
                        m_lowerValue.push_back(it.value() * m_precon[std::size_t(c)]);
                    } else if (c > r && c < block.begin + block.size) {
                        m_upperIndex.push_back(int(c));
                        m_upperValue.push_back(it.value() * m_precon[std::size_t(r)]);
                    }
                }
                m_lowerStart[std::size_t(r) + 1] = std::int64_t(m_lowerIndex.size());
                m_upperStart[std::size_t(r) + 1] = std::int64_t(m_upperIndex.size());
            }
    }
    return true;
}

bool BlockIcConjugateGradient::factorMic(const Block& block) {
    // Bridson & Müller-Fischer's MIC(0) written for any symmetric M-matrix (here the Poisson matrix,
    // rows in cell order, so a cell's lower neighbours come first): e_r = A_rr − Σ_c (A_rc p_c)² −
    // τ Σ_c A_rc p_c² Σ_{m > c, m ≠ r} A_cm over the lower neighbours c of r in the block, and the
    // safety net e_r = A_rr where e_r < σ A_rr.
    constexpr double tau = 0.97, sigma = 0.25;
    const SparseMatrix& A = *m_matrix;
    const Eigen::Index b0 = block.begin, b1 = block.begin + block.size;
    for (Eigen::Index r = b0; r < b1; ++r) {
        double diagonal = 0;
        for (SparseMatrix::InnerIterator it(A, r); it; ++it)
            if (it.index() == r) diagonal = it.value();
        double e = diagonal;
        for (SparseMatrix::InnerIterator it(A, r); it; ++it) {
            const Eigen::Index c = it.index();
            if (c >= r || c < b0) continue;
            const double arc = it.value(), pc = m_precon[std::size_t(c)];
            double others = 0;
            for (SparseMatrix::InnerIterator jt(A, c); jt; ++jt)
                if (jt.index() > c && jt.index() != r && jt.index() < b1) others += jt.value();
            e -= (arc * pc) * (arc * pc) + tau * arc * others * pc * pc;
        }
        if (e < sigma * diagonal) e = diagonal;
        if (!(e > 0) || !std::isfinite(e)) return false;
        m_precon[std::size_t(r)] = 1 / std::sqrt(e);
    }
    return true;
}

void BlockIcConjugateGradient::applyMic(const Block& block, const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
    // L = (E⁻¹ + strictly lower A) E with E = diag(p): solve L q = r forwards, then Lᵀ z = q backwards.
    const Eigen::Index b0 = block.begin, b1 = block.begin + block.size;
    for (Eigen::Index i = b0; i < b1; ++i) {
        double t = r[i];
        for (std::int64_t e = m_lowerStart[std::size_t(i)]; e < m_lowerStart[std::size_t(i) + 1]; ++e)
            t -= m_lowerValue[std::size_t(e)] * z[m_lowerIndex[std::size_t(e)]];
        z[i] = t * m_precon[std::size_t(i)];
    }
    for (Eigen::Index i = b1 - 1; i >= b0; --i) {
        double t = z[i];
        for (std::int64_t e = m_upperStart[std::size_t(i)]; e < m_upperStart[std::size_t(i) + 1]; ++e)
            t -= m_upperValue[std::size_t(e)] * z[m_upperIndex[std::size_t(e)]];
        z[i] = t * m_precon[std::size_t(i)];
    }
}

void BlockIcConjugateGradient::precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z, int threads) const {
    forEachChunk(threads, std::int64_t(m_blocks.size()), [&](std::int64_t b0, std::int64_t b1) {
        for (std::int64_t b = b0; b < b1; ++b) {
            const Block& block = m_blocks[std::size_t(b)];
            if (m_factor == Factor::ModifiedIncompleteCholesky) applyMic(block, r, z);
            else z.segment(block.begin, block.size) = block.eigen->solve(r.segment(block.begin, block.size));
        }
    }, 1);
}

BlockIcConjugateGradient::Report BlockIcConjugateGradient::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int maxIterations,
                                                                 int threads) const {
    // Hestenes & Stiefel's preconditioned CG as Eigen's conjugate_gradient() has it (the same stop:
    // |r|² < tolerance²·|b|²), with the loops fused so that each pass over the vectors does one
    // chunked product or update and its dot product.
    const SparseMatrix& A = *m_matrix;
    const std::int64_t n = A.rows();
    Report report;
    // The matrix is symmetric: column i is row i, so y_i is a dot product of column i with x.
    auto multiplyDot = [&](const Eigen::VectorXd& v, Eigen::VectorXd& y) {
        return sumOverChunks(threads, n, [&](std::int64_t b0, std::int64_t b1) {
            double dot = 0;
            for (std::int64_t i = b0; i < b1; ++i) {
                double s = 0;
                for (SparseMatrix::InnerIterator it(A, Eigen::Index(i)); it; ++it) s += it.value() * v[it.index()];
                y[i] = s;
                dot += s * v[i];
            }
            return dot;
        });
    };
    auto dot = [&](const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
        return sumOverChunks(threads, n, [&](std::int64_t b0, std::int64_t b1) {
            double s = 0;
            for (std::int64_t i = b0; i < b1; ++i) s += u[i] * v[i];
            return s;
        });
    };
    const double rhsNorm2 = dot(b, b);
    if (rhsNorm2 == 0) {
        x.setZero();
        report.converged = true;
        return report;
    }
    const double threshold = std::max(tolerance * tolerance * rhsNorm2, std::numeric_limits<double>::min());
    Eigen::VectorXd r(n), p(n), z(n), q(n);
    multiplyDot(x, q);
    forEachChunk(threads, n, [&](std::int64_t b0, std::int64_t b1) {
        for (std::int64_t i = b0; i < b1; ++i) r[i] = b[i] - q[i];
    });
    double residualNorm2 = dot(r, r);
    if (residualNorm2 < threshold) {
        report.residual = std::sqrt(residualNorm2 / rhsNorm2);
        report.converged = true;
        return report;
    }
    precondition(r, p, threads);
    double absNew = dot(r, p);
    int i = 0;
    while (i < maxIterations) {
        const double alpha = absNew / multiplyDot(p, q);
        residualNorm2 = sumOverChunks(threads, n, [&](std::int64_t b0, std::int64_t b1) {
            double s = 0;
            for (std::int64_t k = b0; k < b1; ++k) {
                x[k] += alpha * p[k];
                r[k] -= alpha * q[k];
                s += r[k] * r[k];
            }
            return s;
        });
        ++i;
        if (residualNorm2 < threshold) break;
        precondition(r, z, threads);
        const double absOld = absNew;
        absNew = dot(r, z);
        const double beta = absNew / absOld;
        forEachChunk(threads, n, [&](std::int64_t b0, std::int64_t b1) {
            for (std::int64_t k = b0; k < b1; ++k) p[k] = z[k] + beta * p[k];
        });
    }
    report.iterations = i;
    report.residual = std::sqrt(residualNorm2 / rhsNorm2);
    report.converged = residualNorm2 < threshold;
    return report;
}

}  // namespace detail

bool PressureProjector::Impl::build(const MacGrid& grid, bool useDirect, int threads, std::string& error) {
    labels = grid.cellTypes();
    dims = {grid.nx(), grid.ny(), grid.nz()};
    direct = useDirect;
    detail::assemblePoisson(grid, system);
    ldlt.reset();
    cg.reset();
    if (system.cellOfRow.empty()) return true;
    if (direct) {
        ldlt = std::make_unique<Eigen::SimplicialLDLT<SparseMatrix>>();
        ldlt->compute(system.matrix);
        if (ldlt->info() != Eigen::Success) {
            error = "fluid: the pressure matrix could not be factorised";
            return false;
        }
    } else {
        cg = std::make_unique<detail::BlockIcConjugateGradient>();
        if (!cg->compute(system.matrix, threads)) {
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
    const int threads = options.threads;
    ProjectionReport report;
    grid.enforceSolidFaces(threads);
    report.maxDivergenceBefore = grid.maxAbsDivergence(threads);

    const bool useDirect = options.solver == PressureSolver::Direct || (options.solver == PressureSolver::Auto && grid.is2D());
    const std::array<int, 3> dims{grid.nx(), grid.ny(), grid.nz()};
    if (im.labels == grid.cellTypes() && im.dims == dims && im.direct == useDirect && (im.ldlt || im.cg || im.system.cellOfRow.empty())) {
        report.reusedFactorisation = true;
    } else {
        std::string error;
        if (!im.build(grid, useDirect, threads, error)) {
            im.labels.clear();
            return Result<ProjectionReport>::failure(error);
        }
    }
    if (im.phiOfCell.size() != grid.cellCount()) im.phiOfCell.assign(grid.cellCount(), 0.0);

    const double h = grid.cellSize();
    const detail::PoissonSystem& system = im.system;
    const std::int64_t rows = std::int64_t(system.cellOfRow.size());
    Eigen::VectorXd rhs, phi(rows);
    if (rows > 0) {
        detail::poissonRightHandSide(grid, system, rhs, threads);
        for (std::int64_t r = 0; r < rows; ++r) phi[r] = im.phiOfCell[system.cellOfRow[std::size_t(r)]];
        if (im.direct) {
            phi = im.ldlt->solve(rhs);
            report.residual = rhs.norm() > 0 ? (system.matrix * phi - rhs).norm() / rhs.norm() : 0;
        } else {
            const auto solved = im.cg->solve(rhs, phi, options.tolerance, options.maxIterations, threads);
            report.iterations = solved.iterations;
            report.residual = solved.residual;
            if (!solved.converged && !(report.residual <= 10 * options.tolerance))
                return Result<ProjectionReport>::failure("fluid: the pressure solve did not converge (relative residual " +
                                                         std::to_string(report.residual) + " after " + std::to_string(report.iterations) +
                                                         " iterations)");
        }
        if (!phi.allFinite()) return Result<ProjectionReport>::failure("fluid: the pressure solve gave non-finite values");
    }

    std::fill(im.phiOfCell.begin(), im.phiOfCell.end(), 0.0);
    detail::forEachChunk(threads, rows, [&](std::int64_t b, std::int64_t e) {
        for (std::int64_t r = b; r < e; ++r) im.phiOfCell[system.cellOfRow[std::size_t(r)]] = phi[r];
    });

    grid.forEachOpenFaceParallel(threads, [&](int a, int i, int j, int k, std::size_t fi) {
        if (!grid.touchesFluid(a, i, j, k)) return;
        std::array<int, 3> lo{i, j, k};
        lo[a] -= 1;
        grid.faces(a)[fi] -= (im.phiOfCell[grid.cellIndex(i, j, k)] - im.phiOfCell[grid.cellIndex(lo[0], lo[1], lo[2])]) / h;
    });
    m_pressure.resize(grid.cellCount());
    const double scale = options.density / dt;
    detail::forEachChunk(threads, std::int64_t(m_pressure.size()), [&](std::int64_t b, std::int64_t e) {
        for (std::int64_t c = b; c < e; ++c) m_pressure[std::size_t(c)] = im.phiOfCell[std::size_t(c)] * scale;
    });
    report.maxDivergenceAfter = grid.maxAbsDivergence(threads);
    return report;
}

}  // namespace isolab::animation
