// Cloth: the simulation's set-up, the spring forces, position-based dynamics after Müller et al. 2007
// (Gauss–Seidel colour by colour), symplectic Euler as the explicit reference, the step and its
// divergence test. The implicit integrator is in ClothImplicit.cpp. Every loop is parallel
// (geom::parallelFor) and gives the same bits on any number of threads: each index writes only
// what it owns, particles gather their springs' terms, sums go by fixed chunks.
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
    if (o.threads < 0) return fail("threads must be >= 0 (0: every core), not " + std::to_string(o.threads));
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

}  // namespace

void ClothSimulation::Workspace::buildIncidence(const ParticleSystem& s) {
    std::vector<std::uint32_t>& start = incidenceStart;
    start.assign(s.size() + 1, 0);
    for (const Spring& sp : s.springs) {
        ++start[sp.a + 1];
        ++start[sp.b + 1];
    }
    for (std::size_t i = 0; i < s.size(); ++i) start[i + 1] += start[i];
    incidence.resize(start.back());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < s.springs.size(); ++k) {
        const Spring& sp = s.springs[k];
        const auto spring = static_cast<std::uint32_t>(k);
        incidence[fill[sp.a]++] = {spring, sp.b, true};
        incidence[fill[sp.b]++] = {spring, sp.a, false};
    }
}

void ClothSimulation::Workspace::buildPbdConstraints(const ParticleSystem& s) {
    const std::vector<std::uint32_t> colours = s.springColours.empty() ? colourSprings(s) : s.springColours;
    // The colours in use, in order: any ids validateParticleSystem accepted become 0, 1, 2, ...
    std::vector<std::uint32_t> palette = colours;
    std::sort(palette.begin(), palette.end());
    palette.erase(std::unique(palette.begin(), palette.end()), palette.end());
    const auto colourOf = [&](std::size_t k) {
        return static_cast<std::size_t>(std::lower_bound(palette.begin(), palette.end(), colours[k]) - palette.begin());
    };
    const auto moves = [&](const Spring& sp) { return sp.pbdStiffness > 0 && s.inverseMasses[sp.a] + s.inverseMasses[sp.b] > 0; };
    pbdColourStart.assign(palette.size() + 1, 0);
    for (std::size_t k = 0; k < s.springs.size(); ++k)
        if (moves(s.springs[k])) ++pbdColourStart[colourOf(k) + 1];
    for (std::size_t c = 0; c < palette.size(); ++c) pbdColourStart[c + 1] += pbdColourStart[c];
    pbdSpring.resize(pbdColourStart.back());
    pbdConstraints.resize(pbdColourStart.back());
    std::vector<std::uint32_t> fill(pbdColourStart.begin(), pbdColourStart.end() - 1);
    for (std::size_t k = 0; k < s.springs.size(); ++k) {
        const Spring& sp = s.springs[k];
        if (!moves(sp)) continue;
        const std::uint32_t slot = fill[colourOf(k)]++;
        pbdSpring[slot] = static_cast<std::uint32_t>(k);
        pbdConstraints[slot] = {sp.a, sp.b, sp.restLength, 0, 0};
    }
    pbdIterations = 0;  // moveA, moveB not made yet
}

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
    w.springForce.resize(m_system.springs.size());
    w.springBlocks.resize(m_system.springs.size());
    w.springKv.resize(m_system.springs.size());
    w.diagonal.resize(n);
    w.preconditioner.resize(n);
    w.buildIncidence(m_system);
    w.rowBlocks.resize(w.incidence.size());
    w.buildPbdConstraints(m_system);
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

void ClothSimulation::computeSpringTerms(bool jacobians, bool velocityTerm) {
    // Each spring writes only its own slots; the particles gather them (Workspace::Incidence).
    const ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    const double h = m_options.timeStep;
    detail::parallelEach(s.springs.size(), m_options.threads, detail::kSpringGrain, [&](std::size_t k) {
        const Spring& sp = s.springs[k];
        const Point3 &xa = s.positions[sp.a], &xb = s.positions[sp.b];
        w.springForce[k] = detail::springForce(xa, xb, s.velocities[sp.a], s.velocities[sp.b], sp);
        if (!jacobians) return;
        const detail::Sym3 K = detail::springStiffnessJacobian(xa, xb, sp.restLength, sp.stiffness, true);
        // h² ∂f/∂x v0 (first Newton iteration only): row a gets K (v_b − v_a), row b the opposite.
        if (velocityTerm) w.springKv[k] = K * (s.velocities[sp.b] - s.velocities[sp.a]) * (h * h);
        detail::Sym3 J{h * h * K.xx, h * h * K.xy, h * h * K.xz, h * h * K.yy, h * h * K.yz, h * h * K.zz};
        if (sp.damping > 0) {
            const Vector3 u = geom::normalized(xb - xa);
            const double c = h * sp.damping;
            J.xx += c * u.x * u.x; J.xy += c * u.x * u.y; J.xz += c * u.x * u.z;
            J.yy += c * u.y * u.y; J.yz += c * u.y * u.z; J.zz += c * u.z * u.z;
        }
        w.springBlocks[k] = J;
    });
}

void ClothSimulation::computeForces() {
    computeSpringTerms(false, false);
    const ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    detail::parallelEach(s.size(), m_options.threads, detail::kParticleGrain,
                         [&](std::size_t i) { w.force[i] = w.particleForce(s, m_options, i); });
}

void ClothSimulation::stepSymplectic() {
    computeForces();
    const double h = m_options.timeStep;
    ParticleSystem& s = m_system;
    detail::parallelEach(s.size(), m_options.threads, detail::kParticleGrain, [&](std::size_t i) {
        if (s.isPinned(i)) return;
        s.velocities[i] += m_work->force[i] * (h * s.inverseMasses[i]);
        s.positions[i] += s.velocities[i] * h;
    });
}

void ClothSimulation::stepPositionBased() {
    // Müller et al. (2007), algorithm 1: predict p = x + h v (external forces and drag only), project
    // the distance constraints |p_a − p_b| = l0 with stiffness k' = 1 − (1 − k)^(1/N) so the result
    // after N Gauss–Seidel sweeps does not depend on N, keep p out of the obstacles, then v = (p − x)/h
    // (resolveCollisions and step() do the last part). A sweep goes colour by colour: a colour's
    // constraints share no particle, so they are projected at once, in parallel, and the sweep
    // is the serial Gauss–Seidel sweep over the springs in colour order, on any number of threads.
    ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    const double h = m_options.timeStep;
    const int iterations = m_options.pbdIterations, threads = m_options.threads;
    const double decay = std::exp(-m_options.airDamping * h);
    detail::parallelEach(s.size(), threads, detail::kParticleGrain, [&](std::size_t i) {
        if (s.isPinned(i)) return;
        s.velocities[i] = (s.velocities[i] + m_options.gravity * h) * decay;
        s.positions[i] += s.velocities[i] * h;
    });
    if (w.pbdIterations != iterations) {
        for (std::size_t c = 0; c < w.pbdConstraints.size(); ++c) {
            const Spring& sp = s.springs[w.pbdSpring[c]];
            const double kPrime = 1.0 - std::pow(1.0 - sp.pbdStiffness, 1.0 / iterations);
            const double wa = s.inverseMasses[sp.a], wb = s.inverseMasses[sp.b];
            w.pbdConstraints[c].moveA = kPrime * wa / (wa + wb);
            w.pbdConstraints[c].moveB = kPrime * wb / (wa + wb);
        }
        w.pbdIterations = iterations;
    }
    const Workspace::PbdConstraint* constraints = w.pbdConstraints.data();
    const auto project = [&](std::size_t c) {
        // One square root and one divide: the correction d (l − l0)/l, shared by the ends as moveA : moveB.
        const Workspace::PbdConstraint& k = constraints[c];
        Point3 &pa = s.positions[k.a], &pb = s.positions[k.b];
        const Vector3 d = pa - pb;
        const double l = geom::length(d);
        if (!(l > 0)) return;
        const double stretch = (l - k.restLength) / l;
        pa -= d * (stretch * k.moveA);
        pb += d * (stretch * k.moveB);
    };
    const std::size_t colours = w.pbdColourStart.size() - 1;
    const bool obstacles = !m_colliders.planes.empty() || !m_colliders.spheres.empty() || !m_colliders.meshes.empty();
    for (int it = 0; it < iterations; ++it) {
        // Alternate the colour order (symmetric Gauss–Seidel): a chain then converges from both ends alike.
        const bool forward = it % 2 == 0;
        for (std::size_t cc = 0; cc < colours; ++cc) {
            const std::size_t colour = forward ? cc : colours - 1 - cc;
            const std::size_t begin = w.pbdColourStart[colour];
            detail::parallelEach(w.pbdColourStart[colour + 1] - begin, threads, detail::kConstraintGrain,
                                 [&](std::size_t c) { project(begin + c); });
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

std::string ClothSimulation::divergenceReason() {
    // The sums in parallel, by fixed chunks; the message (rare) from a serial look for the first offender.
    const ParticleSystem& s = m_system;
    const int threads = m_options.threads;
    std::vector<double>& partial = m_work->partialSums;
    const auto finite = [](const auto& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
    const double kinetic = detail::sumOverChunks(s.size(), threads, partial, [&](std::size_t begin, std::size_t end) {
        double sum = 0;
        bool bad = false;
        for (std::size_t i = begin; i < end; ++i) {
            bad = bad || !finite(s.positions[i]) || !finite(s.velocities[i]);
            if (!s.isPinned(i)) sum += 0.5 * geom::lengthSquared(s.velocities[i]) / s.inverseMasses[i];
        }
        return bad ? std::numeric_limits<double>::quiet_NaN() : sum;
    });
    if (!std::isfinite(kinetic))
        for (std::size_t i = 0; i < s.size(); ++i) {
            if (!finite(s.positions[i])) return "particle " + std::to_string(i) + " has a non-finite position";
            if (!finite(s.velocities[i])) return "particle " + std::to_string(i) + " has a non-finite velocity";
        }
    const double bound = 0.5 * freeMass(s) * m_options.limits.maxRmsSpeed * m_options.limits.maxRmsSpeed;
    if (!std::isfinite(kinetic) || kinetic > bound)
        return "kinetic energy " + number(kinetic) + " J over the bound " + number(bound) + " J";
    const auto strain = [&](std::size_t k) {
        const Spring& sp = s.springs[k];
        return std::abs(geom::distance(s.positions[sp.a], s.positions[sp.b]) - sp.restLength) / sp.restLength;
    };
    const double over = detail::sumOverChunks(s.springs.size(), threads, partial, [&](std::size_t begin, std::size_t end) {
        double count = 0;
        for (std::size_t k = begin; k < end; ++k)
            if (!(strain(k) <= m_options.limits.maxStrain)) ++count;
        return count;
    });
    if (over > 0)
        for (std::size_t k = 0; k < s.springs.size(); ++k)
            if (const double e = strain(k); !(e <= m_options.limits.maxStrain))
                return "spring " + std::to_string(k) + " strained by " + number(e) + ", over " + number(m_options.limits.maxStrain);
    return {};
}

}  // namespace isolab::animation
