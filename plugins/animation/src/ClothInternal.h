#pragma once
/// @file ClothInternal.h
/// @brief The scratch state ClothSimulation keeps between steps (shared by ClothSolver.cpp and
/// ClothCollision.cpp; not part of the public API).

#include <array>
#include <cstdint>
#include <vector>

#include "Cloth.h"

namespace isolab::animation {

struct ClothSimulation::Workspace {
    // The state at the start of the step: collisions read it, divergence restores it.
    std::vector<geom::Point3> startPositions;
    std::vector<geom::Vector3> startVelocities;

    std::vector<geom::Vector3> force;  ///< N

    // Position-based: each spring's per-sweep stiffness k' for pbdKPrimeIterations sweeps (made
    // once; the springs never change, the sweep count only through setOptions).
    std::vector<double> pbdKPrime;
    int pbdKPrimeIterations = 0;

    // Implicit Euler: per-spring h·∂f/∂v + h²·∂f/∂x blocks (as the symmetric K of ∂f_a/∂x_b), and
    // the conjugate-gradient vectors.
    std::vector<detail::Sym3> springBlocks;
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
