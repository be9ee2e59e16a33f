// Skinning (plugins/animation/src/Skinning.h) against analytic truth: a rigid bone moves its
// vertices exactly, the twisted "candy wrapper" collapses under linear blending and keeps its
// radius under dual quaternions, distance weights follow their formula, heat weights are
// symmetric, smooth and sum to one, and bad input is refused.
#include <catch2/catch.hpp>

#include <cmath>

#include "AnimationTestSupport.h"
#include "Skinning.h"

using namespace isolab;
using namespace isolab::animation;
using Catch::Matchers::WithinAbs;

namespace {

constexpr double kRadius = 10, kLength = 100;
constexpr int kRings = 51, kSegments = 32;  // rings every 2 mm along x

/// An open cylinder along x from 0 to 100 mm, radius 10, with outward normals.
geom::TriangleMesh cylinder() { return test::tube(0, kLength, kRadius, kRings, kSegments); }

const std::vector<BoneSegment> kBones{{{0, 0, 0}, {50, 0, 0}}, {{50, 0, 0}, {100, 0, 0}}};

double ringX(int r) { return kLength * r / (kRings - 1); }

/// The mean distance from the x axis of ring @p r's vertices.
double ringRadius(const geom::TriangleMesh& m, int r) {
    double sum = 0;
    for (int s = 0; s < kSegments; ++s) {
        const auto& p = m.positions[static_cast<std::size_t>(r * kSegments + s)];
        sum += std::hypot(p[1], p[2]);
    }
    return sum / kSegments;
}

/// Every vertex on bone 0 alone.
SkinBinding rigidBinding(std::size_t vertices) {
    SkinBinding b;
    b.boneCount = 2;
    b.bones.assign(vertices, {0, 1, 0, 0});
    b.weights.assign(vertices, {1, 0, 0, 0});
    return b;
}

}  // namespace

TEST_CASE("Skinning: a vertex on one bone moves rigidly with it under both methods, normals included", "[animation][skinning]") {
    const geom::TriangleMesh mesh = cylinder();
    const geom::Transform motion = geom::Transform::translate({3, -4, 5}) * geom::Transform::rotate(0.7, {1, 2, 3});
    const std::vector<geom::Transform> skinning{motion, geom::Transform{}};
    for (SkinningMethod method : {SkinningMethod::LinearBlend, SkinningMethod::DualQuaternion}) {
        auto out = skinMesh(mesh, rigidBinding(mesh.vertexCount()), skinning, {.method = method, .threads = 2});
        REQUIRE(out);
        for (std::size_t v = 0; v < mesh.vertexCount(); v += 37) {
            const auto& p = mesh.positions[v];
            const geom::Point3 want = motion(geom::Point3(p[0], p[1], p[2]));
            CHECK_THAT(out->positions[v][0], WithinAbs(want.x, 1e-4));
            CHECK_THAT(out->positions[v][1], WithinAbs(want.y, 1e-4));
            CHECK_THAT(out->positions[v][2], WithinAbs(want.z, 1e-4));
            const auto& n = mesh.normals[v];
            const geom::Vector3 wantN = normalized(motion(geom::Vector3{n[0], n[1], n[2]}));
            CHECK_THAT(out->normals[v][0], WithinAbs(wantN.x, 1e-5));
            CHECK_THAT(out->normals[v][1], WithinAbs(wantN.y, 1e-5));
            CHECK_THAT(out->normals[v][2], WithinAbs(wantN.z, 1e-5));
        }
        CHECK(out->triangles == mesh.triangles);
    }
}

TEST_CASE("Skinning: a twist of 180 degrees collapses the candy wrapper under linear blending and keeps its radius under dual quaternions", "[animation][skinning]") {
    const geom::TriangleMesh mesh = cylinder();
    // Weights that fall linearly from bone 0 to bone 1 between x = 30 and x = 70: 1/2 each at x = 50.
    SkinBinding binding;
    binding.boneCount = 2;
    for (const auto& p : mesh.positions) {
        const float w1 = static_cast<float>(std::clamp((p[0] - 30.0) / 40.0, 0.0, 1.0));
        binding.bones.push_back({0, 1, 0, 0});
        binding.weights.push_back({1 - w1, w1, 0, 0});
    }
    // Bind: joint 0 at the origin, joint 1 at x = 50; now joint 1 is turned half a turn about x.
    const std::vector<geom::Transform> bind{geom::Transform{}, geom::Transform::translate({50, 0, 0})};
    const std::vector<geom::Transform> now{geom::Transform{}, geom::Transform::translate({50, 0, 0}) * geom::Transform::rotateX(M_PI)};
    auto skinning = skinningTransforms(bind, now);
    REQUIRE(skinning);
    auto lbs = skinMesh(mesh, binding, *skinning, {.method = SkinningMethod::LinearBlend});
    auto dqs = skinMesh(mesh, binding, *skinning, {.method = SkinningMethod::DualQuaternion});
    REQUIRE(lbs);
    REQUIRE(dqs);
    const int middle = (kRings - 1) / 2;
    REQUIRE(ringX(middle) == 50);
    CHECK_THAT(ringRadius(*lbs, middle), WithinAbs(0, 1e-4));  // (v + S v) / 2 lies on the axis
    for (int r = 0; r < kRings; ++r) CHECK_THAT(ringRadius(*dqs, r), WithinAbs(kRadius, 1e-4));
    // DQS at the middle ring turns it a quarter turn: (x, y, z) -> (x, -z, y).
    const auto& before = mesh.positions[static_cast<std::size_t>(middle * kSegments)];
    const auto& after = dqs->positions[static_cast<std::size_t>(middle * kSegments)];
    CHECK_THAT(after[0], WithinAbs(before[0], 1e-4));
    CHECK_THAT(after[1], WithinAbs(-before[2], 1e-4));
    CHECK_THAT(after[2], WithinAbs(before[1], 1e-4));
    // Beyond the blend both follow bone 1 rigidly.
    const auto& end = mesh.positions[mesh.vertexCount() - 5];
    CHECK_THAT(lbs->positions[mesh.vertexCount() - 5][1], WithinAbs(-end[1], 1e-4));
    CHECK_THAT(dqs->positions[mesh.vertexCount() - 5][2], WithinAbs(-end[2], 1e-4));
}

TEST_CASE("Skinning: distance weights follow 1 / d^p over the nearest bones", "[animation][skinning]") {
    const geom::TriangleMesh mesh = cylinder();
    auto binding = automaticWeights(mesh, kBones, {.method = WeightMethod::Distance, .maxInfluences = 2, .falloff = 2});
    REQUIRE(binding);
    REQUIRE(checkBinding(*binding, mesh.vertexCount()));
    // A vertex at x = 10 on the surface: 10 mm from bone 0, sqrt(40^2 + 10^2) from bone 1.
    const std::size_t v = 5 * kSegments;
    REQUIRE(mesh.positions[v][0] == 10);
    const double w0 = 1.0 / 100, w1 = 1.0 / (1600 + 100);
    CHECK(binding->bones[v][0] == 0);
    CHECK_THAT(binding->weights[v][0], WithinAbs(w0 / (w0 + w1), 1e-6));
    CHECK_THAT(binding->weights[v][1], WithinAbs(w1 / (w0 + w1), 1e-6));
    // One influence: the nearest bone alone.
    auto single = automaticWeights(mesh, kBones, {.method = WeightMethod::Distance, .maxInfluences = 1});
    REQUIRE(single);
    CHECK(single->weights[v][0] == 1);
    CHECK(single->bones[mesh.vertexCount() - 1][0] == 1);
}

TEST_CASE("Skinning: heat weights are symmetric about the joint, near one along each bone and rise smoothly across the joint", "[animation][skinning]") {
    const geom::TriangleMesh mesh = cylinder();
    auto binding = automaticWeights(mesh, kBones, {.method = WeightMethod::Heat});
    REQUIRE(binding);
    REQUIRE(checkBinding(*binding, mesh.vertexCount()));
    const auto weightOf = [&](std::size_t v, std::uint32_t bone) {
        for (int i = 0; i < kMaxInfluences; ++i)
            if (binding->bones[v][static_cast<std::size_t>(i)] == bone) return static_cast<double>(binding->weights[v][static_cast<std::size_t>(i)]);
        return 0.0;
    };
    const auto ringWeight = [&](int r, std::uint32_t bone) {
        double sum = 0;
        for (int s = 0; s < kSegments; ++s) sum += weightOf(static_cast<std::size_t>(r * kSegments + s), bone);
        return sum / kSegments;
    };
    CHECK(ringWeight(2, 0) > 0.95);
    CHECK(ringWeight(kRings - 3, 1) > 0.95);
    // Mirror symmetry about x = 50: ring r's weight of bone 1 is ring (50 - r)'s of bone 0.
    for (int r = 0; r < kRings; r += 5) CHECK_THAT(ringWeight(r, 1), WithinAbs(ringWeight(kRings - 1 - r, 0), 1e-3));
    CHECK_THAT(ringWeight((kRings - 1) / 2, 1), WithinAbs(0.5, 1e-3));
    for (int r = 1; r < kRings; ++r) CHECK(ringWeight(r, 1) >= ringWeight(r - 1, 1) - 1e-6);
    // Not a step: the weight changes over more than two rings around the joint.
    CHECK(ringWeight(22, 1) > 0.02);
    CHECK(ringWeight(22, 1) < 0.48);
}

TEST_CASE("Skinning: bad bindings, transforms and bones are refused with a reason", "[animation][skinning]") {
    const geom::TriangleMesh mesh = cylinder();
    const SkinBinding rigid = rigidBinding(mesh.vertexCount());
    auto scaled = skinMesh(mesh, rigid, std::vector<geom::Transform>{geom::Transform::scale(2), geom::Transform{}}, {.method = SkinningMethod::DualQuaternion});
    REQUIRE_FALSE(scaled);
    CHECK(scaled.diagnostics().front().message.find("bone 0's motion scales, shears or mirrors") != std::string::npos);
    CHECK(skinMesh(mesh, rigid, std::vector<geom::Transform>{geom::Transform::scale(2), geom::Transform{}}, {.method = SkinningMethod::LinearBlend}));
    auto count = skinMesh(mesh, rigid, std::vector<geom::Transform>{geom::Transform{}}, {});
    REQUIRE_FALSE(count);
    CHECK(count.diagnostics().front().message == "skinning: 1 bone transforms for a binding of 2 bones");
    SkinBinding bad = rigid;
    bad.weights[3] = {0.5f, 0.2f, 0, 0};
    auto sum = skinMesh(mesh, bad, std::vector<geom::Transform>(2), {});
    REQUIRE_FALSE(sum);
    CHECK(sum.diagnostics().front().message.rfind("the skin binding's vertex 3 has weights summing to 0.7", 0) == 0);

    const std::vector<BoneSegment> degenerate{{{1, 2, 3}, {1, 2, 3}}};
    auto zero = automaticWeights(mesh, degenerate);
    REQUIRE_FALSE(zero);
    CHECK(zero.diagnostics().front().message == "skin weights: bone 0 has zero length");
    CHECK_FALSE(automaticWeights(geom::TriangleMesh{}, kBones));
    CHECK_FALSE(automaticWeights(mesh, std::vector<BoneSegment>{}));
    auto budget = automaticWeights(mesh, kBones, {.method = WeightMethod::Heat, .maxMemoryBytes = 1024});
    REQUIRE_FALSE(budget);
    CHECK(budget.diagnostics().front().message.find("over the memory budget") != std::string::npos);
}
