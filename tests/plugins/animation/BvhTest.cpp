// BVH motion capture (plugins/animation/src/Bvh.h): Debian's CMU and Boxing captures read by us and
// by Assimp as a peer (joint world positions compared frame by frame), writer -> reader round
// trips, playback at the file's frame rate, and a table of damaged files, each refused with a
// message and a line.
#include <catch2/catch.hpp>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "Bvh.h"
#include "TempDir.h"

using namespace isolab::animation;
using isolab::geom::Point3;
using isolab::geom::Vector3;

namespace {

const std::filesystem::path kBvhDir = "/usr/share/assimp/models/BVH";

/// World positions of every node of Assimp's scene at key @p frame: each animated node's local
/// transform is T(position key) R(rotation key) (its last key when it has fewer), the others
/// (end sites) keep their node transform; composed down the node tree.
std::map<std::string, Point3> assimpPositions(const aiScene& scene, unsigned frame) {
    std::map<std::string, const aiNodeAnim*> channels;
    const aiAnimation& anim = *scene.mAnimations[0];
    for (unsigned c = 0; c < anim.mNumChannels; ++c) channels[anim.mChannels[c]->mNodeName.C_Str()] = anim.mChannels[c];
    std::map<std::string, Point3> out;
    struct Item {
        const aiNode* node;
        aiMatrix4x4 parentWorld;
    };
    std::vector<Item> stack{{scene.mRootNode, aiMatrix4x4()}};
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        aiMatrix4x4 local = item.node->mTransformation;
        if (const auto it = channels.find(item.node->mName.C_Str()); it != channels.end()) {
            const aiNodeAnim& ch = *it->second;
            const aiVector3D& p = ch.mPositionKeys[std::min(frame, ch.mNumPositionKeys - 1)].mValue;
            const aiQuaternion& q = ch.mRotationKeys[std::min(frame, ch.mNumRotationKeys - 1)].mValue;
            local = aiMatrix4x4(q.GetMatrix());
            local.a4 = p.x;
            local.b4 = p.y;
            local.c4 = p.z;
        }
        const aiMatrix4x4 world = item.parentWorld * local;
        out[item.node->mName.C_Str()] = {world.a4, world.b4, world.c4};
        for (unsigned c = 0; c < item.node->mNumChildren; ++c) stack.push_back({item.node->mChildren[c], world});
    }
    return out;
}

/// Assimp names an end site "EndSite_<parent>"; we name it "<parent>_End".
std::string assimpName(const Skeleton& s, const Joint& j) { return j.endSite ? "EndSite_" + s.joint(j.parent).name : j.name; }

std::size_t realJoints(const Skeleton& s) {
    return static_cast<std::size_t>(std::count_if(s.joints().begin(), s.joints().end(), [](const Joint& j) { return !j.endSite; }));
}

double maxDistance(const std::vector<Point3>& a, const std::vector<Point3>& b) {
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, isolab::geom::distance(a[i], b[i]));
    return d;
}

/// A two-joint file with the given CHANNELS lines and motion lines.
std::string smallBvh(const std::string& motion, const std::string& frames = "2") {
    return "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
           "  JOINT Knee\n  {\n    OFFSET 0 -4 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 -3 0\n    }\n  }\n}\n"
           "MOTION\nFrames: " +
           frames + "\nFrame Time: 0.5\n" + motion;
}

}  // namespace

TEST_CASE("readBvh: Debian's captures agree with Assimp's reader joint by joint", "[animation][bvh]") {
    struct Case {
        const char* file;
        std::size_t joints;
        std::size_t frames;
        double frameTime;
    };
    const Case c = GENERATE(Case{"01_01.bvh", 31, 2752, 0.0083333}, Case{"01_03.bvh", 31, 4511, 0.0083333}, Case{"Boxing_Toes.bvh", 21, 3070, 0.01});
    const auto path = kBvhDir / c.file;
    CAPTURE(path.string());
    if (!std::filesystem::exists(path)) {
        WARN("skipped: " << path << " is missing (Debian package assimp-testmodels)");
        return;
    }
    const auto motion = readBvh(path);
    REQUIRE(motion);
    CHECK(realJoints(motion->skeleton) == c.joints);
    CHECK(motion->frames.size() == c.frames);
    CHECK(motion->frameTimeSeconds == Approx(c.frameTime));

    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), 0);
    REQUIRE(scene);
    REQUIRE(scene->mNumAnimations == 1);
    const aiAnimation& anim = *scene->mAnimations[0];
    CHECK(anim.mNumChannels == c.joints);
    CHECK(anim.mTicksPerSecond == Approx(motion->frameRateHz()).epsilon(1e-6));
    const auto assimpFrames = static_cast<std::size_t>(anim.mChannels[0]->mNumRotationKeys);
    // Assimp reads the frames the header declares (Boxing_Toes: 3069 of the 3070 lines).
    CHECK(assimpFrames == (std::string(c.file) == "Boxing_Toes.bvh" ? 3069u : c.frames));

    for (std::size_t frame : {std::size_t{0}, std::size_t{1}, std::size_t{517}, assimpFrames / 2, assimpFrames - 1}) {
        CAPTURE(frame);
        const auto ours = jointWorldPositions(motion->skeleton, motion->frames[frame]);
        const auto theirs = assimpPositions(*scene, static_cast<unsigned>(frame));
        double worst = 0;
        for (std::size_t j = 0; j < ours.size(); ++j) {
            const Joint& joint = motion->skeleton.joints()[j];
            const auto it = theirs.find(assimpName(motion->skeleton, joint));
            CAPTURE(joint.name);
            REQUIRE(it != theirs.end());
            worst = std::max(worst, isolab::geom::distance(ours[j], it->second));
        }
        // Assimp computes in float; the figures are 20 (CMU) to 200 (Boxing, cm) units tall.
        CHECK(worst < 2e-4);
    }
}

TEST_CASE("readBvh: Boxing_Toes' extra motion line is read, with a warning", "[animation][bvh]") {
    const auto path = kBvhDir / "Boxing_Toes.bvh";
    if (!std::filesystem::exists(path)) {
        WARN("skipped: " << path << " is missing (Debian package assimp-testmodels)");
        return;
    }
    const auto motion = readBvh(path);
    REQUIRE(motion);
    CHECK(motion->frames.size() == 3070);
    REQUIRE(motion.diagnostics().size() == 1);
    const auto& w = motion.diagnostics().front();
    CHECK(w.severity == isolab::Severity::Warning);
    CHECK_THAT(w.text(), Catch::Contains("Boxing_Toes.bvh:128") && Catch::Contains("declares 3069") && Catch::Contains("3070"));
}

TEST_CASE("readBvh: values land on the right joints and axes", "[animation][bvh]") {
    // A UTF-8 byte order mark (Windows editors write one) is skipped.
    const auto motion = parseBvh("\xEF\xBB\xBF" + smallBvh("1 2 3 90 0 0 0 0 0\n-1 -2 -3 0 0 0 0 90 0\n"));
    REQUIRE(motion);
    CHECK(motion.diagnostics().empty());
    const Skeleton& s = motion->skeleton;
    REQUIRE(s.size() == 3);
    CHECK(s.joint(2).endSite);
    CHECK(s.joint(2).name == "Knee_End");
    CHECK(s.joint(1).rotationOrder() == EulerOrder{2, 0, 1});
    CHECK(motion->frameRateHz() == Approx(2));
    CHECK(motion->durationSeconds() == Approx(0.5));
    // Frame 0: hips at (1, 2, 3) turned 90 degrees about z, so the knee (0, -4, 0) swings to +x.
    auto p = jointWorldPositions(s, motion->frames[0]);
    CHECK(p[1].x == Approx(5));
    CHECK(p[1].y == Approx(2).margin(1e-12));
    CHECK(p[2].x == Approx(8));
    // Frame 1: the knee turns 90 degrees about x: the shin (0, -3, 0) points along -z.
    p = jointWorldPositions(s, motion->frames[1]);
    CHECK(p[1].y == Approx(-6));
    CHECK(p[2].z == Approx(-6));
    CHECK(p[2].y == Approx(-6).margin(1e-12));
}

TEST_CASE("poseAt: plays at the file's frame rate, slerps between frames, clamps outside", "[animation][bvh]") {
    const auto motion = parseBvh(smallBvh("0 0 0 0 0 0 0 0 0\n2 0 0 90 0 0 0 0 0\n"));
    REQUIRE(motion);
    CHECK(frameIndexAt(*motion, 0) == 0);
    CHECK(frameIndexAt(*motion, 0.49) == 0);
    CHECK(frameIndexAt(*motion, 0.5) == 1);
    CHECK(frameIndexAt(*motion, 100) == 1);
    CHECK(frameIndexAt(*motion, -3) == 0);
    CHECK(frameIndexAt(*motion, std::nan("")) == 0);
    const Pose mid = poseAt(*motion, 0.25);
    CHECK(mid.rootTranslation.x == Approx(1));
    CHECK(std::abs(dot(mid.rotations[0], Quaternion::fromAxisAngle({0, 0, 1}, isolab::geom::kPi / 4))) == Approx(1));
    CHECK(poseAt(*motion, 7).rootTranslation.x == Approx(2));
    CHECK(poseAt(*motion, -1).rootTranslation.x == Approx(0));

    // The CMU file at 120 Hz: t = 1 s is frame 120 exactly.
    const auto cmu = readBvh(kBvhDir / "01_01.bvh");
    if (!cmu) return;
    CHECK(frameIndexAt(*cmu, 1.0) == 120);
    const Pose at1 = poseAt(*cmu, 120 * cmu->frameTimeSeconds);
    CHECK(at1.rootTranslation.x == Approx(cmu->frames[120].rootTranslation.x));
    CHECK(cmu->durationSeconds() == Approx(2751 * 0.0083333));
}

TEST_CASE("writeBvh: CMU capture round trips through the writer", "[animation][bvh]") {
    const auto path = kBvhDir / "01_01.bvh";
    if (!std::filesystem::exists(path)) {
        WARN("skipped: " << path << " is missing (Debian package assimp-testmodels)");
        return;
    }
    const auto motion = readBvh(path);
    REQUIRE(motion);
    isolab::test::TempDir dir;
    const auto out = dir / "walk.bvh";
    REQUIRE(writeBvh(*motion, out));
    const auto back = readBvh(out);
    REQUIRE(back);
    CHECK(back.diagnostics().empty());
    REQUIRE(back->skeleton.size() == motion->skeleton.size());
    REQUIRE(back->frames.size() == motion->frames.size());
    CHECK(back->frameTimeSeconds == motion->frameTimeSeconds);
    for (std::size_t j = 0; j < motion->skeleton.size(); ++j) {
        CHECK(back->skeleton.joint(static_cast<int>(j)).name == motion->skeleton.joint(static_cast<int>(j)).name);
        CHECK(back->skeleton.joint(static_cast<int>(j)).channels == motion->skeleton.joint(static_cast<int>(j)).channels);
    }
    double worst = 0, worstAngle = 0;
    for (std::size_t f = 0; f < motion->frames.size(); f += 97) {
        worst = std::max(worst, maxDistance(jointWorldPositions(motion->skeleton, motion->frames[f]), jointWorldPositions(back->skeleton, back->frames[f])));
        for (std::size_t j = 0; j < motion->skeleton.size(); ++j)
            worstAngle = std::max(worstAngle, angleBetween(motion->frames[f].rotations[j], back->frames[f].rotations[j]));
    }
    CHECK(worst < 1e-9);        // angles go through quaternion -> Euler -> degrees; numbers are exact
    CHECK(worstAngle < 1e-12);  // radians
}

TEST_CASE("writeBvh: channel orders, moving offsets and a skeleton not read from a file", "[animation][bvh]") {
    // Non-root joint with 6 channels in an unusual order, and a root with XYZ rotations.
    const std::string text =
        "HIERARCHY\nROOT r\n{\nOFFSET 1 2 3\nCHANNELS 6 Xrotation Yrotation Zrotation Zposition Xposition Yposition\n"
        "JOINT a\n{\nOFFSET 0 1 0\nCHANNELS 6 Yrotation Xposition Zrotation Yposition Xrotation Zposition\nEnd Site\n{\nOFFSET 0 0 1\n}\n}\n}\n"
        "MOTION\nFrames: 2\nFrame Time: 0.04\n10 20 30 1 2 3 40 0.5 50 1.5 60 2.5\n-10 -20 -30 3 2 1 -40 0.1 -50 0.2 -60 0.3\n";
    const auto motion = parseBvh(text);
    REQUIRE(motion);
    REQUIRE(motion->frames[0].offsets.size() == 3);
    CHECK(motion->frames[0].rootTranslation.z == 1);
    CHECK(motion->frames[0].rootTranslation.x == 2);
    CHECK(motion->frames[0].offsets[1].x == 0.5);
    CHECK(motion->frames[0].offsets[1].z == 2.5);
    const auto written = writeBvhText(*motion);
    REQUIRE(written);
    const auto back = parseBvh(*written);
    REQUIRE(back);
    for (std::size_t f = 0; f < 2; ++f)
        CHECK(maxDistance(jointWorldPositions(motion->skeleton, motion->frames[f]), jointWorldPositions(back->skeleton, back->frames[f])) < 1e-9);

    // A hand-made skeleton: no channels anywhere. The writer adds ZXY rotations (and root positions).
    Motion made;
    Joint root;
    root.name = "base";
    made.skeleton.addJoint(root);
    Joint tip;
    tip.name = "tip";
    tip.parent = 0;
    tip.offset = {0, 2, 0};
    made.skeleton.addJoint(tip);
    Pose pose = made.skeleton.restPose();
    pose.rootTranslation = {1, 0, 0};
    pose.rotations[0] = Quaternion::fromAxisAngle({1, 1, 0}, 0.7);
    pose.rotations[1] = Quaternion::fromAxisAngle({0, 0, 1}, -0.3);
    made.frames = {pose};
    const auto madeText = writeBvhText(made);
    REQUIRE(madeText);
    CHECK_THAT(*madeText, Catch::Contains("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"));
    const auto madeBack = parseBvh(*madeText);
    REQUIRE(madeBack);
    CHECK(maxDistance(jointWorldPositions(made.skeleton, pose), jointWorldPositions(madeBack->skeleton, madeBack->frames[0])) < 1e-9);

    // What cannot be written is refused.
    Motion cyclic = made;
    cyclic.skeleton = Skeleton{};
    Joint loop = tip;
    loop.parent = 1;
    cyclic.skeleton.addJoint(root);
    cyclic.skeleton.addJoint(loop);
    CHECK_THAT(writeBvhText(cyclic).errorText(), Catch::Contains("cyclic"));
    Motion spaced = made;
    spaced.skeleton = Skeleton{};
    root.name = "my root";
    spaced.skeleton.addJoint(root);
    spaced.frames = {spaced.skeleton.restPose()};
    CHECK_THAT(writeBvhText(spaced).errorText(), Catch::Contains("spaces"));
    Motion twice = made;
    Joint again = tip;
    again.name = "base";
    twice.skeleton.addJoint(again);
    twice.frames = {twice.skeleton.restPose()};
    CHECK_THAT(writeBvhText(twice).errorText(), Catch::Contains("duplicate joint name 'base'"));
}

TEST_CASE("readBvh: more complete motion lines than Frames declares are read, with a warning", "[animation][bvh]") {
    const auto motion = parseBvh(smallBvh("0 0 0 0 0 0 0 0 0\n1 0 0 0 0 0 0 0 0\n2 0 0 0 0 0 0 0 0\n\n"), {}, "extra.bvh");
    REQUIRE(motion);
    CHECK(motion->frames.size() == 3);
    REQUIRE(motion.diagnostics().size() == 1);
    CHECK_THAT(motion.diagnostics()[0].text(), Catch::StartsWith("extra.bvh:17: Frames: declares 2 frames, the file holds 3"));
}

TEST_CASE("readBvh: damaged files are refused with a message and a line", "[animation][bvh]") {
    const std::string hips = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n";
    const std::string tail = "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
    std::string deep = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
    for (int i = 1; i < 300; ++i) deep += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
    struct Case {
        std::string name, text, message;
        int line;  // 0: any
    };
    const std::vector<Case> cases = {
        {"empty file", "", "empty file", 1},
        {"not BVH", "solid cube\nfacet normal 0 0 1\n", "expected HIERARCHY", 1},
        {"empty hierarchy", "HIERARCHY\n", "empty hierarchy", 2},
        {"hierarchy without ROOT", "HIERARCHY\nMOTION\nFrames: 0\n", "expected ROOT", 2},
        {"truncated hierarchy", hips + "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\nJOINT Knee\n{\nOFFSET 0 -4", "truncated", 0},
        {"truncated motion lines", smallBvh("0 0 0 0 0 0 0 0 0\n", "3"), "truncated: Frames: declares 3 frames, the file holds 1", 0},
        {"motion line cut short at the end", smallBvh("0 0 0 0 0 0 0 0 0\n0 0 0 0"), "truncated: motion frame 2 has 4 of 9 values", 20},
        {"wrong number of values", smallBvh("0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n"), "motion frame 1 has 8 values, expected 9", 19},
        {"too many values", smallBvh("0 0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n"), "more than 9 values", 19},
        {"CHANNELS 4", hips + "CHANNELS 4 Xposition Zrotation Xrotation Yrotation\n" + tail, "CHANNELS 4 for 'Hips': expected 3 or 6", 5},
        {"CHANNELS 0 on a joint", hips + "CHANNELS 0\n" + tail, "expected 3 or 6", 5},
        {"CHANNELS on an End Site", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n}\n" + tail,
         "for an End Site: expected none", 9},
        {"fewer channel names than the count", hips + "CHANNELS 3 Zrotation Xrotation\n}\nMOTION\n", "unknown channel '}'", 6},
        {"unknown channel", hips + "CHANNELS 3 Zrotation Wrotation Yrotation\n" + tail, "unknown channel 'Wrotation'", 5},
        {"three positions, no rotation", hips + "CHANNELS 3 Xposition Yposition Zposition\n" + tail, "need Xrotation, Yrotation and Zrotation", 5},
        {"a channel twice", hips + "CHANNELS 3 Zrotation Zrotation Yrotation\n" + tail, "listed twice", 5},
        {"NaN in the motion", smallBvh("0 0 0 0 nan 0 0 0 0\n0 0 0 0 0 0 0 0 0\n"), "non-finite value 'nan'", 19},
        {"infinite offset", "HIERARCHY\nROOT Hips\n{\nOFFSET 0 inf 0\n", "non-finite", 4},
        {"not a number", smallBvh("0 0 0 0 zero 0 0 0 0\n0 0 0 0 0 0 0 0 0\n"), "not a number: 'zero'", 19},
        {"huge Frames count", smallBvh("0 0 0 0 0 0 0 0 0\n", "1000000000000"), "over the limit", 17},
        {"Frames count beyond 64 bits", smallBvh("", "99999999999999999999999"), "not a non-negative integer", 17},
        {"negative Frames count", smallBvh("", "-2"), "not a non-negative integer", 17},
        {"zero frame time", "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\nFrames: 0\nFrame Time: 0\n",
         "Frame Time must be positive", 9},
        {"duplicate joint names", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\nJOINT Hips\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n}\n" + tail,
         "duplicate joint name 'Hips'", 6},
        {"nesting too deep", deep, "nested deeper than 256 levels", 0},
        {"ROOT inside a joint (unbalanced braces)", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\nROOT b\n", "ROOT inside a joint", 6},
        {"closing brace missing", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\nMOTION\nFrames: 0\n", "MOTION inside 'Hips': a closing brace is missing", 6},
        {"closing brace too many", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\n}\n}\nMOTION\n", "expected MOTION, found '}'", 7},
        {"joint without a name", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\nJOINT\n{\nOFFSET 0 1 0\n", "missing joint name", 7},
        {"no OFFSET", "HIERARCHY\nROOT a\n{\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\n", "no OFFSET in 'a'", 5},
        {"no CHANNELS", hips + tail, "no CHANNELS in 'Hips'", 5},
        {"a second ROOT", "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\nROOT b\n", "a second ROOT", 7},
        {"a hierarchy after the motion", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\n" + tail + "HIERARCHY\n", "a second hierarchy", 11},
        {"end of file before MOTION", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\n}\n", "truncated: expected MOTION", 0},
        {"end of file in the Frames line", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\n}\nMOTION\n", "truncated: expected Frames:", 0},
        {"text after Frame Time", hips + "CHANNELS 3 Zrotation Xrotation Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1 0 0 0\n", "after Frame Time", 9},
    };
    for (const auto& c : cases) {
        CAPTURE(c.name);
        const auto start = std::chrono::steady_clock::now();
        const auto result = parseBvh(c.text, {}, "bad.bvh");
        CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(2));
        REQUIRE_FALSE(result);
        CHECK_THAT(result.errorText(), Catch::Contains(c.message));
        if (c.line > 0) CHECK_THAT(result.errorText(), Catch::StartsWith("bad.bvh:" + std::to_string(c.line) + ": "));
        else CHECK_THAT(result.errorText(), Catch::StartsWith("bad.bvh:"));
    }
}

TEST_CASE("readBvh: the frame memory limit is checked from the header, before allocating", "[animation][bvh]") {
    // 100 000 frames of 3 joints fit the default limit but not 1 MiB.
    std::string text = smallBvh("0 0 0 0 0 0 0 0 0\n", "100000");
    BvhReadOptions small;
    small.maxFrameBytes = 1 << 20;
    CHECK_THAT(parseBvh(text, small).errorText(), Catch::Contains("over the limit of 1 MiB"));
    // With the default limit, the lying header costs nothing: the file is short, so "truncated".
    const auto start = std::chrono::steady_clock::now();
    CHECK_THAT(parseBvh(smallBvh("0 0 0 0 0 0 0 0 0\n", "4000000")).errorText(), Catch::Contains("truncated"));
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
    // More lines than the limit holds, under a header that declares few, are refused as they come.
    std::string many;
    for (int i = 0; i < 20000; ++i) many += "0 0 0 0 0 0 0 0 0\n";
    CHECK_THAT(parseBvh(smallBvh(many, "1"), small).errorText(), Catch::Contains("over the memory limit"));
    // And a deeper nesting limit can be given.
    BvhReadOptions shallow;
    shallow.maxDepth = 1;
    CHECK_THAT(parseBvh(smallBvh("0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n"), shallow).errorText(), Catch::Contains("nested deeper than 1"));
}

TEST_CASE("readBvh: a missing file names the file", "[animation][bvh]") {
    const auto result = readBvh("/nonexistent/walk.bvh");
    REQUIRE_FALSE(result);
    CHECK_THAT(result.errorText(), Catch::Contains("/nonexistent/walk.bvh"));
}

TEST_CASE("readBvh: end sites get unique names, also beside joints named like them", "[animation][bvh]") {
    std::string text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
    for (const char* name : {"A_End", "A_End3"}) text += "JOINT " + std::string(name) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\n";
    for (int i = 0; i < 3; ++i) text += "End Site\n{\nOFFSET 0 0 1\n}\n";
    text += "}\nMOTION\nFrames: 1\nFrame Time: 1\n0 0 0 0 0 0 0 0 0\n";
    const auto motion = parseBvh(text);
    REQUIRE(motion);
    std::vector<std::string> names;
    for (const auto& j : motion->skeleton.joints()) names.push_back(j.name);
    CHECK(names == std::vector<std::string>{"A", "A_End", "A_End3", "A_End2", "A_End4", "A_End5"});
}
