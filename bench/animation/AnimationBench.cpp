// bench_animation: what the animation plugin's cloth and skinning cost, side by side with peers in
// one run (issue 15, "Speed"; DESIGN.md, "Performance").
//
// Cloth: a 1 m x 1 m cloth of 100 x 100 particles (0.5 kg, lumped by area) lying in the xy plane,
// pinned at its corners (0, 0) and (99, 0), falls under gravity (0, 0, -9.81) m/s^2 and swings for
// --steps steps of h = 1/240 s from rest.
//   - ours, position-based: ClothSimulation with Integrator::PositionBased, pbdIterations =
//     --iterations, the grid's springs (structural and both shear diagonals at pbdStiffness 1,
//     bend two apart at 0.5), no colliders, no air damping.
//   - Bullet 3.24 soft body: btSoftRigidDynamicsWorld (btSoftBodyRigidBodyCollisionConfiguration,
//     btDbvtBroadphase, btSequentialImpulseConstraintSolver, btDefaultSoftBodySolver), the patch
//     from btSoftBodyHelpers::CreatePatch (100 x 100 nodes, corners 1 + 2 fixed, gendiags: one
//     diagonal per cell) with the cells' other diagonals and the bend links appended so its links
//     are exactly our springs, our particle masses node by node, m_cfg.piterations = --iterations,
//     viterations = diterations = 0 (Bullet's defaults), kDP = 0. Stiffness: our PBD projects a
//     spring with k' = 1 - (1 - k)^(1/N) per sweep (Müller et al. 2007), Bullet with the
//     material's kLST per sweep, so the bend links get kLST = our k' and the others 1: the same
//     correction per sweep. One stepSimulation(h, 0) per step: one internal step of h.
//     Bullet's double-precision build (bullet-float64, as our cloth is double) unless CMake's
//     ISOLAB_BENCH_BULLET_FLOAT takes its single-precision default; the table names the one used.
//   - ours, implicit (Baraff & Witkin): the same cloth with the grid's default N/m stiffness and
//     damping, one Newton step, CG to 1e-5; Bullet has no equivalent (its soft bodies are PBD), so
//     it is compared with our PBD only. --implicit-steps steps.
//   Each run builds the simulations (not timed) and times the steps; runs alternate ours and
//   Bullet's. The like-work check: the lowest z, the mean z, and the mean and largest structural
//   stretch after the last run. They agree between our PBD and Bullet's as the iterations grow; at
//   few iterations Bullet stretches less, as its link projection (PSolve_Links: the correction
//   (l0^2 - l^2) / (l0^2 + l^2) along the link, no square root) pulls a link stretched far past
//   l0 back by more than l - l0. Ours sweeps colour by colour (the grid's 12 spring colours, each
//   colour's constraints at once): from one pinned edge a sweep carries a correction a few springs
//   on, not across the cloth as a sweep in spring order did, so at 20 iterations the mean stretch
//   is 1.39 % where the serial sweep had 0.89 %; 25 coloured sweeps give 0.80 %.
//   Threads: ours on 1 and on 2 (ClothSolverOptions::threads; the same particles to the bit on
//   either), Bullet's default soft-body solver (btDefaultSoftBodySolver) on the calling thread
//   only. So PBD / Bullet is given for each of our thread counts against Bullet's one thread, and
//   the scaling is ours on 2 threads over ours on 1. Each run times PBD on 1 thread, Bullet, PBD
//   on 2, then the implicit integrator on 1 and on 2.
//
// Skinning: a cylinder of 1000 rings x 100 vertices (10^5 vertices, 2 10^5 triangles, with normals),
// radius 30 mm, 500 mm long, on a chain of 10 bones along it, distance weights (4 influences); each
// frame a different pose (every joint bent and twisted). skinMesh() per frame (positions and
// normals into a new mesh, as the plugin calls it) with LBS and DQS on 1 and 2 threads, against a
// plain single-threaded LBS with Eigen (the blended 3x4 matrix per vertex, its cofactor matrix for
// the normals, as ours) writing into preallocated arrays; its positions are checked against ours.
//
// Medians of --runs runs (5); the machine is shared, so the ratios are the figures.
//
//   bench_animation [--runs N] [--steps N] [--implicit-steps N] [--iterations N] [--frames N]
//                   [--only cloth|skin|fluid]
// Fluid: FluidBench.cpp (stable fluids and FLIP steps per second, our pressure solve against Eigen's).
// Exit codes: 0 done, 1 a simulation or skinning failed, 2 bad arguments.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <BulletSoftBody/btDefaultSoftBodySolver.h>
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <btBulletDynamicsCommon.h>

#include "BenchTiming.h"
#include "Cloth.h"
#include "Skinning.h"

using namespace isolab;
using namespace isolab::animation;

namespace {

constexpr int kGrid = 100;            // particles per side
constexpr double kTimeStep = 1.0 / 240;
constexpr double kGravity = -9.81;    // m/s^2 along z

struct Options {
    int runs = 5;
    int steps = 240;
    int implicitSteps = 60;
    int iterations = 20;
    int frames = 20;
    bool cloth = true, skin = true, fluid = true;
    bool runsGiven = false;  // the fluid section's default is 3 runs
};

std::optional<Options> parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (i + 1 >= argc) return std::nullopt;
        const char* v = argv[++i];
        if (a == "--runs") o.runs = std::max(1, std::atoi(v)), o.runsGiven = true;
        else if (a == "--steps") o.steps = std::max(1, std::atoi(v));
        else if (a == "--implicit-steps") o.implicitSteps = std::max(1, std::atoi(v));
        else if (a == "--iterations") o.iterations = std::max(1, std::atoi(v));
        else if (a == "--frames") o.frames = std::max(1, std::atoi(v));
        else if (a == "--only") {
            const std::string w = v;
            if (w != "cloth" && w != "skin" && w != "fluid") return std::nullopt;
            o.cloth = w == "cloth";
            o.skin = w == "skin";
            o.fluid = w == "fluid";
        } else
            return std::nullopt;
    }
    return o;
}

[[noreturn]] void fail(const std::string& what) {
    std::fprintf(stderr, "bench_animation: %s\n", what.c_str());
    std::exit(1);
}

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------------
// Cloth

ParticleSystem gridCloth() {
    GridClothOptions o;
    o.nx = o.ny = kGrid;
    o.width = o.height = 1;
    o.pinned = {{0, 0}, {kGrid - 1, 0}};
    auto cloth = makeGridCloth(o);
    if (!cloth) fail(cloth.errorText());
    return std::move(*cloth);
}

ClothSimulation clothSimulation(const ParticleSystem& cloth, Integrator integrator, int iterations, int threads) {
    ClothSolverOptions o;
    o.integrator = integrator;
    o.timeStep = kTimeStep;
    o.gravity = {0, 0, kGravity};
    o.pbdIterations = iterations;
    o.threads = threads;
    auto sim = ClothSimulation::create(cloth, {}, o);
    if (!sim) fail(sim.errorText());
    return std::move(*sim);
}

/// A Bullet soft-body world holding the same cloth as @p cloth.
struct BulletCloth {
    std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> configuration;
    std::unique_ptr<btCollisionDispatcher> dispatcher;
    std::unique_ptr<btDbvtBroadphase> broadphase;
    std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
    std::unique_ptr<btDefaultSoftBodySolver> softSolver;
    std::unique_ptr<btSoftRigidDynamicsWorld> world;
    btSoftBody* body = nullptr;  // owned by us, removed from the world first

    BulletCloth(const ParticleSystem& cloth, int iterations) {
        configuration = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
        dispatcher = std::make_unique<btCollisionDispatcher>(configuration.get());
        broadphase = std::make_unique<btDbvtBroadphase>();
        solver = std::make_unique<btSequentialImpulseConstraintSolver>();
        softSolver = std::make_unique<btDefaultSoftBodySolver>();
        world = std::make_unique<btSoftRigidDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(), configuration.get(),
                                                           softSolver.get());
        world->setGravity(btVector3(0, 0, btScalar(kGravity)));
        btSoftBodyWorldInfo& info = world->getWorldInfo();
        info.m_gravity = btVector3(0, 0, btScalar(kGravity));
        info.m_broadphase = broadphase.get();
        info.m_dispatcher = dispatcher.get();
        info.m_sparsesdf.Initialize();

        const int n = kGrid;
        const auto idx = [n](int i, int j) { return i + n * j; };  // Bullet's IDX and our gridIndex agree
        body = btSoftBodyHelpers::CreatePatch(info, btVector3(0, 0, 0), btVector3(1, 0, 0), btVector3(0, 1, 0), btVector3(1, 1, 0), n, n,
                                              1 + 2, true);
        // The diagonals CreatePatch leaves out (it makes one per cell, alternating) and the bend
        // links, so the links are our springs.
        const double bendPerSweep = 1.0 - std::pow(1.0 - GridClothOptions{}.bend.pbdStiffness, 1.0 / iterations);
        btSoftBody::Material* bend = body->appendMaterial();
        bend->m_kLST = btScalar(bendPerSweep);
        bend->m_kAST = 1;
        bend->m_kVST = 1;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                if (i + 1 < n && j + 1 < n) {
                    if ((i + j) & 1) body->appendLink(idx(i + 1, j), idx(i, j + 1));
                    else body->appendLink(idx(i, j), idx(i + 1, j + 1));
                }
                if (i + 2 < n) body->appendLink(idx(i, j), idx(i + 2, j), bend);
                if (j + 2 < n) body->appendLink(idx(i, j), idx(i, j + 2), bend);
            }
        if (std::size_t(body->m_links.size()) != cloth.springs.size())
            fail("Bullet's patch has " + std::to_string(body->m_links.size()) + " links, our cloth " + std::to_string(cloth.springs.size()) +
                 " springs");
        for (std::size_t p = 0; p < cloth.size(); ++p)
            body->setMass(int(p), cloth.isPinned(p) ? btScalar(0) : btScalar(1.0 / cloth.inverseMasses[p]));
        body->m_cfg.piterations = iterations;
        body->m_cfg.viterations = 0;
        body->m_cfg.diterations = 0;
        body->m_cfg.kDP = 0;
        world->addSoftBody(body);
    }
    ~BulletCloth() {
        world->removeSoftBody(body);
        delete body;
    }
    BulletCloth(const BulletCloth&) = delete;
    BulletCloth& operator=(const BulletCloth&) = delete;

    void step() { world->stepSimulation(btScalar(kTimeStep), 0); }
    std::vector<geom::Point3> positions() const {
        std::vector<geom::Point3> p;
        p.reserve(std::size_t(body->m_nodes.size()));
        for (int i = 0; i < body->m_nodes.size(); ++i) {
            const btVector3& x = body->m_nodes[i].m_x;
            p.emplace_back(double(x.x()), double(x.y()), double(x.z()));
        }
        return p;
    }
};

/// What the cloth looks like after the steps: the like-work check.
struct ClothShape {
    double lowestZ = 0, meanZ = 0;
    double maxStretch = 0;   ///< largest (l - l0) / l0 of the structural springs
    double meanStretch = 0;  ///< their mean
};

ClothShape shapeOf(const std::vector<geom::Point3>& positions, const ParticleSystem& cloth) {
    ClothShape s;
    s.lowestZ = positions.front().z;
    for (const auto& p : positions) {
        s.lowestZ = std::min(s.lowestZ, p.z);
        s.meanZ += p.z / double(positions.size());
    }
    std::size_t structural = 0;
    for (const Spring& sp : cloth.springs)
        if (sp.kind == SpringKind::Structural) {
            const double stretch = (geom::distance(positions[sp.a], positions[sp.b]) - sp.restLength) / sp.restLength;
            s.maxStretch = std::max(s.maxStretch, stretch);
            s.meanStretch += stretch;
            ++structural;
        }
    s.meanStretch /= double(structural);
    return s;
}

struct ClothRow {
    ClothRow(const char* rowName, int rowThreads, int rowSteps) : name(rowName), threads(rowThreads), steps(rowSteps) {}
    const char* name = "";
    int threads = 1;
    int steps = 0;
    std::vector<double> stepsPerSecond;  ///< one per run
    ClothShape shape;
    double cgIterationsPerStep = 0;
    std::vector<geom::Point3> positions;  ///< after the last run
    double median() const { return bench::median(stepsPerSecond); }
};

/// One run of our cloth on row.threads threads: a new simulation (built untimed), row.steps steps.
void timeOurs(ClothRow& row, const ParticleSystem& cloth, Integrator integrator, int iterations) {
    ClothSimulation sim = clothSimulation(cloth, integrator, iterations, row.threads);
    long cg = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < row.steps; ++k) {
        if (auto st = sim.step(); !st) fail(std::string(row.name) + ": " + st.errorText());
        cg += sim.lastStepStats().cgIterations;
    }
    row.stepsPerSecond.push_back(row.steps / seconds(t0));
    row.positions = sim.state().positions;
    row.shape = shapeOf(row.positions, cloth);
    row.cgIterationsPerStep = double(cg) / row.steps;
}

/// The load average (/proc/loadavg's first three fields), or "" where there is none: the machine is shared.
std::string loadAverage() {
    std::FILE* f = std::fopen("/proc/loadavg", "r");
    if (!f) return "";
    double l1 = 0, l5 = 0, l15 = 0;
    const bool read = std::fscanf(f, "%lf %lf %lf", &l1, &l5, &l15) == 3;
    std::fclose(f);
    char text[64] = "";
    if (read) std::snprintf(text, sizeof text, "%.2f %.2f %.2f", l1, l5, l15);
    return text;
}

void runCloth(const Options& o) {
    const ParticleSystem cloth = gridCloth();
    ClothRow pbd1{"Isolab PBD", 1, o.steps}, pbd2{"Isolab PBD", 2, o.steps}, bullet{"Bullet soft body", 1, o.steps};
    ClothRow implicit1{"Isolab implicit", 1, o.implicitSteps}, implicit2{"Isolab implicit", 2, o.implicitSteps};
    const std::string loadBefore = loadAverage();
    for (int r = 0; r < o.runs; ++r) {
        timeOurs(pbd1, cloth, Integrator::PositionBased, o.iterations);
        {
            BulletCloth sim(cloth, o.iterations);
            const auto t0 = std::chrono::steady_clock::now();
            for (int k = 0; k < o.steps; ++k) sim.step();
            bullet.stepsPerSecond.push_back(o.steps / seconds(t0));
            bullet.shape = shapeOf(sim.positions(), cloth);
        }
        timeOurs(pbd2, cloth, Integrator::PositionBased, o.iterations);
    }
    for (int r = 0; r < o.runs; ++r) {
        timeOurs(implicit1, cloth, Integrator::ImplicitEuler, o.iterations);
        timeOurs(implicit2, cloth, Integrator::ImplicitEuler, o.iterations);
    }
    const bool same = pbd1.positions == pbd2.positions && implicit1.positions == implicit2.positions;

    std::printf("Cloth %d x %d particles (%zu springs), h = 1/240 s, %d PBD iterations, from rest; median of %d runs; load average %s before, %s after\n",
                kGrid, kGrid, cloth.springs.size(), o.iterations, o.runs, loadBefore.c_str(), loadAverage().c_str());
    std::printf("Bullet %s (%s), btSoftRigidDynamicsWorld, piterations %d, single-threaded (btDefaultSoftBodySolver)\n",
                ISOLAB_BENCH_BULLET_MODULE, sizeof(btScalar) == 8 ? "double" : "float", o.iterations);
    std::printf("%-18s %7s %6s %10s %9s | %10s %10s %8s %8s | %s\n", "solver", "threads", "steps", "steps/s", "ms/step", "lowest z",
                "mean z", "stretch", "(max)", "ratio");
    const auto row = [](const ClothRow& c, const std::string& ratio) {
        std::printf("%-18s %7d %6d %10.1f %9.3f | %8.4f m %8.4f m %7.2f%% %7.1f%% | %s\n", c.name, c.threads, c.steps, c.median(),
                    1000 / c.median(), c.shape.lowestZ, c.shape.meanZ, 100 * c.shape.meanStretch, 100 * c.shape.maxStretch, ratio.c_str());
    };
    char text[160];
    std::snprintf(text, sizeof text, "Isolab PBD / Bullet = %.2f (steps/s; > 1: we are faster)", pbd1.median() / bullet.median());
    row(pbd1, text);
    std::snprintf(text, sizeof text, "Isolab PBD / Bullet = %.2f; 2-thread scaling %.2f", pbd2.median() / bullet.median(),
                  pbd2.median() / pbd1.median());
    row(pbd2, text);
    row(bullet, "");
    std::snprintf(text, sizeof text, "implicit / Isolab PBD = %.3f (1 thread each), %.1f CG iterations/step", implicit1.median() / pbd1.median(),
                  implicit1.cgIterationsPerStep);
    row(implicit1, text);
    std::snprintf(text, sizeof text, "2-thread scaling %.2f", implicit2.median() / implicit1.median());
    row(implicit2, text);
    std::printf("Cloth threads: ours gives the same particles on 1 and 2 threads: %s. Bullet's soft body has no threads.\n\n",
                same ? "yes" : "NO (a bug)");
    if (!same) fail("the cloth's particles differ between 1 and 2 threads");
}

// ---------------------------------------------------------------------------------------------
// Skinning

constexpr int kRings = 1000, kSegments = 100, kBones = 10;
constexpr double kRadiusMm = 30, kLengthMm = 500;

geom::TriangleMesh cylinder() {
    geom::TriangleMesh m;
    for (int r = 0; r < kRings; ++r)
        for (int s = 0; s < kSegments; ++s) {
            const double a = 2 * M_PI * s / kSegments, z = kLengthMm * r / (kRings - 1);
            m.positions.push_back({float(kRadiusMm * std::cos(a)), float(kRadiusMm * std::sin(a)), float(z)});
            m.normals.push_back({float(std::cos(a)), float(std::sin(a)), 0.f});
        }
    for (int r = 0; r + 1 < kRings; ++r)
        for (int s = 0; s < kSegments; ++s) {
            const auto v = [](int rr, int ss) { return std::uint32_t(rr * kSegments + (ss % kSegments)); };
            m.triangles.push_back({v(r, s), v(r, s + 1), v(r + 1, s + 1)});
            m.triangles.push_back({v(r, s), v(r + 1, s + 1), v(r + 1, s)});
        }
    return m;
}

/// The skinning transforms of frame @p f: every joint bent about x and twisted about z, by angles
/// that change from frame to frame.
std::vector<geom::Transform> pose(int f) {
    const double bone = kLengthMm / kBones;
    std::vector<geom::Transform> bind, current;
    geom::Transform parent;
    for (int j = 0; j < kBones; ++j) {
        bind.push_back(geom::Transform::translate({0, 0, bone * j}));
        const geom::Transform local = (j == 0 ? geom::Transform() : geom::Transform::translate({0, 0, bone})) *
                                      geom::Transform::rotateX(0.2 * std::sin(0.3 * f + j)) * geom::Transform::rotateZ(0.15 * std::cos(0.2 * f + j));
        parent = parent * local;
        current.push_back(parent);
    }
    auto s = skinningTransforms(bind, current);
    if (!s) fail(s.errorText());
    return std::move(*s);
}

/// The peer: linear blend skinning as one writes it with Eigen, one thread, into preallocated
/// arrays (positions and normals, the normals by the blended linear part's cofactor matrix).
struct EigenSkin {
    Eigen::Matrix3Xf positions, normals;
    Eigen::Matrix<std::uint32_t, 4, Eigen::Dynamic> bones;
    Eigen::Matrix4Xf weights;
};

using Affine34 = Eigen::Matrix<double, 3, 4>;

EigenSkin eigenInput(const geom::TriangleMesh& mesh, const SkinBinding& binding) {
    const auto n = Eigen::Index(mesh.vertexCount());
    EigenSkin e{Eigen::Matrix3Xf(3, n), Eigen::Matrix3Xf(3, n), Eigen::Matrix<std::uint32_t, 4, Eigen::Dynamic>(4, n), Eigen::Matrix4Xf(4, n)};
    for (Eigen::Index v = 0; v < n; ++v)
        for (int c = 0; c < 4; ++c) {
            if (c < 3) {
                e.positions(c, v) = mesh.positions[std::size_t(v)][std::size_t(c)];
                e.normals(c, v) = mesh.normals[std::size_t(v)][std::size_t(c)];
            }
            e.bones(c, v) = binding.bones[std::size_t(v)][std::size_t(c)];
            e.weights(c, v) = binding.weights[std::size_t(v)][std::size_t(c)];
        }
    return e;
}

std::vector<Affine34> eigenTransforms(const std::vector<geom::Transform>& skinning) {
    std::vector<Affine34> out(skinning.size());
    for (std::size_t j = 0; j < skinning.size(); ++j)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) out[j](r, c) = skinning[j].matrix()(r, c);
    return out;
}

void eigenLbs(const EigenSkin& in, const std::vector<Affine34>& skinning, Eigen::Matrix3Xf& positions, Eigen::Matrix3Xf& normals) {
    for (Eigen::Index v = 0; v < in.positions.cols(); ++v) {
        Affine34 m = Affine34::Zero();
        for (int i = 0; i < 4; ++i) {
            const float w = in.weights(i, v);
            if (w != 0) m += double(w) * skinning[in.bones(i, v)];
        }
        const Eigen::Matrix3d a = m.leftCols<3>();
        positions.col(v) = (a * in.positions.col(v).cast<double>() + m.col(3)).cast<float>();
        Eigen::Matrix3d cofactor;
        cofactor.row(0) = a.row(1).cross(a.row(2));
        cofactor.row(1) = a.row(2).cross(a.row(0));
        cofactor.row(2) = a.row(0).cross(a.row(1));
        normals.col(v) = (cofactor * in.normals.col(v).cast<double>()).normalized().cast<float>();
    }
}

void runSkinning(const Options& o) {
    const geom::TriangleMesh mesh = cylinder();
    std::vector<BoneSegment> bones;
    for (int j = 0; j < kBones; ++j)
        bones.push_back({{0, 0, kLengthMm * j / kBones}, {0, 0, kLengthMm * (j + 1) / kBones}});
    WeightOptions wo;
    wo.method = WeightMethod::Distance;
    const auto t0 = std::chrono::steady_clock::now();
    auto binding = automaticWeights(mesh, bones, wo);
    const double weightSeconds = seconds(t0);
    if (!binding) fail(binding.errorText());

    std::vector<std::vector<geom::Transform>> frames;
    std::vector<std::vector<Affine34>> eigenFrames;
    for (int f = 0; f < o.frames; ++f) {
        frames.push_back(pose(f));
        eigenFrames.push_back(eigenTransforms(frames.back()));
    }
    const EigenSkin eigenIn = eigenInput(mesh, *binding);
    Eigen::Matrix3Xf eigenPositions(3, eigenIn.positions.cols()), eigenNormals(3, eigenIn.positions.cols());

    struct Variant {
        const char* name;
        SkinningMethod method;
        int threads;
        std::vector<double> ms;
    };
    std::vector<Variant> variants{{"Isolab LBS", SkinningMethod::LinearBlend, 1, {}},
                                  {"Isolab LBS", SkinningMethod::LinearBlend, 2, {}},
                                  {"Isolab DQS", SkinningMethod::DualQuaternion, 1, {}},
                                  {"Isolab DQS", SkinningMethod::DualQuaternion, 2, {}}};
    std::vector<double> eigenMs;
    // Warm-up, and the check that the peer computes what we do.
    auto check = skinMesh(mesh, *binding, frames[0], {SkinningMethod::LinearBlend, 1});
    if (!check) fail(check.errorText());
    eigenLbs(eigenIn, eigenFrames[0], eigenPositions, eigenNormals);
    double maxDifferenceMm = 0, maxNormalDifference = 0;
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
        for (int c = 0; c < 3; ++c) {
            maxDifferenceMm = std::max(maxDifferenceMm, double(std::abs(check->positions[v][std::size_t(c)] - eigenPositions(c, Eigen::Index(v)))));
            maxNormalDifference = std::max(maxNormalDifference, double(std::abs(check->normals[v][std::size_t(c)] - eigenNormals(c, Eigen::Index(v)))));
        }

    for (int r = 0; r < o.runs; ++r) {
        for (Variant& variant : variants) {
            const SkinOptions so{variant.method, variant.threads};
            variant.ms.push_back(bench::medianMs(1, [&] {
                                     for (int f = 0; f < o.frames; ++f)
                                         if (auto m = skinMesh(mesh, *binding, frames[std::size_t(f)], so); !m) fail(m.errorText());
                                 }) /
                                 o.frames);
        }
        eigenMs.push_back(bench::medianMs(1, [&] {
                              for (int f = 0; f < o.frames; ++f) eigenLbs(eigenIn, eigenFrames[std::size_t(f)], eigenPositions, eigenNormals);
                          }) /
                          o.frames);
    }
    const double eigen = bench::median(eigenMs);
    std::printf("Skinning %zu vertices (%zu triangles, normals), %d bones, 4 influences (distance weights: %.2f s once), %d frames a run; median of %d runs\n",
                mesh.vertexCount(), mesh.triangleCount(), kBones, weightSeconds, o.frames, o.runs);
    std::printf("peer: single-threaded Eigen LBS into preallocated arrays; vs our LBS: positions within %.2g mm, normals within %.2g\n",
                maxDifferenceMm, maxNormalDifference);
    std::printf("%-12s %7s %10s | %18s | %s\n", "skinning", "threads", "ms/frame", "Eigen LBS / ours", "scaling (1 thread / 2 threads)");
    for (std::size_t i = 0; i < variants.size(); ++i) {
        const Variant& v = variants[i];
        const double ms = bench::median(v.ms);
        char scaling[64] = "";
        if (v.threads == 2) std::snprintf(scaling, sizeof scaling, "%.2f", bench::median(variants[i - 1].ms) / ms);
        std::printf("%-12s %7d %10.3f | %18.2f | %s\n", v.name, v.threads, ms, eigen / ms, scaling);
    }
    std::printf("%-12s %7d %10.3f | %18.2f |\n", "Eigen LBS", 1, eigen, 1.0);
    std::printf("(Eigen LBS / ours > 1: we are faster. Ours returns a new mesh per frame, triangles copied; the peer writes in place.)\n");
}

}  // namespace

namespace isolab::bench {
void runFluidBench(int runs);  // FluidBench.cpp
}

int main(int argc, char** argv) {
    const auto options = parse(argc, argv);
    if (!options) {
        std::fprintf(stderr, "usage: bench_animation [--runs N] [--steps N] [--implicit-steps N] [--iterations N] [--frames N] [--only cloth|skin|fluid]\n");
        return 2;
    }
    if (options->cloth) runCloth(*options);
    if (options->skin) runSkinning(*options);
    if (options->fluid) isolab::bench::runFluidBench(options->runsGiven ? options->runs : 3);
    return 0;
}
