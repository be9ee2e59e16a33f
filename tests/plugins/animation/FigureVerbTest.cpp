// The animation verbs as a user runs them (isolab-cli mocap, skin): a CMU capture becomes a scene
// whose joint nodes, evaluated at any time t (sceneAtTime), stand where forward kinematics of the
// BVH puts the joints; the ray tracer renders it at two times and the figure has moved; a cylinder
// skinned to a two-bone BVH arm bends with it; bad files and options fail with exit status 2 or 3
// and a message, writing nothing.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "AnimationTestSupport.h"
#include "Bvh.h"
#include "FigureScene.h"
#include "PngImage.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

using namespace isolab;
using namespace isolab::animation;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::Contains;

namespace {

const std::filesystem::path kCmu = "/usr/share/assimp/models/BVH/01_01.bvh";

test::ProcessRun cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args); }

/// The world position (mm) of the scene node named @p name at time @p t.
geom::Point3 nodePosition(const plugin::Scene& scene, const std::string& name, double t) {
    auto at = plugin::sceneAtTime(scene, t);
    REQUIRE(at);
    for (plugin::NodeId id : at->nodeIds())
        if (at->node(id).name == name && at->node(id).type == "group") {
            auto world = plugin::worldTransform(*at, id);
            REQUIRE(world);
            return (*world)(geom::Point3{0, 0, 0});
        }
    FAIL("no node " << name);
    return {};
}

/// A two-joint arm along +x: shoulder at the origin, elbow at 50, wrist end site at 100; the elbow
/// bends 90 degrees about z over one second (two frames).
const std::string kArm = test::armBvh();

}  // namespace

TEST_CASE("mocap verb: a CMU capture becomes keyed joint nodes that stand where forward kinematics puts them", "[animation][mocap][cli]") {
    REQUIRE(std::filesystem::exists(kCmu));  // assimp-testmodels (scripts/setup)
    test::TempDir dir;
    const auto scenePath = dir.path() / "walk.scene.json";
    const auto run = cli({"mocap", kCmu.string(), "-o", scenePath.string(), "--height", "1750", "--fps", "30", "--end", "4"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(run.out);
    CHECK(report["frames"] == 2752);
    CHECK_THAT(report["frame_rate_hz"].get<double>(), WithinAbs(1 / 0.0083333, 1e-6));  // the file's "Frame Time: .0083333"
    CHECK_THAT(report["end_s"].get<double>(), WithinAbs(4, 1e-9));
    CHECK(report["keys"].get<int>() == report["keyed_joints"].get<int>() * 121);
    CHECK_THAT(report["height_mm"].get<double>(), WithinAbs(1750, 1e-6));

    auto scene = plugin::loadScene(scenePath);
    REQUIRE(scene);
    auto motion = readBvh(kCmu);
    REQUIRE(motion);
    const double mm = 1750 / restHeight(motion->skeleton);
    // At keys (exact) and between them (slerped between keys 1/30 s apart: within a few mm).
    for (double t : {0.0, 1.0, 2.5, 3.0 + 1.0 / 60}) {
        const auto fk = jointWorldPositions(motion->skeleton, poseAt(*motion, t));
        const double tolerance = std::abs(t * 30 - std::round(t * 30)) < 1e-9 ? 1e-6 * 1750 : 10.0;
        for (const char* name : {"Hips", "LeftHand", "RightFoot", "Head"}) {
            const auto j = motion->skeleton.find(name);
            REQUIRE(j);
            const geom::Point3 p = fk[static_cast<std::size_t>(*j)];
            const geom::Point3 want{p.x * mm, -p.z * mm, p.y * mm};  // BVH's +y up turned onto +z
            const geom::Point3 got = nodePosition(*scene, name, t);
            CAPTURE(t, name);
            CHECK_THAT(got.x, WithinAbs(want.x, tolerance));
            CHECK_THAT(got.y, WithinAbs(want.y, tolerance));
            CHECK_THAT(got.z, WithinAbs(want.z, tolerance));
        }
    }
    // The figure stands: the head is above the feet at every key.
    CHECK(nodePosition(*scene, "Head", 2).z > nodePosition(*scene, "LeftFoot", 2).z + 1000);

    // The ray tracer renders the scene at two times; the figure has walked between them.
    const auto a = dir.path() / "a.png", b = dir.path() / "b.png";
    for (const auto& [time, png] : {std::pair{"0", a}, std::pair{"3.5", b}}) {
        const auto render = cli({"render", scenePath.string(), "-o", png.string(), "--width", "160", "--height", "120", "--time", time});
        INFO(render.err);
        REQUIRE(render.status == 0);
    }
    test::PngImage imageA, imageB;
    std::string error;
    REQUIRE(test::readPngImage(a, imageA, error));
    REQUIRE(test::readPngImage(b, imageB, error));
    REQUIRE(imageA.width == 160);
    std::size_t differing = 0, lit = 0;
    for (std::size_t i = 0; i < imageA.rgba.size(); i += 4) {
        differing += imageA.rgba[i] != imageB.rgba[i] ? 1 : 0;
        lit += imageA.rgba[i] != imageA.rgba[0] ? 1 : 0;
    }
    CHECK(lit > 100);        // the figure is in view
    CHECK(differing > 100);  // and moved
}

TEST_CASE("mocap verb: bad files and options fail with a message and write nothing", "[animation][mocap][cli]") {
    test::TempDir dir;
    const auto truncated = dir.path() / "short.bvh";
    {
        std::ofstream f(truncated);
        f << kArm.substr(0, kArm.size() - 20);
    }
    const auto out = dir.path() / "out.scene.json";
    const auto bad = cli({"mocap", truncated.string(), "-o", out.string()});
    CHECK(bad.status == 3);
    CHECK_THAT(bad.err, Contains("short.bvh"));
    CHECK_FALSE(std::filesystem::exists(out));
    const auto missing = cli({"mocap", (dir.path() / "none.bvh").string(), "-o", out.string()});
    CHECK(missing.status != 0);
    const auto negative = cli({"mocap", kCmu.string(), "-o", out.string(), "--fps", "-3"});
    CHECK(negative.status == 2);
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("skin verb: a cylinder on a two-bone arm bends with the elbow, its far end following the wrist", "[animation][skinning][cli]") {
    test::TempDir dir;
    const auto arm = dir.path() / "arm.bvh";
    {
        std::ofstream f(arm);
        f << kArm;
    }
    // A cylinder of radius 5 along x from 0 to 100 (the arm in its rest pose, y up as the file).
    const int rings = 41, segments = 16;
    const geom::TriangleMesh tube = test::tube(0, 100, 5, rings, segments);
    const auto input = dir.path() / "tube.ply", output = dir.path() / "bent.ply";
    REQUIRE(geom::writeMesh(tube, input));
    const auto run = cli({"skin", input.string(), "--motion", arm.string(), "--up", "y", "--time", "1", "-o", output.string()});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(run.out);
    CHECK(report["bones"] == 2);
    auto bent = geom::readMesh(output);
    REQUIRE(bent);
    REQUIRE(bent->vertexCount() == tube.vertexCount());
    // The far ring follows the forearm turned 90 degrees about z at the elbow: x -> 50, y -> x - 50.
    for (int s = 0; s < segments; ++s) {
        const auto& p = bent->positions[static_cast<std::size_t>((rings - 1) * segments + s)];
        const auto& q = tube.positions[static_cast<std::size_t>((rings - 1) * segments + s)];
        CHECK_THAT(p[0], WithinAbs(50 - q[1], 0.05));
        CHECK_THAT(p[1], WithinAbs(q[0] - 50, 0.05));
    }
    // The near ring stays with the upper arm (heat weights leave it a trace of the forearm's, under 1e-4).
    CHECK_THAT(bent->positions[0][0], WithinAbs(0, 1e-2));
    // A sequence of the whole motion at 4 frames per second: frames 0 to 4.
    const auto seq = dir.path() / "seq";
    const auto sequence = cli({"skin", input.string(), "--motion", arm.string(), "--up", "y", "--sequence", seq.string(), "--fps", "4", "--weights", "distance",
                               "--method", "linear-blend"});
    INFO(sequence.err);
    REQUIRE(sequence.status == 0);
    CHECK(nlohmann::json::parse(sequence.out)["frames"] == 5);
    CHECK(std::filesystem::exists(seq / "frame_0004.ply"));
    // No destination: a usage error.
    CHECK(cli({"skin", input.string(), "--motion", arm.string()}).status == 2);

    // The same tube as a mesh node of a document, moved by its group's transform: skinned where it
    // stands, as the file was (the group puts it back where the file has it).
    plugin::Scene doc;
    plugin::NodeTree group = plugin::singleNode("group", "placed", {{"transform", plugin::Value(plugin::transformValue(geom::Transform::translate({10, 0, 0})))}});
    REQUIRE(plugin::AddNodeCommand(std::move(group), doc.rootId()).redo(doc));
    plugin::NodeId placed = plugin::kNoNode;
    for (plugin::NodeId id : doc.nodeIds())
        if (doc.node(id).name == "placed") placed = id;
    geom::TriangleMesh shifted = tube;
    for (auto& p : shifted.positions) p[0] -= 10;
    REQUIRE(plugin::AddNodeCommand(plugin::singleNode("mesh", "tube", {}, std::make_shared<const geom::TriangleMesh>(shifted)), placed).redo(doc));
    plugin::NodeId meshId = plugin::kNoNode;
    for (plugin::NodeId id : doc.nodeIds())
        if (doc.node(id).type == "mesh") meshId = id;
    const auto docPath = dir.path() / "doc.json", fromNode = dir.path() / "from-node.ply";
    REQUIRE(plugin::saveScene(doc, docPath));
    const auto byNode = cli({"skin", "--scene", docPath.string(), "--node", std::to_string(meshId), "--motion", arm.string(), "--up", "y", "--time", "1",
                             "-o", fromNode.string()});
    INFO(byNode.err);
    REQUIRE(byNode.status == 0);
    auto same = geom::readMesh(fromNode);
    REQUIRE(same);
    REQUIRE(same->vertexCount() == bent->vertexCount());
    double worst = 0;
    for (std::size_t v = 0; v < same->vertexCount(); ++v)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(same->positions[v][c]) - double(bent->positions[v][c])));
    CHECK(worst < 1e-3);
    // Both a file and a node, or a node that is not there: usage errors.
    CHECK(cli({"skin", input.string(), "--scene", docPath.string(), "--node", std::to_string(meshId), "--motion", arm.string(), "-o", fromNode.string()}).status == 2);
    const auto missing = cli({"skin", "--scene", docPath.string(), "--node", "999", "--motion", arm.string(), "-o", fromNode.string()});
    CHECK(missing.status != 0);
    CHECK_THAT(missing.err, Contains("not in the document"));
}

TEST_CASE("ik verb: a figure's arm reaches a target at a time t, keyed there, the rest of the motion unchanged", "[animation][ik][cli]") {
    test::TempDir dir;
    const auto arm = dir.path() / "arm.bvh", figure = dir.path() / "arm.scene.json", posed = dir.path() / "posed.scene.json";
    {
        std::ofstream f(arm);
        f << kArm;
    }
    REQUIRE(cli({"mocap", arm.string(), "--up", "y", "-o", figure.string()}).status == 0);
    auto before = plugin::loadScene(figure);
    REQUIRE(before);
    CHECK_THAT(nodePosition(*before, "Elbow_End", 0.5).x, WithinAbs(50 + 50 * std::cos(M_PI / 4), 1e-6));  // half way: the elbow at 45 degrees

    // The wrist (the end site) to (30, 60, 10): both joints turn.
    const auto run = cli({"ik", figure.string(), "--effector", "Elbow_End", "--joints", "2", "--target", "30,60,10", "--time", "0.5", "-o", posed.string()});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(run.out);
    CHECK(report["converged"] == true);
    CHECK(report["joints"] == "Shoulder, Elbow");
    CHECK_THAT(report["reach_mm"].get<double>(), WithinAbs(100, 1e-9));
    auto after = plugin::loadScene(posed);
    REQUIRE(after);
    const geom::Point3 wrist = nodePosition(*after, "Elbow_End", 0.5);
    CHECK(std::hypot(wrist.x - 30, wrist.y - 60, wrist.z - 10) < 0.5);
    // The forearm keeps its length; the keys at 0 and 1 s are as they were.
    const geom::Point3 elbow = nodePosition(*after, "Elbow", 0.5);
    CHECK_THAT(std::hypot(wrist.x - elbow.x, wrist.y - elbow.y, wrist.z - elbow.z), WithinAbs(50, 1e-6));
    for (double t : {0.0, 1.0}) {
        const geom::Point3 a = nodePosition(*before, "Elbow_End", t), b = nodePosition(*after, "Elbow_End", t);
        CHECK(std::hypot(a.x - b.x, a.y - b.y, a.z - b.z) < 1e-9);
    }

    // Out of reach: stretched toward the target, not converged, a warning; CCD as well.
    const auto far = cli({"ik", figure.string(), "--effector", "Elbow_End", "--target", "0,300,0", "--method", "ccd", "-o", posed.string()});
    REQUIRE(far.status == 0);
    CHECK(nlohmann::json::parse(far.out)["converged"] == false);
    CHECK_THAT(nlohmann::json::parse(far.out)["error_mm"].get<double>(), WithinAbs(200, 0.5));
    CHECK_THAT(far.err, Contains("from the target"));
    // No such joint, too long a chain: a clear error.
    const auto missing = cli({"ik", figure.string(), "--effector", "Knee", "--target", "0,0,0", "-o", posed.string()});
    CHECK(missing.status == 3);
    CHECK_THAT(missing.err, Contains("no node named 'Knee'"));
    const auto tooLong = cli({"ik", figure.string(), "--effector", "Elbow_End", "--joints", "5", "--target", "0,0,0", "-o", posed.string()});
    CHECK(tooLong.status == 3);
    CHECK_THAT(tooLong.err, Contains("joint(s) above it"));
}

TEST_CASE("ik verb: joint limits from --limits or a joint's joint_limits property hold the pose", "[animation][ik][cli]") {
    test::TempDir dir;
    const auto arm = dir.path() / "arm.bvh", figure = dir.path() / "arm.scene.json", posed = dir.path() / "posed.scene.json";
    {
        std::ofstream f(arm);
        f << kArm;
    }
    REQUIRE(cli({"mocap", arm.string(), "--up", "y", "-o", figure.string()}).status == 0);
    const auto ik = [&](const std::string& scene, std::vector<std::string> extra) {
        std::vector<std::string> args{"ik", scene, "--effector", "Elbow_End", "--joints", "2", "--target", "50,50,0", "--method", "ccd", "-o", posed.string()};
        args.insert(args.end(), extra.begin(), extra.end());
        return cli(args);
    };

    // The shoulder held still: only the elbow turns, 90 degrees, and the wrist still reaches (50, 50, 0).
    const auto held = ik(figure.string(), {"--limits", "Shoulder 0 0 0 0 0 0"});
    INFO(held.err);
    REQUIRE(held.status == 0);
    CHECK(nlohmann::json::parse(held.out)["limited_joints"] == 1);
    CHECK(nlohmann::json::parse(held.out)["converged"] == true);
    auto after = plugin::loadScene(posed);
    REQUIRE(after);
    const geom::Point3 elbow = nodePosition(*after, "Elbow", 0), wrist = nodePosition(*after, "Elbow_End", 0);
    CHECK(std::hypot(elbow.x - 50, elbow.y, elbow.z) < 1e-9);  // the shoulder did not turn
    CHECK(std::hypot(wrist.x - 50, wrist.y - 50, wrist.z) < 0.5);

    // The elbow may bend 30 degrees at most (about its z axis): the wrist stops on that bound.
    const auto bound = ik(figure.string(), {"--limits", "Shoulder 0 0 0 0 0 0; Elbow 0 30 0 0 0 0"});
    REQUIRE(bound.status == 0);
    CHECK(nlohmann::json::parse(bound.out)["converged"] == false);
    after = plugin::loadScene(posed);
    REQUIRE(after);
    const geom::Point3 stopped = nodePosition(*after, "Elbow_End", 0);
    CHECK_THAT(stopped.x, WithinAbs(50 + 50 * std::cos(M_PI / 6), 1e-6));
    CHECK_THAT(stopped.y, WithinAbs(50 * std::sin(M_PI / 6), 1e-6));

    // The same limits stored on the joints, as the Pose dock reads them.
    auto scene = plugin::loadScene(figure);
    REQUIRE(scene);
    for (plugin::NodeId id : scene->nodeIds()) {
        const std::string& name = scene->node(id).name;
        if (scene->node(id).type != "group" || (name != "Shoulder" && name != "Elbow")) continue;
        const std::vector<double> limits = name == "Shoulder" ? std::vector<double>{0, 0, 0, 0, 0, 0} : std::vector<double>{0, 30, 0, 0, 0, 0};
        REQUIRE(plugin::SetPropertyCommand(id, "joint_limits", plugin::Value(limits)).redo(*scene));
    }
    const auto limited = dir.path() / "limited.scene.json";
    REQUIRE(plugin::saveScene(*scene, limited));
    const auto stored = ik(limited.string(), {});
    INFO(stored.err);
    REQUIRE(stored.status == 0);
    CHECK(nlohmann::json::parse(stored.out)["limited_joints"] == 2);
    after = plugin::loadScene(posed);
    REQUIRE(after);
    CHECK_THAT(nodePosition(*after, "Elbow_End", 0).y, WithinAbs(50 * std::sin(M_PI / 6), 1e-6));

    // Bad limits: a clear message, nothing written.
    std::filesystem::remove(posed);
    for (const auto& [limits, words] : std::vector<std::pair<std::string, std::string>>{
             {"Elbow 0 30 0 0", "six numbers"}, {"Elbow 30 0 0 0 0 0", "min <= max"}, {"Elbow 0 200 0 0 0 0", "[-180, 180]"}, {"Elbow 0 x 0 0 0 0", "not a number"}}) {
        const auto bad = ik(figure.string(), {"--limits", limits});
        CHECK(bad.status != 0);
        CHECK_THAT(bad.err, Contains(words));
        CHECK_FALSE(std::filesystem::exists(posed));
    }
    const auto stranger = ik(figure.string(), {"--limits", "Knee 0 0 0 0 0 0"});
    CHECK(stranger.status == 0);
    CHECK_THAT(stranger.err, Contains("not one of the joints that turn"));
}
