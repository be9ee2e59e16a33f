// The course's example scenes in data-synth/scenes (lamp, flume and rider, Lego technic brick) each
// make a watertight mesh through isolab-cli.
#include "SpecPluginSupport.h"

using namespace isolab;
namespace fs = std::filesystem;

TEST_CASE("data-synth scenes: every example spec makes a watertight mesh", "[plugins][scenes]") {
    struct Case {
        std::string verb, file;
        double minVolume, maxVolume;  ///< mm³, rough sanity bounds from the designs
    };
    const Case c = GENERATE(Case{"csg", "lego-technic-2x4.csg.json", 1200, 4800},  // 31.8 x 15.8 x 9.6 = 4823 solid box
                            Case{"csg", "lamp.csg.json", 1e5, 1e6},
                            Case{"sweep", "flume.sweep.json", 1e9, 1e10},
                            Case{"sweep", "flume-rider.sweep.json", 5e8, 5e9});
    CAPTURE(c.file);
    test::TempDir dir;
    const auto out = dir / "scene.ply";
    const auto v = test::runVerb({c.verb, (fs::path(ISOLAB_SCENES_DIR) / c.file).string(), "-o", out.string()});
    INFO(v.run.err);
    REQUIRE(v.run.status == 0);
    CHECK(v.report["watertight"] == true);
    auto mesh = geom::readMesh(out);
    REQUIRE(mesh);
    const auto topology = geom::analyseTopology(*mesh);
    CHECK(topology.watertight());
    CHECK(topology.components >= 1);
    const double volume = geom::enclosedVolumeMm3(*mesh);
    CHECK(volume > c.minVolume);
    CHECK(volume < c.maxVolume);
}
