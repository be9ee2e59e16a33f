#pragma once
/// @file Fluid.h
/// @brief Fluid simulation (course notes: fluid), Qt- and VTK-free: incompressible Navier-Stokes on
/// a staggered MAC grid in 2D and 3D by operator splitting (Stam 1999, "Stable fluids"; Bridson &
/// Müller-Fischer 2007, "Fluid simulation", SIGGRAPH course notes), and a free-surface liquid by
/// FLIP/PIC (Zhu & Bridson 2005, "Animating sand as a fluid") whose particles can be splatted into a
/// scalar grid for the isosurface engine.
///
/// Units and conventions. Everything is SI: lengths in metres (m), times in seconds (s), velocities
/// in m/s, accelerations in m/s², densities in kg/m³, kinematic viscosity in m²/s, pressure in Pa.
/// No axis is "up" by itself: gravity is an option (default −y, 9.81 m/s², so that 2D scenes in the
/// x–y plane fall "down").
///
/// The grid. nx × ny × nz cubic cells of edge h; cell (i, j, k) spans origin + h·[i, i+1] × [j, j+1]
/// × [k, k+1]. 2D is the same grid with nz = 1: then there is no z velocity, no z walls take part,
/// and every stencil is the 2D one (the z faces exist but stay zero). The MAC layout stores the x
/// velocity u at the centres of the x faces, (i, j + ½, k + ½)·h for i in [0, nx], and likewise v
/// and w. Arrays are x-fastest: cell (i, j, k) is i + nx·(j + ny·k); u face (i, j, k) is
/// i + (nx+1)·(j + ny·k), v face i + nx·(j + (ny+1)·k), w face i + nx·(j + ny·k).
///
/// Boundaries. The six domain walls are solid, each no-slip or free-slip, and may move tangentially
/// (a lid): no-slip ghost values are 2·u_wall − u_inside, free-slip ghost values mirror the inside.
/// Solid cells inside the domain (obstacles, from a per-cell mask or a signed-distance callback) are
/// static: every face touching one has zero velocity.
///
/// Failures. Bad input (h <= 0, cell counts < 1, a grid over the memory budget, a time step that is
/// <= 0 or not finite, negative or non-finite viscosity or density) is a Result with a message and
/// nothing is allocated. A step whose velocities become non-finite, or whose CFL number
/// (max |u|·dt/h per substep) exceeds the limit, fails with "the fluid diverged at step k, t = ... s
/// (reason): reduce the time step" and the state stays at the last good step.
///
/// Threads. The solvers' loops run on geom::parallelFor (`threads`, 0: every core) over fixed
/// chunks; sums (CG's dot products, particle-to-grid weights) are added per chunk in chunk order,
/// so the state after any number of steps is the same bit for bit on any number of threads.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "isolab/geom/Parallel.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Vector3.h"

namespace isolab::animation {

// ---------------------------------------------------------------------------------------------
// The MAC grid

enum class WallType : std::uint8_t { NoSlip, FreeSlip };

/// The domain walls, in the order of FluidGridSpec::walls.
enum class Wall : std::uint8_t { XMin = 0, XMax, YMin, YMax, ZMin, ZMax };

struct WallCondition {
    WallType type = WallType::FreeSlip;
    /// m/s: the wall's own velocity (a moving lid). Only the tangential components count, and only
    /// for no-slip walls; the normal velocity at a wall is always zero.
    geom::Vector3 velocity{0, 0, 0};
};

/// 2 GiB: the default memory budget of a grid and its solver.
inline constexpr std::size_t defaultFluidMemoryBudget = std::size_t(2) << 30;

struct FluidGridSpec {
    std::array<int, 3> cells{64, 64, 1};  ///< nx, ny, nz (>= 1 each; nz = 1 is 2D)
    double cellSize = 0.01;               ///< h, m (> 0, finite)
    geom::Point3 origin{0, 0, 0};         ///< m: the corner of cell (0, 0, 0)
    std::array<WallCondition, 6> walls{}; ///< indexed by Wall
    /// Bytes the grid and its solvers may use; create() refuses a grid whose estimate
    /// (estimateFluidMemoryBytes) is over it, before allocating anything.
    std::size_t memoryBudgetBytes = defaultFluidMemoryBudget;
};

/// The memory a grid of these cells and its solver need (velocities, copies, labels, the pressure
/// matrix and its preconditioner), bytes. Liquid adds particlesPerCell particles per cell.
double estimateFluidMemoryBytes(const std::array<int, 3>& cells, int particlesPerCell = 0);

enum class CellType : std::uint8_t { Fluid, Air, Solid };

/// A staggered grid with velocities on faces and a label per cell.
class MacGrid {
public:
    /// Fails on cell counts < 1, h <= 0 or not finite, non-finite origin or wall velocity, or an
    /// estimate over the memory budget ("512 x 512 x 512 cells need 32.0 GiB, over the budget of
    /// 2.0 GiB"). Every cell starts Fluid, every velocity zero.
    static Result<MacGrid> create(const FluidGridSpec& spec);

    const FluidGridSpec& spec() const { return m_spec; }
    int nx() const { return m_n[0]; }
    int ny() const { return m_n[1]; }
    int nz() const { return m_n[2]; }
    int size(int axis) const { return m_n[axis]; }
    bool is2D() const { return m_n[2] == 1; }
    int dimension() const { return is2D() ? 2 : 3; }
    double cellSize() const { return m_spec.cellSize; }
    geom::Point3 origin() const { return m_spec.origin; }
    std::size_t cellCount() const { return m_types.size(); }
    std::size_t cellIndex(int i, int j, int k) const { return std::size_t(i) + std::size_t(m_n[0]) * (std::size_t(j) + std::size_t(m_n[1]) * std::size_t(k)); }
    geom::Point3 cellCentre(int i, int j, int k) const;

    /// The face grid of a velocity component: (nx+1, ny, nz) for axis 0 and so on.
    std::array<int, 3> faceDims(int axis) const;
    std::size_t faceIndex(int axis, int i, int j, int k) const {
        const auto& d = m_faceDims[axis];
        return std::size_t(i) + std::size_t(d[0]) * (std::size_t(j) + std::size_t(d[1]) * std::size_t(k));
    }
    std::vector<double>& faces(int axis) { return m_faces[axis]; }             ///< m/s
    const std::vector<double>& faces(int axis) const { return m_faces[axis]; }  ///< m/s
    double face(int axis, int i, int j, int k) const { return m_faces[axis][faceIndex(axis, i, j, k)]; }
    double& face(int axis, int i, int j, int k) { return m_faces[axis][faceIndex(axis, i, j, k)]; }
    /// The face value with ghosts: a tangential index one outside the grid (-1 or n) gives the wall's
    /// ghost value (no-slip: 2·u_wall − u_inside; free-slip: u_inside); the normal index is clamped.
    double faceWithGhosts(int axis, int i, int j, int k) const;

    CellType cellType(int i, int j, int k) const { return m_types[cellIndex(i, j, k)]; }
    void setCellType(int i, int j, int k, CellType t) { m_types[cellIndex(i, j, k)] = t; }
    const std::vector<CellType>& cellTypes() const { return m_types; }
    std::vector<CellType>& cellTypes() { return m_types; }
    /// Outside the grid counts as solid (the walls).
    bool isSolid(int i, int j, int k) const;
    /// True when the face separates a solid (or a wall) from anything: its velocity is fixed at 0.
    bool isSolidFace(int axis, int i, int j, int k) const;
    /// Whether face (axis, i, j, k), open (not solid), has a Fluid cell on either side.
    bool touchesFluid(int axis, int i, int j, int k) const;
    /// Calls f(axis, i, j, k, faceIndex) for every open face (not isSolidFace), axis by axis, x
    /// fastest. @p f may change the faces' velocities, not the cell types.
    template <class F>
    void forEachOpenFace(F&& f) const {
        for (int a = 0; a < dimension(); ++a) {
            const auto d = faceDims(a);
            for (int k = 0; k < d[2]; ++k)
                for (int j = 0; j < d[1]; ++j)
                    for (int i = 0; i < d[0]; ++i)
                        if (!isSolidFace(a, i, j, k)) f(a, i, j, k, faceIndex(a, i, j, k));
        }
    }
    /// forEachOpenFace on up to @p threads workers (0: every core), rows of faces (fixed j, k) a
    /// task: @p f must write only what face (axis, i, j, k) owns and read nothing another call writes.
    template <class F>
    void forEachOpenFaceParallel(int threads, F&& f) const {
        for (int a = 0; a < dimension(); ++a) {
            const auto d = faceDims(a);
            forEachRowParallel(threads, d, [&](int j, int k) {
                for (int i = 0; i < d[0]; ++i)
                    if (!isSolidFace(a, i, j, k)) f(a, i, j, k, faceIndex(a, i, j, k));
            });
        }
    }
    /// Calls f(i, j, k, cellIndex) for every cell, rows of cells (fixed j, k) a task on up to
    /// @p threads workers: @p f must write only what its cell owns.
    template <class F>
    void forEachCellParallel(int threads, F&& f) const {
        forEachRowParallel(threads, m_n, [&](int j, int k) {
            for (int i = 0; i < m_n[0]; ++i) f(i, j, k, cellIndex(i, j, k));
        });
    }

    /// Marks the cells whose mask value is non-zero as Solid and the others Fluid. @p mask has
    /// cellCount() entries, x fastest. Fails on a wrong size.
    Status setSolidMask(std::span<const std::uint8_t> mask);
    /// Marks Solid the cells whose centre has signedDistance(point) < 0 (point in m; negative inside
    /// the obstacle), leaving the others as they are. @return the number of cells marked.
    std::size_t addSolid(const std::function<double(const geom::Point3&)>& signedDistance);

    /// The velocity component @p axis at a point in grid units (cell (i,j,k) spans [i, i+1] ...),
    /// trilinear, the point clamped to the domain, ghosts beyond the walls. m/s.
    double sampleComponent(int axis, const std::array<double, 3>& gridPoint) const;
    /// As above, also giving the least and greatest of the face values interpolated (for limiters).
    double sampleComponent(int axis, const std::array<double, 3>& gridPoint, double& lo, double& hi) const;
    /// The interpolated velocity at a point in grid units (z ignored in 2D). m/s.
    geom::Vector3 velocityAtGrid(const std::array<double, 3>& gridPoint) const;
    /// The interpolated velocity at a point in metres. m/s.
    geom::Vector3 velocityAt(const geom::Point3& point) const;
    /// Grid units from metres and back.
    std::array<double, 3> toGrid(const geom::Point3& point) const;
    geom::Point3 fromGrid(const std::array<double, 3>& gridPoint) const;

    /// ∇·u of a cell, 1/s.
    double divergence(int i, int j, int k) const;
    /// The largest |∇·u| over Fluid cells, 1/s. @p threads: workers (0: every core).
    double maxAbsDivergence(int threads = 1) const;
    /// The largest |component| over all faces, m/s (the CFL speed); NaN if any is not finite.
    double maxFaceSpeed(int threads = 1) const;
    /// False if any face velocity is NaN or infinite.
    bool allFinite(int threads = 1) const;

    /// Sets the velocity of every solid face (walls and obstacles) to zero.
    void enforceSolidFaces(int threads = 1);

private:
    /// Calls row(j, k) for the d[1] × d[2] rows of d[0] entries, about 4096 entries a task.
    template <class Row>
    static void forEachRowParallel(int threads, const std::array<int, 3>& d, Row&& row) {
        geom::ParallelOptions options;
        options.threads = threads;
        options.grain = std::max<std::int64_t>(1, 4096 / d[0]);
        geom::parallelFor(
            std::int64_t(d[1]) * d[2],
            [&](std::int64_t r0, std::int64_t r1) {
                for (std::int64_t r = r0; r < r1; ++r) row(int(r % d[1]), int(r / d[1]));
                return true;
            },
            options);
    }
    explicit MacGrid(const FluidGridSpec& spec);
    FluidGridSpec m_spec;
    std::array<int, 3> m_n{};
    std::array<std::array<int, 3>, 3> m_faceDims{};
    std::array<std::vector<double>, 3> m_faces;
    std::vector<CellType> m_types;
};

// ---------------------------------------------------------------------------------------------
// Pressure projection

enum class PressureSolver : std::uint8_t {
    Auto,               ///< Direct in 2D, ConjugateGradient in 3D (where LDLT's fill-in is large)
    Direct,             ///< Eigen SimplicialLDLT, factorised once per domain (cell labels)
    ConjugateGradient,  ///< conjugate gradients, block-Jacobi incomplete Cholesky (Eigen's per block), warm-started
};

struct ProjectionOptions {
    double density = 1000;       ///< ρ, kg/m³ (> 0): only scales the reported pressure
    PressureSolver solver = PressureSolver::Auto;
    double tolerance = 1e-8;     ///< CG: relative residual |Ap − b| / |b|
    int maxIterations = 2000;    ///< CG iterations
    int threads = 0;             ///< workers (0: every core); the LDLT solve itself is serial
};

struct ProjectionReport {
    int iterations = 0;              ///< CG iterations (0 for the direct solver)
    double residual = 0;             ///< relative residual reached
    double maxDivergenceBefore = 0;  ///< 1/s
    double maxDivergenceAfter = 0;   ///< 1/s
    bool reusedFactorisation = false;
};

/// Keeps the factorisation (or preconditioner) and the last pressure between projections; reused
/// while the cell labels do not change.
class PressureProjector {
public:
    PressureProjector();
    PressureProjector(PressureProjector&&) noexcept;
    PressureProjector& operator=(PressureProjector&&) noexcept;
    ~PressureProjector();

    /// Makes the velocity of @p grid divergence-free over its Fluid cells: solves the Poisson
    /// equation (Δt/ρ) ∇²p = ∇·u* with p = 0 in Air cells (a free surface) and ∂p/∂n such that
    /// the normal velocity at solid faces is zero, then u = u* − (Δt/ρ) ∇p. Closed regions (no Air
    /// neighbour) get a zero-mean right-hand side, so the pressure is defined up to a constant.
    /// Fails on a non-positive or non-finite dt or if the solver fails (message says why).
    Result<ProjectionReport> project(MacGrid& grid, double dt, const ProjectionOptions& options);

    /// The last pressure, Pa, one per cell (zero outside Fluid cells).
    const std::vector<double>& pressure() const { return m_pressure; }

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    std::vector<double> m_pressure;
};

// ---------------------------------------------------------------------------------------------
// Divergence and substeps

struct FluidStepLimits {
    /// Adaptive substeps: each step of dt is split into ceil(CFL / targetCfl) substeps, at most
    /// maxSubsteps. false: one substep per step.
    bool adaptiveSubsteps = true;
    double targetCfl = 1.0;
    int maxSubsteps = 32;
    /// A substep whose CFL (max |u|·Δt/h) is over maxCfl diverges, as does a non-finite velocity.
    double maxCfl = 5.0;
};

namespace detail {
class ImplicitViscosity;  // FluidPoisson.h
}

// ---------------------------------------------------------------------------------------------
// Stable fluids: a single phase filling every non-solid cell (smoke, water in a closed box)

enum class AdvectionScheme : std::uint8_t {
    SemiLagrangian,  ///< Stam 1999: RK2 backtrace, trilinear, first order in space
    MacCormack,      ///< Selle et al. 2008: a forward and a backward semi-Lagrangian step, the error corrected, clamped to the stencil's extrema (second order)
};

/// Smoke's body forces (Fedkiw, Stam & Jensen 2001, "Visual simulation of smoke", section 3):
/// buoyancy f = densityAcceleration·s + temperatureAcceleration·T per unit mass, with s the dye
/// (smoke density) and T the temperature above the ambient, and vorticity confinement
/// f = ε h (N × ω), N = ∇|ω| / |∇|ω||, which gives back the small swirls numerical dissipation
/// takes away.
struct SmokeForces {
    geom::Vector3 densityAcceleration{0, 0, 0};      ///< m/s² per unit dye: −α·up (smoke is heavier than air)
    geom::Vector3 temperatureAcceleration{0, 0, 0};  ///< m/s² per unit temperature: β·up (hot air rises)
    double vorticityConfinement = 0;                 ///< ε, dimensionless (>= 0; 0: off)
};

/// Cells held at a dye and temperature, their faces at an inflow velocity, every substep (before
/// advection, so the inflow is projected with the rest).
struct FluidSource {
    std::vector<std::uint8_t> cells;  ///< per cell (cellCount() entries, x fastest): non-zero inside
    double dye = 1;                   ///< dimensionless (>= 0)
    double temperature = 0;           ///< above the ambient (>= 0)
    /// m/s held on the faces of the source's cells (an inflow); none: the flow passes through.
    std::optional<geom::Vector3> velocity;
};

enum class ViscosityScheme : std::uint8_t {
    Explicit,  ///< forward Euler, sub-cycled so that ν·Δt/h² stays under 0.9/(2·dimension)
    Implicit,  ///< backward Euler per velocity component, solved by the projection's CG: no sub-cycles
};

struct StableFluidOptions {
    double density = 1000;                 ///< ρ, kg/m³ (> 0)
    double viscosity = 0;                  ///< ν, kinematic, m²/s (>= 0)
    geom::Vector3 gravity{0, -9.81, 0};    ///< body force per unit mass, m/s²
    AdvectionScheme advection = AdvectionScheme::MacCormack;
    ViscosityScheme viscosityScheme = ViscosityScheme::Explicit;
    ProjectionOptions projection{};
    FluidStepLimits limits{};
    int threads = 0;  ///< workers (0: every core, >= 0); overrides projection.threads
    SmokeForces smoke{};
};

/// Stam's splitting per substep: hold the source, advect (u, the dye and the temperature), add body
/// forces, diffuse (ViscosityScheme), then project.
class StableFluidSolver {
public:
    /// Fails on invalid options (density <= 0, viscosity < 0, non-finite values, targetCfl or
    /// maxCfl <= 0, maxSubsteps < 1). Every non-solid cell of @p grid becomes Fluid.
    static Result<StableFluidSolver> create(MacGrid grid, const StableFluidOptions& options);

    /// Advances by @p dt seconds (> 0, finite), in substeps (FluidStepLimits). Failure: bad dt, or
    /// "the fluid diverged at step k, t = ... s (reason): reduce the time step"; the state then
    /// stays at the last good step.
    Status step(double dt);

    const MacGrid& grid() const { return m_grid; }
    /// The grid, to set an initial velocity; call before stepping (labels must not be changed).
    MacGrid& grid() { return m_grid; }
    /// A passive scalar per cell (dimensionless: smoke density), advected with the flow.
    std::vector<double>& dye() { return m_dye; }
    const std::vector<double>& dye() const { return m_dye; }
    /// The temperature above the ambient per cell, advected like the dye (buoyancy's T).
    std::vector<double>& temperature() { return m_temperature; }
    const std::vector<double>& temperature() const { return m_temperature; }
    /// Sets (or, with no cells, removes) the source. Fails on a mask of the wrong size or a
    /// negative or non-finite value.
    Status setSource(FluidSource source);
    const std::vector<double>& pressure() const { return m_projector.pressure(); }  ///< Pa
    const StableFluidOptions& options() const { return m_options; }
    double time() const { return m_time; }  ///< s
    std::uint64_t stepCount() const { return m_stepCount; }
    int lastSubsteps() const { return m_lastSubsteps; }
    const ProjectionReport& lastProjection() const { return m_lastProjection; }

private:
    StableFluidSolver(MacGrid grid, const StableFluidOptions& options);
    Status substep(double dt);
    MacGrid m_grid;
    StableFluidOptions m_options;
    PressureProjector m_projector;
    std::vector<double> m_dye;
    std::vector<double> m_temperature;
    FluidSource m_source;
    std::shared_ptr<detail::ImplicitViscosity> m_viscosity;  // made on the first implicit step
    double m_time = 0;
    std::uint64_t m_stepCount = 0;
    int m_lastSubsteps = 0;
    ProjectionReport m_lastProjection;
};

// ---------------------------------------------------------------------------------------------
// FLIP/PIC liquid

struct FlipOptions {
    double density = 1000;               ///< ρ, kg/m³ (> 0)
    geom::Vector3 gravity{0, -9.81, 0};  ///< m/s²
    /// The FLIP share of the particle velocity update: 1 = pure FLIP (noisy), 0 = pure PIC
    /// (viscous); Zhu & Bridson use 0.95.
    double flipRatio = 0.95;
    int particlesPerAxis = 2;            ///< seeding: particlesPerAxis^dimension per cell (1..4)
    std::uint32_t seed = 1;              ///< seeding jitter
    int extrapolationLayers = 3;         ///< cells of velocity extrapolated into air
    ProjectionOptions projection{};
    FluidStepLimits limits{};
    int threads = 0;                     ///< workers (0: every core, >= 0); overrides projection.threads
};

/// Particles carry position and velocity; each substep: particle-to-grid (trilinear weights per face
/// grid), label cells with particles Fluid and the others Air, gravity, projection with p = 0 in air,
/// velocity extrapolation, grid-to-particle (FLIP/PIC blend), RK2 advection through the grid,
/// particles kept inside the domain and out of solid cells.
class FlipSolver {
public:
    /// Fails on invalid options (density <= 0, flipRatio outside [0, 1], particlesPerAxis outside
    /// 1..4, limits as for StableFluidSolver).
    static Result<FlipSolver> create(MacGrid grid, const FlipOptions& options);

    /// Seeds particlesPerAxis^dimension jittered particles in every non-solid cell whose seed
    /// points satisfy insideLiquid(point) < 0 (a signed distance, m, negative inside), at rest.
    /// @return the number of particles added.
    std::size_t addLiquid(const std::function<double(const geom::Point3&)>& insideLiquid);
    /// addLiquid for the axis-aligned box [lo, hi] (m).
    std::size_t addLiquidBox(const geom::Point3& lo, const geom::Point3& hi);

    /// As StableFluidSolver::step.
    Status step(double dt);

    const MacGrid& grid() const { return m_grid; }
    const std::vector<geom::Point3>& positions() const { return m_positions; }   ///< m
    const std::vector<geom::Vector3>& velocities() const { return m_velocities; }  ///< m/s
    std::vector<geom::Vector3>& velocities() { return m_velocities; }
    /// Cells holding at least one particle (as labelled by the last step, or now if none).
    std::size_t liquidCellCount() const;
    const FlipOptions& options() const { return m_options; }
    double time() const { return m_time; }
    std::uint64_t stepCount() const { return m_stepCount; }
    int lastSubsteps() const { return m_lastSubsteps; }
    const ProjectionReport& lastProjection() const { return m_lastProjection; }
    /// Particles per cell at seeding, for particleDensityGrid's normalisation.
    int particlesPerCell() const;

private:
    FlipSolver(MacGrid grid, const FlipOptions& options);
    Status substep(double dt);
    void labelCells();
    MacGrid m_grid;
    FlipOptions m_options;
    PressureProjector m_projector;
    std::vector<geom::Point3> m_positions;
    std::vector<geom::Vector3> m_velocities;
    double m_time = 0;
    std::uint64_t m_stepCount = 0;
    int m_lastSubsteps = 0;
    ProjectionReport m_lastProjection;
};

// ---------------------------------------------------------------------------------------------
// Particles to a scalar grid (for the isosurface engine)

/// Samples on the nodes of a regular grid: value (i, j, k) at origin + spacing·(i, j, k), m,
/// values[i + dims[0]·(j + dims[1]·k)]. In 2D dims[2] = 1 (a marching-squares image).
struct FluidScalarGrid {
    std::array<int, 3> dims{0, 0, 0};
    double spacing = 0;            ///< m
    geom::Point3 origin{0, 0, 0};  ///< m
    std::vector<float> values;
    double isoLevel = 0.5;         ///< the liquid surface: values > isoLevel are inside
};

struct DensityGridOptions {
    int samplesPerCell = 2;        ///< nodes per fluid cell along each axis (1..8)
    double kernelRadiusCells = 1.5;  ///< the splat radius R in fluid cells (> 0)
};

/// A smoothed particle splat: value(x) = Σ_p W(|x − x_p| / R) / W̄, with W(s) = (1 − s²)³ for s < 1
/// and W̄ the sum inside a uniformly seeded liquid (particlesPerCell per cell of edge h), so the
/// interior is ≈ 1, the outside 0, and the surface lies near isoLevel = 0.5. The nodes cover the
/// domain plus one spacing on every side (so the surface closes at the walls). Fails on bad options
/// or a grid over the memory budget of the fluid grid.
Result<FluidScalarGrid> particleDensityGrid(std::span<const geom::Point3> particles, const MacGrid& grid,
                                            int particlesPerCell, const DensityGridOptions& options = {});
Result<FluidScalarGrid> particleDensityGrid(const FlipSolver& solver, const DensityGridOptions& options = {});

namespace detail {
/// Holds the source's cells at its dye and temperature and the faces of its cells at its velocity.
void applySource(MacGrid& grid, const FluidSource& source, std::vector<double>& dye, std::vector<double>& temperature, int threads);
/// Adds buoyancy and vorticity confinement (SmokeForces) over dt to the open faces.
void addSmokeForces(MacGrid& grid, const SmokeForces& forces, const std::vector<double>& dye, const std::vector<double>& temperature, double dt,
                    int threads);
/// Checks a time step and a grid against the limits: the number of substeps for dt, or a failure.
Result<int> planSubsteps(const MacGrid& grid, double maxSpeed, double dt, const FluidStepLimits& limits,
                         std::uint64_t stepCount, double time);
Status validateLimits(const FluidStepLimits& limits);
std::string divergedMessage(std::uint64_t stepCount, double time, const std::string& reason);
}  // namespace detail

}  // namespace isolab::animation
