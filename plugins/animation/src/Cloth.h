#pragma once
/// @file Cloth.h
/// @brief Cloth and cable simulation (course notes: cloth modelling), Qt- and VTK-free: a mass-spring
/// particle system with structural, shear and bend springs (Provot 1995), integrated implicitly
/// (Baraff & Witkin 1998, "Large steps in cloth simulation"), by position-based dynamics (Müller et
/// al. 2007) or by symplectic Euler; collisions with spheres, planes and static triangle meshes,
/// self-collision, pinned particles, divergence detection, and a frame cache for scrubbing.
///
/// Units and conventions. Everything here is SI: lengths in metres (m), masses in kilograms (kg),
/// times in seconds (s), forces in newtons, stiffness in N/m, damping in N·s/m, energies in joules.
/// Scene meshes are in millimetres (TriangleMesh.h): the functions that read or write a TriangleMesh
/// take the scale explicitly (metresPerMeshUnit, meshUnitsPerMetre). No axis is "up" by itself:
/// gravity is an option (default −z, 9.81 m/s²). A particle with inverse mass 0 is pinned: it never
/// moves and its velocity is zero.
///
/// Failures. Bad input (negative masses, non-finite stiffness, a zero time step, indices out of
/// range) is a Result with a message; a simulation that diverges (non-finite state, kinetic energy or
/// spring strain over DivergenceLimits) reports it from step(), and the state stays at the last good
/// frame.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/geom/Vector3.h"

namespace isolab::animation {

// ---------------------------------------------------------------------------------------------
// The particle system

/// Provot's three spring families: along the grid lines (structural), across the cells' diagonals
/// (shear), and skipping one particle (bend). A triangle mesh has structural edges and bend springs
/// across shared edges.
enum class SpringKind : std::uint8_t { Structural, Shear, Bend };

/// A linear spring between particles a and b: force k (l − l0) along the spring, plus damping
/// c ((v_b − v_a) · u) u on the relative velocity along it (u the unit direction from a to b).
struct Spring {
    std::uint32_t a = 0, b = 0;
    double restLength = 0;    ///< l0, m (> 0)
    double stiffness = 0;     ///< k, N/m (mass-spring integrators)
    double damping = 0;       ///< c, N·s/m
    double pbdStiffness = 1;  ///< position-based dynamics: the fraction of the constraint error corrected per solve, [0, 1]
    SpringKind kind = SpringKind::Structural;
};

/// The parameters of one spring family in the builders. A family with enabled = false (or zero
/// stiffness and pbdStiffness) makes no springs.
struct SpringParameters {
    double stiffness = 0;     ///< N/m
    double damping = 0;       ///< N·s/m
    double pbdStiffness = 1;  ///< [0, 1]
    bool enabled = true;
};

/// Particles (#P), springs and an optional surface. Positions m, velocities m/s, inverse masses 1/kg
/// (0 = pinned).
struct ParticleSystem {
    std::vector<geom::Point3> positions;    ///< #P, m
    std::vector<geom::Vector3> velocities;  ///< #P, m/s
    std::vector<double> inverseMasses;      ///< #P, 1/kg; 0 pins the particle
    std::vector<Spring> springs;
    /// #F triangles over the particles (counter-clockwise), or empty (a cable): the output mesh and
    /// point–triangle self-collision use them.
    std::vector<std::array<std::uint32_t, 3>> triangles;
    /// Per spring, its colour for position-based dynamics: no two springs of one colour share a
    /// particle, so a colour's constraints are projected in parallel (Gauss–Seidel colour by colour).
    /// The builders fill it; empty, the simulation colours the springs itself (colourSprings).
    std::vector<std::uint32_t> springColours;

    std::size_t size() const { return positions.size(); }
    bool isPinned(std::size_t i) const { return inverseMasses[i] == 0; }
};

/// Checks sizes, finite values, inverse masses >= 0, spring indices and rest lengths > 0, stiffness
/// and damping finite and >= 0, pbdStiffness in [0, 1], triangle indices, and that springColours
/// (when given) has one colour per spring with no two springs of a colour on one particle. The
/// message names the first offender ("spring 12: stiffness is not finite").
Status validateParticleSystem(const ParticleSystem& system);

/// A greedy colouring of the springs (first fit in spring order: each spring takes the lowest
/// colour that neither of its particles has yet), at most 2·degree − 1 colours. For a mesh cloth,
/// whose springs have no pattern to exploit; a grid has its own 12-colour partition
/// (makeGridCloth). Spring indices must be valid.
std::vector<std::uint32_t> colourSprings(const ParticleSystem& system);

/// Total mass of the free (unpinned) particles, kg.
double freeMass(const ParticleSystem& system);

/// A rectangular cloth of nx × ny particles; particle (i, j) (0 <= i < nx, 0 <= j < ny) has index
/// i + nx·j and sits at origin + uAxis·width·i/(nx−1) + vAxis·height·j/(ny−1).
struct GridClothOptions {
    int nx = 11, ny = 11;                ///< particles per row and per column, >= 2
    double width = 1, height = 1;        ///< m, along uAxis and vAxis
    geom::Point3 origin;                 ///< position of particle (0, 0), m
    geom::Vector3 uAxis{1, 0, 0};        ///< direction of the rows (normalised by the builder)
    geom::Vector3 vAxis{0, 1, 0};        ///< direction of the columns (not parallel to uAxis)
    double totalMass = 0.5;              ///< kg, lumped by area (a corner gets a quarter cell, an edge half)
    SpringParameters structural{2000, 1, 1};
    SpringParameters shear{500, 0.5, 1};
    SpringParameters bend{20, 0.05, 0.5};
    std::vector<std::pair<int, int>> pinned;  ///< (i, j) of the pinned particles
};
/// The grid index of particle (i, j).
constexpr std::uint32_t gridIndex(int nx, int i, int j) { return static_cast<std::uint32_t>(i + nx * j); }
/// Builds the grid: structural springs between row and column neighbours, shear springs on both
/// diagonals of each cell, bend springs between particles two apart along rows and columns;
/// triangles split each cell along its (i, j)–(i+1, j+1) diagonal. The springs get 12 colours, two
/// per direction of each family (by the parity of i, j, or of i/2, j/2 for bend springs): as few
/// as a particle has springs, and of even sizes.
Result<ParticleSystem> makeGridCloth(const GridClothOptions& options);

/// A cable (chain) of particleCount particles from start to end, rest length `length` (>= the
/// distance between the ends), mass lumped by length (the ends get half a segment). It starts at
/// rest length as a V dipping along sagDirection, with the apex half-way along.
struct CableOptions {
    int particleCount = 41;              ///< >= 2
    geom::Point3 start;                  ///< m
    geom::Point3 end{1, 0, 0};           ///< m
    double length = 1.2;                 ///< m
    double totalMass = 0.12;             ///< kg
    geom::Vector3 sagDirection{0, 0, -1};
    SpringParameters stretch{1e5, 1, 1};
    SpringParameters bend{0, 0, 0, false};  ///< springs between particles two apart (a stiff cable)
    bool pinStart = true, pinEnd = true;
};
Result<ParticleSystem> makeCable(const CableOptions& options);

/// A cloth on the vertices of a triangle mesh: structural springs on the edges, bend springs between
/// the two opposite vertices of each pair of triangles sharing an edge; mass lumped by area (a third
/// of each triangle to each corner). Rest lengths are the mesh's. Fails on a mesh with no triangles,
/// indices out of range, degenerate (repeated-index or zero-area) triangles or zero total area.
/// Non-manifold edges (three or more triangles) get bend springs between every pair and a warning.
struct MeshClothOptions {
    double metresPerMeshUnit = 0.001;   ///< TriangleMesh positions are mm: 0.001 makes metres
    double totalMass = 0.5;             ///< kg
    SpringParameters stretch{2000, 1, 1};
    SpringParameters bend{20, 0.05, 0.5};
    std::vector<std::uint32_t> pinned;  ///< vertex indices
};
Result<ParticleSystem> makeClothFromMesh(const geom::TriangleMesh& mesh, const MeshClothOptions& options);

// ---------------------------------------------------------------------------------------------
// Colliders

/// A solid ball. Particles are kept at least `thickness` outside its surface.
struct SphereCollider {
    geom::Point3 centre;       ///< m
    double radius = 1;         ///< m, > 0
    double thickness = 0.005;  ///< m, >= 0
    double friction = 0.3;     ///< Coulomb coefficient, >= 0
};

/// A solid half-space: the points x with (x − point) · normal < 0 are inside. Particles are kept at
/// least `thickness` above it.
struct PlaneCollider {
    geom::Point3 point;             ///< m
    geom::Vector3 normal{0, 0, 1};  ///< outward (normalised on use), non-zero
    double thickness = 0.005;       ///< m
    double friction = 0.3;
};

/// A static triangle mesh treated as a two-sided thin shell: a particle is kept at least `thickness`
/// from it on the side it was on at the start of the step (a closed mesh therefore keeps outside
/// particles outside). Triangles are held in metres with a uniform grid over their bounds.
class MeshCollider {
public:
    /// Fails on a mesh with no triangles, indices out of range or non-finite positions; degenerate
    /// triangles are skipped (with a warning).
    static Result<MeshCollider> create(const geom::TriangleMesh& mesh, double metresPerMeshUnit, double thickness,
                                       double friction);

    double thickness() const { return m_thickness; }
    double friction() const { return m_friction; }
    std::size_t triangleCount() const { return m_triangles.size(); }

    /// The closest point of the mesh to @p p among the triangles within @p radius (m); false when
    /// there is none. @p normal is the unit normal of that triangle.
    bool closestPoint(const geom::Point3& p, double radius, geom::Point3& closest, geom::Vector3& normal) const;
    /// The first crossing of the segment a → b with the mesh: the parameter t in [0, 1] and the
    /// triangle's unit normal; false when the segment does not cross it.
    bool firstCrossing(const geom::Point3& a, const geom::Point3& b, double& t, geom::Vector3& normal) const;

private:
    struct Triangle {
        geom::Point3 a, b, c;
        geom::Vector3 normal;
    };
    MeshCollider() = default;
    template <class F>
    void forEachTriangleNear(const geom::Point3& lo, const geom::Point3& hi, F&& f) const;

    std::vector<Triangle> m_triangles;
    geom::Point3 m_gridOrigin;
    double m_cellSize = 1;
    std::array<int, 3> m_gridDims{1, 1, 1};
    std::vector<std::uint32_t> m_cellStart;     ///< (cells + 1) offsets into m_cellTriangles
    std::vector<std::uint32_t> m_cellTriangles;
    double m_thickness = 0;
    double m_friction = 0;
};

/// The static obstacles of a simulation.
struct ClothColliders {
    std::vector<SphereCollider> spheres;
    std::vector<PlaneCollider> planes;
    std::vector<MeshCollider> meshes;
};

// ---------------------------------------------------------------------------------------------
// The simulation

enum class Integrator : std::uint8_t {
    /// Backward Euler with one Newton step per time step (newtonIterations) and a filtered
    /// conjugate-gradient solve, 3×3 block-Jacobi preconditioned (Baraff & Witkin 1998): stable at
    /// large time steps, dissipative.
    ImplicitEuler,
    /// Position-based dynamics (Müller et al. 2007): springs become distance constraints with
    /// pbdStiffness, projected by Gauss–Seidel colour by colour (ParticleSystem::springColours; the
    /// N/m stiffness and the spring damping are not used; airDamping damps); unconditionally
    /// stable, the cloth stretches less with more iterations or smaller steps.
    PositionBased,
    /// Symplectic (semi-implicit) Euler: the explicit reference; stable only for h < 2/ω_max.
    SymplecticEuler,
};

/// Particle–particle (and particle–triangle) self-collision, found with a uniform hash grid.
/// Particles connected by a spring, and a particle and a triangle that shares a vertex with it or
/// with one of its structural/shear neighbours, are never separated. The thickness should be below
/// the shortest structural rest length.
struct SelfCollisionOptions {
    bool enabled = false;
    double thickness = 0.01;    ///< m: the least distance kept between non-neighbour particles
    double friction = 0.1;      ///< Coulomb coefficient between cloth layers
    int iterations = 4;         ///< projection passes per step (>= 1)
    bool pointTriangle = true;  ///< also keep particles `thickness` away from non-adjacent triangles
};

/// When a step counts as diverged.
struct DivergenceLimits {
    double maxStrain = 10;        ///< |l − l0| / l0 of any spring
    double maxRmsSpeed = 1000;    ///< m/s: kinetic energy over ½ · freeMass · maxRmsSpeed² diverges
};

struct ClothSolverOptions {
    Integrator integrator = Integrator::ImplicitEuler;
    double timeStep = 1.0 / 240;         ///< h, s (> 0, finite)
    geom::Vector3 gravity{0, 0, -9.81};  ///< m/s²
    double airDamping = 0;               ///< 1/s: drag force −airDamping · m · v on every particle
    /// implicit: Newton iterations per step. 1 is Baraff & Witkin's linearly implicit step; more
    /// solve backward Euler more exactly (at that many times the cost), which keeps a cloth whose
    /// particles move far transversally in one step from gaining energy (the linearised springs
    /// have no transverse stiffness at rest length).
    int newtonIterations = 1;
    int cgMaxIterations = 1000;          ///< implicit: conjugate-gradient iterations per solve
    double cgTolerance = 1e-5;           ///< implicit: stop when |r|_P < cgTolerance · |b|_P
    int pbdIterations = 20;              ///< position-based: constraint projection sweeps per step
    int collisionIterations = 2;         ///< obstacle passes per step (>= 1)
    SelfCollisionOptions selfCollision;
    DivergenceLimits limits;
    /// Worker threads (geom::parallelFor): n > 0 at most n, 0 every core. The result does not
    /// depend on it, to the bit: every sum is made in an order fixed by the system alone.
    /// Self-collision runs on the calling thread.
    int threads = 0;
};

/// Energies of the free particles, J. Gravitational energy is −Σ m g · x (zero at the origin);
/// elastic energy Σ ½ k (l − l0)² over the springs (mass-spring stiffness).
struct ClothEnergy {
    double kinetic = 0;
    double gravitational = 0;
    double elastic = 0;
    double total() const { return kinetic + gravitational + elastic; }
};
ClothEnergy computeEnergy(const ParticleSystem& system, const geom::Vector3& gravity);

/// What the last step did (for tests and diagnostics).
struct StepStats {
    int cgIterations = 0;        ///< implicit: conjugate-gradient iterations of the step (all Newton iterations)
    bool cgConverged = true;     ///< implicit: whether every solve reached the tolerance
    std::size_t obstacleContacts = 0;  ///< particles that touched an obstacle
    std::size_t selfContacts = 0;      ///< self-collision projections (all passes)
};

/// A simulation: the particle system, its obstacles and options, the time and step count. step()
/// advances by one time step (integrate, then collisions: self-collision and obstacle passes, the
/// obstacles last, then the velocity response); on divergence it returns the failure and keeps
/// the previous state.
class ClothSimulation {
public:
    /// Fails on an invalid system (validateParticleSystem), invalid colliders or options (time step
    /// <= 0 or not finite, iteration counts < 1, negative damping or thickness...). Warns when the
    /// self-collision thickness exceeds the shortest structural spring.
    static Result<ClothSimulation> create(ParticleSystem system, ClothColliders colliders, ClothSolverOptions options);

    ClothSimulation(ClothSimulation&&) noexcept;
    ClothSimulation& operator=(ClothSimulation&&) noexcept;
    ~ClothSimulation();

    /// One time step. Failure: "the simulation diverged at step k, t = ... s (reason): reduce the
    /// time step or the stiffness"; the state is left at the last good frame (time and step count
    /// too), so the caller can change the options and go on.
    Status step();
    /// @p steps steps, stopping at the first failure.
    Status advance(int steps);

    /// New options for the following steps (same checks as create()).
    Status setOptions(const ClothSolverOptions& options);

    const ParticleSystem& state() const { return m_system; }
    const ClothColliders& colliders() const { return m_colliders; }
    const ClothSolverOptions& options() const { return m_options; }
    double time() const { return m_time; }  ///< s
    std::uint64_t stepCount() const { return m_stepCount; }
    const StepStats& lastStepStats() const { return m_stats; }
    ClothEnergy energy() const { return computeEnergy(m_system, m_options.gravity); }

private:
    struct Workspace;
    ClothSimulation(ParticleSystem system, ClothColliders colliders, ClothSolverOptions options);

    void stepImplicit();
    /// Solves A Δv = b (Workspace: diagonal, rowBlocks, preconditioner, rhs → dv) by filtered PCG.
    void solveFiltered();
    void stepPositionBased();
    void stepSymplectic();
    /// Per spring, in parallel: its force on particle a (Workspace::springForce), with
    /// @p jacobians its block J of A, with @p velocityTerm h² K (v_b − v_a) (stepImplicit).
    void computeSpringTerms(bool jacobians, bool velocityTerm);
    /// Sums spring, damping, gravity and drag forces into Workspace::force (N).
    void computeForces();
    /// Keeps the particles out of the obstacles (positions), recording the contacts of the step.
    void resolveObstacles();
    /// One pass of self-collision projection (positions), recording the contacts of the step.
    void resolveSelfCollisions();
    /// Obstacle and self-collision passes, then the velocity response (normal and friction).
    void resolveCollisions(bool positionBased);
    /// Why the step diverged, or "" (its sums are in parallel, over the workspace's partial sums).
    std::string divergenceReason();

    ParticleSystem m_system;
    ClothColliders m_colliders;
    ClothSolverOptions m_options;
    double m_time = 0;
    std::uint64_t m_stepCount = 0;
    StepStats m_stats;
    std::unique_ptr<Workspace> m_work;
};

// ---------------------------------------------------------------------------------------------
// The frame cache

/// Particle positions per frame (float, m), frame k at time k / framesPerSecond; frame 0 is the
/// initial state. Scrubbing is a lookup.
class ClothCache {
public:
    ClothCache() = default;
    ClothCache(double framesPerSecond, std::size_t particleCount, std::vector<std::array<std::uint32_t, 3>> triangles);

    double framesPerSecond() const { return m_fps; }
    std::size_t frameCount() const { return m_particleCount == 0 ? 0 : m_positions.size() / m_particleCount; }
    std::size_t particleCount() const { return m_particleCount; }
    const std::vector<std::array<std::uint32_t, 3>>& triangles() const { return m_triangles; }

    /// #P positions of frame @p k (m); the caller keeps k < frameCount().
    std::span<const std::array<float, 3>> frame(std::size_t k) const;
    /// The frame nearest to time @p seconds, clamped to the frames there are (0 when empty).
    std::size_t frameIndexAt(double seconds) const;
    /// Frame @p k as a mesh in the scene's units (meshUnitsPerMetre = 1000 for mm), with the cloth's
    /// triangles and no normals.
    geom::TriangleMesh mesh(std::size_t k, double meshUnitsPerMetre) const;

    /// Bytes needed to hold @p frames frames of @p particles particles (saturates instead of
    /// overflowing).
    static std::uint64_t bytesFor(std::uint64_t frames, std::uint64_t particles);

    void reserveFrames(std::size_t frames) { m_positions.reserve(frames * m_particleCount); }
    void appendFrame(std::span<const geom::Point3> positions);

private:
    double m_fps = 24;
    std::size_t m_particleCount = 0;
    std::vector<std::array<float, 3>> m_positions;
    std::vector<std::array<std::uint32_t, 3>> m_triangles;
};

struct BakeOptions {
    int frameCount = 48;                  ///< frames including frame 0 (the initial state), >= 1
    double framesPerSecond = 24;          ///< > 0
    int substepsPerFrame = 10;            ///< time step = 1 / (framesPerSecond · substepsPerFrame)
    std::uint64_t memoryBudgetBytes = 512ull << 20;  ///< the cache may not need more
    /// Called after each frame with the fraction done (0, 1]; returning false cancels.
    std::function<bool(double fraction)> progress;
};

enum class BakeOutcome : std::uint8_t { Completed, Cancelled, Diverged };

struct ClothBake {
    ClothCache cache;                     ///< the frames done (all of them when Completed)
    BakeOutcome outcome = BakeOutcome::Completed;
    std::string message;                  ///< why it stopped early ("" when Completed)
};

/// Simulates options.frameCount frames and stores them. The solver's timeStep is replaced by
/// 1 / (framesPerSecond · substepsPerFrame). Fails (nothing simulated) on bad input or when the
/// cache would exceed memoryBudgetBytes ("480 frames of 10000 particles need 54.9 MiB, over the
/// budget of 32.0 MiB"). A cancel or a divergence is not a failure: the result holds the frames
/// done, its outcome and message, and a warning with the same message.
Result<ClothBake> bakeCloth(ParticleSystem system, ClothColliders colliders, ClothSolverOptions solver,
                            const BakeOptions& options);

// ---------------------------------------------------------------------------------------------
// Internals exposed for tests

namespace detail {

/// A symmetric 3×3 matrix.
struct Sym3 {
    double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    geom::Vector3 operator*(const geom::Vector3& v) const {
        return {xx * v.x + xy * v.y + xz * v.z, xy * v.x + yy * v.y + yz * v.z, xz * v.x + yz * v.y + zz * v.z};
    }
};

/// ∂f_a/∂x_b of a spring from a to b (f_a the spring force on a; ∂f_a/∂x_a = −K):
/// K = k [u uᵀ + (1 − l0/l)(I − u uᵀ)]. With @p definite, the transverse term is dropped for a
/// compressed spring (l < l0), which keeps −∂f/∂x positive semidefinite (Choi & Ko 2002).
Sym3 springStiffnessJacobian(const geom::Point3& a, const geom::Point3& b, double restLength, double stiffness,
                             bool definite);
/// The spring force on particle a (N), damping included.
geom::Vector3 springForce(const geom::Point3& a, const geom::Point3& b, const geom::Vector3& va,
                          const geom::Vector3& vb, const Spring& spring);

}  // namespace detail

}  // namespace isolab::animation
