#pragma once
/// @file FluidPoisson.h
/// @brief The pressure projection's linear algebra (internal; Eigen, so not in Fluid.h): the
/// Poisson matrix of a grid's Fluid cells and the preconditioned conjugate gradients that solve it
/// on geom::parallelFor, deterministic on any number of threads. bench_animation times it against
/// Eigen's ConjugateGradient on the same system.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include "Fluid.h"

namespace isolab::animation::detail {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// The discrete Poisson equation Σ_nb (φ_c − φ_nb) = b_c over the Fluid cells of a grid: one row
/// per Fluid cell in cell order, Neumann at solid faces, φ = 0 in Air cells; each closed component
/// (no Air neighbour) has its first row pinned (+1 on the diagonal) so the matrix is definite.
struct PoissonSystem {
    std::vector<int> rowOfCell;          ///< -1 outside Fluid cells
    std::vector<std::size_t> cellOfRow;
    std::vector<int> componentOfRow;
    std::vector<std::uint8_t> closedComponent;  ///< per component: 1 when it has no Air neighbour
    int componentCount = 0;
    SparseMatrix matrix;                 ///< symmetric positive definite, both triangles stored
};

/// Builds the system for the current cell labels of @p grid.
void assemblePoisson(const MacGrid& grid, PoissonSystem& system);

/// The right-hand side −h² ∇·u* per row, with each closed component's mean removed (its
/// compatibility condition). @p threads: workers (0: every core).
void poissonRightHandSide(const MacGrid& grid, const PoissonSystem& system, Eigen::VectorXd& rhs, int threads);

/// Conjugate gradients preconditioned by block-Jacobi incomplete Cholesky: the rows are cut into
/// contiguous blocks (as many as the size asks for, never as the thread count does) and each
/// diagonal block gets its own factor, so the blocks' triangular solves run side by side: the
/// modified incomplete Cholesky MIC(0) of zero fill (Gustafsson 1978; Bridson & Müller-Fischer
/// 2007, section 4.3: the dropped fill, times τ = 0.97, moved onto the diagonal, one number a row),
/// or Eigen's IncompleteCholesky (Lin & Moré 1999, natural order). Matrix-vector products, updates
/// and dot products run on fixed chunks; the dot products add their chunks in order.
class BlockIcConjugateGradient {
public:
    BlockIcConjugateGradient();
    ~BlockIcConjugateGradient();
    BlockIcConjugateGradient(BlockIcConjugateGradient&&) noexcept;
    BlockIcConjugateGradient& operator=(BlockIcConjugateGradient&&) noexcept;

    enum class Factor : std::uint8_t { ModifiedIncompleteCholesky, EigenIncompleteCholesky };

    /// Factorises the blocks of @p matrix (kept by reference: it must outlive the solver), one
    /// block a task on up to @p threads workers. @return false if a block's factorisation fails.
    bool compute(const SparseMatrix& matrix, int threads, Factor factor = Factor::ModifiedIncompleteCholesky);

    struct Report {
        int iterations = 0;
        double residual = 0;  ///< |b − Ax| / |b|
        bool converged = false;
    };
    /// Solves Ax = b from the guess in @p x until |b − Ax| < tolerance·|b| or maxIterations.
    Report solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int maxIterations, int threads) const;

    int blockCount() const { return int(m_blocks.size()); }

private:
    using EigenFactor = Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>;
    struct Block {
        Eigen::Index begin = 0, size = 0;
        std::unique_ptr<EigenFactor> eigen;  // EigenIncompleteCholesky only
    };
    bool factorMic(const Block& block);
    void applyMic(const Block& block, const Eigen::VectorXd& r, Eigen::VectorXd& z) const;
    void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z, int threads) const;
    const SparseMatrix* m_matrix = nullptr;
    std::vector<Block> m_blocks;
    Factor m_factor = Factor::ModifiedIncompleteCholesky;
    std::vector<double> m_precon;  // MIC(0): 1/sqrt(e) per row
    // MIC(0)'s triangular factors without the matrix's branches: per row, the in-block neighbours
    // below (A_rc·p_c) and above (A_mr·p_r), contiguous, so a solve streams them.
    std::vector<std::int64_t> m_lowerStart, m_upperStart;
    std::vector<int> m_lowerIndex, m_upperIndex;
    std::vector<double> m_lowerValue, m_upperValue;
};

/// Backward-Euler viscosity (I − νΔt∇²) u_new = u per velocity component (FluidViscosity.cpp),
/// the matrices and their preconditioners kept while νΔt/h² and the solid cells stay the same.
class ImplicitViscosity {
public:
    /// Diffuses the open faces of @p grid over dt (CG to the relative residual @p tolerance).
    Status diffuse(MacGrid& grid, double viscosity, double dt, double tolerance, int threads);

private:
    struct Axis {
        std::vector<int> rowOfFace;  // -1 for solid faces
        std::vector<std::size_t> faceOfRow;
        Eigen::VectorXd wallRhs;     // the moving no-slip walls' ghost terms
        SparseMatrix matrix;
        BlockIcConjugateGradient cg;
    };
    bool build(const MacGrid& grid, int axis, double alpha, int threads);
    std::array<Axis, 3> m_axes;  // never moved: each cg points at its matrix
    double m_alpha = -1;
    std::vector<CellType> m_labels;
};

}  // namespace isolab::animation::detail
