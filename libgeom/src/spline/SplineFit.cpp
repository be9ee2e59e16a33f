// Global interpolation and least-squares approximation (SplineFit.h).
#include "isolab/geom/SplineFit.h"

#include <cmath>
#include <string>

#include "isolab/geom/BSplineBasis.h"
#include "spline/DenseSolve.h"

namespace isolab::geom {

namespace {

std::size_t z(int i) { return static_cast<std::size_t>(i); }

Status checkPoints(const std::vector<Point3>& points, int degree) {
    if (degree < 1) return Status::failure("degree: must be at least 1");
    if (points.size() < z(degree) + 1)
        return Status::failure("points: a degree-" + std::to_string(degree) + " fit needs at least " + std::to_string(degree + 1) +
                               " points (it has " + std::to_string(points.size()) + ")");
    for (std::size_t k = 0; k < points.size(); ++k)
        if (!std::isfinite(points[k].x) || !std::isfinite(points[k].y) || !std::isfinite(points[k].z))
            return Status::failure("points[" + std::to_string(k) + "]: is not a finite point");
    return Ok{};
}

/// Rows of basis functions N_{i,p}(u_k) for the given rows, as a dense matrix of n + 1 columns.
void basisRow(const std::vector<double>& U, int p, double u, int columns, double* row) {
    for (int c = 0; c < columns; ++c) row[c] = 0;
    const int span = findSpan(U, p, u);
    double N[64];
    std::vector<double> heap;
    double* out = p < 64 ? N : (heap.resize(z(p) + 1), heap.data());
    basisFunctions(span, u, p, U, out);
    for (int j = 0; j <= p; ++j) row[span - p + j] = out[j];
}

}  // namespace

Result<std::vector<double>> fitParameters(const std::vector<Point3>& points, Parameterisation parameterisation) {
    if (auto ok = checkPoints(points, 1); !ok) return Result<std::vector<double>>::failureFrom(ok);
    std::vector<double> u(points.size(), 0.0);
    for (std::size_t k = 1; k < points.size(); ++k) {
        const double d = distance(points[k], points[k - 1]);
        if (parameterisation != Parameterisation::Uniform && d == 0)
            return Result<std::vector<double>>::failure("points[" + std::to_string(k) + "]: repeats the point before it");
        u[k] = u[k - 1] + (parameterisation == Parameterisation::Uniform ? 1.0
                           : parameterisation == Parameterisation::ChordLength ? d
                                                                                : std::sqrt(d));
    }
    const double total = u.back();
    for (auto& t : u) t /= total;
    u.back() = 1;
    return u;
}

Result<NurbsCurve> interpolateCurve(const std::vector<Point3>& points, int degree, Parameterisation parameterisation) {
    if (auto ok = checkPoints(points, degree); !ok) return Result<NurbsCurve>::failureFrom(ok);
    auto u = fitParameters(points, parameterisation);
    if (!u) return Result<NurbsCurve>::failureFrom(u);
    return interpolateCurve(points, degree, *u);
}

Result<NurbsCurve> interpolateCurve(const std::vector<Point3>& points, int degree, const std::vector<double>& u) {
    if (auto ok = checkPoints(points, degree); !ok) return Result<NurbsCurve>::failureFrom(ok);
    if (u.size() != points.size()) return Result<NurbsCurve>::failure("parameters: needs one per point");
    for (std::size_t k = 1; k < u.size(); ++k)
        if (!(u[k] > u[k - 1]) || !std::isfinite(u[k])) return Result<NurbsCurve>::failure("parameters[" + std::to_string(k) + "]: must increase");
    const int n = static_cast<int>(points.size()) - 1, p = degree;
    // Knots by averaging (eq. 9.8).
    std::vector<double> U(z(n + p + 2));
    for (int k = 0; k <= p; ++k) {
        U[z(k)] = u.front();
        U[z(n + 1 + k)] = u.back();
    }
    for (int j = 1; j <= n - p; ++j) {
        double s = 0;
        for (int i = j; i < j + p; ++i) s += u[z(i)];
        U[z(j + p)] = s / p;
    }
    const int N = n + 1;
    std::vector<double> A(z(N) * z(N)), B(z(N) * 3);
    for (int k = 0; k <= n; ++k) {
        basisRow(U, p, u[z(k)], N, &A[z(k) * z(N)]);
        B[z(3 * k)] = points[z(k)].x;
        B[z(3 * k + 1)] = points[z(k)].y;
        B[z(3 * k + 2)] = points[z(k)].z;
    }
    if (!detail::solveSquare(std::move(A), N, B, 3)) return Result<NurbsCurve>::failure("points: the interpolation system is singular");
    std::vector<Point3> P(z(N));
    for (int i = 0; i < N; ++i) P[z(i)] = {B[z(3 * i)], B[z(3 * i + 1)], B[z(3 * i + 2)]};
    return bsplineCurve(p, std::move(P), std::move(U));
}

Result<NurbsCurve> approximateCurve(const std::vector<Point3>& points, int degree, int controlPoints, Parameterisation parameterisation) {
    if (auto ok = checkPoints(points, degree); !ok) return Result<NurbsCurve>::failureFrom(ok);
    const int m = static_cast<int>(points.size()) - 1, p = degree, n = controlPoints - 1;
    if (controlPoints <= degree || controlPoints > m + 1)
        return Result<NurbsCurve>::failure("control_points: must be in [" + std::to_string(degree + 1) + ", " + std::to_string(m + 1) +
                                           "] (it is " + std::to_string(controlPoints) + ")");
    if (n == m) return interpolateCurve(points, degree, parameterisation);
    auto uk = fitParameters(points, parameterisation);
    if (!uk) return Result<NurbsCurve>::failureFrom(uk);
    const auto& u = *uk;
    // Knots by eq. 9.69: every span holds data parameters, so the system has full rank.
    std::vector<double> U(z(n + p + 2));
    for (int k = 0; k <= p; ++k) {
        U[z(k)] = 0;
        U[z(n + 1 + k)] = 1;
    }
    const double d = double(m + 1) / double(n - p + 1);
    for (int j = 1; j <= n - p; ++j) {
        const int i = static_cast<int>(j * d);
        const double alpha = j * d - i;
        U[z(p + j)] = (1 - alpha) * u[z(i - 1)] + alpha * u[z(i)];
    }
    std::vector<Point3> P(z(n + 1));
    P.front() = points.front();
    P.back() = points.back();
    const int rows = m - 1, cols = n - 1;
    if (cols > 0) {
        std::vector<double> A(z(rows) * z(cols)), B(z(rows) * 3);
        std::vector<double> row(z(n + 1));
        for (int k = 1; k < m; ++k) {
            basisRow(U, p, u[z(k)], n + 1, row.data());
            for (int i = 1; i < n; ++i) A[z(k - 1) * z(cols) + z(i - 1)] = row[z(i)];
            // R_k = Q_k − N_0(u_k) Q_0 − N_n(u_k) Q_m (eq. 9.63)
            const Vector3 r = points[z(k)].fromOrigin() - points.front().fromOrigin() * row[0] - points.back().fromOrigin() * row[z(n)];
            B[z(3 * (k - 1))] = r.x;
            B[z(3 * (k - 1) + 1)] = r.y;
            B[z(3 * (k - 1) + 2)] = r.z;
        }
        if (!detail::solveLeastSquares(std::move(A), rows, cols, B, 3))
            return Result<NurbsCurve>::failure("points: the least-squares system is rank deficient (too few distinct points per span)");
        for (int i = 1; i < n; ++i) P[z(i)] = {B[z(3 * (i - 1))], B[z(3 * (i - 1) + 1)], B[z(3 * (i - 1) + 2)]};
    }
    return bsplineCurve(p, std::move(P), std::move(U));
}

}  // namespace isolab::geom
