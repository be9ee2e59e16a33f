// Skeleton, quaternions, forward kinematics and retargeting (plugins/animation/src/Skeleton.h,
// Quaternion.h) against analytic truth: quaternion identities, Euler round trips, the planar
// two-link arm, hierarchy checks and retargeting of scaled skeletons.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "Quaternion.h"
#include "Skeleton.h"

using namespace isolab::animation;
using isolab::geom::Point3;
using isolab::geom::Transform;
using isolab::geom::Vector3;
using isolab::geom::kPi;

namespace {

Quaternion randomRotation(std::mt19937& rng) {
    std::normal_distribution<double> n(0, 1);
    return Quaternion{n(rng), n(rng), n(rng), n(rng)}.normalized();
}

void checkNear(const Vector3& a, const Vector3& b, double tol = 1e-12) {
    CAPTURE(a.x, a.y, a.z, b.x, b.y, b.z);
    CHECK(std::abs(a.x - b.x) <= tol);
    CHECK(std::abs(a.y - b.y) <= tol);
    CHECK(std::abs(a.z - b.z) <= tol);
}
void checkNear(const Point3& a, const Point3& b, double tol = 1e-12) { checkNear(a.fromOrigin(), b.fromOrigin(), tol); }

Joint makeJoint(std::string name, int parent, Vector3 offset, std::vector<Channel> channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation}) {
    Joint j;
    j.name = std::move(name);
    j.parent = parent;
    j.offset = offset;
    j.channels = std::move(channels);
    return j;
}

/// shoulder (root at the origin) -> elbow (L1 along x) -> hand (L2 along x, an end site).
Skeleton twoLinkArm(double l1, double l2) {
    Skeleton s;
    s.addJoint(makeJoint("shoulder", -1, {0, 0, 0}));
    s.addJoint(makeJoint("elbow", 0, {l1, 0, 0}));
    Joint hand = makeJoint("hand", 1, {l2, 0, 0}, {});
    hand.endSite = true;
    s.addJoint(hand);
    return s;
}

/// A small biped, Y up: hips at height 2 * leg, legs down, spine up.
Skeleton biped(double scale) {
    Skeleton s;
    s.addJoint(makeJoint("Hips", -1, {0, 2 * scale, 0}));
    s.addJoint(makeJoint("LeftUpLeg", 0, {0.2 * scale, 0, 0}));
    s.addJoint(makeJoint("LeftLeg", 1, {0, -scale, 0}));
    s.addJoint(makeJoint("LeftFoot", 2, {0, -scale, 0}));
    s.addJoint(makeJoint("Spine", 0, {0, 0.5 * scale, 0}));
    s.addJoint(makeJoint("Head", 4, {0, 0.5 * scale, 0}));
    return s;
}

}  // namespace

TEST_CASE("Quaternion: axis-angle rotations compose and match Rodrigues", "[animation][skeleton]") {
    const Vector3 axis = isolab::geom::normalized(Vector3{1, -2, 0.5});
    const Quaternion a = Quaternion::fromAxisAngle(axis, 0.3), b = Quaternion::fromAxisAngle(axis, 0.9);
    const Quaternion ab = a * b, sum = Quaternion::fromAxisAngle(axis, 1.2);
    CHECK(std::abs(dot(ab, sum)) == Approx(1).margin(1e-14));
    CHECK(sum.angle() == Approx(1.2));
    // q q* is the identity; rotate() agrees with Transform::rotate (Rodrigues' formula).
    const Quaternion id = a * a.conjugate();
    CHECK(id.w == Approx(1));
    CHECK(std::abs(id.x) + std::abs(id.y) + std::abs(id.z) < 1e-15);
    const Vector3 v{0.3, 4, -2};
    checkNear(sum.rotate(v), Transform::rotate(1.2, axis)(v), 1e-12);
    checkNear(sum.toTransform()(v), Transform::rotate(1.2, axis)(v), 1e-12);
    // A quarter turn about z takes x to y.
    checkNear(Quaternion::fromAxisAngle({0, 0, 1}, kPi / 2).rotate({1, 0, 0}), {0, 1, 0}, 1e-15);
    // (a b) v = a (b v): the product applies b first.
    const Quaternion c = Quaternion::fromAxisAngle({0, 1, 0}, 0.7);
    checkNear((a * c).rotate(v), a.rotate(c.rotate(v)), 1e-12);
    // Degenerate input gives the identity, never NaN.
    CHECK(Quaternion::fromAxisAngle({0, 0, 0}, 1).w == 1);
    CHECK(Quaternion{0, 0, 0, 0}.normalized().w == 1);
}

TEST_CASE("Quaternion: rotation matrix round trip for random rotations", "[animation][skeleton]") {
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i) {
        const Quaternion q = randomRotation(rng);
        const auto m = q.toRotationMatrix();
        CHECK(m.determinant() == Approx(1).margin(1e-12));
        const Quaternion back = Quaternion::fromRotationMatrix(m);
        CHECK(std::abs(dot(q, back)) == Approx(1).margin(1e-12));  // q and -q are one rotation
        CHECK(back.w >= 0);
    }
    // The branches of Shepperd's method: half turns about each axis (trace -1).
    for (const Vector3 axis : {Vector3{1, 0, 0}, Vector3{0, 1, 0}, Vector3{0, 0, 1}, Vector3{1, 1, 0}}) {
        const Quaternion q = Quaternion::fromAxisAngle(axis, kPi);
        CHECK(std::abs(dot(q, Quaternion::fromRotationMatrix(q.toRotationMatrix()))) == Approx(1).margin(1e-12));
    }
}

TEST_CASE("slerp: endpoints, constant speed, shortest arc, unit length", "[animation][skeleton]") {
    const Vector3 axis{0, 0, 1};
    const Quaternion a = Quaternion::fromAxisAngle(axis, 0.2), b = Quaternion::fromAxisAngle(axis, 1.4);
    CHECK(std::abs(dot(slerp(a, b, 0), a)) == Approx(1));
    CHECK(std::abs(dot(slerp(a, b, 1), b)) == Approx(1));
    for (double t : {0.1, 0.25, 0.5, 0.9}) {
        const Quaternion s = slerp(a, b, t);
        CHECK(s.norm() == Approx(1).margin(1e-14));
        CHECK(std::abs(dot(s, Quaternion::fromAxisAngle(axis, 0.2 + 1.2 * t))) == Approx(1).margin(1e-13));
    }
    // -b is the same rotation: slerp must still take the short way (through 0.8 rad, not the long arc).
    const Quaternion minusB{-b.w, -b.x, -b.y, -b.z};
    CHECK(std::abs(dot(slerp(a, minusB, 0.5), Quaternion::fromAxisAngle(axis, 0.8))) == Approx(1).margin(1e-13));
    // Nearly equal inputs (the lerp fallback) stay unit and between them.
    const Quaternion c = Quaternion::fromAxisAngle(axis, 0.2 + 1e-9);
    CHECK(slerp(a, c, 0.5).norm() == Approx(1));
}

TEST_CASE("rotationBetween: takes one direction onto another, opposite ones included", "[animation][skeleton]") {
    const Vector3 from{1, 2, 3}, to{-2, 0.5, 1};
    checkNear(rotationBetween(from, to).rotate(isolab::geom::normalized(from)), isolab::geom::normalized(to), 1e-12);
    checkNear(rotationBetween({1, 0, 0}, {-1, 0, 0}).rotate({1, 0, 0}), {-1, 0, 0}, 1e-12);
    CHECK(rotationBetween({0, 0, 0}, {1, 0, 0}).w == 1);
}

TEST_CASE("Euler angles: every rotation order round trips, gimbal lock included", "[animation][skeleton]") {
    const EulerOrder order = GENERATE(EulerOrder{0, 1, 2}, EulerOrder{0, 2, 1}, EulerOrder{1, 0, 2}, EulerOrder{1, 2, 0}, EulerOrder{2, 0, 1},
                                      EulerOrder{2, 1, 0});
    CAPTURE(order[0], order[1], order[2]);
    // quaternionFromEuler is R_a0 R_a1 R_a2 by definition: check it against the matrix product.
    const std::array<double, 3> angles{0.4, -0.7, 1.1};
    Transform product;
    for (int k = 0; k < 3; ++k) {
        Vector3 axis;
        axis[order[static_cast<std::size_t>(k)]] = 1;
        product = product * Transform::rotate(angles[static_cast<std::size_t>(k)], axis);
    }
    const Vector3 v{0.3, -1, 2};
    checkNear(quaternionFromEuler(order, angles).rotate(v), product(v), 1e-12);

    std::mt19937 rng(11);
    for (int i = 0; i < 100; ++i) {
        const Quaternion q = randomRotation(rng);
        const auto e = eulerFromQuaternion(q, order);
        CHECK(std::abs(e[1]) <= kPi / 2 + 1e-12);
        CHECK(std::abs(dot(quaternionFromEuler(order, e), q)) == Approx(1).margin(1e-12));
    }
    for (double middle : {kPi / 2, -kPi / 2}) {
        const Quaternion q = quaternionFromEuler(order, {0.3, middle, -0.5});
        CHECK(std::abs(dot(quaternionFromEuler(order, eulerFromQuaternion(q, order)), q)) == Approx(1).margin(1e-9));
    }
}

TEST_CASE("forwardKinematics: planar two-link arm matches the closed form", "[animation][skeleton]") {
    const double l1 = 3, l2 = 2;
    const Skeleton arm = twoLinkArm(l1, l2);
    REQUIRE(arm.checkHierarchy());
    const double t1 = GENERATE(0.0, 0.5, -1.2, 2.8);
    const double t2 = GENERATE(0.0, 0.9, -2.0);
    CAPTURE(t1, t2);
    Pose pose = arm.restPose();
    pose.rootTranslation = {1, -2, 0.5};
    pose.rotations[0] = Quaternion::fromAxisAngle({0, 0, 1}, t1);
    pose.rotations[1] = Quaternion::fromAxisAngle({0, 0, 1}, t2);
    const auto p = jointWorldPositions(arm, pose);
    const Point3 base{1, -2, 0.5};
    checkNear(p[0], base);
    checkNear(p[1], base + Vector3{l1 * std::cos(t1), l1 * std::sin(t1), 0});
    checkNear(p[2], base + Vector3{l1 * std::cos(t1) + l2 * std::cos(t1 + t2), l1 * std::sin(t1) + l2 * std::sin(t1 + t2), 0}, 1e-12);
    // World rotations compose: the hand's frame is turned by t1 + t2 about z.
    const auto w = jointWorldRotations(arm, pose);
    CHECK(std::abs(dot(w[2], Quaternion::fromAxisAngle({0, 0, 1}, t1 + t2))) == Approx(1).margin(1e-12));
    // worldFromJoint maps the joint's local x axis onto the bone direction.
    const auto frames = forwardKinematics(arm, pose);
    checkNear(frames[1](Vector3{1, 0, 0}), {std::cos(t1 + t2), std::sin(t1 + t2), 0}, 1e-12);
}

TEST_CASE("forwardKinematics: joints listed before their parents give the same positions", "[animation][skeleton]") {
    // hand (0) -> elbow (1) -> shoulder (2, root): indices in reverse order.
    Skeleton s;
    s.addJoint(makeJoint("hand", 1, {2, 0, 0}, {}));
    s.addJoint(makeJoint("elbow", 2, {3, 0, 0}));
    s.addJoint(makeJoint("shoulder", -1, {0, 0, 0}));
    REQUIRE(s.checkHierarchy());
    CHECK(s.root() == 2);
    CHECK(s.topologicalOrder() == std::vector<int>{2, 1, 0});
    CHECK(s.chain(2, 0) == std::vector<int>{2, 1, 0});
    CHECK(s.chain(0, 2).empty());
    Pose pose = s.restPose();
    pose.rotations[2] = Quaternion::fromAxisAngle({0, 0, 1}, kPi / 2);
    const auto p = jointWorldPositions(s, pose);
    checkNear(p[0], {0, 5, 0}, 1e-12);
    checkNear(p[1], {0, 3, 0}, 1e-12);
}

TEST_CASE("checkHierarchy: refuses empty, rootless, two-rooted, cyclic and dangling skeletons", "[animation][skeleton]") {
    CHECK_THAT(Skeleton{}.checkHierarchy().errorText(), Catch::Contains("no joints"));

    Skeleton twoRoots;
    twoRoots.addJoint(makeJoint("a", -1, {}));
    twoRoots.addJoint(makeJoint("b", -1, {}));
    CHECK_THAT(twoRoots.checkHierarchy().errorText(), Catch::Contains("2 roots"));

    Skeleton cycle;  // root, then b -> c -> b
    cycle.addJoint(makeJoint("root", -1, {}));
    cycle.addJoint(makeJoint("b", 2, {}));
    cycle.addJoint(makeJoint("c", 1, {}));
    CHECK_THAT(cycle.checkHierarchy().errorText(), Catch::Contains("cyclic"));

    Skeleton self;
    self.addJoint(makeJoint("root", -1, {}));
    self.addJoint(makeJoint("loop", 1, {}));
    CHECK_THAT(self.checkHierarchy().errorText(), Catch::Contains("its own parent"));

    Skeleton dangling;
    dangling.addJoint(makeJoint("root", -1, {}));
    dangling.addJoint(makeJoint("lost", 7, {}));
    CHECK_THAT(dangling.checkHierarchy().errorText(), Catch::Contains("out of range") && Catch::Contains("'lost'"));

    Skeleton allCycle;  // no root at all
    allCycle.addJoint(makeJoint("a", 1, {}));
    allCycle.addJoint(makeJoint("b", 0, {}));
    CHECK_THAT(allCycle.checkHierarchy().errorText(), Catch::Contains("0 roots"));

    Skeleton nanOffset;
    nanOffset.addJoint(makeJoint("root", -1, {}));
    nanOffset.addJoint(makeJoint("bad", 0, {std::nan(""), 0, 0}));
    CHECK_THAT(nanOffset.checkHierarchy().errorText(), Catch::Contains("not finite"));

    CHECK(biped(1).checkHierarchy());
}

TEST_CASE("rest heights: skeleton height and hip height of a biped", "[animation][skeleton]") {
    const Skeleton s = biped(1.5);
    CHECK(restHeight(s) == Approx(3 * 1.5));  // feet at 0, head at 2 + 0.5 + 0.5 (scaled)
    CHECK(restHipHeight(s) == Approx(2 * 1.5));
}

TEST_CASE("retarget: rotations copied by name, root translation scaled by hip height", "[animation][retarget]") {
    const Skeleton source = biped(1);
    Skeleton target = biped(2);
    // The target lacks "Head" and has an extra "Tail" joint: both listed as unmatched or absent.
    Skeleton renamed;
    for (Joint j : target.joints()) {
        if (j.name == "Head") j.name = "Tail";
        renamed.addJoint(j);
    }
    std::mt19937 rng(3);
    std::vector<Pose> frames;
    for (int f = 0; f < 4; ++f) {
        Pose p = source.restPose();
        p.rootTranslation = {0.1 * f, 2 + 0.05 * f, -0.2 * f};
        for (auto& q : p.rotations) q = randomRotation(rng);
        frames.push_back(p);
    }
    SECTION("same names everywhere: the target's pose is the source's, scaled by 2") {
        auto result = retarget(source, frames, target);
        REQUIRE(result);
        CHECK(result->rootScale == Approx(2));
        CHECK(result->matched.size() == source.size());
        CHECK(result->unmatched.empty());
        REQUIRE(result->frames.size() == frames.size());
        for (std::size_t f = 0; f < frames.size(); ++f) {
            const auto a = jointWorldPositions(source, frames[f]);
            const auto b = jointWorldPositions(target, result->frames[f]);
            for (std::size_t j = 0; j < a.size(); ++j) checkNear(b[j], Point3::origin() + a[j].fromOrigin() * 2.0, 1e-12);
        }
    }
    SECTION("unmatched joints keep the rest pose and are reported") {
        auto result = retarget(source, frames, renamed);
        REQUIRE(result);
        CHECK(result->unmatched == std::vector<std::string>{"Tail"});
        CHECK(result->matched.size() == source.size() - 1);
        const int tail = *renamed.find("Tail");
        for (const auto& p : result->frames) CHECK(p.rotations[static_cast<std::size_t>(tail)].w == 1);
        const int leg = *renamed.find("LeftLeg");
        CHECK(result->frames[2].rotations[static_cast<std::size_t>(leg)].w == frames[2].rotations[static_cast<std::size_t>(*source.find("LeftLeg"))].w);
    }
    SECTION("invalid skeletons and frames are refused") {
        CHECK_THAT(retarget(Skeleton{}, frames, target).errorText(), Catch::Contains("source skeleton"));
        std::vector<Pose> bad = frames;
        bad[1].rotations.pop_back();
        CHECK_THAT(retarget(source, bad, target).errorText(), Catch::Contains("frame 1"));
    }
}

TEST_CASE("retarget: a T-pose motion on an A-pose skeleton points the target's bones where the source's point", "[animation][retarget]") {
    // The same arm twice: straight out along +x (T-pose) in the source, hanging along -y (A-pose,
    // longer bones) in the target.
    const auto arm = [](Vector3 bone) {
        Skeleton s;
        s.addJoint(makeJoint("Chest", -1, {0, 0, 0}));
        s.addJoint(makeJoint("Shoulder", 0, {1, 0, 0}));
        s.addJoint(makeJoint("Elbow", 1, bone));
        Joint end = makeJoint("Elbow_End", 2, bone);
        end.endSite = true;
        end.channels.clear();
        s.addJoint(end);
        return s;
    };
    const Skeleton source = arm({1, 0, 0}), target = arm({0, -1.5, 0});
    std::mt19937 rng(11);
    std::vector<Pose> frames;
    for (int f = 0; f < 5; ++f) {
        Pose p = source.restPose();
        for (auto& q : p.rotations) q = randomRotation(rng);
        frames.push_back(p);
    }
    auto result = retarget(source, frames, target);
    REQUIRE(result);
    CHECK(result->corrected == 2);  // the shoulder and the elbow; the chest's bone agrees
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const auto a = jointWorldPositions(source, frames[f]);
        const auto b = jointWorldPositions(target, result->frames[f]);
        for (int bone : {2, 3}) {  // upper arm (shoulder to elbow), forearm (elbow to end)
            const Vector3 da = isolab::geom::normalized(a[static_cast<std::size_t>(bone)] - a[static_cast<std::size_t>(bone - 1)]);
            const Vector3 db = isolab::geom::normalized(b[static_cast<std::size_t>(bone)] - b[static_cast<std::size_t>(bone - 1)]);
            CHECK(isolab::geom::length(da - db) < 1e-9);
        }
        for (const auto& q : result->frames[f].rotations) CHECK(q.norm() == Approx(1).margin(1e-12));
    }
    // The rest pose maps to the source's rest bones: the hanging arm is raised to the T.
    auto still = retarget(source, std::vector<Pose>{source.restPose()}, target);
    REQUIRE(still);
    const auto raised = jointWorldPositions(target, still->frames[0]);
    checkNear(raised[3], Point3{1 + 1.5 + 1.5, 0, 0}, 1e-12);
}
