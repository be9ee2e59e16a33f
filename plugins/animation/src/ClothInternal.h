#pragma once
/// @file ClothInternal.h
/// @brief The scratch state ClothSimulation keeps between steps (shared by ClothSolver.cpp and
/// ClothCollision.cpp; not part of the public API).

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "Cloth.h"
#include "isolab/geom/Parallel.h"

namespace isolab::animation {

struct ClothSimulation::Workspace {
    // The state at the start of the step: collisions read it, divergence restores it.
    std::vector<geom::Point3> startPositions;
    std::vector<geom::Vector3> startVelocities;

    std::vector<geom::Vector3> force;  ///< N

    /// The springs at each particle (CSR over the particles, each row in spring order). The
    /// integrators gather a particle's spring terms through it rather than scatter each spring
    /// into both ends: one worker sums a particle's terms, always in the same order, with no race.
    struct Incidence {
        std::uint32_t spring = 0;
        std::uint32_t other = 0;  ///< the spring's other particle
        bool atA = false;         ///< the particle is the spring's a (its force is +springForce)
    };
    std::vector<std::uint32_t> incidenceStart;
    std::vector<Incidence> incidence;
    void buildIncidence(const ParticleSystem& system);
    std::vector<geom::Vector3> springForce;  ///< per spring: its force on a (N)
    /// Particle i's force (N): gravity and drag (none on a pinned particle), then its springs' in
    /// spring order (springForce made).
    geom::Vector3 particleForce(const ParticleSystem& s, const ClothSolverOptions& o, std::size_t i) const {
        geom::Vector3 f;
        if (!s.isPinned(i)) {
            const double m = 1.0 / s.inverseMasses[i];
            f = o.gravity * m - s.velocities[i] * (o.airDamping * m);
        }
        for (std::uint32_t e = incidenceStart[i]; e < incidenceStart[i + 1]; ++e) {
            if (incidence[e].atA) f += springForce[incidence[e].spring];
            else f -= springForce[incidence[e].spring];
        }
        return f;
    }
    std::vector<double> partialSums;         ///< per fixed chunk (detail::sumOverChunks)

    // Position-based: the springs as distance constraints, grouped by colour (no two of a colour
    // share a particle), without those that cannot move (both ends pinned, pbdStiffness 0). The
    // share of the correction each end takes, k' w / (w_a + w_b), is made for pbdIterations
    // sweeps (k' = 1 − (1 − k)^(1/N)) and remade only when that changes.
    struct PbdConstraint {
        std::uint32_t a = 0, b = 0;
        double restLength = 0;     ///< m
        double moveA = 0, moveB = 0;
    };
    std::vector<PbdConstraint> pbdConstraints;
    std::vector<std::uint32_t> pbdSpring;        ///< per constraint, its spring
    std::vector<std::uint32_t> pbdColourStart;   ///< (colours + 1) offsets into pbdConstraints
    int pbdIterations = 0;                       ///< the sweep count moveA/moveB are made for
    /// The constraints by colour (the system's colours, or colourSprings'), each colour in spring order.
    void buildPbdConstraints(const ParticleSystem& system);

    // Implicit Euler: per-spring h·∂f/∂v + h²·∂f/∂x blocks J (as the symmetric K of ∂f_a/∂x_b) and
    // h² K (v_b − v_a); A assembled as block rows, the diagonal per particle and the off-diagonal
    // blocks −J in incidence's order (rowBlocks holds J); the conjugate-gradient vectors.
    std::vector<detail::Sym3> springBlocks;
    std::vector<geom::Vector3> springKv;
    std::vector<detail::Sym3> diagonal, rowBlocks;
    std::vector<geom::Vector3> rhs, dv, residual, direction, product, precondResidual;
    std::vector<detail::Sym3> preconditioner;  ///< per particle: the inverse of A's diagonal block

    // Obstacle contacts of this step, per particle.
    std::vector<std::uint8_t> inContact;
    std::vector<geom::Vector3> contactNormal;
    std::vector<double> contactPush;  ///< m moved out along the normal this step
    std::vector<double> contactFriction;

    // Self-collision: spring neighbours (CSR, sorted), the structural/shear ring (CSR, sorted),
    // the hash grid and the pairs that touched this step.
    std::vector<std::uint32_t> neighbourStart, neighbours;
    std::vector<std::uint32_t> ringStart, ring;
    std::vector<std::uint32_t> cellStart, cellItems;
    double meanStructuralLength = 0;  ///< m: the hash cells are at least this big (fewer cells per triangle)
    /// A contact constraint C = Σ g_k (x_k · n) − thickness >= 0 over 2 (point–point) or 4
    /// (point–triangle) particles: point–point has g = (−1, +1) with n from the first to the second;
    /// point–triangle g = (1, −w_a, −w_b, −w_c) with n from the triangle towards the point.
    struct SelfContact {
        std::array<std::uint32_t, 4> index{};
        std::array<double, 4> coefficient{};
        int count = 0;
        geom::Vector3 normal;
    };
    std::vector<SelfContact> selfContacts;
};

namespace detail {

// The work of one chunk of the parallel loops: enough to outweigh a task (a few hundred ns), few
// enough that two workers share a 100 × 100 cloth's loops evenly.
inline constexpr std::int64_t kParticleGrain = 512;
inline constexpr std::int64_t kSpringGrain = 1024;
inline constexpr std::int64_t kConstraintGrain = 512;
/// The fixed chunk of the sums: their partial sums, one per chunk, are added in chunk order, so a
/// sum has the same bits on any number of threads.
inline constexpr std::size_t kSumChunk = 512;

/// Calls f(i) for every i in [0, count), in chunks of at most @p grain on up to @p threads workers
/// (geom::parallelFor); f writes only what index i owns.
template <class F>
void parallelEach(std::size_t count, int threads, std::int64_t grain, F&& f) {
    geom::parallelFor(
        static_cast<std::int64_t>(count),
        [&](std::int64_t begin, std::int64_t end) {
            for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) f(i);
            return true;
        },
        geom::ParallelOptions{.threads = threads, .grain = grain, .progress = {}});
}

/// The sum of chunk(begin, end) over the fixed chunks [c·kSumChunk, (c+1)·kSumChunk) of
/// [0, count), run in parallel and added in chunk order (@p partial holds the partial sums).
/// chunk may also write what its indices own: the loops of a solver fuse with their dot products.
template <class Chunk>
double sumOverChunks(std::size_t count, int threads, std::vector<double>& partial, Chunk&& chunk) {
    const std::size_t chunks = (count + kSumChunk - 1) / kSumChunk;
    partial.resize(chunks);
    parallelEach(chunks, threads, 1, [&](std::size_t c) {
        partial[c] = chunk(c * kSumChunk, std::min(count, (c + 1) * kSumChunk));
    });
    double sum = 0;
    for (const double p : partial) sum += p;
    return sum;
}

/// Whether @p b is in the sorted CSR row @p a.
inline bool inRow(const std::vector<std::uint32_t>& start, const std::vector<std::uint32_t>& items, std::uint32_t a,
                  std::uint32_t b) {
    for (std::uint32_t k = start[a]; k < start[a + 1]; ++k)
        if (items[k] == b) return true;
    return false;
}

/// The point of triangle (a, b, c) closest to p, with its barycentric weights (wa + wb + wc = 1).
geom::Point3 closestPointOnTriangle(const geom::Point3& p, const geom::Point3& a, const geom::Point3& b,
                                    const geom::Point3& c, double& wa, double& wb, double& wc);

}  // namespace detail

}  // namespace isolab::animation
