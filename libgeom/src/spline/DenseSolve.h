#pragma once
// Small dense solvers for the spline fits (Eigen is not a dependency): LU with partial pivoting
// for the square interpolation systems, Householder QR for least squares (no normal equations,
// whose condition number is the square of the matrix's).
#include <vector>

namespace isolab::geom::detail {

/// Solves A X = B for X (A: n x n row-major, B: n x k row-major, overwritten with X).
/// @return false when A is singular to working precision.
bool solveSquare(std::vector<double> A, int n, std::vector<double>& B, int k);

/// Minimises |A X − B| (A: rows x cols, rows >= cols, B: rows x k); X (cols x k) replaces B's
/// first cols rows (B is resized). @return false when A is rank deficient.
bool solveLeastSquares(std::vector<double> A, int rows, int cols, std::vector<double>& B, int k);

}  // namespace isolab::geom::detail
