// The staggered MAC grid (Harlow & Welch 1965; Bridson & Müller-Fischer 2007, section 2): storage,
// ghost values at the walls, trilinear sampling, divergence, solid cells; and the step limits shared
// by the solvers.
#include "Fluid.h"
#include "FluidParallel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace isolab::animation {

namespace {

std::string formatBytes(double bytes) {
    char buffer[64];
    if (bytes >= double(1 << 30))
        std::snprintf(buffer, sizeof buffer, "%.1f GiB", bytes / double(1 << 30));
    else if (bytes >= double(1 << 20))
        std::snprintf(buffer, sizeof buffer, "%.1f MiB", bytes / double(1 << 20));
    else
        std::snprintf(buffer, sizeof buffer, "%.1f KiB", bytes / 1024.0);
    return buffer;
}

bool finite3(const geom::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

double estimateFluidMemoryBytes(const std::array<int, 3>& cells, int particlesPerCell) {
    const double n = double(cells[0]) * double(cells[1]) * double(cells[2]);
    // Three face arrays and up to three copies of them in the solvers (advection, FLIP's old grid,
    // the last good state): 4 × 3 × 8 bytes; dye and its copies 3 × 8; labels 1; pressure, the
    // right-hand side, CG's vectors and the index map ~ 8 × 8; the matrix and its preconditioner
    // (7 entries of 12 bytes, twice) ~ 170; smoke's temperature and its copies 24, vorticity
    // confinement's cell fields (centre velocity, ω, force, |ω|) 80; FLIP's slab buffers of
    // particle-to-grid (weights and sums of one axis, up to twice the faces) 32.
    const double perCell = 96 + 24 + 1 + 64 + 170 + 24 + 80 + 32;
    // Particles: position and velocity (48 bytes) and a copy for the last good state.
    return n * perCell + n * double(particlesPerCell) * 96;
}

MacGrid::MacGrid(const FluidGridSpec& spec) : m_spec(spec), m_n(spec.cells) {
    for (int a = 0; a < 3; ++a) {
        m_faceDims[a] = m_n;
        m_faceDims[a][a] += 1;
        m_faces[a].assign(std::size_t(m_faceDims[a][0]) * std::size_t(m_faceDims[a][1]) * std::size_t(m_faceDims[a][2]), 0.0);
    }
    m_types.assign(std::size_t(m_n[0]) * std::size_t(m_n[1]) * std::size_t(m_n[2]), CellType::Fluid);
}

Result<MacGrid> MacGrid::create(const FluidGridSpec& spec) {
    for (int a = 0; a < 3; ++a)
        if (spec.cells[a] < 1)
            return Result<MacGrid>::failure("fluid grid: cell counts must be >= 1, got " + std::to_string(spec.cells[0]) + " x " +
                                            std::to_string(spec.cells[1]) + " x " + std::to_string(spec.cells[2]));
    if (!(spec.cellSize > 0) || !std::isfinite(spec.cellSize))
        return Result<MacGrid>::failure("fluid grid: the cell size h must be positive and finite, got " + std::to_string(spec.cellSize) + " m");
    if (!std::isfinite(spec.origin.x) || !std::isfinite(spec.origin.y) || !std::isfinite(spec.origin.z))
        return Result<MacGrid>::failure("fluid grid: the origin is not finite");
    for (const auto& w : spec.walls)
        if (!finite3(w.velocity)) return Result<MacGrid>::failure("fluid grid: a wall velocity is not finite");
    const double bytes = estimateFluidMemoryBytes(spec.cells);
    if (bytes > double(spec.memoryBudgetBytes))
        return Result<MacGrid>::failure("fluid grid: " + std::to_string(spec.cells[0]) + " x " + std::to_string(spec.cells[1]) + " x " +
                                        std::to_string(spec.cells[2]) + " cells need " + formatBytes(bytes) + ", over the budget of " +
                                        formatBytes(double(spec.memoryBudgetBytes)));
    return MacGrid(spec);
}

geom::Point3 MacGrid::cellCentre(int i, int j, int k) const {
    const double h = m_spec.cellSize;
    return {m_spec.origin.x + (i + 0.5) * h, m_spec.origin.y + (j + 0.5) * h, m_spec.origin.z + (k + 0.5) * h};
}

std::array<int, 3> MacGrid::faceDims(int axis) const { return m_faceDims[axis]; }

double MacGrid::faceWithGhosts(int axis, int i, int j, int k) const {
    std::array<int, 3> idx{i, j, k};
    const auto& d = m_faceDims[axis];
    // The normal index is clamped (the wall face itself); the tangential ones reflect across the wall.
    idx[axis] = std::clamp(idx[axis], 0, d[axis] - 1);
    int ghostAxis = -1, ghostSide = 0;
    for (int a = 0; a < 3; ++a) {
        if (a == axis) continue;
        if (idx[a] < 0) { ghostAxis = a; ghostSide = 0; break; }
        if (idx[a] >= d[a]) { ghostAxis = a; ghostSide = 1; break; }
    }
    if (ghostAxis < 0) return m_faces[axis][faceIndex(axis, idx[0], idx[1], idx[2])];
    idx[ghostAxis] = ghostSide == 0 ? 0 : d[ghostAxis] - 1;
    const double inside = faceWithGhosts(axis, idx[0], idx[1], idx[2]);  // corners: the other axis may still be a ghost
    const WallCondition& wall = m_spec.walls[std::size_t(2 * ghostAxis + ghostSide)];
    if (wall.type == WallType::FreeSlip || (is2D() && ghostAxis == 2)) return inside;
    return 2 * wall.velocity[axis] - inside;
}

bool MacGrid::isSolid(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i >= m_n[0] || j >= m_n[1] || k >= m_n[2]) return true;
    return m_types[cellIndex(i, j, k)] == CellType::Solid;
}

bool MacGrid::isSolidFace(int axis, int i, int j, int k) const {
    std::array<int, 3> lo{i, j, k};
    lo[axis] -= 1;
    return isSolid(lo[0], lo[1], lo[2]) || isSolid(i, j, k);
}

bool MacGrid::touchesFluid(int axis, int i, int j, int k) const {
    std::array<int, 3> lo{i, j, k};
    lo[axis] -= 1;
    return m_types[cellIndex(lo[0], lo[1], lo[2])] == CellType::Fluid || m_types[cellIndex(i, j, k)] == CellType::Fluid;
}

Status MacGrid::setSolidMask(std::span<const std::uint8_t> mask) {
    if (mask.size() != m_types.size())
        return Status::failure("fluid grid: the solid mask has " + std::to_string(mask.size()) + " entries, the grid " +
                               std::to_string(m_types.size()) + " cells");
    for (std::size_t c = 0; c < mask.size(); ++c) m_types[c] = mask[c] ? CellType::Solid : CellType::Fluid;
    enforceSolidFaces();
    return Ok{};
}

std::size_t MacGrid::addSolid(const std::function<double(const geom::Point3&)>& signedDistance) {
    std::size_t marked = 0;
    for (int k = 0; k < m_n[2]; ++k)
        for (int j = 0; j < m_n[1]; ++j)
            for (int i = 0; i < m_n[0]; ++i) {
                geom::Point3 p = cellCentre(i, j, k);
                if (signedDistance(p) < 0) {
                    m_types[cellIndex(i, j, k)] = CellType::Solid;
                    ++marked;
                }
            }
    enforceSolidFaces();
    return marked;
}

double MacGrid::sampleComponent(int axis, const std::array<double, 3>& gridPoint) const {
    double lo, hi;
    return sampleComponent(axis, gridPoint, lo, hi);
}

double MacGrid::sampleComponent(int axis, const std::array<double, 3>& gridPoint, double& lo, double& hi) const {
    const int dims = dimension();
    std::array<int, 3> i0{0, 0, 0};
    std::array<double, 3> t{0, 0, 0};
    for (int a = 0; a < dims; ++a) {
        // Face samples of this component sit at integer positions along the axis and at half
        // integers across it; beyond half a cell outside the walls there is nothing to sample.
        double f;
        if (a == axis) {
            f = std::clamp(gridPoint[a], 0.0, double(m_n[a]));
            i0[a] = std::min(int(std::floor(f)), m_n[a] - 1);
        } else {
            f = std::clamp(gridPoint[a] - 0.5, -0.5, double(m_n[a]) - 0.5);
            i0[a] = std::min(int(std::floor(f)), m_n[a] - 1);
        }
        t[a] = f - i0[a];
    }
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    // Fast path: the whole stencil inside the face grid (no ghosts).
    const auto& d = m_faceDims[axis];
    bool interior = true;
    for (int a = 0; a < dims; ++a) interior = interior && i0[a] >= 0 && i0[a] + 1 < d[a];
    if (interior) {
        const double* f = m_faces[axis].data() + faceIndex(axis, i0[0], i0[1], i0[2]);
        const std::size_t sy = std::size_t(d[0]), sz = std::size_t(d[0]) * std::size_t(d[1]);
        auto corner = [&](std::size_t offset) {
            const double v = f[offset];
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            return v;
        };
        const double c0 = (corner(0) * (1 - t[0]) + corner(1) * t[0]) * (1 - t[1]) + (corner(sy) * (1 - t[0]) + corner(sy + 1) * t[0]) * t[1];
        if (dims == 2) return c0;
        const double c1 =
            (corner(sz) * (1 - t[0]) + corner(sz + 1) * t[0]) * (1 - t[1]) + (corner(sz + sy) * (1 - t[0]) + corner(sz + sy + 1) * t[0]) * t[1];
        return c0 * (1 - t[2]) + c1 * t[2];
    }
    auto at = [&](int di, int dj, int dk) {
        const double v = faceWithGhosts(axis, i0[0] + di, i0[1] + dj, i0[2] + dk);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        return v;
    };
    const double c00 = at(0, 0, 0) * (1 - t[0]) + at(1, 0, 0) * t[0];
    const double c10 = at(0, 1, 0) * (1 - t[0]) + at(1, 1, 0) * t[0];
    const double c0 = c00 * (1 - t[1]) + c10 * t[1];
    if (dims == 2) return c0;
    const double c01 = at(0, 0, 1) * (1 - t[0]) + at(1, 0, 1) * t[0];
    const double c11 = at(0, 1, 1) * (1 - t[0]) + at(1, 1, 1) * t[0];
    const double c1 = c01 * (1 - t[1]) + c11 * t[1];
    return c0 * (1 - t[2]) + c1 * t[2];
}

geom::Vector3 MacGrid::velocityAtGrid(const std::array<double, 3>& g) const {
    return {sampleComponent(0, g), sampleComponent(1, g), is2D() ? 0.0 : sampleComponent(2, g)};
}

geom::Vector3 MacGrid::velocityAt(const geom::Point3& point) const { return velocityAtGrid(toGrid(point)); }

std::array<double, 3> MacGrid::toGrid(const geom::Point3& p) const {
    const double inv = 1.0 / m_spec.cellSize;
    return {(p.x - m_spec.origin.x) * inv, (p.y - m_spec.origin.y) * inv, is2D() ? 0.5 : (p.z - m_spec.origin.z) * inv};
}

geom::Point3 MacGrid::fromGrid(const std::array<double, 3>& g) const {
    const double h = m_spec.cellSize;
    return {m_spec.origin.x + g[0] * h, m_spec.origin.y + g[1] * h, m_spec.origin.z + g[2] * h};
}

double MacGrid::divergence(int i, int j, int k) const {
    double d = face(0, i + 1, j, k) - face(0, i, j, k) + face(1, i, j + 1, k) - face(1, i, j, k);
    if (!is2D()) d += face(2, i, j, k + 1) - face(2, i, j, k);
    return d / m_spec.cellSize;
}

// A maximum is the same whatever the order, but the chunks are the fixed ones all the same.
double MacGrid::maxAbsDivergence(int threads) const {
    const std::int64_t rows = std::int64_t(m_n[1]) * m_n[2];
    return detail::maxOverChunks(threads, rows, [&](std::int64_t r0, std::int64_t r1) {
        double m = 0;
        for (std::int64_t r = r0; r < r1; ++r) {
            const int j = int(r % m_n[1]), k = int(r / m_n[1]);
            for (int i = 0; i < m_n[0]; ++i)
                if (m_types[cellIndex(i, j, k)] == CellType::Fluid) m = std::max(m, std::abs(divergence(i, j, k)));
        }
        return m;
    }, std::max<std::int64_t>(1, detail::kFluidChunk / m_n[0]));
}

double MacGrid::maxFaceSpeed(int threads) const {
    double m = 0;
    for (int a = 0; a < dimension(); ++a) {
        const std::vector<double>& f = m_faces[a];
        m = std::max(m, detail::maxOverChunks(threads, std::int64_t(f.size()), [&](std::int64_t b, std::int64_t e) {
            double c = 0;
            for (std::int64_t x = b; x < e; ++x) {
                if (!std::isfinite(f[std::size_t(x)])) return std::numeric_limits<double>::quiet_NaN();
                c = std::max(c, std::abs(f[std::size_t(x)]));
            }
            return c;
        }));
        if (std::isnan(m)) return m;
    }
    return m;
}

bool MacGrid::allFinite(int threads) const {
    // maxFaceSpeed is NaN exactly when a face is not finite; the z faces of a 2D grid count too.
    if (std::isnan(maxFaceSpeed(threads))) return false;
    if (is2D())
        for (double v : m_faces[2])
            if (!std::isfinite(v)) return false;
    return true;
}

void MacGrid::enforceSolidFaces(int threads) {
    for (int a = 0; a < 3; ++a) {
        const auto& d = m_faceDims[a];
        if (is2D() && a == 2) {
            std::fill(m_faces[2].begin(), m_faces[2].end(), 0.0);
            continue;
        }
        detail::forEachChunk(threads, std::int64_t(d[1]) * d[2], [&](std::int64_t r0, std::int64_t r1) {
            for (std::int64_t r = r0; r < r1; ++r) {
                const int j = int(r % d[1]), k = int(r / d[1]);
                for (int i = 0; i < d[0]; ++i)
                    if (isSolidFace(a, i, j, k)) m_faces[a][faceIndex(a, i, j, k)] = 0;
            }
        }, std::max<std::int64_t>(1, detail::kFluidChunk / d[0]));
    }
}

namespace detail {

std::string divergedMessage(std::uint64_t stepCount, double time, const std::string& reason) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "the fluid diverged at step %llu, t = %.6g s (%s): reduce the time step",
                  static_cast<unsigned long long>(stepCount), time, reason.c_str());
    return buffer;
}

Status validateLimits(const FluidStepLimits& limits) {
    if (!(limits.targetCfl > 0) || !std::isfinite(limits.targetCfl)) return Status::failure("fluid: targetCfl must be positive and finite");
    if (!(limits.maxCfl > 0) || !std::isfinite(limits.maxCfl)) return Status::failure("fluid: maxCfl must be positive and finite");
    if (limits.maxSubsteps < 1) return Status::failure("fluid: maxSubsteps must be >= 1");
    return Ok{};
}

Result<int> planSubsteps(const MacGrid& grid, double maxSpeed, double dt, const FluidStepLimits& limits, std::uint64_t stepCount,
                         double time) {
    if (!(dt > 0) || !std::isfinite(dt))
        return Result<int>::failure("fluid: the time step must be positive and finite, got " + std::to_string(dt) + " s");
    if (!std::isfinite(maxSpeed)) return Result<int>::failure(divergedMessage(stepCount, time, "non-finite velocity"));
    const double cfl = maxSpeed * dt / grid.cellSize();
    int substeps = 1;
    if (limits.adaptiveSubsteps)
        substeps = int(std::clamp(std::ceil(cfl / limits.targetCfl), 1.0, double(limits.maxSubsteps)));
    if (cfl / substeps > limits.maxCfl) {
        char reason[96];
        std::snprintf(reason, sizeof reason, "CFL number %.3g over the limit %.3g", cfl / substeps, limits.maxCfl);
        return Result<int>::failure(divergedMessage(stepCount, time, reason));
    }
    return substeps;
}

}  // namespace detail

}  // namespace isolab::animation
