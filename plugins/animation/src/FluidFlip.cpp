// A free-surface liquid by FLIP/PIC (Brackbill & Ruppel 1986; Zhu & Bridson 2005, "Animating sand as
// a fluid", section 4; Bridson & Müller-Fischer 2007, section 6): particles carry the velocity, the
// MAC grid is rebuilt from them every substep to make it divergence-free, and the particles take
// back the change (FLIP) blended with the grid velocity itself (PIC). And the particle splat that
// turns the liquid into a scalar grid for the isosurface engine.
#include "Fluid.h"
#include "FluidParallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace isolab::animation {

namespace {

bool finite3(const geom::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Particle-to-grid: the trilinear-weighted average of the particles' velocity component on each
/// face. @p valid marks faces that received any weight. The particles are cut into slabs of cells
/// along the grid's last axis (fixed by the grid, not by the threads), a slab a task; each slab
/// sums its particles, in index order, into a buffer of its face layers and one more on each side,
/// and the buffers are added face by face in slab order: the same sums on any number of threads,
/// without atomics on doubles.
void particlesToGrid(MacGrid& grid, const std::vector<geom::Point3>& positions, const std::vector<geom::Vector3>& velocities,
                     std::array<std::vector<std::uint8_t>, 3>& valid, int threads) {
    const int dims = grid.dimension();
    const int slabAxis = dims - 1;
    const int layers = grid.size(slabAxis);
    const int thickness = std::max(2, (layers + 31) / 32);
    const int slabs = (layers + thickness - 1) / thickness;
    // The particles of each slab, in index order (a counting sort).
    std::vector<int> slabOf(positions.size());
    detail::forEachChunk(threads, std::int64_t(positions.size()), [&](std::int64_t b, std::int64_t e) {
        for (std::int64_t p = b; p < e; ++p) {
            const double g = grid.toGrid(positions[std::size_t(p)])[slabAxis];
            slabOf[std::size_t(p)] = std::clamp(int(std::floor(g)) / thickness, 0, slabs - 1);
        }
    });
    std::vector<std::size_t> start(std::size_t(slabs) + 1, 0);
    for (int s : slabOf) ++start[std::size_t(s) + 1];
    for (int s = 0; s < slabs; ++s) start[std::size_t(s) + 1] += start[std::size_t(s)];
    std::vector<std::uint32_t> order(positions.size());
    {
        std::vector<std::size_t> next(start.begin(), start.end() - 1);
        for (std::size_t p = 0; p < positions.size(); ++p) order[next[std::size_t(slabOf[p])]++] = std::uint32_t(p);
    }

    for (int a = 0; a < dims; ++a) {
        const auto d = grid.faceDims(a);
        const std::size_t plane = dims == 3 ? std::size_t(d[0]) * std::size_t(d[1]) : std::size_t(d[0]);
        const int faceLayers = d[slabAxis];
        auto layerLo = [&](int s) { return std::max(0, s * thickness - 1); };
        auto layerHi = [&](int s) { return std::min(faceLayers, (s + 1) * thickness + 1); };
        std::vector<std::vector<double>> weight(static_cast<std::size_t>(slabs)), sum(static_cast<std::size_t>(slabs));
        detail::forEachChunk(threads, slabs, [&](std::int64_t s0, std::int64_t s1) {
            for (int s = int(s0); s < int(s1); ++s) {
                const int lo = layerLo(s);
                const std::size_t size = plane * std::size_t(layerHi(s) - lo);
                auto& w = weight[std::size_t(s)];
                auto& f = sum[std::size_t(s)];
                w.assign(size, 0.0);
                f.assign(size, 0.0);
                for (std::size_t o = start[std::size_t(s)]; o < start[std::size_t(s) + 1]; ++o) {
                    const std::size_t p = order[o];
                    const auto g = grid.toGrid(positions[p]);
                    std::array<int, 3> i0{0, 0, 0};
                    std::array<double, 3> t{0, 0, 0};
                    for (int b = 0; b < dims; ++b) {
                        const double x = g[b] - (b == a ? 0.0 : 0.5);
                        i0[b] = int(std::floor(x));
                        t[b] = x - i0[b];
                    }
                    const double v = velocities[p][a];
                    for (int c = 0; c < (dims == 2 ? 4 : 8); ++c) {
                        const std::array<int, 3> n{i0[0] + (c & 1), i0[1] + ((c >> 1) & 1), dims == 3 ? i0[2] + ((c >> 2) & 1) : 0};
                        if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= d[0] || n[1] >= d[1] || n[2] >= d[2]) continue;
                        if (n[slabAxis] < lo || n[slabAxis] >= layerHi(s)) continue;  // only a particle outside the domain reaches past its slab
                        const double wc = ((c & 1) ? t[0] : 1 - t[0]) * ((c & 2) ? t[1] : 1 - t[1]) * (dims == 3 ? ((c & 4) ? t[2] : 1 - t[2]) : 1.0);
                        const std::size_t local = grid.faceIndex(a, n[0], n[1], n[2]) - plane * std::size_t(lo);
                        w[local] += wc;
                        f[local] += wc * v;
                    }
                }
            }
        }, 1);
        auto& f = grid.faces(a);
        valid[a].assign(f.size(), 0);
        detail::forEachChunk(threads, faceLayers, [&](std::int64_t l0, std::int64_t l1) {
            for (int layer = int(l0); layer < int(l1); ++layer) {
                const int sFirst = std::max(0, (layer - 1) / thickness - 1), sLast = std::min(slabs - 1, (layer + 1) / thickness);
                for (std::size_t x = 0; x < plane; ++x) {
                    const std::size_t fi = plane * std::size_t(layer) + x;
                    double w = 0, v = 0;
                    for (int s = sFirst; s <= sLast; ++s)
                        if (layer >= layerLo(s) && layer < layerHi(s)) {
                            const std::size_t local = fi - plane * std::size_t(layerLo(s));
                            w += weight[std::size_t(s)][local];
                            v += sum[std::size_t(s)][local];
                        }
                    if (w > 1e-9) {
                        f[fi] = v / w;
                        valid[a][fi] = 1;
                    } else {
                        f[fi] = 0;
                    }
                }
            }
        }, 1);
    }
    if (dims == 2) valid[2].assign(grid.faces(2).size(), 0);
}

/// Extends the velocity from valid faces into the others, one layer of face neighbours at a time
/// (the average of the valid neighbours), so that particles near the surface sample sensible values.
void extrapolate(MacGrid& grid, std::array<std::vector<std::uint8_t>, 3>& valid, int layers, int threads) {
    const int dims = grid.dimension();
    for (int a = 0; a < dims; ++a) {
        const auto d = grid.faceDims(a);
        auto& f = grid.faces(a);
        auto& ok = valid[a];
        for (int layer = 0; layer < layers; ++layer) {
            // A face is written only when it was not valid, from valid neighbours only: the rows
            // of a layer run side by side.
            std::vector<std::uint8_t> next = ok;
            std::atomic<bool> changed{false};
            detail::forEachChunk(threads, std::int64_t(d[1]) * d[2], [&](std::int64_t r0, std::int64_t r1) {
                for (std::int64_t r = r0; r < r1; ++r) {
                    const int j = int(r % d[1]), k = int(r / d[1]);
                    for (int i = 0; i < d[0]; ++i) {
                        const std::size_t fi = grid.faceIndex(a, i, j, k);
                        if (ok[fi] || grid.isSolidFace(a, i, j, k)) continue;
                        double sum = 0;
                        int count = 0;
                        const std::array<std::array<int, 3>, 6> steps{{{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}}};
                        for (int n = 0; n < 2 * dims; ++n) {
                            const int ii = i + steps[std::size_t(n)][0], jj = j + steps[std::size_t(n)][1], kk = k + steps[std::size_t(n)][2];
                            if (ii < 0 || jj < 0 || kk < 0 || ii >= d[0] || jj >= d[1] || kk >= d[2]) continue;
                            const std::size_t ni = grid.faceIndex(a, ii, jj, kk);
                            if (ok[ni] && !grid.isSolidFace(a, ii, jj, kk)) { sum += f[ni]; ++count; }
                        }
                        if (count > 0) {
                            f[fi] = sum / count;
                            next[fi] = 1;
                            changed.store(true, std::memory_order_relaxed);
                        }
                    }
                }
            }, std::max<std::int64_t>(1, detail::kFluidChunk / d[0]));
            ok.swap(next);
            if (!changed) break;
        }
    }
    grid.enforceSolidFaces(threads);
}

}  // namespace

FlipSolver::FlipSolver(MacGrid grid, const FlipOptions& options) : m_grid(std::move(grid)), m_options(options) {
    m_options.projection.density = options.density;
    m_options.projection.threads = options.threads;
    labelCells();
}

Result<FlipSolver> FlipSolver::create(MacGrid grid, const FlipOptions& options) {
    using R = Result<FlipSolver>;
    if (!(options.density > 0) || !std::isfinite(options.density)) return R::failure("FLIP: the density must be positive and finite (kg/m³)");
    if (!(options.flipRatio >= 0 && options.flipRatio <= 1)) return R::failure("FLIP: flipRatio must be in [0, 1]");
    if (options.particlesPerAxis < 1 || options.particlesPerAxis > 4) return R::failure("FLIP: particlesPerAxis must be in 1..4");
    if (options.extrapolationLayers < 1) return R::failure("FLIP: extrapolationLayers must be >= 1");
    if (!finite3(options.gravity)) return R::failure("FLIP: gravity is not finite");
    if (options.threads < 0) return R::failure("FLIP: threads must be >= 0 (0: every core)");
    if (auto s = detail::validateLimits(options.limits); !s) return R::failureFrom(s);
    const double bytes = estimateFluidMemoryBytes(grid.spec().cells, int(std::pow(options.particlesPerAxis, grid.dimension())));
    if (bytes > double(grid.spec().memoryBudgetBytes))
        return R::failure("FLIP: the grid and its particles need " + std::to_string(bytes / double(1 << 20)) + " MiB, over the memory budget");
    return FlipSolver(std::move(grid), options);
}

int FlipSolver::particlesPerCell() const {
    int n = 1;
    for (int a = 0; a < m_grid.dimension(); ++a) n *= m_options.particlesPerAxis;
    return n;
}

std::size_t FlipSolver::addLiquid(const std::function<double(const geom::Point3&)>& insideLiquid) {
    std::mt19937 rng(m_options.seed + std::uint32_t(m_positions.size()));
    const int ppa = m_options.particlesPerAxis;
    std::uniform_real_distribution<double> jitter(-0.25 / ppa, 0.25 / ppa);
    const double h = m_grid.cellSize();
    const geom::Point3 o = m_grid.origin();
    const int dims = m_grid.dimension();
    std::size_t added = 0;
    for (int k = 0; k < m_grid.nz(); ++k)
        for (int j = 0; j < m_grid.ny(); ++j)
            for (int i = 0; i < m_grid.nx(); ++i) {
                if (m_grid.cellType(i, j, k) == CellType::Solid) continue;
                for (int c = 0; c < (dims == 2 ? ppa * ppa : ppa * ppa * ppa); ++c) {
                    const int a = c % ppa, b = (c / ppa) % ppa, e = c / (ppa * ppa);
                    geom::Point3 p{o.x + (i + (a + 0.5) / ppa + jitter(rng)) * h, o.y + (j + (b + 0.5) / ppa + jitter(rng)) * h,
                                   dims == 2 ? o.z + 0.5 * h : o.z + (k + (e + 0.5) / ppa + jitter(rng)) * h};
                    if (insideLiquid(p) < 0) {
                        m_positions.push_back(p);
                        m_velocities.push_back({0, 0, 0});
                        ++added;
                    }
                }
            }
    labelCells();
    return added;
}

std::size_t FlipSolver::addLiquidBox(const geom::Point3& lo, const geom::Point3& hi) {
    const bool flat = m_grid.is2D();
    return addLiquid([&](const geom::Point3& p) {
        double d = std::max({lo.x - p.x, p.x - hi.x, lo.y - p.y, p.y - hi.y});
        if (!flat) d = std::max({d, lo.z - p.z, p.z - hi.z});
        return d;
    });
}

void FlipSolver::labelCells() {
    auto& types = m_grid.cellTypes();
    for (auto& t : types)
        if (t != CellType::Solid) t = CellType::Air;
    for (const auto& p : m_positions) {
        const auto g = m_grid.toGrid(p);
        const int i = std::clamp(int(std::floor(g[0])), 0, m_grid.nx() - 1), j = std::clamp(int(std::floor(g[1])), 0, m_grid.ny() - 1),
                  k = m_grid.is2D() ? 0 : std::clamp(int(std::floor(g[2])), 0, m_grid.nz() - 1);
        auto& t = types[m_grid.cellIndex(i, j, k)];
        if (t == CellType::Air) t = CellType::Fluid;
    }
}

std::size_t FlipSolver::liquidCellCount() const {
    return std::size_t(std::count(m_grid.cellTypes().begin(), m_grid.cellTypes().end(), CellType::Fluid));
}

Status FlipSolver::substep(double dt) {
    const int threads = m_options.threads;
    std::array<std::vector<std::uint8_t>, 3> valid;
    particlesToGrid(m_grid, m_positions, m_velocities, valid, threads);
    labelCells();
    m_grid.enforceSolidFaces(threads);
    MacGrid old = m_grid;
    extrapolate(old, valid, m_options.extrapolationLayers, threads);

    const int dims = m_grid.dimension();
    for (int a = 0; a < dims; ++a) {
        const double dv = m_options.gravity[a] * dt;
        auto& f = m_grid.faces(a);
        detail::forEachChunk(threads, std::int64_t(f.size()), [&](std::int64_t b, std::int64_t e) {
            for (std::int64_t x = b; x < e; ++x) f[std::size_t(x)] += dv;
        });
    }
    auto projection = m_projector.project(m_grid, dt, m_options.projection);
    if (!projection) return Status::failureFrom(projection);
    m_lastProjection = *projection;

    // The velocity is known on faces next to liquid; extend it into the air.
    for (int a = 0; a < dims; ++a) valid[a].assign(m_grid.faces(a).size(), 0);
    m_grid.forEachOpenFaceParallel(threads, [&](int a, int i, int j, int k, std::size_t fi) {
        if (m_grid.touchesFluid(a, i, j, k)) valid[a][fi] = 1;
    });
    extrapolate(m_grid, valid, m_options.extrapolationLayers, threads);

    // Grid-to-particle: FLIP adds the grid's change, PIC takes the grid's value. Then RK2 through
    // the divergence-free grid velocity; particles stay inside the domain and a particle that would
    // end in a solid cell stays where it was. Each particle is its own: chunks side by side.
    const double ratio = m_options.flipRatio;
    const double dtOverH = dt / m_grid.cellSize();
    const double eps = 1e-4;
    detail::forEachChunk(threads, std::int64_t(m_positions.size()), [&](std::int64_t b, std::int64_t e) {
        for (std::size_t p = std::size_t(b); p < std::size_t(e); ++p) {
            const auto g = m_grid.toGrid(m_positions[p]);
            const geom::Vector3 picV = m_grid.velocityAtGrid(g);
            const geom::Vector3 flipV = m_velocities[p] + (picV - old.velocityAtGrid(g));
            m_velocities[p] = flipV * ratio + picV * (1 - ratio);
        }
        for (std::size_t p = std::size_t(b); p < std::size_t(e); ++p) {
            geom::Point3& position = m_positions[p];
            const auto g = m_grid.toGrid(position);
            const geom::Vector3 v1 = m_grid.velocityAtGrid(g);
            const std::array<double, 3> mid{g[0] + 0.5 * dtOverH * v1.x, g[1] + 0.5 * dtOverH * v1.y, g[2] + 0.5 * dtOverH * v1.z};
            const geom::Vector3 v2 = m_grid.velocityAtGrid(mid);
            std::array<double, 3> end{g[0] + dtOverH * v2.x, g[1] + dtOverH * v2.y, dims == 3 ? g[2] + dtOverH * v2.z : 0.5};
            for (int a = 0; a < dims; ++a) end[a] = std::clamp(end[a], eps, m_grid.size(a) - eps);
            const int i = std::min(int(end[0]), m_grid.nx() - 1), j = std::min(int(end[1]), m_grid.ny() - 1),
                      k = dims == 3 ? std::min(int(end[2]), m_grid.nz() - 1) : 0;
            if (m_grid.cellType(i, j, k) == CellType::Solid) continue;
            position = m_grid.fromGrid(end);
            if (dims == 2) position.z = m_grid.origin().z + 0.5 * m_grid.cellSize();
        }
    });
    return Ok{};
}

Status FlipSolver::step(double dt) {
    auto maxParticleSpeed = [&] {
        return detail::maxOverChunks(m_options.threads, std::int64_t(m_velocities.size()), [&](std::int64_t b, std::int64_t e) {
            double m = 0;
            for (std::size_t p = std::size_t(b); p < std::size_t(e); ++p) {
                const geom::Vector3& v = m_velocities[p];
                if (!finite3(v)) return std::numeric_limits<double>::quiet_NaN();
                m = std::max({m, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
            }
            return m;
        });
    };
    auto plan = detail::planSubsteps(m_grid, maxParticleSpeed(), dt, m_options.limits, m_stepCount, m_time);
    if (!plan) return Status::failureFrom(plan);
    const int substeps = *plan;
    const double sub = dt / substeps;
    const MacGrid savedGrid = m_grid;
    const auto savedPositions = m_positions;
    const auto savedVelocities = m_velocities;
    auto restore = [&](const Status& failure) {
        m_grid = savedGrid;
        m_positions = savedPositions;
        m_velocities = savedVelocities;
        return failure;
    };
    for (int s = 0; s < substeps; ++s) {
        if (auto status = substep(sub); !status) return restore(status);
        const double speed = maxParticleSpeed();
        if (!std::isfinite(speed) || !m_grid.allFinite(m_options.threads))
            return restore(Status::failure(detail::divergedMessage(m_stepCount, m_time, "non-finite velocity")));
        const double cfl = speed * sub / m_grid.cellSize();
        if (cfl > m_options.limits.maxCfl)
            return restore(Status::failure(detail::divergedMessage(
                m_stepCount, m_time, "CFL number " + std::to_string(cfl) + " over the limit " + std::to_string(m_options.limits.maxCfl))));
    }
    m_lastSubsteps = substeps;
    m_time += dt;
    ++m_stepCount;
    return Ok{};
}

// ---------------------------------------------------------------------------------------------

Result<FluidScalarGrid> particleDensityGrid(std::span<const geom::Point3> particles, const MacGrid& grid, int particlesPerCell,
                                            const DensityGridOptions& options) {
    using R = Result<FluidScalarGrid>;
    if (options.samplesPerCell < 1 || options.samplesPerCell > 8) return R::failure("density grid: samplesPerCell must be in 1..8");
    if (!(options.kernelRadiusCells > 0) || !std::isfinite(options.kernelRadiusCells))
        return R::failure("density grid: kernelRadiusCells must be positive and finite");
    if (particlesPerCell < 1) return R::failure("density grid: particlesPerCell must be >= 1");
    const int dims = grid.dimension();
    const double h = grid.cellSize();
    FluidScalarGrid out;
    out.spacing = h / options.samplesPerCell;
    out.origin = grid.origin();
    double nodes = 1;
    for (int a = 0; a < 3; ++a) {
        if (a < dims) {
            out.dims[a] = grid.size(a) * options.samplesPerCell + 3;  // the domain's nodes and one more on each side
            out.origin[a] -= out.spacing;
        } else {
            out.dims[a] = 1;
            out.origin[a] += 0.5 * h;
        }
        nodes *= out.dims[a];
    }
    if (nodes * sizeof(float) > double(grid.spec().memoryBudgetBytes))
        return R::failure("density grid: " + std::to_string(nodes) + " nodes are over the memory budget");
    out.values.assign(std::size_t(nodes), 0.0f);

    const double radius = options.kernelRadiusCells * h;
    // W̄: the kernel summed over a uniform liquid of particlesPerCell / h^d particles per unit volume.
    const double integral = dims == 3 ? 4 * std::numbers::pi * radius * radius * radius * 16.0 / 315.0 : std::numbers::pi * radius * radius / 4.0;
    const double full = particlesPerCell / std::pow(h, dims) * integral;
    const double inv = 1.0 / out.spacing;
    const int reach = int(std::ceil(radius * inv));
    for (const auto& p : particles) {
        std::array<int, 3> c{0, 0, 0}, lo{0, 0, 0}, hi{0, 0, 0};
        for (int a = 0; a < dims; ++a) {
            c[a] = int(std::lround((p[a] - out.origin[a]) * inv));
            lo[a] = std::max(0, c[a] - reach);
            hi[a] = std::min(out.dims[a] - 1, c[a] + reach);
        }
        for (int k = lo[2]; k <= hi[2]; ++k)
            for (int j = lo[1]; j <= hi[1]; ++j)
                for (int i = lo[0]; i <= hi[0]; ++i) {
                    const double dx = out.origin.x + i * out.spacing - p.x, dy = out.origin.y + j * out.spacing - p.y,
                                 dz = dims == 3 ? out.origin.z + k * out.spacing - p.z : 0.0;
                    const double s2 = (dx * dx + dy * dy + dz * dz) / (radius * radius);
                    if (s2 >= 1) continue;
                    const double w = (1 - s2) * (1 - s2) * (1 - s2);
                    out.values[std::size_t(i) + std::size_t(out.dims[0]) * (std::size_t(j) + std::size_t(out.dims[1]) * std::size_t(k))] +=
                        float(w / full);
                }
    }
    return out;
}

Result<FluidScalarGrid> particleDensityGrid(const FlipSolver& solver, const DensityGridOptions& options) {
    return particleDensityGrid(solver.positions(), solver.grid(), solver.particlesPerCell(), options);
}

}  // namespace isolab::animation
