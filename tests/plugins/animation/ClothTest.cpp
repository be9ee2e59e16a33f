// Cloth (plugins/animation/src/Cloth.h) against analytic truth: the catenary, energy that does not
// grow, resting contact on a sphere and a plane, self-collision, pins, divergence, the frame cache.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "Cloth.h"

using namespace isolab;
using namespace isolab::animation;
using geom::Point3;
using geom::Vector3;

namespace {

/// The catenary y = a cosh(x/a) through supports a span d apart with arc length L: solve
/// 2a sinh(d/(2a)) = L for a by bisection (the left side falls monotonically from ∞ to d as a grows).
double catenaryParameter(double span, double length) {
    double lo = 1e-3, hi = 1e3;
    for (int i = 0; i < 200; ++i) {
        const double a = 0.5 * (lo + hi);
        (2 * a * std::sinh(span / (2 * a)) > length ? lo : hi) = a;
    }
    return 0.5 * (lo + hi);
}
double catenarySag(double span, double length) {
    const double a = catenaryParameter(span, length);
    return a * (std::cosh(span / (2 * a)) - 1);
}

double maxSpeed(const ParticleSystem& s) {
    double v = 0;
    for (const auto& u : s.velocities) v = std::max(v, geom::length(u));
    return v;
}
double maxStrain(const ParticleSystem& s) {
    double e = 0;
    for (const Spring& sp : s.springs)
        e = std::max(e, std::abs(geom::distance(s.positions[sp.a], s.positions[sp.b]) - sp.restLength) / sp.restLength);
    return e;
}

/// A horizontal square cloth of n × n particles, side `size` m, centred above (0, 0) at height z.
GridClothOptions squareCloth(int n, double size, double z) {
    GridClothOptions g;
    g.nx = g.ny = n;
    g.width = g.height = size;
    g.origin = {-size / 2, -size / 2, z};
    g.totalMass = 0.2;
    g.structural = {2000, 2, 1};
    g.shear = {500, 1, 1};
    g.bend = {5, 0.05, 0.3};
    return g;
}

/// The least distance between particles that no spring joins (brute force, the test's own truth).
double closestNonNeighbours(const ParticleSystem& s) {
    std::vector<std::vector<bool>> joined(s.size(), std::vector<bool>(s.size(), false));
    for (const Spring& sp : s.springs) joined[sp.a][sp.b] = joined[sp.b][sp.a] = true;
    double best = std::numeric_limits<double>::max();
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j)
            if (!joined[i][j]) best = std::min(best, geom::distance(s.positions[i], s.positions[j]));
    return best;
}

/// The cable of the issue: length 1.2 between supports 1 apart at z = 0, hanging along −z.
CableOptions issueCable(double stiffness) {
    CableOptions c;
    c.particleCount = 41;
    c.start = {0, 0, 0};
    c.end = {1, 0, 0};
    c.length = 1.2;
    c.totalMass = 0.12;
    c.stretch = {stiffness, 0.5, 1};
    return c;
}

ClothSimulation simulation(ParticleSystem s, ClothSolverOptions o, ClothColliders c = {}) {
    auto sim = ClothSimulation::create(std::move(s), std::move(c), o);
    REQUIRE(sim);
    return std::move(*sim);
}

/// The energies over @p steps steps: the first and last total, the largest gain of one step, the
/// largest kinetic energy.
struct EnergyRun {
    double initial = 0, last = 0, worstGain = 0, maxKinetic = 0;
};
EnergyRun runEnergy(ClothSimulation& sim, int steps) {
    EnergyRun r;
    r.initial = r.last = sim.energy().total();
    for (int k = 0; k < steps; ++k) {
        REQUIRE(sim.step());
        const ClothEnergy e = sim.energy();
        r.worstGain = std::max(r.worstGain, e.total() - r.last);
        r.maxKinetic = std::max(r.maxKinetic, e.kinetic);
        r.last = e.total();
    }
    return r;
}

}  // namespace

TEST_CASE("cloth: the catenary's sag for the issue's cable is 0.2923", "[animation][cloth]") {
    CHECK(catenarySag(1.0, 1.2) == Approx(0.2923).margin(5e-5));
    const double a = catenaryParameter(1.0, 1.2);
    CHECK(2 * a * std::sinh(0.5 / a) == Approx(1.2).epsilon(1e-12));
}

TEST_CASE("cloth: a hanging cable settles to the catenary with the implicit integrator at h = 1/60 s",
          "[animation][cloth]") {
    const double exactSag = catenarySag(1.0, 1.2);
    auto cable = makeCable(issueCable(1e6));
    REQUIRE(cable);
    const std::size_t middle = cable->size() / 2;
    ClothSolverOptions o;
    o.integrator = Integrator::ImplicitEuler;
    o.timeStep = 1.0 / 60;
    o.airDamping = 1.0;
    auto sim = simulation(std::move(*cable), o);
    REQUIRE(sim.advance(600));  // 10 s
    const ParticleSystem& s = sim.state();
    const double sag = -s.positions[middle].z;
    CAPTURE(sag, exactSag, maxStrain(s), maxSpeed(s));
    CHECK(sag == Approx(exactSag).epsilon(0.01));
    CHECK(sag == Approx(exactSag).epsilon(0.002));  // the discrete chain is this close
    CHECK(maxStrain(s) < 1e-3);
    CHECK(maxSpeed(s) < 1e-3);
    // The shape, not only the lowest point: every particle on the catenary z = a cosh((x − ½)/a) − c.
    const double a = catenaryParameter(1.0, 1.2);
    double worst = 0;
    for (const auto& p : s.positions) worst = std::max(worst, std::abs(p.z - (a * std::cosh((p.x - 0.5) / a) - a - exactSag)));
    CHECK(worst < 0.01 * exactSag);
}

TEST_CASE("cloth: explicit Euler diverges at the same step and stiffness, is detected, keeps the last good frame",
          "[animation][cloth]") {
    auto cable = makeCable(issueCable(1e6));
    REQUIRE(cable);
    ClothSolverOptions o;
    o.integrator = Integrator::SymplecticEuler;
    o.timeStep = 1.0 / 60;
    o.airDamping = 1.0;
    auto sim = simulation(*cable, o);
    Status failure = Ok{};
    ParticleSystem lastGood = sim.state();
    for (int k = 0; k < 600 && failure; ++k) {
        lastGood = sim.state();
        failure = sim.step();
    }
    REQUIRE_FALSE(failure);
    CAPTURE(failure.errorText());
    CHECK_THAT(failure.errorText(), Catch::Contains("the simulation diverged at step") &&
                                        Catch::Contains("reduce the time step or the stiffness"));
    CHECK(sim.stepCount() < 20);
    for (std::size_t i = 0; i < lastGood.size(); ++i) {
        CHECK(sim.state().positions[i] == lastGood.positions[i]);
        CHECK(sim.state().velocities[i] == lastGood.velocities[i]);
    }
    // With a small enough step the same explicit integrator is fine: the divergence was the step's.
    o.timeStep = 1e-5;
    auto small = simulation(*cable, o);
    CHECK(small.advance(2000));
}

TEST_CASE("cloth: a hanging cable settles to the catenary with position-based dynamics", "[animation][cloth]") {
    const double exactSag = catenarySag(1.0, 1.2);
    auto cable = makeCable(issueCable(0));
    REQUIRE(cable);
    const std::size_t middle = cable->size() / 2;
    ClothSolverOptions o;
    o.integrator = Integrator::PositionBased;
    o.timeStep = 1.0 / 600;
    o.pbdIterations = 50;
    o.airDamping = 2.0;
    auto sim = simulation(std::move(*cable), o);
    REQUIRE(sim.advance(6000));
    const double sag = -sim.state().positions[middle].z;
    CAPTURE(sag, exactSag, maxStrain(sim.state()));
    CHECK(sag == Approx(exactSag).epsilon(0.01));
}

TEST_CASE("cloth: the spring Jacobian is the derivative of the spring force, and its definite form is PSD",
          "[animation][cloth]") {
    const Point3 a{0.1, -0.2, 0.3};
    const auto b = GENERATE(Point3{0.5, 0.1, 0.2}, Point3{0.15, -0.18, 0.33});  // stretched, compressed
    Spring sp{0, 1, 0.3, 1000, 0, 1, SpringKind::Structural};
    const double l = geom::distance(a, b);
    CAPTURE(l);
    const detail::Sym3 K = detail::springStiffnessJacobian(a, b, sp.restLength, sp.stiffness, false);
    const double eps = 1e-7;
    for (int axis = 0; axis < 3; ++axis) {
        Point3 plus = b, minus = b;
        plus[axis] += eps;
        minus[axis] -= eps;
        const Vector3 numeric = (detail::springForce(a, plus, {}, {}, sp) - detail::springForce(a, minus, {}, {}, sp)) / (2 * eps);
        Vector3 unit;
        unit[axis] = 1;
        const Vector3 analytic = K * unit;
        for (int r = 0; r < 3; ++r) CHECK(analytic[r] == Approx(numeric[r]).margin(1e-4));
    }
    const detail::Sym3 D = detail::springStiffnessJacobian(a, b, sp.restLength, sp.stiffness, true);
    for (const Vector3 y : {Vector3{1, 0, 0}, Vector3{0, 1, 0}, Vector3{0, 0, 1}, Vector3{1, -2, 0.5}, Vector3{-0.3, 0.2, 1}})
        CHECK(geom::dot(y, D * y) >= 0);
    if (l > sp.restLength)
        CHECK(D.xy == K.xy);
    else
        CHECK(geom::dot(Vector3{0, 0, 1}, K * Vector3{0, 0, 1}) < 0);  // the exact one is indefinite
}

TEST_CASE("cloth: the implicit integrator does not gain energy without input", "[animation][cloth]") {
    SECTION("a pinned cloth swinging under gravity, with damping") {
        auto g = squareCloth(11, 0.5, 0);
        g.pinned = {{0, 10}, {10, 10}};
        auto cloth = makeGridCloth(g);
        REQUIRE(cloth);
        ClothSolverOptions o;
        o.timeStep = 1.0 / 60;
        o.airDamping = 0.1;
        auto sim = simulation(std::move(*cloth), o);
        const EnergyRun r = runEnergy(sim, 300);
        CAPTURE(r.initial, r.last, r.maxKinetic, r.worstGain);
        CHECK(r.worstGain <= 1e-9);
        CHECK(r.maxKinetic > 0.05);   // it swung: the test is not of a frozen cloth
        CHECK(r.last < r.initial - 0.1);
    }
    SECTION("a free cloth without gravity or damping, stretched and bent, released at rest") {
        auto g = squareCloth(9, 0.4, 0);
        g.structural.damping = g.shear.damping = g.bend.damping = 0;
        auto cloth = makeGridCloth(g);
        REQUIRE(cloth);
        for (auto& p : cloth->positions)  // 10 % wider, and a bump
            p = {1.1 * p.x, p.y, 0.05 * std::cos(7 * p.x) * std::sin(5 * p.y + 0.3)};
        ClothSolverOptions o;
        o.timeStep = 1.0 / 60;
        o.gravity = {0, 0, 0};
        auto sim = simulation(std::move(*cloth), o);
        const EnergyRun r = runEnergy(sim, 300);
        CAPTURE(r.initial, r.last, r.worstGain, r.maxKinetic);
        CHECK(r.worstGain <= 1e-9 * r.initial);
        CHECK(r.maxKinetic > 0.01 * r.initial);  // it moved (backward Euler damps the stiff modes hard)
        CHECK(r.last < r.initial);
    }
    SECTION("a free cloth without gravity or damping, kicked: two Newton iterations per step") {
        // One Newton step from a flat cloth at rest length sees no transverse stiffness, so a large
        // transverse kick stretches the springs to second order and the first step gains energy;
        // a second iteration solves backward Euler closely enough that it does not.
        auto g = squareCloth(9, 0.4, 0);
        g.structural.damping = g.shear.damping = g.bend.damping = 0;
        auto cloth = makeGridCloth(g);
        REQUIRE(cloth);
        for (std::size_t i = 0; i < cloth->size(); ++i)  // a deterministic, non-uniform kick
            cloth->velocities[i] = {0.3 * std::sin(1.7 * i), 0.2 * std::cos(2.3 * i), 0.5 * std::sin(0.9 * i + 1)};
        ClothSolverOptions o;
        o.timeStep = 1.0 / 60;
        o.gravity = {0, 0, 0};
        o.newtonIterations = 2;
        auto sim = simulation(std::move(*cloth), o);
        const EnergyRun r = runEnergy(sim, 300);
        CAPTURE(r.initial, r.last, r.worstGain);
        CHECK(r.worstGain <= 1e-9 * r.initial);
        CHECK(r.last < r.initial);
    }
}

TEST_CASE("cloth: symplectic Euler at a small step keeps the energy (forces and energy agree)", "[animation][cloth]") {
    auto g = squareCloth(7, 0.3, 0);
    g.structural.damping = g.shear.damping = g.bend.damping = 0;
    g.pinned = {{0, 6}};
    auto cloth = makeGridCloth(g);
    REQUIRE(cloth);
    ClothSolverOptions o;
    o.integrator = Integrator::SymplecticEuler;
    o.timeStep = 1e-4;
    auto sim = simulation(std::move(*cloth), o);
    const double initial = sim.energy().total();
    double worst = 0, maxKinetic = 0;
    for (int k = 0; k < 5000; ++k) {
        REQUIRE(sim.step());
        worst = std::max(worst, std::abs(sim.energy().total() - initial));
        maxKinetic = std::max(maxKinetic, sim.energy().kinetic);
    }
    CAPTURE(initial, worst, maxKinetic);
    CHECK(maxKinetic > 0.05);
    CHECK(worst < 0.01 * maxKinetic);
}

TEST_CASE("cloth: a cloth dropped on a sphere rests on it without passing through", "[animation][cloth]") {
    const auto integrator = GENERATE(Integrator::ImplicitEuler, Integrator::PositionBased);
    CAPTURE(static_cast<int>(integrator));
    const double radius = 0.3, thickness = 0.01;
    auto cloth = makeGridCloth(squareCloth(15, 1.0, 0.4));
    REQUIRE(cloth);
    const std::size_t centre = gridIndex(15, 7, 7);
    ClothColliders colliders;
    colliders.spheres.push_back({{0, 0, 0}, radius, thickness, 0.6});
    ClothSolverOptions o;
    o.integrator = integrator;
    o.timeStep = 1.0 / 120;
    o.airDamping = 0.5;
    o.pbdIterations = 20;
    auto sim = simulation(std::move(*cloth), o, colliders);
    double closest = std::numeric_limits<double>::max();
    for (int k = 0; k < 720; ++k) {  // 6 s
        REQUIRE(sim.step());
        for (const auto& p : sim.state().positions) closest = std::min(closest, geom::distance(p, Point3{}));
    }
    const ParticleSystem& s = sim.state();
    CAPTURE(closest, geom::distance(s.positions[centre], Point3{}), maxSpeed(s));
    CHECK(closest >= radius + thickness - 1e-9);  // never inside, at any step
    CHECK(geom::distance(s.positions[centre], Point3{}) == Approx(radius + thickness).margin(1e-3));
    CHECK(s.positions[centre].z > 0);  // on top
    CHECK(maxSpeed(s) < 0.02);
    CHECK(sim.lastStepStats().obstacleContacts > 0);
}

TEST_CASE("cloth: a cloth dropped on a plane ends flat at the plane's height", "[animation][cloth]") {
    const auto integrator = GENERATE(Integrator::ImplicitEuler, Integrator::PositionBased);
    CAPTURE(static_cast<int>(integrator));
    const double height = -0.2, thickness = 0.005;
    auto g = squareCloth(11, 0.5, 0.1);
    g.vAxis = {0, 1, 0.2};  // tilted: one edge lands first
    auto cloth = makeGridCloth(g);
    REQUIRE(cloth);
    ClothColliders colliders;
    colliders.planes.push_back({{0, 0, height}, {0, 0, 1}, thickness, 0.5});
    ClothSolverOptions o;
    o.integrator = integrator;
    o.timeStep = 1.0 / 120;
    o.airDamping = 0.5;
    auto sim = simulation(std::move(*cloth), o, colliders);
    REQUIRE(sim.advance(360));
    const ParticleSystem& s = sim.state();
    double lo = 1e9, hi = -1e9;
    for (const auto& p : s.positions) {
        lo = std::min(lo, p.z);
        hi = std::max(hi, p.z);
    }
    CAPTURE(lo, hi, maxSpeed(s));
    CHECK(lo >= height + thickness - 1e-9);
    CHECK(hi <= height + thickness + 1e-3);
    CHECK(maxSpeed(s) < 0.01);
}

TEST_CASE("cloth: self-collision keeps a heap of cloth a thickness apart", "[animation][cloth]") {
    const double thickness = 0.012;
    // A vertical cloth, slightly leaning, dropped onto the floor: it folds onto itself.
    GridClothOptions g;
    g.nx = g.ny = 13;
    g.width = g.height = 0.48;  // 4 cm spacing
    g.origin = {-0.24, 0, 0.02};
    g.uAxis = {1, 0, 0};
    g.vAxis = {0, 0.15, 1};
    g.totalMass = 0.1;
    g.structural = {1000, 1, 1};
    g.shear = {200, 0.5, 1};
    g.bend = {0.5, 0.01, 0.1};
    auto cloth = makeGridCloth(g);
    REQUIRE(cloth);
    ClothColliders colliders;
    colliders.planes.push_back({{0, 0, 0}, {0, 0, 1}, 0.005, 0.5});
    ClothSolverOptions o;
    o.timeStep = 1.0 / 240;
    o.airDamping = 0.5;
    o.selfCollision.enabled = true;
    o.selfCollision.thickness = thickness;
    SECTION("with self-collision") {
        auto sim = simulation(*cloth, o, colliders);
        double worst = std::numeric_limits<double>::max();
        for (int k = 0; k < 480; ++k) {
            REQUIRE(sim.step());
            if (k % 10 == 9) worst = std::min(worst, closestNonNeighbours(sim.state()));
        }
        CAPTURE(worst);
        CHECK(worst >= thickness * 0.9);
        CHECK(sim.state().positions.back().z < 0.1);  // the top edge came down: it is a heap
    }
    SECTION("without, the same drop interpenetrates (the scenario tests something)") {
        o.selfCollision.enabled = false;
        auto sim = simulation(*cloth, o, colliders);
        double worst = std::numeric_limits<double>::max();
        for (int k = 0; k < 480; ++k) {
            REQUIRE(sim.step());
            if (k % 10 == 9) worst = std::min(worst, closestNonNeighbours(sim.state()));
        }
        CAPTURE(worst);
        CHECK(worst < thickness * 0.5);
    }
}

TEST_CASE("cloth: pinned particles never move", "[animation][cloth]") {
    const auto integrator = GENERATE(Integrator::ImplicitEuler, Integrator::PositionBased, Integrator::SymplecticEuler);
    CAPTURE(static_cast<int>(integrator));
    auto g = squareCloth(9, 0.4, 0.1);
    g.pinned = {{0, 8}, {8, 8}, {4, 4}};
    auto cloth = makeGridCloth(g);
    REQUIRE(cloth);
    // A pinned particle with a velocity, and one inside the sphere: neither moves.
    cloth->velocities[gridIndex(9, 0, 8)] = {1, 2, 3};
    ClothColliders colliders;
    colliders.spheres.push_back({{0, 0, 0.1}, 0.02, 0.005, 0.3});  // around the pinned centre only
    ClothSolverOptions o;
    o.integrator = integrator;
    o.timeStep = integrator == Integrator::SymplecticEuler ? 2e-4 : 1.0 / 120;
    o.selfCollision.enabled = true;
    o.selfCollision.thickness = 0.01;
    const ParticleSystem initial = *cloth;
    auto sim = simulation(std::move(*cloth), o, colliders);
    const Status run = sim.advance(integrator == Integrator::SymplecticEuler ? 1000 : 120);
    INFO(run.errorText());
    REQUIRE(run);
    for (const std::size_t i : {gridIndex(9, 0, 8), gridIndex(9, 8, 8), gridIndex(9, 4, 4)}) {
        CHECK(sim.state().positions[i] == initial.positions[i]);
        CHECK(sim.state().velocities[i] == Vector3{});
    }
    CHECK(sim.state().positions[0].z < initial.positions[0].z - 0.05);  // the free ones fell
}

TEST_CASE("cloth: bad input is a clear failure", "[animation][cloth]") {
    auto cloth = makeGridCloth(squareCloth(5, 0.2, 0));
    REQUIRE(cloth);
    const ClothSolverOptions fine;
    SECTION("negative mass") {
        ParticleSystem s = *cloth;
        s.inverseMasses[3] = -2;
        auto sim = ClothSimulation::create(s, {}, fine);
        REQUIRE_FALSE(sim);
        CHECK_THAT(sim.errorText(), Catch::Contains("particle 3") && Catch::Contains("inverse mass"));
        auto g = squareCloth(5, 0.2, 0);
        g.totalMass = -1;
        auto built = makeGridCloth(g);
        REQUIRE_FALSE(built);
        CHECK_THAT(built.errorText(), Catch::Contains("total mass"));
    }
    SECTION("non-finite stiffness") {
        auto g = squareCloth(5, 0.2, 0);
        g.shear.stiffness = std::numeric_limits<double>::quiet_NaN();
        auto built = makeGridCloth(g);
        REQUIRE_FALSE(built);
        CHECK_THAT(built.errorText(), Catch::Contains("shear springs") && Catch::Contains("stiffness"));
        ParticleSystem s = *cloth;
        s.springs[7].stiffness = std::numeric_limits<double>::infinity();
        auto sim = ClothSimulation::create(s, {}, fine);
        REQUIRE_FALSE(sim);
        CHECK_THAT(sim.errorText(), Catch::Contains("spring 7") && Catch::Contains("stiffness"));
    }
    SECTION("zero or non-finite time step") {
        ClothSolverOptions o;
        o.timeStep = GENERATE(0.0, -0.01, std::numeric_limits<double>::quiet_NaN());
        auto sim = ClothSimulation::create(*cloth, {}, o);
        REQUIRE_FALSE(sim);
        CHECK_THAT(sim.errorText(), Catch::Contains("time step"));
        auto ok = simulation(*cloth, fine);
        const Status set = ok.setOptions(o);
        REQUIRE_FALSE(set);
        CHECK(ok.options().timeStep == fine.timeStep);
    }
    SECTION("other builders and colliders") {
        CableOptions c = issueCable(1e5);
        c.length = 0.9;  // shorter than the span
        auto cable = makeCable(c);
        REQUIRE_FALSE(cable);
        CHECK_THAT(cable.errorText(), Catch::Contains("at least the distance"));
        ClothColliders colliders;
        colliders.spheres.push_back({{0, 0, 0}, -1, 0.01, 0.3});
        auto sim = ClothSimulation::create(*cloth, colliders, fine);
        REQUIRE_FALSE(sim);
        CHECK_THAT(sim.errorText(), Catch::Contains("sphere collider 0") && Catch::Contains("radius"));
        geom::TriangleMesh mesh;
        mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
        mesh.triangles = {{0, 1, 5}};
        auto fromMesh = makeClothFromMesh(mesh, {});
        REQUIRE_FALSE(fromMesh);
        CHECK_THAT(fromMesh.errorText(), Catch::Contains("triangle 0") && Catch::Contains("out of range"));
    }
    SECTION("a stiffness that explodes, with the state kept") {
        ParticleSystem s = *cloth;
        for (Spring& sp : s.springs) sp.stiffness = 1e7;
        ClothSolverOptions o;
        o.integrator = Integrator::SymplecticEuler;
        o.timeStep = 1.0 / 30;
        s.velocities[12] = {0, 0, 1};
        auto sim = simulation(s, o);
        Status st = Ok{};
        while (st && sim.stepCount() < 100) st = sim.step();
        REQUIRE_FALSE(st);
        CHECK_THAT(st.errorText(), Catch::Contains("diverged at step " + std::to_string(sim.stepCount() + 1)));
        for (const auto& p : sim.state().positions) CHECK(std::isfinite(p.x + p.y + p.z));
        CHECK(maxStrain(sim.state()) <= o.limits.maxStrain);
    }
}

TEST_CASE("cloth: a baked cache is the simulation frame by frame, with its budget, cancel and divergence", "[animation][cloth]") {
    auto cloth = makeGridCloth([] {
        auto g = squareCloth(7, 0.3, 0);
        g.pinned = {{0, 6}, {6, 6}};
        return g;
    }());
    REQUIRE(cloth);
    ClothSolverOptions solver;
    BakeOptions bake;
    bake.frameCount = 25;
    bake.framesPerSecond = 24;
    bake.substepsPerFrame = 4;
    SECTION("frames match a direct simulation; lookup by time; meshes in mm") {
        int calls = 0;
        double last = 0;
        bake.progress = [&](double fraction) {
            CHECK(fraction > last);
            last = fraction;
            ++calls;
            return true;
        };
        auto baked = bakeCloth(*cloth, {}, solver, bake);
        REQUIRE(baked);
        CHECK(baked->outcome == BakeOutcome::Completed);
        CHECK(baked->cache.frameCount() == 25);
        CHECK(calls == 24);
        CHECK(last == 1.0);
        CHECK(baked->cache.frameIndexAt(0.5) == 12);
        CHECK(baked->cache.frameIndexAt(0.52) == 12);
        CHECK(baked->cache.frameIndexAt(-1) == 0);
        CHECK(baked->cache.frameIndexAt(100) == 24);
        solver.timeStep = 1.0 / 96;
        auto direct = simulation(*cloth, solver);
        REQUIRE(direct.advance(48));
        const auto frame = baked->cache.frame(12);
        for (std::size_t i = 0; i < frame.size(); ++i)
            CHECK(frame[i][2] == Approx(direct.state().positions[i].z).margin(1e-6));
        CHECK(baked->cache.frame(0)[0][2] == 0.0f);
        const geom::TriangleMesh mesh = baked->cache.mesh(12, 1000);
        CHECK(mesh.triangles.size() == 72);
        CHECK(mesh.positions[3][2] == Approx(1000 * frame[3][2]));
    }
    SECTION("over the memory budget: nothing simulated, the sizes named") {
        bake.frameCount = 1000;
        bake.memoryBudgetBytes = 64 * 1024;
        auto baked = bakeCloth(*cloth, {}, solver, bake);
        REQUIRE_FALSE(baked);
        CHECK_THAT(baked.errorText(), Catch::Contains("1000 frames of 49 particles need 0.6 MiB, over the budget of 0.1 MiB"));
    }
    SECTION("cancel keeps the frames done") {
        bake.progress = [](double fraction) { return fraction < 0.2; };  // false at frame 5 of 24
        auto baked = bakeCloth(*cloth, {}, solver, bake);
        REQUIRE(baked);
        CHECK(baked->outcome == BakeOutcome::Cancelled);
        CHECK(baked->cache.frameCount() == 6);
        CHECK_THAT(baked->message, Catch::Contains("cancelled after 6 of 25 frames"));
        CHECK(baked.diagnostics().size() == 1);
    }
    SECTION("divergence keeps the frames done and says why") {
        for (Spring& sp : cloth->springs) sp.stiffness = 1e7;
        solver.integrator = Integrator::SymplecticEuler;
        auto baked = bakeCloth(*cloth, {}, solver, bake);
        REQUIRE(baked);
        CHECK(baked->outcome == BakeOutcome::Diverged);
        CHECK(baked->cache.frameCount() >= 1);
        CHECK(baked->cache.frameCount() < 25);
        CHECK_THAT(baked->message, Catch::Contains("diverged") && Catch::Contains("frames kept"));
    }
}

namespace {

/// A grid as a TriangleMesh in mm (the scene's units).
geom::TriangleMesh gridMeshMm(int n, double sizeM, double zM) {
    auto cloth = makeGridCloth(squareCloth(n, sizeM, zM));
    REQUIRE(cloth);
    geom::TriangleMesh mesh;
    for (const auto& p : cloth->positions)
        mesh.positions.push_back({static_cast<float>(1000 * p.x), static_cast<float>(1000 * p.y), static_cast<float>(1000 * p.z)});
    mesh.triangles = cloth->triangles;
    return mesh;
}

}  // namespace

TEST_CASE("cloth: a cloth from a triangle mesh has edge and bend springs and lumped masses", "[animation][cloth]") {
    geom::TriangleMesh quad;  // two triangles sharing the edge 0–2, mm
    quad.positions = {{0, 0, 0}, {100, 0, 0}, {100, 100, 0}, {0, 100, 0}};
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    MeshClothOptions o;
    o.totalMass = 0.3;
    o.pinned = {1};
    auto cloth = makeClothFromMesh(quad, o);
    REQUIRE(cloth);
    std::size_t structural = 0, bend = 0;
    for (const Spring& sp : cloth->springs) {
        if (sp.kind == SpringKind::Structural) ++structural;
        if (sp.kind == SpringKind::Bend) {
            ++bend;
            CHECK(std::min(sp.a, sp.b) == 1);
            CHECK(std::max(sp.a, sp.b) == 3);
            CHECK(sp.restLength == Approx(std::sqrt(2) * 0.1));
        }
    }
    CHECK(structural == 5);
    CHECK(bend == 1);
    CHECK(cloth->isPinned(1));
    CHECK(1 / cloth->inverseMasses[0] == Approx(0.1));  // a third of both triangles: 0.3 · (1/3 + 1/3) / 2
    CHECK(1 / cloth->inverseMasses[3] == Approx(0.05));
    CHECK(cloth->positions[2].x == Approx(0.1));         // metres
}

TEST_CASE("cloth: a mesh cloth dropped on a mesh collider rests on it", "[animation][cloth]") {
    MeshClothOptions o;
    o.totalMass = 0.2;
    auto cloth = makeClothFromMesh(gridMeshMm(11, 0.5, 0.2), o);
    REQUIRE(cloth);
    geom::TriangleMesh floor;  // a 2 m square at z = −100 mm, as the scene would hold it
    floor.positions = {{-1000, -1000, -100}, {1000, -1000, -100}, {1000, 1000, -100}, {-1000, 1000, -100}};
    floor.triangles = {{0, 1, 2}, {0, 2, 3}};
    const double thickness = 0.004;
    auto collider = MeshCollider::create(floor, 0.001, thickness, 0.5);
    REQUIRE(collider);
    ClothColliders colliders;
    colliders.meshes.push_back(std::move(*collider));
    ClothSolverOptions solver;
    solver.timeStep = 1.0 / 60;  // it lands at about 1.7 m/s: 28 mm a step, seven times the thickness
    solver.airDamping = 0.5;
    auto sim = simulation(std::move(*cloth), solver, std::move(colliders));
    double lowest = 1e9;
    for (int k = 0; k < 240; ++k) {
        REQUIRE(sim.step());
        for (const auto& p : sim.state().positions) lowest = std::min(lowest, p.z);
    }
    double highest = -1e9;
    for (const auto& p : sim.state().positions) highest = std::max(highest, p.z);
    CAPTURE(lowest, highest, maxSpeed(sim.state()));
    CHECK(lowest >= -0.1 + thickness - 1e-6);
    CHECK(highest <= -0.1 + thickness + 1e-3);
    CHECK(maxSpeed(sim.state()) < 0.01);
}

TEST_CASE("cloth: point-triangle self-collision stops a particle on a triangle's face", "[animation][cloth]") {
    // A pinned 2 × 2 cloth of two 1 m triangles and, as part of the same system, one free particle
    // dropping onto the middle of a triangle, far from every vertex: point–point contact cannot see it.
    auto sheet = makeGridCloth([] {
        GridClothOptions g;
        g.nx = g.ny = 2;
        g.origin = {0, 0, 0};
        g.pinned = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
        return g;
    }());
    REQUIRE(sheet);
    ParticleSystem s = *sheet;
    s.positions.push_back({0.7, 0.3, 0.1});  // above triangle (0,0)-(1,0)-(1,1)
    s.velocities.push_back({});
    s.inverseMasses.push_back(1 / 0.01);
    const double thickness = 0.02;
    ClothSolverOptions o;
    o.timeStep = 1.0 / 240;
    o.selfCollision.enabled = true;
    o.selfCollision.thickness = thickness;
    o.selfCollision.pointTriangle = GENERATE(true, false);
    CAPTURE(o.selfCollision.pointTriangle);
    auto sim = simulation(s, o);
    REQUIRE(sim.advance(240));
    const Point3 p = sim.state().positions.back();
    CAPTURE(p.z);
    if (o.selfCollision.pointTriangle) {
        CHECK(p.z == Approx(thickness).margin(1e-6));
        CHECK(p.x == Approx(0.7).margin(1e-6));
        CHECK(geom::length(sim.state().velocities.back()) < 1e-6);
    } else {
        CHECK(p.z < -1);  // fell through
    }
}
