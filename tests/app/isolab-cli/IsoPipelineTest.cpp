// isolab-cli iso beyond the basics: out-of-core streaming gives the in-memory result, and the
// post-processing options keep the mesh watertight with the sphere's volume.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include <sstream>

#include "RunProcess.h"
#include "TestSupport.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using nlohmann::json;

namespace {
/// Runs isolab-cli with the words of `args`; parses stdout as JSON into `out` when given.
int runCli(const std::string& args, json* out) {
    std::vector<std::string> words;
    std::istringstream in(args);
    for (std::string w; in >> w;) words.push_back(w);
    const auto r = test::runProcess(ISOLAB_CLI, words);
    if (out && r.status == 0) *out = json::parse(r.out);
    return r.status;
}
}  // namespace

TEST_CASE("isolab-cli iso: a volume over --max-memory is streamed with the in-memory result", "[cli]") {
    test::TempDir dir;
    auto v = volume::Volume::allocate({150, 140, 60}, volume::ScalarType::Int16);  // 2.4 MiB
    REQUIRE(v);
    v->geometry.spacingMm = {0.6, 0.7, 2.5};
    v->geometry.originMm = {-45, -49, -75};
    test::fillFromPatient<int16_t>(*v, [](const geom::Vec3d& p) { return test::smoothSphere(p, {0, 0, 0}, 15, 3.75); });
    const auto path = dir / "sphere.nii";
    REQUIRE(volume::writeVolume(*v, path));

    // Both methods, the default (MC33) first: the streamed surface is the in-memory one of that method.
    for (const std::string method : {"", "mc33", "mc"}) {
        CAPTURE(method);
        const std::string flag = method.empty() ? "" : " --method " + method;
        json inCore, streamed;
        REQUIRE(runCli("iso " + path.string() + " --level 500" + flag, &inCore) == 0);
        REQUIRE(runCli("iso " + path.string() + " --level 500" + flag + " --max-memory 1500K", &streamed) == 0);
        CHECK(inCore["streamed"] == false);
        CHECK(streamed["streamed"] == true);
        CHECK(streamed["method"] == (method.empty() ? "mc33" : method));
        CHECK(streamed["method"] == inCore["method"]);
        CHECK(streamed["triangles"] == inCore["triangles"]);
        CHECK(streamed["vertices"] == inCore["vertices"]);
        CHECK(streamed["watertight"] == true);
        CHECK(streamed["area_mm2"].get<double>() == Approx(inCore["area_mm2"].get<double>()).epsilon(1e-6));
        CHECK(streamed["volume_mm3"].get<double>() == Approx(inCore["volume_mm3"].get<double>()).epsilon(1e-6));
    }
    // Too small even for one slab: a message, exit 3.
    CHECK(runCli("iso " + path.string() + " --level 500 --max-memory 10K", nullptr) == 3);
}

TEST_CASE("isolab-cli iso: --largest, --smooth and --decimate keep a watertight sphere", "[cli]") {
    test::TempDir dir;
    auto v = volume::Volume::allocate({70, 60, 50}, volume::ScalarType::Float32);
    REQUIRE(v);
    v->geometry.spacingMm = {1, 1, 1};
    // A big sphere and a small one: --largest keeps the big one.
    test::fillFromPatient<float>(*v, [](const geom::Vec3d& p) {
        return std::max(test::smoothSphere(p, {25, 30, 25}, 16, 1.5), test::smoothSphere(p, {58, 30, 25}, 5, 1.5));
    });
    const auto path = dir / "two.nrrd";
    REQUIRE(volume::writeVolume(*v, path));
    const double bigVolume = 4.0 / 3.0 * geom::kPi * 16 * 16 * 16;
    json plain, processed;
    REQUIRE(runCli("iso " + path.string() + " --level 500", &plain) == 0);
    CHECK(plain["components"] == 2);
    const auto out = dir / "processed.ply";
    REQUIRE(runCli("iso " + path.string() + " --level 500 --largest --smooth 10 --decimate 0.25 -o " + out.string(), &processed) == 0);
    CHECK(processed["components"] == 1);
    CHECK(processed["watertight"] == true);
    CHECK(processed["manifold"] == true);
    CHECK(processed["triangles"].get<double>() <= 0.26 * plain["triangles"].get<double>());
    CHECK(processed["volume_mm3"].get<double>() == Approx(bigVolume).epsilon(0.02));
    CHECK(processed["postprocess"].size() == 3);
    json bad;
    CHECK(runCli("iso " + path.string() + " --level 500 --decimate 0", nullptr) == 2);
    CHECK(runCli("iso " + path.string() + " --level 500 --smooth -1", nullptr) == 2);
    CHECK(runCli("iso " + path.string() + " --level 500 --method flying", nullptr) == 2);
}
