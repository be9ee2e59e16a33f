// Cloth: the time integrators. Implicit backward Euler after Baraff & Witkin 1998 (one Newton step,
// full 3×3 spring Jacobians, modified preconditioned conjugate gradient with constraint filtering);
// position-based dynamics after Müller et al. 2007; symplectic Euler as the explicit reference.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "ClothInternal.h"

namespace isolab::animation {

using geom::Point3;
using geom::Vector3;

namespace {

std::string number(double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.6g", v);
    return buffer;
}

Status checkOptions(const ClothSolverOptions& o) {
    const auto fail = [](const std::string& message) { return Status::failure(message, "cloth solver options"); };
    if (!std::isfinite(o.timeStep) || o.timeStep <= 0)
        return fail("the time step must be finite and > 0 s, not " + number(o.timeStep));
    if (!std::isfinite(o.gravity.x) || !std::isfinite(o.gravity.y) || !std::isfinite(o.gravity.z))
        return fail("gravity is not finite");
    if (!std::isfinite(o.airDamping) || o.airDamping < 0)
        return fail("air damping must be finite and >= 0 1/s, not " + number(o.airDamping));
    if (o.cgMaxIterations < 1) return fail("cgMaxIterations must be >= 1");
    if (o.newtonIterations < 1) return fail("newtonIterations must be >= 1");
    if (!(o.cgTolerance > 0 && o.cgTolerance < 1)) return fail("cgTolerance must be in (0, 1)");
    if (o.pbdIterations < 1) return fail("pbdIterations must be >= 1");
    if (o.collisionIterations < 1) return fail("collisionIterations must be >= 1");
    const SelfCollisionOptions& s = o.selfCollision;
    if (s.enabled) {
        if (!std::isfinite(s.thickness) || s.thickness <= 0)
            return fail("the self-collision thickness must be finite and > 0 m, not " + number(s.thickness));
        if (!std::isfinite(s.friction) || s.friction < 0) return fail("the self-collision friction must be finite and >= 0");
        if (s.iterations < 1) return fail("self-collision iterations must be >= 1");
    }
    if (!(o.limits.maxStrain > 0) || !(o.limits.maxRmsSpeed > 0))
        return fail("the divergence limits must be > 0 (infinity turns a test off)");
    return Ok{};
}

Status checkColliders(const ClothColliders& c) {
    const auto bad = [](double v) { return !std::isfinite(v) || v < 0; };
    for (std::size_t i = 0; i < c.spheres.size(); ++i) {
        const SphereCollider& s = c.spheres[i];
        const std::string where = "sphere collider " + std::to_string(i);
        if (!std::isfinite(s.centre.x) || !std::isfinite(s.centre.y) || !std::isfinite(s.centre.z))
            return Status::failure("the centre is not finite", where);
        if (!std::isfinite(s.radius) || s.radius <= 0) return Status::failure("the radius must be finite and > 0 m", where);
        if (bad(s.thickness) || bad(s.friction)) return Status::failure("thickness and friction must be finite and >= 0", where);
    }
    for (std::size_t i = 0; i < c.planes.size(); ++i) {
        const PlaneCollider& p = c.planes[i];
        const std::string where = "plane collider " + std::to_string(i);
        const double n = geom::length(p.normal);
        if (!std::isfinite(n) || n == 0) return Status::failure("the normal must be finite and non-zero", where);
        if (!std::isfinite(p.point.x) || !std::isfinite(p.point.y) || !std::isfinite(p.point.z))
            return Status::failure("the point is not finite", where);
        if (bad(p.thickness) || bad(p.friction)) return Status::failure("thickness and friction must be finite and >= 0", where);
    }
    return Ok{};
}

/// CSR rows of the particles joined to each particle by the springs @p accept lets through.
template <class Accept>
void buildAdjacency(const ParticleSystem& s, Accept accept, std::vector<std::uint32_t>& start,
                    std::vector<std::uint32_t>& items) {
    std::vector<std::vector<std::uint32_t>> rows(s.size());
    for (const Spring& sp : s.springs)
        if (accept(sp)) {
            rows[sp.a].push_back(sp.b);
            rows[sp.b].push_back(sp.a);
        }
    start.assign(s.size() + 1, 0);
    items.clear();
    for (std::size_t i = 0; i < rows.size(); ++i) {
        std::sort(rows[i].begin(), rows[i].end());
        rows[i].erase(std::unique(rows[i].begin(), rows[i].end()), rows[i].end());
        items.insert(items.end(), rows[i].begin(), rows[i].end());
        start[i + 1] = static_cast<std::uint32_t>(items.size());
    }
}

double dotAll(const std::vector<Vector3>& a, const std::vector<Vector3>& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += geom::dot(a[i], b[i]);
    return sum;
}

/// The inverse of a symmetric positive definite 3×3 matrix (adjugate over determinant).
detail::Sym3 inverse(const detail::Sym3& m) {
    const double cxx = m.yy * m.zz - m.yz * m.yz, cxy = m.xz * m.yz - m.xy * m.zz, cxz = m.xy * m.yz - m.xz * m.yy;
    const double det = m.xx * cxx + m.xy * cxy + m.xz * cxz;
    const double inv = 1.0 / det;
    return {cxx * inv, cxy * inv, cxz * inv, (m.xx * m.zz - m.xz * m.xz) * inv, (m.xy * m.xz - m.xx * m.yz) * inv,
            (m.xx * m.yy - m.xy * m.xy) * inv};
}

}  // namespace

ClothSimulation::ClothSimulation(ParticleSystem system, ClothColliders colliders, ClothSolverOptions options)
    : m_system(std::move(system)), m_colliders(std::move(colliders)), m_options(options),
      m_work(std::make_unique<Workspace>()) {
    const std::size_t n = m_system.size();
    // Pinned particles never move: their velocity is zero from the start.
    for (std::size_t i = 0; i < n; ++i)
        if (m_system.isPinned(i)) m_system.velocities[i] = {};
    Workspace& w = *m_work;
    w.force.resize(n);
    for (auto* v : {&w.rhs, &w.dv, &w.residual, &w.direction, &w.product, &w.precondResidual})
        v->resize(n);
    w.springBlocks.resize(m_system.springs.size());
    w.preconditioner.resize(n);
    w.inContact.assign(n, 0);
    w.contactNormal.assign(n, Vector3{});
    w.contactPush.assign(n, 0.0);
    w.contactFriction.assign(n, 0.0);
    buildAdjacency(m_system, [](const Spring&) { return true; }, w.neighbourStart, w.neighbours);
    std::size_t structural = 0;
    for (const Spring& sp : m_system.springs)
        if (sp.kind == SpringKind::Structural) {
            w.meanStructuralLength += sp.restLength;
            ++structural;
        }
    if (structural > 0) w.meanStructuralLength /= static_cast<double>(structural);
    buildAdjacency(m_system, [](const Spring& sp) { return sp.kind != SpringKind::Bend; }, w.ringStart, w.ring);
}

ClothSimulation::ClothSimulation(ClothSimulation&&) noexcept = default;
ClothSimulation& ClothSimulation::operator=(ClothSimulation&&) noexcept = default;
ClothSimulation::~ClothSimulation() = default;

Result<ClothSimulation> ClothSimulation::create(ParticleSystem system, ClothColliders colliders, ClothSolverOptions options) {
    if (auto st = validateParticleSystem(system); !st) return Result<ClothSimulation>::failureFrom(st);
    if (auto st = checkColliders(colliders); !st) return Result<ClothSimulation>::failureFrom(st);
    if (auto st = checkOptions(options); !st) return Result<ClothSimulation>::failureFrom(st);
    double shortest = std::numeric_limits<double>::infinity();
    for (const Spring& sp : system.springs)
        if (sp.kind == SpringKind::Structural) shortest = std::min(shortest, sp.restLength);
    Result<ClothSimulation> result(ClothSimulation(std::move(system), std::move(colliders), options));
    if (options.selfCollision.enabled && options.selfCollision.thickness > shortest)
        result.addWarning("the self-collision thickness " + number(options.selfCollision.thickness) +
                          " m exceeds the shortest structural spring (" + number(shortest) +
                          " m): particles two springs apart may be pushed apart at rest");
    return result;
}

Status ClothSimulation::setOptions(const ClothSolverOptions& options) {
    if (auto st = checkOptions(options); !st) return st;
    m_options = options;
    return Ok{};
}

void ClothSimulation::computeForces() {
    const ParticleSystem& s = m_system;
    std::vector<Vector3>& f = m_work->force;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s.isPinned(i)) {
            f[i] = {};
            continue;
        }
        const double m = 1.0 / s.inverseMasses[i];
        f[i] = m_options.gravity * m - s.velocities[i] * (m_options.airDamping * m);
    }
    for (const Spring& sp : s.springs) {
        const Vector3 fa = detail::springForce(s.positions[sp.a], s.positions[sp.b], s.velocities[sp.a], s.velocities[sp.b], sp);
        f[sp.a] += fa;
        f[sp.b] -= fa;
    }
}

void ClothSimulation::stepSymplectic() {
    computeForces();
    const double h = m_options.timeStep;
    ParticleSystem& s = m_system;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s.isPinned(i)) continue;
        s.velocities[i] += m_work->force[i] * (h * s.inverseMasses[i]);
        s.positions[i] += s.velocities[i] * h;
    }
}

void ClothSimulation::stepImplicit() {
    // Baraff & Witkin (1998), equation (6) with one Newton step:
    //   (M − h ∂f/∂v − h² ∂f/∂x) Δv = h (f0 + h ∂f/∂x v0),   x1 = x0 + h (v0 + Δv).
    // Each spring s from a to b contributes K_s = ∂f_a/∂x_b (∂f_a/∂x_a = −K_s) and D_s = c u uᵀ; the
    // matrix A is applied without assembling it: (A y)_a = m_a (1 + h γ) y_a + Σ_s J_s (y_a − y_b)
    // with J_s = h D_s + h² K_s. Compressed springs use the definite K (Cloth.h) so A stays positive
    // definite and CG converges. Further Newton iterations (newtonIterations > 1) solve the same
    // backward Euler equations g(v) = M (v − v0) − h f(x0 + h v, v) = 0 more exactly, linearised
    // about the current iterate: A_k δ = −g(v_k).
    ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    const std::size_t n = s.size();
    const double h = m_options.timeStep;
    const double drag = 1.0 + h * m_options.airDamping;
    m_stats.cgIterations = 0;
    m_stats.cgConverged = true;

    std::vector<Vector3>& b = w.rhs;
    std::vector<detail::Sym3> diagonal(n);
    for (int newton = 0; newton < m_options.newtonIterations; ++newton) {
        if (newton > 0)
            for (std::size_t i = 0; i < n; ++i)
                if (!s.isPinned(i)) s.positions[i] = w.startPositions[i] + s.velocities[i] * h;
        computeForces();
        for (std::size_t i = 0; i < n; ++i) {
            b[i] = w.force[i] * h;
            if (newton > 0 && !s.isPinned(i)) b[i] -= (s.velocities[i] - w.startVelocities[i]) / s.inverseMasses[i];
            const double m = s.isPinned(i) ? 1.0 : drag / s.inverseMasses[i];
            diagonal[i] = {m, 0, 0, m, 0, m};
        }
        for (std::size_t k = 0; k < s.springs.size(); ++k) {
            const Spring& sp = s.springs[k];
            const detail::Sym3 K =
                detail::springStiffnessJacobian(s.positions[sp.a], s.positions[sp.b], sp.restLength, sp.stiffness, true);
            if (newton == 0) {
                // h² ∂f/∂x v0: row a gets K (v_b − v_a), row b the opposite.
                const Vector3 kv = K * (s.velocities[sp.b] - s.velocities[sp.a]) * (h * h);
                b[sp.a] += kv;
                b[sp.b] -= kv;
            }
            detail::Sym3 J{h * h * K.xx, h * h * K.xy, h * h * K.xz, h * h * K.yy, h * h * K.yz, h * h * K.zz};
            if (sp.damping > 0) {
                const Vector3 u = geom::normalized(s.positions[sp.b] - s.positions[sp.a]);
                const double c = h * sp.damping;
                J.xx += c * u.x * u.x; J.xy += c * u.x * u.y; J.xz += c * u.x * u.z;
                J.yy += c * u.y * u.y; J.yz += c * u.y * u.z; J.zz += c * u.z * u.z;
            }
            w.springBlocks[k] = J;
            for (const std::uint32_t p : {sp.a, sp.b}) {
                detail::Sym3& d = diagonal[p];
                d.xx += J.xx; d.xy += J.xy; d.xz += J.xz; d.yy += J.yy; d.yz += J.yz; d.zz += J.zz;
            }
        }
        for (std::size_t i = 0; i < n; ++i) w.preconditioner[i] = inverse(diagonal[i]);
        solveFiltered();
        for (std::size_t i = 0; i < n; ++i)
            if (!s.isPinned(i)) s.velocities[i] += w.dv[i];
    }
    for (std::size_t i = 0; i < n; ++i)
        if (!s.isPinned(i)) s.positions[i] = w.startPositions[i] + s.velocities[i] * h;
}

void ClothSimulation::solveFiltered() {
    // The modified preconditioned conjugate gradient of Baraff & Witkin, section 5.3, with the
    // inverse of A's 3×3 diagonal blocks as P (they use the scalar diagonal; the blocks keep the
    // springs' directions and take fewer iterations on stiff cloth). Their filter: a pinned particle's three degrees of freedom are constrained
    // (S = 0) with the prescribed velocity change z = 0 (its velocity is and stays zero).
    const ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    const std::size_t n = s.size();
    const double drag = 1.0 + m_options.timeStep * m_options.airDamping;
    const auto filter = [&](std::vector<Vector3>& v) {
        for (std::size_t i = 0; i < n; ++i)
            if (s.isPinned(i)) v[i] = {};
    };
    const auto applyA = [&](const std::vector<Vector3>& y, std::vector<Vector3>& out) {
        for (std::size_t i = 0; i < n; ++i) out[i] = y[i] * (s.isPinned(i) ? 1.0 : drag / s.inverseMasses[i]);
        for (std::size_t k = 0; k < s.springs.size(); ++k) {
            const Spring& sp = s.springs[k];
            const Vector3 jy = w.springBlocks[k] * (y[sp.a] - y[sp.b]);
            out[sp.a] += jy;
            out[sp.b] -= jy;
        }
    };
    std::vector<Vector3>& b = w.rhs;
    std::vector<Vector3>& dv = w.dv;
    std::vector<Vector3>& r = w.residual;
    std::vector<Vector3>& c = w.direction;
    std::vector<Vector3>& q = w.product;
    std::vector<Vector3>& sv = w.precondResidual;
    std::fill(dv.begin(), dv.end(), Vector3{});
    filter(b);
    for (std::size_t i = 0; i < n; ++i) sv[i] = w.preconditioner[i] * b[i];
    const double delta0 = dotAll(b, sv);
    r = b;  // b − A·0, filtered
    for (std::size_t i = 0; i < n; ++i) c[i] = sv[i];
    filter(c);
    double deltaNew = dotAll(r, c);
    const double stop = m_options.cgTolerance * m_options.cgTolerance * delta0;
    int iteration = 0;
    while (deltaNew > stop && iteration < m_options.cgMaxIterations) {
        applyA(c, q);
        filter(q);
        const double cq = dotAll(c, q);
        if (!(cq > 0)) break;  // A is positive definite on the free space; only round-off gets here
        const double alpha = deltaNew / cq;
        for (std::size_t i = 0; i < n; ++i) {
            dv[i] += c[i] * alpha;
            r[i] -= q[i] * alpha;
            sv[i] = w.preconditioner[i] * r[i];
        }
        const double deltaOld = deltaNew;
        deltaNew = dotAll(r, sv);
        const double beta = deltaNew / deltaOld;
        for (std::size_t i = 0; i < n; ++i) c[i] = sv[i] + c[i] * beta;
        filter(c);
        ++iteration;
    }
    m_stats.cgIterations += iteration;
    m_stats.cgConverged = m_stats.cgConverged && deltaNew <= stop;
}

void ClothSimulation::stepPositionBased() {
    // Müller et al. (2007), algorithm 1: predict p = x + h v (external forces and drag only), project
    // the distance constraints |p_a − p_b| = l0 with stiffness k' = 1 − (1 − k)^(1/N) so the result
    // after N Gauss–Seidel sweeps does not depend on N, keep p out of the obstacles, then v = (p − x)/h
    // (resolveCollisions and step() do the last part).
    ParticleSystem& s = m_system;
    const std::size_t n = s.size();
    const double h = m_options.timeStep;
    const int iterations = m_options.pbdIterations;
    const double decay = std::exp(-m_options.airDamping * h);
    for (std::size_t i = 0; i < n; ++i) {
        if (s.isPinned(i)) continue;
        s.velocities[i] = (s.velocities[i] + m_options.gravity * h) * decay;
        s.positions[i] += s.velocities[i] * h;
    }
    std::vector<double>& kPrime = m_work->pbdKPrime;
    if (m_work->pbdKPrimeIterations != iterations || kPrime.size() != s.springs.size()) {
        kPrime.resize(s.springs.size());
        for (std::size_t k = 0; k < s.springs.size(); ++k) kPrime[k] = 1.0 - std::pow(1.0 - s.springs[k].pbdStiffness, 1.0 / iterations);
        m_work->pbdKPrimeIterations = iterations;
    }
    const bool obstacles = !m_colliders.planes.empty() || !m_colliders.spheres.empty() || !m_colliders.meshes.empty();
    for (int it = 0; it < iterations; ++it) {
        // Alternate the sweep direction: a chain then converges from both ends alike.
        const bool forward = it % 2 == 0;
        for (std::size_t kk = 0; kk < s.springs.size(); ++kk) {
            const std::size_t k = forward ? kk : s.springs.size() - 1 - kk;
            const Spring& sp = s.springs[k];
            const double wa = s.inverseMasses[sp.a], wb = s.inverseMasses[sp.b];
            if (wa + wb == 0 || kPrime[k] == 0) continue;
            const Vector3 d = s.positions[sp.a] - s.positions[sp.b];
            const double l = geom::length(d);
            if (!(l > 0)) continue;
            const Vector3 correction = d * (kPrime[k] * (l - sp.restLength) / (l * (wa + wb)));
            s.positions[sp.a] -= correction * wa;
            s.positions[sp.b] += correction * wb;
        }
        if (obstacles) resolveObstacles();
    }
}

Status ClothSimulation::step() {
    ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    w.startPositions = s.positions;
    w.startVelocities = s.velocities;
    std::fill(w.inContact.begin(), w.inContact.end(), 0);
    std::fill(w.contactPush.begin(), w.contactPush.end(), 0.0);
    m_stats = {};

    switch (m_options.integrator) {
        case Integrator::ImplicitEuler: stepImplicit(); break;
        case Integrator::PositionBased: stepPositionBased(); break;
        case Integrator::SymplecticEuler: stepSymplectic(); break;
    }
    const bool positionBased = m_options.integrator == Integrator::PositionBased;
    resolveCollisions(positionBased);
    m_stats.obstacleContacts = static_cast<std::size_t>(std::count(w.inContact.begin(), w.inContact.end(), 1));
    m_stats.selfContacts = w.selfContacts.size();

    const std::string reason = divergenceReason();
    if (!reason.empty()) {
        s.positions = w.startPositions;
        s.velocities = w.startVelocities;
        return Status::failure("the simulation diverged at step " + std::to_string(m_stepCount + 1) + ", t = " +
                               number(m_time + m_options.timeStep) + " s (" + reason +
                               "): reduce the time step or the stiffness");
    }
    ++m_stepCount;
    m_time += m_options.timeStep;
    return Ok{};
}

Status ClothSimulation::advance(int steps) {
    for (int i = 0; i < steps; ++i)
        if (auto st = step(); !st) return st;
    return Ok{};
}

std::string ClothSimulation::divergenceReason() const {
    const ParticleSystem& s = m_system;
    double kinetic = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Point3& p = s.positions[i];
        const Vector3& v = s.velocities[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return "particle " + std::to_string(i) + " has a non-finite position";
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            return "particle " + std::to_string(i) + " has a non-finite velocity";
        if (!s.isPinned(i)) kinetic += 0.5 * geom::lengthSquared(v) / s.inverseMasses[i];
    }
    const double bound = 0.5 * freeMass(s) * m_options.limits.maxRmsSpeed * m_options.limits.maxRmsSpeed;
    if (!std::isfinite(kinetic) || kinetic > bound)
        return "kinetic energy " + number(kinetic) + " J over the bound " + number(bound) + " J";
    for (std::size_t k = 0; k < s.springs.size(); ++k) {
        const Spring& sp = s.springs[k];
        const double strain = std::abs(geom::distance(s.positions[sp.a], s.positions[sp.b]) - sp.restLength) / sp.restLength;
        if (!(strain <= m_options.limits.maxStrain))
            return "spring " + std::to_string(k) + " strained by " + number(strain) + ", over " + number(m_options.limits.maxStrain);
    }
    return {};
}

}  // namespace isolab::animation
