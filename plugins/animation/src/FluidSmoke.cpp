// Smoke on the stable-fluids solver (Fedkiw, Stam & Jensen 2001, "Visual simulation of smoke"):
// a source held at a density, temperature and inflow velocity, buoyancy from the density and the
// temperature, and vorticity confinement. Every loop writes only what its own face or cell owns.
#include "Fluid.h"
#include "FluidParallel.h"

#include <cmath>

namespace isolab::animation::detail {

namespace {

/// The cells on the two sides of an open face (both inside the grid: open faces are not walls).
std::array<std::size_t, 2> faceCells(const MacGrid& grid, int axis, int i, int j, int k) {
    std::array<int, 3> lo{i, j, k};
    lo[axis] -= 1;
    return {grid.cellIndex(lo[0], lo[1], lo[2]), grid.cellIndex(i, j, k)};
}

}  // namespace

void applySource(MacGrid& grid, const FluidSource& source, std::vector<double>& dye, std::vector<double>& temperature, int threads) {
    grid.forEachCellParallel(threads, [&](int, int, int, std::size_t c) {
        if (!source.cells[c] || grid.cellTypes()[c] == CellType::Solid) return;
        dye[c] = source.dye;
        temperature[c] = source.temperature;
    });
    if (!source.velocity) return;
    const geom::Vector3 velocity = *source.velocity;
    grid.forEachOpenFaceParallel(threads, [&](int a, int i, int j, int k, std::size_t fi) {
        const auto [lo, hi] = faceCells(grid, a, i, j, k);
        if (source.cells[lo] || source.cells[hi]) grid.faces(a)[fi] = velocity[a];
    });
}

void addSmokeForces(MacGrid& grid, const SmokeForces& forces, const std::vector<double>& dye, const std::vector<double>& temperature, double dt,
                    int threads) {
    const geom::Vector3& alpha = forces.densityAcceleration;
    const geom::Vector3& beta = forces.temperatureAcceleration;
    if (alpha.x != 0 || alpha.y != 0 || alpha.z != 0 || beta.x != 0 || beta.y != 0 || beta.z != 0)
        grid.forEachOpenFaceParallel(threads, [&](int a, int i, int j, int k, std::size_t fi) {
            const auto [lo, hi] = faceCells(grid, a, i, j, k);
            grid.faces(a)[fi] += dt * (alpha[a] * 0.5 * (dye[lo] + dye[hi]) + beta[a] * 0.5 * (temperature[lo] + temperature[hi]));
        });
    if (forces.vorticityConfinement <= 0) return;

    // ω at cell centres by central differences of the cell-centred velocity, then N = ∇|ω| / |∇|ω||
    // and f = ε h (N × ω), both on interior non-solid cells (one cell in from the walls); the face
    // force is the mean of its two cells'.
    const double h = grid.cellSize();
    const bool flat = grid.is2D();
    const std::size_t n = grid.cellCount();
    std::vector<geom::Vector3> centre(n), omega(n, {0, 0, 0}), force(n, {0, 0, 0});
    std::vector<double> magnitude(n, 0.0);
    grid.forEachCellParallel(threads, [&](int i, int j, int k, std::size_t c) {
        centre[c] = {0.5 * (grid.face(0, i, j, k) + grid.face(0, i + 1, j, k)), 0.5 * (grid.face(1, i, j, k) + grid.face(1, i, j + 1, k)),
                     flat ? 0.0 : 0.5 * (grid.face(2, i, j, k) + grid.face(2, i, j, k + 1))};
    });
    auto interior = [&](int i, int j, int k) {
        return i > 0 && j > 0 && i + 1 < grid.nx() && j + 1 < grid.ny() && (flat || (k > 0 && k + 1 < grid.nz())) &&
               grid.cellType(i, j, k) != CellType::Solid;
    };
    const std::size_t sy = std::size_t(grid.nx()), sz = std::size_t(grid.nx()) * std::size_t(grid.ny());
    grid.forEachCellParallel(threads, [&](int i, int j, int k, std::size_t c) {
        if (!interior(i, j, k)) return;
        const auto dx = (centre[c + 1] - centre[c - 1]) / (2 * h), dy = (centre[c + sy] - centre[c - sy]) / (2 * h);
        const auto dz = flat ? geom::Vector3{0, 0, 0} : (centre[c + sz] - centre[c - sz]) / (2 * h);
        omega[c] = {dy.z - dz.y, dz.x - dx.z, dx.y - dy.x};
        magnitude[c] = geom::length(omega[c]);
    });
    const double epsilon = forces.vorticityConfinement;
    grid.forEachCellParallel(threads, [&](int i, int j, int k, std::size_t c) {
        if (!interior(i, j, k)) return;
        const geom::Vector3 gradient{(magnitude[c + 1] - magnitude[c - 1]) / (2 * h), (magnitude[c + sy] - magnitude[c - sy]) / (2 * h),
                                     flat ? 0.0 : (magnitude[c + sz] - magnitude[c - sz]) / (2 * h)};
        const double length = geom::length(gradient);
        if (!(length > 1e-12)) return;
        force[c] = geom::cross(gradient / length, omega[c]) * (epsilon * h);
    });
    grid.forEachOpenFaceParallel(threads, [&](int a, int i, int j, int k, std::size_t fi) {
        const auto [lo, hi] = faceCells(grid, a, i, j, k);
        grid.faces(a)[fi] += dt * 0.5 * (force[lo][a] + force[hi][a]);
    });
}

}  // namespace isolab::animation::detail
