// Implicit viscosity (Bridson & Müller-Fischer 2007, section 8; Stam 1999, "diffuse"): backward
// Euler (I − νΔt∇²) u_new = u on each velocity component's open faces, unconditionally stable, so a
// viscous fluid needs no sub-cycles. The walls enter as the explicit step's ghosts do: a no-slip
// ghost 2·u_wall − u moves its term onto the diagonal and the right-hand side, a free-slip ghost
// (equal to u) drops out; solid faces are fixed at zero. Solved by the projection's conjugate
// gradients (FluidPoisson.h), so it runs on every core with the same bits.
#include "FluidPoisson.h"

#include <cmath>

#include "FluidParallel.h"

namespace isolab::animation::detail {

Status ImplicitViscosity::diffuse(MacGrid& grid, double viscosity, double dt, double tolerance, int threads) {
    if (viscosity <= 0) return Ok{};
    const double h = grid.cellSize();
    const double alpha = viscosity * dt / (h * h);
    const int dims = grid.dimension();
    // The matrices depend on α and the solid cells only: assembled and factorised again when either changes.
    const bool rebuild = alpha != m_alpha || grid.cellTypes() != m_labels;
    m_alpha = alpha;
    m_labels = grid.cellTypes();
    for (int a = 0; a < dims; ++a) {
        Axis& axis = m_axes[std::size_t(a)];
        if (rebuild && !build(grid, a, alpha, threads)) return Status::failure("fluid: the viscosity matrix's incomplete Cholesky failed");
        const Eigen::Index rows = Eigen::Index(axis.faceOfRow.size());
        if (rows == 0) continue;
        auto& faces = grid.faces(a);
        Eigen::VectorXd rhs(rows), u(rows);
        forEachChunk(threads, rows, [&](std::int64_t r0, std::int64_t r1) {
            for (std::int64_t r = r0; r < r1; ++r) u[r] = faces[axis.faceOfRow[std::size_t(r)]], rhs[r] = u[r] + axis.wallRhs[r];
        });
        const auto solved = axis.cg.solve(rhs, u, tolerance, 1000, threads);
        if (!solved.converged && !(solved.residual <= 10 * tolerance)) {
            m_alpha = -1;
            return Status::failure("fluid: the implicit viscosity solve did not converge (relative residual " + std::to_string(solved.residual) + ")");
        }
        forEachChunk(threads, rows, [&](std::int64_t r0, std::int64_t r1) {
            for (std::int64_t r = r0; r < r1; ++r) faces[axis.faceOfRow[std::size_t(r)]] = u[r];
        });
    }
    return Ok{};
}

bool ImplicitViscosity::build(const MacGrid& grid, int a, double alpha, int threads) {
    Axis& axis = m_axes[std::size_t(a)];
    const int dims = grid.dimension();
    const auto d = grid.faceDims(a);
    axis.rowOfFace.assign(grid.faces(a).size(), -1);
    axis.faceOfRow.clear();
    grid.forEachOpenFace([&](int faceAxis, int, int, int, std::size_t fi) {
        if (faceAxis != a) return;
        axis.rowOfFace[fi] = int(axis.faceOfRow.size());
        axis.faceOfRow.push_back(fi);
    });
    const Eigen::Index rows = Eigen::Index(axis.faceOfRow.size());
    axis.wallRhs = Eigen::VectorXd::Zero(rows);
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(std::size_t(rows) * std::size_t(2 * dims + 1));
    for (Eigen::Index r = 0; r < rows; ++r) {
        const std::size_t fi = axis.faceOfRow[std::size_t(r)];
        const int i = int(fi % std::size_t(d[0])), j = int((fi / std::size_t(d[0])) % std::size_t(d[1])), k = int(fi / (std::size_t(d[0]) * std::size_t(d[1])));
        double diagonal = 1;
        for (int b = 0; b < dims; ++b)
            for (int side = -1; side <= 1; side += 2) {
                std::array<int, 3> n{i, j, k};
                n[b] += side;
                if (n[b] < 0 || n[b] >= d[b]) {
                    // Beyond a wall across the component (along it, the neighbour of an open face
                    // is always a face of the grid): the wall's ghost.
                    const WallCondition& wall = grid.spec().walls[std::size_t(2 * b + (side > 0 ? 1 : 0))];
                    if (wall.type == WallType::NoSlip) diagonal += 2 * alpha, axis.wallRhs[r] += 2 * alpha * wall.velocity[a];
                    continue;
                }
                diagonal += alpha;
                const int neighbour = axis.rowOfFace[grid.faceIndex(a, n[0], n[1], n[2])];
                if (neighbour >= 0) triplets.emplace_back(r, neighbour, -alpha);  // a solid neighbour is a known zero
            }
        triplets.emplace_back(r, r, diagonal);
    }
    axis.matrix.resize(rows, rows);
    axis.matrix.setFromTriplets(triplets.begin(), triplets.end());
    axis.matrix.makeCompressed();
    return rows == 0 || axis.cg.compute(axis.matrix, threads);
}

}  // namespace isolab::animation::detail
