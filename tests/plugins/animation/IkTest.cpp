// Inverse kinematics (plugins/animation/src/Ik.h): CCD and damped least squares reach reachable
// targets, keep joint limits, stretch toward unreachable targets (error = distance − reach), and
// refuse broken chains; on a synthetic arm and on the CMU skeleton of Debian's assimp models.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <random>

#include "Bvh.h"
#include "Ik.h"

using namespace isolab::animation;
using isolab::geom::Point3;
using isolab::geom::Vector3;

namespace {

using Solver = isolab::Result<IkResult> (*)(const Skeleton&, const Pose&, std::span<const int>, const Point3&, const IkOptions&);

struct NamedSolver {
    const char* name;
    Solver solve;
};
const NamedSolver kSolvers[] = {{"CCD", solveIkCcd}, {"DLS", solveIkDls}};

Joint makeJoint(std::string name, int parent, Vector3 offset, bool endSite = false) {
    Joint j;
    j.name = std::move(name);
    j.parent = parent;
    j.offset = offset;
    if (!endSite) j.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    j.endSite = endSite;
    return j;
}

/// torso (root, at (0, 1, 0)) -> shoulder (0.3 along x) -> elbow (+1 x) -> wrist (+1 x) -> tip
/// (+0.5 x, end site). The IK chain is shoulder..tip: reach 2.5.
Skeleton arm() {
    Skeleton s;
    s.addJoint(makeJoint("torso", -1, {0, 1, 0}));
    s.addJoint(makeJoint("shoulder", 0, {0.3, 0, 0}));
    s.addJoint(makeJoint("elbow", 1, {1, 0, 0}));
    s.addJoint(makeJoint("wrist", 2, {1, 0, 0}));
    s.addJoint(makeJoint("tip", 3, {0.5, 0, 0}, true));
    return s;
}
const std::vector<int> kChain{1, 2, 3, 4};

Quaternion randomRotation(std::mt19937& rng, double maxAngle) {
    std::normal_distribution<double> n(0, 1);
    std::uniform_real_distribution<double> u(0, maxAngle);
    return Quaternion::fromAxisAngle({n(rng), n(rng), n(rng)}, u(rng));
}

/// A start pose with the torso turned, so the chain's base frame is not the world's.
Pose startPose(const Skeleton& s) {
    Pose p = s.restPose();
    p.rotations[0] = Quaternion::fromAxisAngle({0, 1, 0}, 0.5);
    return p;
}

}  // namespace

TEST_CASE("IK: reachable targets are reached by CCD and by DLS", "[animation][ik]") {
    const Skeleton s = arm();
    REQUIRE(checkIkChain(s, kChain));
    const unsigned seed = GENERATE(1u, 2u, 3u, 4u, 5u, 6u);
    std::mt19937 rng(seed);
    // A target made by a random pose of the same chain is reachable by construction.
    Pose goal = startPose(s);
    for (int j : {1, 2, 3}) goal.rotations[static_cast<std::size_t>(j)] = randomRotation(rng, 2.0);
    const Point3 target = jointWorldPositions(s, goal)[4];
    for (const auto& solver : kSolvers) {
        CAPTURE(seed, solver.name);
        IkOptions options;
        options.tolerance = 1e-4;
        // CCD crawls near the edge of the workspace (seed 4's target is at 2.48 of reach 2.5: about
        // 1 900 sweeps to 1e-9); DLS needs a few dozen steps.
        options.maxIterations = 3000;
        const Pose start = startPose(s);
        const auto result = solver.solve(s, start, kChain, target, options);
        REQUIRE(result);
        CAPTURE(result->iterations);
        CHECK(result->converged);
        CHECK(result->error <= 1e-4);
        CHECK(result->iterations >= 1);
        // Independent check: forward kinematics of the solved pose puts the tip on the target.
        const auto p = jointWorldPositions(s, result->pose);
        CHECK(isolab::geom::distance(p[4], target) == Approx(result->error).margin(1e-12));
        // Nothing above the chain moved; bone lengths are kept (rotations only).
        CHECK(std::abs(dot(result->pose.rotations[0], start.rotations[0])) == Approx(1));
        CHECK(isolab::geom::distance(p[2], p[3]) == Approx(1));
        for (const auto& q : result->pose.rotations) CHECK(q.norm() == Approx(1).margin(1e-12));
    }
}

TEST_CASE("IK: joint limits are honoured by both solvers", "[animation][ik]") {
    const Skeleton s = arm();
    IkOptions options;
    options.tolerance = 1e-4;
    options.maxIterations = 300;
    // Shoulder: ±60° about z, ±30° about x, ±45° about y; elbow and wrist a hinge about z, 0°..110°.
    options.limits = {JointLimit{1, {-60, -30, -45}, {60, 30, 45}}, JointLimit{2, {0, 0, 0}, {110, 0, 0}}, JointLimit{3, {0, 0, 0}, {110, 0, 0}}};
    const unsigned seed = GENERATE(11u, 12u, 13u, 14u);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int k = 0; k < 5; ++k) {
        const Point3 target{u(rng), 1 + u(rng), u(rng)};
        for (const auto& solver : kSolvers) {
            CAPTURE(seed, k, solver.name, target.x, target.y, target.z);
            // A start pose outside the limits is clamped first.
            Pose start = startPose(s);
            start.rotations[2] = Quaternion::fromAxisAngle({0, 0, 1}, -1.0);
            const auto result = solver.solve(s, start, kChain, target, options);
            REQUIRE(result);
            CHECK(std::isfinite(result->error));
            for (const auto& limit : options.limits) {
                CAPTURE(limit.joint);
                CHECK(withinLimit(result->pose.rotations[static_cast<std::size_t>(limit.joint)], s.joint(limit.joint).rotationOrder(), limit));
            }
        }
    }
    // A target within the limits: a hinge-only reach in the plane, elbow and wrist at 40°.
    Pose goal = startPose(s);
    goal.rotations[2] = goal.rotations[3] = Quaternion::fromAxisAngle({0, 0, 1}, isolab::geom::radiansFromDegrees(40));
    const Point3 reachable = jointWorldPositions(s, goal)[4];
    for (const auto& solver : kSolvers) {
        CAPTURE(solver.name);
        const auto result = solver.solve(s, startPose(s), kChain, reachable, options);
        REQUIRE(result);
        CHECK(result->converged);
    }
    // A target behind the shoulder cannot be reached without breaking the limits: not converged.
    for (const auto& solver : kSolvers) {
        CAPTURE(solver.name);
        const auto result = solver.solve(s, startPose(s), kChain, {-2, 1, 0}, options);
        REQUIRE(result);
        CHECK_FALSE(result->converged);
        CHECK(withinLimit(result->pose.rotations[1], s.joint(1).rotationOrder(), options.limits[0]));
    }
}

TEST_CASE("IK: an unreachable target stretches the chain toward it", "[animation][ik]") {
    const Skeleton s = arm();
    const double reach = chainReach(s, s.restPose(), kChain);
    CHECK(reach == Approx(2.5));
    // Directions include straight behind the rest pose (a singular start for DLS).
    const Vector3 direction = GENERATE(Vector3{0, 1, 0.3}, Vector3{-1, 0, 0}, Vector3{1, -2, 2}, Vector3{1, 0, 0});
    for (const auto& solver : kSolvers) {
        CAPTURE(solver.name, direction.x, direction.y, direction.z);
        const Pose start = startPose(s);
        const Point3 base = jointWorldPositions(s, start)[1];
        const Point3 target = base + isolab::geom::normalized(direction) * 10.0;
        IkOptions options;
        options.maxIterations = 2000;
        const auto result = solver.solve(s, start, kChain, target, options);
        REQUIRE(result);
        CHECK_FALSE(result->converged);
        CHECK(std::isfinite(result->error));
        CHECK(result->error == Approx(10 - reach).epsilon(1e-4));
        // Every joint of the chain lies on the segment from the base toward the target.
        const auto p = jointWorldPositions(s, result->pose);
        const Vector3 unit = isolab::geom::normalized(direction);
        for (int j : kChain) {
            const Vector3 d = p[static_cast<std::size_t>(j)] - base;
            CHECK(isolab::geom::length(isolab::geom::cross(d, unit)) < 1e-3);
            CHECK(isolab::geom::dot(d, unit) >= -1e-9);
        }
    }
}

TEST_CASE("IK: degenerate targets give finite results", "[animation][ik]") {
    const Skeleton s = arm();
    for (const auto& solver : kSolvers) {
        CAPTURE(solver.name);
        const Pose start = startPose(s);
        // The target on the chain's base joint, and on the current effector.
        for (const Point3 target : {jointWorldPositions(s, start)[1], jointWorldPositions(s, start)[4]}) {
            const auto result = solver.solve(s, start, kChain, target, {});
            REQUIRE(result);
            CHECK(std::isfinite(result->error));
            for (const auto& q : result->pose.rotations) CHECK(q.isFinite());
        }
        IkOptions none;
        none.maxIterations = 0;
        const auto result = solver.solve(s, start, kChain, {5, 5, 5}, none);
        REQUIRE(result);
        CHECK(result->iterations == 0);
        CHECK_FALSE(result->converged);
    }
}

TEST_CASE("IK: broken chains and bad input are refused with a message", "[animation][ik]") {
    const Skeleton s = arm();
    const Pose start = s.restPose();
    for (const auto& solver : kSolvers) {
        CAPTURE(solver.name);
        CHECK_THAT(solver.solve(s, start, std::vector<int>{1, 3, 4}, {1, 1, 1}, {}).errorText(), Catch::Contains("chain is broken") && Catch::Contains("'shoulder'"));
        CHECK_THAT(solver.solve(s, start, std::vector<int>{1}, {1, 1, 1}, {}).errorText(), Catch::Contains("at least two joints"));
        CHECK_THAT(solver.solve(s, start, std::vector<int>{1, 9}, {1, 1, 1}, {}).errorText(), Catch::Contains("not a joint"));
        CHECK_THAT(solver.solve(s, start, kChain, {std::nan(""), 0, 0}, {}).errorText(), Catch::Contains("target is not finite"));
        Pose small = start;
        small.rotations.pop_back();
        CHECK_THAT(solver.solve(s, small, kChain, {1, 1, 1}, {}).errorText(), Catch::Contains("does not fit"));
        Pose nan = start;
        nan.rotations[2].x = std::nan("");
        CHECK_THAT(solver.solve(s, nan, kChain, {1, 1, 1}, {}).errorText(), Catch::Contains("non-finite"));
        IkOptions badLimit;
        badLimit.limits = {JointLimit{2, {10, 0, 0}, {-10, 0, 0}}};
        CHECK_THAT(solver.solve(s, start, kChain, {1, 1, 1}, badLimit).errorText(), Catch::Contains("min <= max"));
    }
}

TEST_CASE("IK: the CMU skeleton's left arm reaches a pose of its own", "[animation][ik]") {
    const auto path = std::filesystem::path("/usr/share/assimp/models/BVH/01_01.bvh");
    if (!std::filesystem::exists(path)) {
        WARN("skipped: " << path << " is missing (Debian package assimp-testmodels)");
        return;
    }
    const auto motion = readBvh(path);
    REQUIRE(motion);
    const Skeleton& s = motion->skeleton;
    const auto arm = s.find("LeftArm"), hand = s.find("LeftHand");
    REQUIRE(arm);
    REQUIRE(hand);
    const auto chain = s.chain(*arm, *hand);
    REQUIRE(chain.size() == 3);  // LeftArm, LeftForeArm, LeftHand
    const Pose start = motion->frames[100];
    Pose goal = start;
    goal.rotations[static_cast<std::size_t>(chain[0])] = goal.rotations[static_cast<std::size_t>(chain[0])] * Quaternion::fromAxisAngle({0, 0, 1}, 0.6);
    goal.rotations[static_cast<std::size_t>(chain[1])] = goal.rotations[static_cast<std::size_t>(chain[1])] * Quaternion::fromAxisAngle({0, 1, 0}, 0.8);
    const Point3 target = jointWorldPositions(s, goal)[static_cast<std::size_t>(*hand)];
    const auto before = jointWorldPositions(s, start);
    for (const auto& solver : kSolvers) {
        CAPTURE(solver.name);
        IkOptions options;
        options.tolerance = 1e-4;
        options.maxIterations = 500;
        const auto result = solver.solve(s, start, chain, target, options);
        REQUIRE(result);
        CHECK(result->converged);
        // The rest of the body stays where it was: the right hand and the head, for example.
        const auto after = jointWorldPositions(s, result->pose);
        for (const char* name : {"RightHand", "Head", "LeftFoot", "LeftShoulder"}) {
            const auto j = static_cast<std::size_t>(*s.find(name));
            CHECK(isolab::geom::distance(before[j], after[j]) < 1e-12);
        }
    }
}

TEST_CASE("IK: a straight chain bends to reach a target inside its reach", "[animation][ik]") {
    // Shoulder at the origin, elbow 100 along x, wrist 100 beyond: straight at rest, so both
    // joints' lever arms are parallel and only a bend can bring the wrist nearer the shoulder.
    Skeleton s;
    s.addJoint(makeJoint("shoulder", -1, {0, 0, 0}));
    s.addJoint(makeJoint("elbow", 0, {100, 0, 0}));
    s.addJoint(makeJoint("wrist", 1, {100, 0, 0}, true));
    const std::vector<int> chain{0, 1, 2};
    for (const Point3 target : {Point3{100, 0, 120}, Point3{50, 30, 0}, Point3{-60, 0, 0}}) {
        for (const auto& solver : kSolvers) {
            CAPTURE(solver.name, target.x, target.y, target.z);
            IkOptions options;
            options.tolerance = 1e-3;
            options.maxIterations = 3000;
            options.damping = 2;
            const auto result = solver.solve(s, s.restPose(), chain, target, options);
            REQUIRE(result);
            CAPTURE(result->iterations, result->error);
            CHECK(result->converged);
            CHECK(isolab::geom::distance(jointWorldPositions(s, result->pose)[2], target) <= 1e-3);
        }
    }
}
