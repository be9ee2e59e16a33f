// Cloth: the implicit integrator, backward Euler after Baraff & Witkin 1998 (one Newton step, full
// 3×3 spring Jacobians, modified preconditioned conjugate gradient with constraint filtering), in
// parallel: every particle gathers its springs' terms (Workspace::Incidence) and the dot products
// go by fixed chunks (detail::sumOverChunks), so the result has the same bits on any thread count.
#include <algorithm>

#include "ClothInternal.h"

namespace isolab::animation {

using geom::Point3;
using geom::Vector3;

namespace {

/// The inverse of a symmetric positive definite 3×3 matrix (adjugate over determinant).
detail::Sym3 inverse(const detail::Sym3& m) {
    const double cxx = m.yy * m.zz - m.yz * m.yz, cxy = m.xz * m.yz - m.xy * m.zz, cxz = m.xy * m.yz - m.xz * m.yy;
    const double det = m.xx * cxx + m.xy * cxy + m.xz * cxz;
    const double inv = 1.0 / det;
    return {cxx * inv, cxy * inv, cxz * inv, (m.xx * m.zz - m.xz * m.xz) * inv, (m.xy * m.xz - m.xx * m.yz) * inv,
            (m.xx * m.yy - m.xy * m.xy) * inv};
}

void add(detail::Sym3& d, const detail::Sym3& j) {
    d.xx += j.xx; d.xy += j.xy; d.xz += j.xz; d.yy += j.yy; d.yz += j.yz; d.zz += j.zz;
}

}  // namespace

void ClothSimulation::stepImplicit() {
    // Baraff & Witkin (1998), equation (6) with one Newton step:
    //   (M − h ∂f/∂v − h² ∂f/∂x) Δv = h (f0 + h ∂f/∂x v0),   x1 = x0 + h (v0 + Δv).
    // Each spring s from a to b contributes K_s = ∂f_a/∂x_b (∂f_a/∂x_a = −K_s) and D_s = c u uᵀ, so
    // (A y)_a = m_a (1 + h γ) y_a + Σ_s J_s (y_a − y_b) with J_s = h D_s + h² K_s: A is assembled
    // once per Newton iteration as block rows (diagonal D_a = m_a (1 + h γ) + Σ_s J_s, off-diagonal
    // −J_s), which the conjugate gradient's products then stream: on bench_animation's cloth, on
    // one thread, 10 % faster (best of 15) than the unassembled gather (each row's J_s looked up
    // by spring) and 5 % faster than J_s (y_a − y_b) once per spring, gathered by particle. A
    // gather makes each spring's product twice where scattering it into both ends made it once:
    // one thread is about 20 % slower than that serial scatter, two 1.3 times faster. Compressed
    // springs use the definite K (Cloth.h) so A stays positive definite and CG converges. Further
    // Newton iterations (newtonIterations > 1) solve the same backward Euler equations
    // g(v) = M (v − v0) − h f(x0 + h v, v) = 0 more exactly, linearised about the current
    // iterate: A_k δ = −g(v_k).
    ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    const std::size_t n = s.size();
    const int threads = m_options.threads;
    const double h = m_options.timeStep;
    const double drag = 1.0 + h * m_options.airDamping;
    m_stats.cgIterations = 0;
    m_stats.cgConverged = true;

    for (int newton = 0; newton < m_options.newtonIterations; ++newton) {
        if (newton > 0)
            detail::parallelEach(n, threads, detail::kParticleGrain, [&](std::size_t i) {
                if (!s.isPinned(i)) s.positions[i] = w.startPositions[i] + s.velocities[i] * h;
            });
        computeSpringTerms(true, newton == 0);
        // Per particle, in spring order: the force, b = h f (+ h² ∂f/∂x v0 on the first iteration,
        // − M (v − v0) on the later ones) and A's diagonal block M (1 + h γ) + Σ J.
        detail::parallelEach(n, threads, detail::kParticleGrain, [&](std::size_t i) {
            const bool pinned = s.isPinned(i);
            const Vector3 f = w.particleForce(s, m_options, i);
            w.force[i] = f;
            Vector3 b = f * h;
            if (newton > 0 && !pinned) b -= (s.velocities[i] - w.startVelocities[i]) / s.inverseMasses[i];
            const double m = pinned ? 1.0 : drag / s.inverseMasses[i];
            detail::Sym3 d{m, 0, 0, m, 0, m};
            for (std::uint32_t e = w.incidenceStart[i]; e < w.incidenceStart[i + 1]; ++e) {
                const Workspace::Incidence& in = w.incidence[e];
                if (newton == 0) {
                    if (in.atA) b += w.springKv[in.spring];
                    else b -= w.springKv[in.spring];
                }
                add(d, w.springBlocks[in.spring]);
                w.rowBlocks[e] = w.springBlocks[in.spring];
            }
            w.rhs[i] = b;
            w.diagonal[i] = d;
            w.preconditioner[i] = inverse(d);
        });
        solveFiltered();
        detail::parallelEach(n, threads, detail::kParticleGrain, [&](std::size_t i) {
            if (!s.isPinned(i)) s.velocities[i] += w.dv[i];
        });
    }
    detail::parallelEach(n, threads, detail::kParticleGrain, [&](std::size_t i) {
        if (!s.isPinned(i)) s.positions[i] = w.startPositions[i] + s.velocities[i] * h;
    });
}

void ClothSimulation::solveFiltered() {
    // The modified preconditioned conjugate gradient of Baraff & Witkin, section 5.3, with the
    // inverse of A's 3×3 diagonal blocks as P (they use the scalar diagonal; the blocks keep the
    // springs' directions and take fewer iterations on stiff cloth). Their filter: a pinned
    // particle's three degrees of freedom are constrained (S = 0) with the prescribed velocity
    // change z = 0 (its velocity is and stays zero). Each loop is one parallel pass over the
    // particles, fused with the dot product that follows it.
    const ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    const std::size_t n = s.size();
    const int threads = m_options.threads;
    std::vector<Vector3>& b = w.rhs;
    std::vector<Vector3>& dv = w.dv;
    std::vector<Vector3>& r = w.residual;
    std::vector<Vector3>& c = w.direction;
    std::vector<Vector3>& q = w.product;
    std::vector<Vector3>& sv = w.precondResidual;
    std::vector<double>& partial = w.partialSums;
    /// Row i of A y: D_i y_i − Σ_s J_s y_other, from the assembled rows.
    const auto rowOfA = [&](const std::vector<Vector3>& y, std::size_t i) {
        Vector3 out = w.diagonal[i] * y[i];
        for (std::uint32_t e = w.incidenceStart[i]; e < w.incidenceStart[i + 1]; ++e) out -= w.rowBlocks[e] * y[w.incidence[e].other];
        return out;
    };

    // dv = 0, b and r = b − A·0 filtered, c = P r filtered; r · c is b · P b (both filtered).
    const double delta0 = detail::sumOverChunks(n, threads, partial, [&](std::size_t begin, std::size_t end) {
        double sum = 0;
        for (std::size_t i = begin; i < end; ++i) {
            dv[i] = {};
            if (s.isPinned(i)) b[i] = {};
            r[i] = b[i];
            sv[i] = s.isPinned(i) ? Vector3{} : w.preconditioner[i] * b[i];
            c[i] = sv[i];
            sum += geom::dot(b[i], sv[i]);
        }
        return sum;
    });
    double deltaNew = delta0;
    const double stop = m_options.cgTolerance * m_options.cgTolerance * delta0;
    int iteration = 0;
    while (deltaNew > stop && iteration < m_options.cgMaxIterations) {
        const double cq = detail::sumOverChunks(n, threads, partial, [&](std::size_t begin, std::size_t end) {
            double sum = 0;
            for (std::size_t i = begin; i < end; ++i) {
                q[i] = s.isPinned(i) ? Vector3{} : rowOfA(c, i);
                sum += geom::dot(c[i], q[i]);
            }
            return sum;
        });
        if (!(cq > 0)) break;  // A is positive definite on the free space; only round-off gets here
        const double alpha = deltaNew / cq;
        const double deltaOld = deltaNew;
        deltaNew = detail::sumOverChunks(n, threads, partial, [&](std::size_t begin, std::size_t end) {
            double sum = 0;
            for (std::size_t i = begin; i < end; ++i) {
                dv[i] += c[i] * alpha;
                r[i] -= q[i] * alpha;
                sv[i] = w.preconditioner[i] * r[i];
                sum += geom::dot(r[i], sv[i]);
            }
            return sum;
        });
        const double beta = deltaNew / deltaOld;
        detail::parallelEach(n, threads, detail::kParticleGrain, [&](std::size_t i) {
            c[i] = s.isPinned(i) ? Vector3{} : sv[i] + c[i] * beta;
        });
        ++iteration;
    }
    m_stats.cgIterations += iteration;
    m_stats.cgConverged = m_stats.cgConverged && deltaNew <= stop;
}

}  // namespace isolab::animation
