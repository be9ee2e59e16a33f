// Stable fluids (Stam 1999) on the MAC grid: semi-Lagrangian advection with an RK2 backtrace, or
// MacCormack's forward-backward correction clamped to the stencil (Selle, Fedkiw, Kim, Liu &
// Rossignac 2008, "An unconditionally stable MacCormack method"), body forces, explicit viscosity
// sub-cycled to its stability limit, and the pressure projection.
#include "Fluid.h"
#include "FluidParallel.h"
#include "FluidPoisson.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isolab::animation {

namespace {

/// The grid position of face (i, j, k) of component @p axis, in grid units.
std::array<double, 3> facePosition(const MacGrid& grid, int axis, int i, int j, int k) {
    std::array<double, 3> p{i + 0.5, j + 0.5, k + 0.5};
    p[axis] = (axis == 0 ? i : axis == 1 ? j : k);
    if (grid.is2D()) p[2] = 0.5;
    return p;
}

/// RK2 (midpoint) backtrace through @p velocity over @p dt, grid units.
std::array<double, 3> traceBack(const MacGrid& velocity, const std::array<double, 3>& p, double dtOverH) {
    const geom::Vector3 v1 = velocity.velocityAtGrid(p);
    const std::array<double, 3> mid{p[0] - 0.5 * dtOverH * v1.x, p[1] - 0.5 * dtOverH * v1.y, p[2] - 0.5 * dtOverH * v1.z};
    const geom::Vector3 v2 = velocity.velocityAtGrid(mid);
    return {p[0] - dtOverH * v2.x, p[1] - dtOverH * v2.y, p[2] - dtOverH * v2.z};
}

/// A cell-centred scalar at a grid position, trilinear and clamped, with the stencil's extrema.
double sampleCells(const MacGrid& grid, const std::vector<double>& values, const std::array<double, 3>& g, double& lo, double& hi) {
    const int dims = grid.dimension();
    std::array<int, 3> i0{0, 0, 0}, i1{0, 0, 0};
    std::array<double, 3> t{0, 0, 0};
    for (int a = 0; a < dims; ++a) {
        const double f = std::clamp(g[a] - 0.5, 0.0, double(grid.size(a) - 1));
        i0[a] = std::min(int(f), grid.size(a) - 1);
        i1[a] = std::min(i0[a] + 1, grid.size(a) - 1);
        t[a] = f - i0[a];
    }
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    double result = 0;
    for (int c = 0; c < (dims == 2 ? 4 : 8); ++c) {
        const int i = (c & 1) ? i1[0] : i0[0], j = (c & 2) ? i1[1] : i0[1], k = (c & 4) ? i1[2] : i0[2];
        const double w = ((c & 1) ? t[0] : 1 - t[0]) * ((c & 2) ? t[1] : 1 - t[1]) * (dims == 3 ? ((c & 4) ? t[2] : 1 - t[2]) : 1.0);
        const double v = values[grid.cellIndex(i, j, k)];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        result += w * v;
    }
    return result;
}

/// Calls f(i, j, k, cell) for every non-solid cell, rows of cells a task on up to @p threads workers.
template <class F>
void forEachOpenCell(const MacGrid& grid, int threads, F&& f) {
    grid.forEachCellParallel(threads, [&](int i, int j, int k, std::size_t c) {
        if (grid.cellTypes()[c] != CellType::Solid) f(i, j, k, c);
    });
}

/// A cell-centred scalar being advected: its values, the start, and MacCormack's limiter bounds.
struct AdvectedScalar {
    std::vector<double>* values;
    std::vector<double> old, lo, hi;
};

/// Self-advection of the velocity of @p grid over dt, and of the cell-centred @p scalars (dye,
/// temperature) with it. Every face and cell is written from the old fields alone, so the rows
/// run side by side.
void advect(MacGrid& grid, const std::vector<std::vector<double>*>& scalars, double dt, AdvectionScheme scheme, int threads) {
    const MacGrid old = grid;
    const double dtOverH = dt / grid.cellSize();
    const bool maccormack = scheme == AdvectionScheme::MacCormack;
    // Forward semi-Lagrangian step into `grid`, remembering the stencil bounds for the limiter.
    std::array<std::vector<double>, 3> lo, hi;
    if (maccormack)
        for (int a = 0; a < grid.dimension(); ++a) {
            lo[a].assign(grid.faces(a).size(), 0.0);
            hi[a].assign(grid.faces(a).size(), 0.0);
        }
    grid.forEachOpenFaceParallel(threads, [&](int a, int i, int j, int k, std::size_t fi) {
        double l = 0, u = 0;
        grid.faces(a)[fi] = old.sampleComponent(a, traceBack(old, facePosition(grid, a, i, j, k), dtOverH), l, u);
        if (maccormack) lo[a][fi] = l, hi[a][fi] = u;
    });
    std::vector<AdvectedScalar> fields;
    for (std::vector<double>* values : scalars) fields.push_back({values, *values, std::vector<double>(values->size()), std::vector<double>(values->size())});
    if (!fields.empty())
        forEachOpenCell(grid, threads, [&](int i, int j, int k, std::size_t c) {
            const auto from = traceBack(old, {i + 0.5, j + 0.5, grid.is2D() ? 0.5 : k + 0.5}, dtOverH);
            for (auto& f : fields) (*f.values)[c] = sampleCells(grid, f.old, from, f.lo[c], f.hi[c]);
        });
    if (!maccormack) return;

    // Backward step: trace the forward result back to the start (forward in time through the old
    // velocity), and correct by half the round-trip error; out-of-bounds results fall back to the
    // clamped value so the scheme stays unconditionally stable.
    const MacGrid forward = grid;
    grid.forEachOpenFaceParallel(threads, [&](int a, int i, int j, int k, std::size_t fi) {
        auto& f = grid.faces(a);
        const double back = forward.sampleComponent(a, traceBack(old, facePosition(grid, a, i, j, k), -dtOverH));
        f[fi] = std::clamp(f[fi] + 0.5 * (old.faces(a)[fi] - back), lo[a][fi], hi[a][fi]);
    });
    if (!fields.empty()) {
        std::vector<std::vector<double>> forwards;
        for (const auto& f : fields) forwards.push_back(*f.values);
        forEachOpenCell(grid, threads, [&](int i, int j, int k, std::size_t c) {
            const auto to = traceBack(old, {i + 0.5, j + 0.5, grid.is2D() ? 0.5 : k + 0.5}, -dtOverH);
            for (std::size_t s = 0; s < fields.size(); ++s) {
                auto& f = fields[s];
                double l, u;
                const double back = sampleCells(grid, forwards[s], to, l, u);
                (*f.values)[c] = std::clamp((*f.values)[c] + 0.5 * (f.old[c] - back), f.lo[c], f.hi[c]);
            }
        });
    }
}

/// Explicit diffusion u += ν Δt ∇²u, sub-cycled so that ν Δt / h² <= 0.9 / (2 · dimension); the
/// Laplacian uses the wall ghosts (no-slip or free-slip, moving lids).
void diffuse(MacGrid& grid, double viscosity, double dt, int threads) {
    if (viscosity <= 0) return;
    const double h = grid.cellSize();
    const int dims = grid.dimension();
    const double limit = 0.9 / (2.0 * dims);
    const int cycles = std::max(1, int(std::ceil(viscosity * dt / (h * h) / limit)));
    const double alpha = viscosity * (dt / cycles) / (h * h);
    for (int cycle = 0; cycle < cycles; ++cycle) {
        const MacGrid old = grid;
        grid.forEachOpenFaceParallel(threads, [&](int a, int i, int j, int k, std::size_t fi) {
            const double c = old.face(a, i, j, k);
            double lap = old.faceWithGhosts(a, i - 1, j, k) + old.faceWithGhosts(a, i + 1, j, k) + old.faceWithGhosts(a, i, j - 1, k) +
                         old.faceWithGhosts(a, i, j + 1, k) - 4 * c;
            if (dims == 3) lap += old.faceWithGhosts(a, i, j, k - 1) + old.faceWithGhosts(a, i, j, k + 1) - 2 * c;
            grid.faces(a)[fi] = c + alpha * lap;
        });
    }
}

void addBodyForce(MacGrid& grid, const geom::Vector3& acceleration, double dt, int threads) {
    grid.forEachOpenFaceParallel(threads, [&](int a, int, int, int, std::size_t fi) { grid.faces(a)[fi] += acceleration[a] * dt; });
}

bool finite3(const geom::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

StableFluidSolver::StableFluidSolver(MacGrid grid, const StableFluidOptions& options)
    : m_grid(std::move(grid)), m_options(options), m_dye(m_grid.cellCount(), 0.0), m_temperature(m_grid.cellCount(), 0.0) {
    m_options.projection.density = options.density;
    m_options.projection.threads = options.threads;
    for (auto& t : m_grid.cellTypes())
        if (t != CellType::Solid) t = CellType::Fluid;
    m_grid.enforceSolidFaces();
}

Result<StableFluidSolver> StableFluidSolver::create(MacGrid grid, const StableFluidOptions& options) {
    using R = Result<StableFluidSolver>;
    if (!(options.density > 0) || !std::isfinite(options.density)) return R::failure("stable fluid: the density must be positive and finite (kg/m³)");
    if (!(options.viscosity >= 0) || !std::isfinite(options.viscosity))
        return R::failure("stable fluid: the viscosity must be >= 0 and finite (m²/s), got " + std::to_string(options.viscosity));
    if (!finite3(options.gravity)) return R::failure("stable fluid: gravity is not finite");
    if (options.threads < 0) return R::failure("stable fluid: threads must be >= 0 (0: every core)");
    if (!finite3(options.smoke.densityAcceleration) || !finite3(options.smoke.temperatureAcceleration))
        return R::failure("stable fluid: the buoyancy accelerations must be finite");
    if (!(options.smoke.vorticityConfinement >= 0) || !std::isfinite(options.smoke.vorticityConfinement))
        return R::failure("stable fluid: the vorticity confinement must be >= 0 and finite");
    if (auto s = detail::validateLimits(options.limits); !s) return R::failureFrom(s);
    return StableFluidSolver(std::move(grid), options);
}

Status StableFluidSolver::substep(double dt) {
    const int threads = m_options.threads;
    if (!m_source.cells.empty()) detail::applySource(m_grid, m_source, m_dye, m_temperature, threads);
    // A scalar is advected only once something has been put in it.
    std::vector<std::vector<double>*> scalars;
    for (auto* s : {&m_dye, &m_temperature})
        if (std::any_of(s->begin(), s->end(), [](double d) { return d != 0; })) scalars.push_back(s);
    advect(m_grid, scalars, dt, m_options.advection, threads);
    addBodyForce(m_grid, m_options.gravity, dt, threads);
    detail::addSmokeForces(m_grid, m_options.smoke, m_dye, m_temperature, dt, threads);
    if (m_options.viscosityScheme == ViscosityScheme::Implicit) {
        if (!m_viscosity) m_viscosity = std::make_shared<detail::ImplicitViscosity>();
        if (auto ok = m_viscosity->diffuse(m_grid, m_options.viscosity, dt, 1e-10, threads); !ok) return ok;
    } else {
        diffuse(m_grid, m_options.viscosity, dt, threads);
    }
    if (!m_grid.allFinite(threads)) return Status::failure(detail::divergedMessage(m_stepCount, m_time, "non-finite velocity"));
    auto projection = m_projector.project(m_grid, dt, m_options.projection);
    if (!projection) return Status::failureFrom(projection);
    m_lastProjection = *projection;
    return Ok{};
}

Status StableFluidSolver::step(double dt) {
    auto plan = detail::planSubsteps(m_grid, m_grid.maxFaceSpeed(m_options.threads), dt, m_options.limits, m_stepCount, m_time);
    if (!plan) return Status::failureFrom(plan);
    const int substeps = *plan;
    const double sub = dt / substeps;
    const MacGrid savedGrid = m_grid;
    const std::vector<double> savedDye = m_dye, savedTemperature = m_temperature;
    auto restore = [&](const Status& failure) {
        m_grid = savedGrid;
        m_dye = savedDye;
        m_temperature = savedTemperature;
        return failure;
    };
    for (int s = 0; s < substeps; ++s) {
        if (auto status = substep(sub); !status) return restore(status);
        const double speed = m_grid.maxFaceSpeed(m_options.threads);
        if (!std::isfinite(speed) || !m_grid.allFinite(m_options.threads))
            return restore(Status::failure(detail::divergedMessage(m_stepCount, m_time, "non-finite velocity")));
        const double cfl = speed * sub / m_grid.cellSize();
        if (cfl > m_options.limits.maxCfl)
            return restore(Status::failure(detail::divergedMessage(m_stepCount, m_time,
                                                                   "CFL number " + std::to_string(cfl) + " over the limit " +
                                                                       std::to_string(m_options.limits.maxCfl))));
    }
    m_lastSubsteps = substeps;
    m_time += dt;
    ++m_stepCount;
    return Ok{};
}

Status StableFluidSolver::setSource(FluidSource source) {
    if (!source.cells.empty() && source.cells.size() != m_grid.cellCount())
        return Status::failure("stable fluid: the source mask has " + std::to_string(source.cells.size()) + " entries, the grid " +
                               std::to_string(m_grid.cellCount()) + " cells");
    if (!(source.dye >= 0) || !std::isfinite(source.dye) || !(source.temperature >= 0) || !std::isfinite(source.temperature))
        return Status::failure("stable fluid: the source's dye and temperature must be >= 0 and finite");
    if (source.velocity && !finite3(*source.velocity)) return Status::failure("stable fluid: the source velocity is not finite");
    m_source = std::move(source);
    return Ok{};
}

}  // namespace isolab::animation
