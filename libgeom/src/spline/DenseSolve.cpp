// Dense LU and Householder QR (DenseSolve.h).
#include "spline/DenseSolve.h"

#include <algorithm>
#include <cmath>

namespace isolab::geom::detail {

namespace {
std::size_t at(int r, int c, int cols) { return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c); }
}  // namespace

bool solveSquare(std::vector<double> A, int n, std::vector<double>& B, int k) {
    double norm = 0;
    for (double a : A) norm = std::max(norm, std::abs(a));
    for (int c = 0; c < n; ++c) {
        int pivot = c;
        for (int r = c + 1; r < n; ++r)
            if (std::abs(A[at(r, c, n)]) > std::abs(A[at(pivot, c, n)])) pivot = r;
        if (!(std::abs(A[at(pivot, c, n)]) > 1e-14 * norm)) return false;
        if (pivot != c) {
            for (int j = 0; j < n; ++j) std::swap(A[at(c, j, n)], A[at(pivot, j, n)]);
            for (int j = 0; j < k; ++j) std::swap(B[at(c, j, k)], B[at(pivot, j, k)]);
        }
        for (int r = c + 1; r < n; ++r) {
            const double f = A[at(r, c, n)] / A[at(c, c, n)];
            if (f == 0) continue;
            for (int j = c; j < n; ++j) A[at(r, j, n)] -= f * A[at(c, j, n)];
            for (int j = 0; j < k; ++j) B[at(r, j, k)] -= f * B[at(c, j, k)];
        }
    }
    for (int r = n - 1; r >= 0; --r)
        for (int j = 0; j < k; ++j) {
            double s = B[at(r, j, k)];
            for (int c = r + 1; c < n; ++c) s -= A[at(r, c, n)] * B[at(c, j, k)];
            B[at(r, j, k)] = s / A[at(r, r, n)];
        }
    return true;
}

bool solveLeastSquares(std::vector<double> A, int rows, int cols, std::vector<double>& B, int k) {
    double norm = 0;
    for (double a : A) norm = std::max(norm, std::abs(a));
    std::vector<double> diag(static_cast<std::size_t>(cols));
    for (int c = 0; c < cols; ++c) {
        // Householder reflection zeroing column c below the diagonal, applied to A and B.
        double s = 0;
        for (int r = c; r < rows; ++r) s += A[at(r, c, cols)] * A[at(r, c, cols)];
        const double alpha = A[at(c, c, cols)] > 0 ? -std::sqrt(s) : std::sqrt(s);
        if (!(std::abs(alpha) > 1e-13 * norm)) return false;
        diag[static_cast<std::size_t>(c)] = alpha;
        A[at(c, c, cols)] -= alpha;  // v = x − alpha e1, stored in column c
        double vv = 0;
        for (int r = c; r < rows; ++r) vv += A[at(r, c, cols)] * A[at(r, c, cols)];
        if (vv == 0) continue;
        for (int j = c + 1; j < cols; ++j) {
            double d = 0;
            for (int r = c; r < rows; ++r) d += A[at(r, c, cols)] * A[at(r, j, cols)];
            d *= 2 / vv;
            for (int r = c; r < rows; ++r) A[at(r, j, cols)] -= d * A[at(r, c, cols)];
        }
        for (int j = 0; j < k; ++j) {
            double d = 0;
            for (int r = c; r < rows; ++r) d += A[at(r, c, cols)] * B[at(r, j, k)];
            d *= 2 / vv;
            for (int r = c; r < rows; ++r) B[at(r, j, k)] -= d * A[at(r, c, cols)];
        }
    }
    // R x = Q^T b: R's diagonal is diag, above it A's upper triangle.
    for (int r = cols - 1; r >= 0; --r)
        for (int j = 0; j < k; ++j) {
            double s = B[at(r, j, k)];
            for (int c = r + 1; c < cols; ++c) s -= A[at(r, c, cols)] * B[at(c, j, k)];
            B[at(r, j, k)] = s / diag[static_cast<std::size_t>(r)];
        }
    B.resize(static_cast<std::size_t>(cols) * static_cast<std::size_t>(k));
    return true;
}

}  // namespace isolab::geom::detail
