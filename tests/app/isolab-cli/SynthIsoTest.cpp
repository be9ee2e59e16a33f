// The foundation's acceptance check end to end: isolab-synth writes a sphere with anisotropic
// spacing (0.6 x 0.7 x 2.5 mm) and 15 degree gantry tilt as a DICOM series; isolab-cli iso must give
// a watertight mesh within 1 % of the true volume, centroid within 0.5 mm, every vertex within
// 0.6 mm of the true sphere. The truth comes from the phantom's own JSON.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "RunProcess.h"
#include "TestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"

using namespace isolab;
using nlohmann::json;

namespace {
/// Runs a program, parses its stdout as JSON into `out`; returns the exit status.
int runJson(const std::string& program, const std::vector<std::string>& args, json& out) {
    const auto r = test::runProcess(program, args);
    if (r.status == 0) out = json::parse(r.out);
    return r.status;
}
}  // namespace

TEST_CASE("isolab-synth + isolab-cli: tilted anisotropic DICOM sphere is exact", "[cli][synth]") {
    const auto [tilt, missing] = GENERATE(std::make_pair(15.0, std::string()), std::make_pair(0.0, std::string()),
                                          std::make_pair(15.0, std::string("7,8,20")));
    CAPTURE(tilt, missing);
    test::TempDir dir;
    const auto series = dir / "sphere-dicom";
    std::vector<std::string> synthArgs{"sphere", "-o", series.string(), "--format", "dicom", "--dims", "110,100,36",
                                       "--spacing", "0.6,0.7,2.5", "--radius", "20", "--tilt", std::to_string(tilt)};
    if (!missing.empty()) synthArgs.insert(synthArgs.end(), {"--missing", missing});
    json synth;
    REQUIRE(runJson(ISOLAB_SYNTH, synthArgs, synth) == 0);
    REQUIRE(synth.contains("truth"));

    json info;
    REQUIRE(runJson(ISOLAB_CLI, {"info", series.string()}, info) == 0);
    CHECK(info["format"] == "dicom");
    CHECK(info["geometry"]["tilt_degrees"].get<double>() == Approx(tilt).margin(0.01));
    CHECK(info["geometry"]["gaps"].size() == (missing.empty() ? 0u : 2u));

    const auto meshPath = dir / "sphere.ply";
    json iso;
    REQUIRE(runJson(ISOLAB_CLI, {"iso", series.string(), "--level", std::to_string(synth["suggested_level"].get<double>()), "-o", meshPath.string()},
                    iso) == 0);
    CHECK(iso["watertight"] == true);

    // Truth from the phantom, checked against the analytic formula first.
    const double radius = 20;
    const double trueVolume = 4.0 / 3.0 * geom::kPi * radius * radius * radius;
    REQUIRE(synth["volume_mm3"].get<double>() == Approx(trueVolume).epsilon(1e-9));
    CHECK(iso["volume_mm3"].get<double>() == Approx(trueVolume).epsilon(0.01));
    auto mesh = geom::readMesh(meshPath);
    REQUIRE(mesh);
    const auto topo = geom::analyseTopology(*mesh);
    CHECK(topo.watertight());
    CHECK(topo.manifold());
    CHECK(topo.eulerCharacteristic == 2);
    const json& c = synth["centroid_lps_mm"];
    const geom::Vec3d centre{c[0].get<double>(), c[1].get<double>(), c[2].get<double>()};
    CHECK(geom::norm(geom::enclosedCentroidMm(*mesh) - centre) < 0.5);
    double worst = 0;
    for (const auto& p : mesh->positions)
        worst = std::max(worst, std::abs(geom::norm(geom::Vec3d{p[0], p[1], p[2]} - centre) - radius));
    CHECK(worst < 0.6);
}
