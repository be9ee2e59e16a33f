// The implicit plugin (blobs verb, course notes 8.3) through the real isolab-cli: one source alone
// is a sphere of the kernel's analytic radius (Wyvill R/2, Nishimura (1 - 1/sqrt 3) R, Blinn
// R sqrt(ln 2 / a)); sources blend into one surface when close and stay apart when far; the same
// field gives the very same mesh as `isolab-cli implicit SPEC.json`; the CT blend unites with a
// volume's isosurface, from a file or from a scene's volume node alike; bad input names the
// parameter and writes nothing.
#include <cmath>
#include <numbers>

#include "SpecPluginSupport.h"
#include "TestSupport.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;

double sphereVolume(double r) { return 4 * kPi * r * r * r / 3; }

/// A ball of radius 12 mm at the origin (1000 inside, 0 outside, a smooth edge) in 1 mm voxels.
fs::path writeBall(const test::TempDir& dir) {
    auto allocated = volume::Volume::allocate({40, 40, 40}, volume::ScalarType::Int16);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.originMm = {-19.5, -19.5, -19.5};
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) { return test::smoothSphere(p, {0, 0, 0}, 12, 1.5); });
    const auto path = dir / "ball.nii.gz";
    REQUIRE(volume::writeVolume(v, path));
    return path;
}

std::string bytes(const fs::path& file) { return test::readText(file); }

}  // namespace

TEST_CASE("blobs: one source alone is a sphere of the kernel's analytic radius", "[plugins][implicit]") {
    test::TempDir dir;
    struct Case {
        const char* kernel;
        double radius;  // of the surface at level 0.5, for R = 10
    };
    const Case c = GENERATE(Case{"wyvill", 5.0}, Case{"metaball", 10 * (1 - 1 / std::sqrt(3.0))}, Case{"blinn", 10 * std::sqrt(std::log(2.0))});
    CAPTURE(c.kernel);
    const auto out = dir / "one.ply";
    const auto v = test::runVerb({"blobs", "--sources=3,-2,7,10", "--kernel", c.kernel, "--level", "0.5", "--resolution", "0.25", "-o", out.string()});
    REQUIRE(v.run.status == 0);
    CHECK(v.report["watertight"] == true);
    CHECK(v.report["sources"] == 1);
    auto mesh = geom::readMesh(out);
    REQUIRE(mesh);
    const auto topology = geom::analyseTopology(*mesh);
    CHECK(topology.components == 1);
    CHECK(topology.eulerCharacteristic == 2);
    CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(sphereVolume(c.radius)).epsilon(0.01));
    CHECK(geom::surfaceAreaMm2(*mesh) == Approx(4 * kPi * c.radius * c.radius).epsilon(0.01));
    // Every vertex lies on the sphere about the source, to a fraction of a voxel.
    for (const auto& p : mesh->positions) {
        const double r = std::sqrt((p[0] - 3) * (p[0] - 3) + (p[1] + 2) * (p[1] + 2) + (p[2] - 7) * (p[2] - 7));
        REQUIRE(std::abs(r - c.radius) < 0.1);
    }
}

TEST_CASE("blobs: close sources blend into one surface, far ones stay two, union and smooth union", "[plugins][implicit]") {
    test::TempDir dir;
    const auto components = [&](std::vector<std::string> args) {
        const auto out = dir / "m.ply";
        args.insert(args.begin(), "blobs");
        args.insert(args.end(), {"-o", out.string()});
        const auto v = test::runVerb(args);
        REQUIRE(v.run.status == 0);
        CHECK(v.report["watertight"] == true);
        auto mesh = geom::readMesh(out);
        REQUIRE(mesh);
        return std::make_pair(geom::analyseTopology(*mesh).components, geom::enclosedVolumeMm3(*mesh));
    };
    // Far apart (centres 30 mm, supports 10 mm): two spheres of radius 5, each its own volume.
    const auto far = components({"--sources=-15,0,0,10,15,0,0,10"});
    CHECK(far.first == 2);
    CHECK(far.second == Approx(2 * sphereVolume(5)).epsilon(0.02));
    // 12 mm apart, summed: the fields add between them, one blob, more than the two spheres.
    const auto sum = components({"--sources=-6,0,0,10,6,0,0,10"});
    CHECK(sum.first == 1);
    CHECK(sum.second > 2 * sphereVolume(5));
    // The union (max) of the same two is the two spheres exactly: apart, since 12 > 2 x 5.
    const auto maxed = components({"--sources=-6,0,0,10,6,0,0,10", "--combine", "union"});
    CHECK(maxed.first == 2);
    CHECK(maxed.second == Approx(2 * sphereVolume(5)).epsilon(0.02));
    // The smooth union fills the gap between them.
    const auto smooth = components({"--sources=-5.5,0,0,10,5.5,0,0,10", "--combine", "smooth-union", "--blend", "0.5"});
    CHECK(smooth.first == 1);
    // A negative strength carves: the second source takes a bite out of the first.
    const auto carved = components({"--sources=0,0,0,10,4,0,0,6", "--strengths=1,-1"});
    CHECK(carved.first == 1);
    CHECK(carved.second < sphereVolume(5));
}

TEST_CASE("blobs: the same field gives the very mesh of isolab-cli implicit's spec", "[plugins][implicit]") {
    test::TempDir dir;
    test::writeText(dir / "two.json", R"({"level": 0.4, "resolution": 0.5,
        "sources": [{"type": "point", "centre": [-6, 1, 2], "radius": 10, "kernel": "metaball"},
                    {"type": "point", "centre": [5, 0, -1], "radius": 8, "kernel": "metaball", "strength": 1.5}]})");
    const auto peer = dir / "implicit.ply";
    const auto spec = test::runVerb({"implicit", (dir / "two.json").string(), "-o", peer.string()});
    REQUIRE(spec.run.status == 0);
    const auto mine = dir / "blobs.ply";
    const auto blobs = test::runVerb({"blobs", "--sources=-6,1,2,10,5,0,-1,8", "--strengths=1,1.5", "--kernel", "metaball", "--level",
                                      "0.4", "--resolution", "0.5", "-o", mine.string()});
    REQUIRE(blobs.run.status == 0);
    CHECK(blobs.report["triangles"] == spec.report["triangles"]);
    CHECK(bytes(mine) == bytes(peer));
}

TEST_CASE("blobs: united with a volume's isosurface, from a file or the scene's volume node alike", "[plugins][implicit]") {
    test::TempDir dir;
    const auto ball = writeBall(dir);
    const auto run = [&](std::vector<std::string> args, const fs::path& out) {
        args.insert(args.begin(), "blobs");
        args.insert(args.end(), {"--with-volume", "--volume-level", "500", "--resolution", "0.5", "-o", out.string()});
        return test::runVerb(args);
    };
    // A blob above the ball, apart from it: two components, the ball's about 4/3 pi 12^3.
    const auto apart = run({"--sources=0,0,30,10", "--volume-file", ball.string()}, dir / "apart.ply");
    REQUIRE(apart.run.status == 0);
    CHECK(apart.report["volume"] == "ball.nii.gz");
    CHECK(apart.report["watertight"] == true);
    auto two = geom::readMesh(dir / "apart.ply");
    REQUIRE(two);
    CHECK(geom::analyseTopology(*two).components == 2);
    CHECK(geom::enclosedVolumeMm3(*two) == Approx(sphereVolume(12) + sphereVolume(5)).epsilon(0.03));
    // 0.5 mm above the ball (the blob's surface spans z 12.5 to 22.5, the ball's top is at 12): a plain
    // union leaves the gap, a smooth blend bridges it into one surface, a knob on the ball.
    const auto gap = run({"--sources=0,0,17.5,10", "--volume-file", ball.string()}, dir / "gap.ply");
    REQUIRE(gap.run.status == 0);
    auto gapped = geom::readMesh(dir / "gap.ply");
    REQUIRE(gapped);
    CHECK(geom::analyseTopology(*gapped).components == 2);
    const auto knob = run({"--sources=0,0,17.5,10", "--volume-blend", "1.9", "--volume-file", ball.string()}, dir / "knob.ply");
    REQUIRE(knob.run.status == 0);
    auto one = geom::readMesh(dir / "knob.ply");
    REQUIRE(one);
    CHECK(geom::analyseTopology(*one).components == 1);
    CHECK(geom::analyseTopology(*one).eulerCharacteristic == 2);

    // The scene's volume node (as the app's document has it) gives the same mesh as the file.
    plugin::Scene scene;
    plugin::NodeTree node = plugin::singleNode("volume", "ball", {{"path", ball.string()}, {"series", std::string()}});
    scene.assignIds(node);
    REQUIRE(scene.insertTree(std::move(node), scene.rootId()));
    REQUIRE(plugin::saveScene(scene, dir / "doc.json"));
    const auto fromScene = run({"--sources=0,0,30,10", "--scene", (dir / "doc.json").string()}, dir / "scene.ply");
    REQUIRE(fromScene.run.status == 0);
    CHECK(fromScene.report["volume"] == "ball");
    CHECK(bytes(dir / "scene.ply") == bytes(dir / "apart.ply"));
}

TEST_CASE("blobs: bad input names the parameter, exits non-zero and writes nothing", "[plugins][implicit]") {
    test::TempDir dir;
    const auto out = dir / "never.ply";
    const auto refused = [&](std::vector<std::string> args, const std::string& expected) {
        args.insert(args.begin(), "blobs");
        args.insert(args.end(), {"-o", out.string()});
        const auto v = test::runVerb(args);
        CAPTURE(args, v.run.err);
        CHECK(v.run.status != 0);
        CHECK_THAT(v.run.err, Catch::Contains(expected));
        CHECK_FALSE(fs::exists(out));
    };
    refused({"--sources=0,0,0"}, "multiple of 4");
    refused({"--sources=0,0,0,10", "--strengths=1,2"}, "one strength per source");
    refused({"--sources=0,0,0,-10"}, "source 1");
    refused({"--sources=0,0,0,10", "--level", "2"}, "implicit.blobs");
    refused({"--sources=0,0,0,10", "--with-volume"}, "needs a volume");
    refused({"--sources=0,0,0,10", "--with-volume", "--volume-file", (dir / "missing.nii").string()}, "missing.nii");
    refused({"--kernel", "gaussian"}, "kernel");
}
