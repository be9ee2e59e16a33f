// Cloth in parallel (plugins/animation/src/Cloth.h, ClothSolverOptions::threads): the springs'
// colours for position-based dynamics are proper colourings, and every integrator gives the same
// particles, to the bit, on one thread and on two.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "Cloth.h"

using namespace isolab;
using namespace isolab::animation;
using geom::Point3;

namespace {

/// Whether no two springs of one colour share a particle (the test's own brute force).
bool properColouring(const ParticleSystem& s) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> seen;  // (particle, colour)
    for (std::size_t k = 0; k < s.springs.size(); ++k)
        for (const std::uint32_t p : {s.springs[k].a, s.springs[k].b})
            if (!seen.insert({p, s.springColours[k]}).second) return false;
    return true;
}

std::size_t colourCount(const ParticleSystem& s) {
    return std::set<std::uint32_t>(s.springColours.begin(), s.springColours.end()).size();
}

/// A 1 m square of n × n particles at height z, pinned at two corners.
ParticleSystem grid(int n, double z) {
    GridClothOptions g;
    g.nx = g.ny = n;
    g.origin = {-0.5, -0.5, z};
    g.totalMass = 0.3;
    g.pinned = {{0, n - 1}, {n - 1, n - 1}};
    auto cloth = makeGridCloth(g);
    REQUIRE(cloth);
    return std::move(*cloth);
}

/// An n × n sheet in mm, wavy, its cells split along alternating diagonals: vertices of degree 4
/// and 8, so the greedy colouring has no grid pattern to fall into.
geom::TriangleMesh wavySheetMm(int n) {
    geom::TriangleMesh mesh;
    const double step = 1000.0 / (n - 1);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            mesh.positions.push_back({static_cast<float>(i * step - 500), static_cast<float>(j * step - 500),
                                      static_cast<float>(300 + 20 * std::sin(0.7 * i) * std::cos(0.5 * j))});
    const auto v = [n](int i, int j) { return static_cast<std::uint32_t>(i + n * j); };
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            if ((i + j) % 2 == 0) {
                mesh.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
                mesh.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
            } else {
                mesh.triangles.push_back({v(i, j), v(i + 1, j), v(i, j + 1)});
                mesh.triangles.push_back({v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
            }
        }
    return mesh;
}

ParticleSystem meshCloth(int n) {
    MeshClothOptions o;
    o.totalMass = 0.3;
    o.pinned = {0, static_cast<std::uint32_t>(n - 1)};
    auto cloth = makeClothFromMesh(wavySheetMm(n), o);
    REQUIRE(cloth);
    return std::move(*cloth);
}

ParticleSystem runOn(int threads, const ParticleSystem& system, ClothSolverOptions o, int steps) {
    o.threads = threads;
    ClothColliders colliders;
    colliders.spheres.push_back({{0.1, 0, 0}, 0.25, 0.01, 0.4});  // the obstacle pass runs in parallel too
    auto sim = ClothSimulation::create(system, colliders, o);
    REQUIRE(sim);
    const Status run = sim->advance(steps);
    INFO(run.errorText());
    REQUIRE(run);
    CHECK(sim->lastStepStats().obstacleContacts > 0);  // the cloth reached the sphere
    return sim->state();
}

}  // namespace

TEST_CASE("cloth: a grid's springs have 12 colours, as many as a particle has springs", "[animation][cloth]") {
    const ParticleSystem s = grid(9, 0);
    REQUIRE(s.springColours.size() == s.springs.size());
    CHECK(properColouring(s));
    CHECK(colourCount(s) == 12);  // the fewest possible: an inner particle has 12 springs
    std::vector<std::size_t> sizes(12, 0);
    for (const std::uint32_t c : s.springColours) ++sizes.at(c);
    for (const std::size_t size : sizes) {
        CAPTURE(size);
        CHECK(size >= 27);  // 9 × 9: 36 structural, 32 shear, 36 or 27 bend springs a colour
        CHECK(size <= 36);
    }
    CHECK(validateParticleSystem(s));
}

TEST_CASE("cloth: cables and mesh cloths are coloured greedily, and a bad colouring is rejected", "[animation][cloth]") {
    CableOptions c;
    c.bend = {100, 0, 0.5, true};
    auto cable = makeCable(c);
    REQUIRE(cable);
    CHECK(properColouring(*cable));
    CHECK(colourCount(*cable) == 4);  // segments by parity, bend springs by the parity of i/2

    const ParticleSystem mesh = meshCloth(12);
    REQUIRE(mesh.springColours.size() == mesh.springs.size());
    CHECK(properColouring(mesh));
    std::vector<std::size_t> degree(mesh.size(), 0);
    for (const Spring& sp : mesh.springs) ++degree[sp.a], ++degree[sp.b];
    const std::size_t most = *std::max_element(degree.begin(), degree.end());
    CAPTURE(most, colourCount(mesh));
    CHECK(colourCount(mesh) >= most);
    CHECK(colourCount(mesh) <= 2 * most - 1);  // first fit's bound
    CHECK(colourSprings(mesh) == mesh.springColours);

    SECTION("two springs of one colour on a particle") {
        ParticleSystem s = grid(5, 0);
        REQUIRE(s.springs[0].a == s.springs[1].a);  // (0, 0) to its right and to its top
        s.springColours[1] = s.springColours[0];
        const Status st = validateParticleSystem(s);
        REQUIRE_FALSE(st);
        CHECK_THAT(st.errorText(), Catch::Contains("two springs of colour 0 share particle 0"));
        CHECK_FALSE(ClothSimulation::create(s, {}, {}));
    }
    SECTION("a colour missing") {
        ParticleSystem s = grid(5, 0);
        s.springColours.pop_back();
        const Status st = validateParticleSystem(s);
        REQUIRE_FALSE(st);
        CHECK_THAT(st.errorText(), Catch::Contains("spring colours for"));
    }
    SECTION("no colours: the simulation colours the springs as colourSprings does") {
        ParticleSystem given = grid(12, 0.3);
        given.springColours = colourSprings(given);
        CHECK(colourCount(given) > 12);  // first fit in the grid's order finds more than the grid's own
        ParticleSystem none = given;
        none.springColours.clear();
        ClothSolverOptions o;
        o.integrator = Integrator::PositionBased;
        const ParticleSystem a = runOn(1, given, o, 60), b = runOn(1, none, o, 60);
        CHECK(a.positions == b.positions);
        const ParticleSystem own = runOn(1, grid(12, 0.3), o, 60);
        CHECK(own.positions != a.positions);  // another colouring is another sweep order
    }
}

TEST_CASE("cloth: one thread and two give the same particles to the bit", "[animation][cloth]") {
    // Large enough that every loop is split into chunks (more than 512 particles, and colours of
    // more than 512 springs), with a sphere in the way and two pins.
    struct Case {
        std::string name;
        Integrator integrator;
        bool mesh;
        double timeStep;
        int steps;
    };
    const auto c = GENERATE(Case{"implicit, grid", Integrator::ImplicitEuler, false, 1.0 / 120, 30},
                            Case{"implicit, mesh", Integrator::ImplicitEuler, true, 1.0 / 120, 30},
                            Case{"position-based, grid", Integrator::PositionBased, false, 1.0 / 120, 60},
                            Case{"position-based, mesh", Integrator::PositionBased, true, 1.0 / 120, 60},
                            Case{"explicit, grid", Integrator::SymplecticEuler, false, 1e-4, 2500});
    CAPTURE(c.name);
    ParticleSystem start = c.mesh ? meshCloth(40) : grid(40, 0.3);
    if (c.integrator == Integrator::SymplecticEuler)
        for (Spring& sp : start.springs) sp.damping *= 0.05;  // explicit damping of 0.2 g particles needs h < 2 m / c
    REQUIRE(start.size() > 1024);
    ClothSolverOptions o;
    o.integrator = c.integrator;
    o.timeStep = c.timeStep;
    o.airDamping = 0.2;
    o.newtonIterations = c.mesh ? 2 : 1;
    const ParticleSystem one = runOn(1, start, o, c.steps), two = runOn(2, start, o, c.steps);
    CHECK(one.positions == two.positions);
    CHECK(one.velocities == two.velocities);
    // It moved: the comparison is of a simulation, not of the start.
    double drop = 0;
    for (std::size_t i = 0; i < start.size(); ++i) drop = std::max(drop, start.positions[i].z - one.positions[i].z);
    CAPTURE(drop);
    CHECK(drop > 0.02);
}
