// data-synth: Shepp–Logan head and CT torso, their values, layout and truth.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "SynthTestUtil.h"
#include "isolab/synth/Phantom.h"

using namespace isolab;
using namespace isolab::synth;
using synthtest::expectedValue;
using synthtest::shapeFromTruth;

namespace {

const StructureTruth& structure(const Truth& t, const std::string& name) {
    for (const auto& s : t.structures)
        if (s.name == name) return s;
    FAIL("no structure " << name);
    return t.structures.front();
}

double valueAt(const Phantom& p, const Vec3d& x) {
    const Vec3d v = p.volume.geometry.voxelFromPatient(x);
    return p.volume.value(std::lround(v.x), std::lround(v.y), std::lround(v.z));
}

}  // namespace

TEST_CASE("shepp-logan: the standard ellipsoids with modified contrast", "[synth][shepp-logan]") {
    PhantomOptions o;
    o.dims = {128, 128, 96};
    o.spacingMm = {1, 1, 1.5};
    auto p = sheppLogan3d(o);
    REQUIRE(p);
    const Truth& t = p->truth;
    REQUIRE(t.structures.size() == 10);
    CHECK(p->suggestedLevel == 100);
    const double sxy = 63.5, sz = 0.5 * 95 * 1.5;
    const auto& skull = structure(t, "skull");
    CHECK(synthtest::vec(synthtest::parameter(skull, "radii_mm")).y == Approx(0.92 * sxy));
    CHECK(synthtest::vec(synthtest::parameter(skull, "radii_mm")).z == Approx(0.90 * sz));
    CHECK(valueAt(*p, {0, 0, 0}) == 200);                                    // brain
    CHECK(valueAt(*p, {0, -0.35 * sxy, -0.25 * sz}) == 400);                 // ellipsoid 4, anterior
    CHECK(valueAt(*p, {-0.22 * sxy, 0, -0.25 * sz}) == 0);                   // ventricle on the right
    CHECK(valueAt(*p, {0, 0.65 * sxy, 0}) == 200);                           // posterior brain, above 6 and 7
    CHECK(valueAt(*p, {0, 0, 0.98 * sz}) == 0);                              // above the head
    const double vHead = structure(t, "skull").volumeMm3;
    CHECK(t.volumeMm3 == Approx(vHead - structure(t, "ventricle_left").volumeMm3 - structure(t, "ventricle_right").volumeMm3 -
                                structure(t, "ellipsoid_9").volumeMm3));
    CHECK(structure(t, "brain").level == 600);
    CHECK(structure(t, "ventricle_left").level == 100);
    // Spot checks against the layered analytic function.
    std::mt19937 rng(5);
    for (int n = 0; n < 200; ++n) {
        const int64_t i = rng() % 128, j = rng() % 128, k = rng() % 96;
        const Vec3d x = p->volume.geometry.patientFromVoxel(double(i), double(j), double(k));
        CHECK(p->volume.value(i, j, k) == Approx(expectedValue(t, x)).margin(0.5));
    }
}

TEST_CASE("ct-torso: HU of each tissue at its centre", "[synth][ct-torso]") {
    PhantomOptions o = defaultOptions("ct-torso");
    o.contrast = GENERATE(false, true);
    auto p = ctTorso(o);
    REQUIRE(p);
    const Truth& t = p->truth;
    CHECK(p->volume.scalarType() == volume::ScalarType::Int16);
    CHECK(p->suggestedLevel == -550);
    CHECK(p->volume.value(0, 0, 0) == -1000);
    CHECK(valueAt(*p, synthtest::vec(synthtest::parameter(structure(t, "lung_left"), "centre_lps_mm"))) == -850);
    CHECK(valueAt(*p, synthtest::vec(synthtest::parameter(structure(t, "lung_right"), "centre_lps_mm"))) == -850);
    CHECK(valueAt(*p, synthtest::vec(synthtest::parameter(structure(t, "vertebra_1"), "centre_lps_mm"))) == 700);
    CHECK(valueAt(*p, synthtest::vec(synthtest::parameter(structure(t, "sternum"), "centre_lps_mm"))) == 800);
    CHECK(valueAt(*p, synthtest::vec(synthtest::parameter(structure(t, "heart"), "centre_lps_mm"))) == (o.contrast ? 300 : 40));
    CHECK(valueAt(*p, {0, 0, 0}) == 40);
    const auto& body = structure(t, "body");
    const double b = synthtest::parameter(body, "semi_axes_mm").at(1);
    CHECK(valueAt(*p, {0, -(b - 6 * (b / 125)), 0}) == -100);  // in the fat layer, 12 mm thick
    CHECK(std::isnan(structure(t, "heart").level) == !o.contrast);
    CHECK(t.volumeMm3 == Approx(body.volumeMm3 - structure(t, "lung_left").volumeMm3 - structure(t, "lung_right").volumeMm3));
    CHECK(t.areaMm2 == Approx(body.areaMm2 + structure(t, "lung_left").areaMm2 + structure(t, "lung_right").areaMm2));
    CHECK(p->volume.range()[1] == 800);
    CHECK(p.diagnostics().empty());  // the body fits the grid
}

TEST_CASE("ct-torso: structures stay 2w apart and inside the soft tissue", "[synth][ct-torso]") {
    auto p = ctTorso(defaultOptions("ct-torso"));
    REQUIRE(p);
    const Truth& t = p->truth;
    const double w = t.edgeHalfWidthMm;
    CHECK(w == Approx(3.0));
    std::vector<Shape> inner;
    for (const auto& s : t.structures)
        if (s.name != "body" && s.name != "soft_tissue") inner.push_back(shapeFromTruth(s));
    CHECK(inner.size() > 20);
    const Shape soft = shapeFromTruth(structure(t, "soft_tissue"));
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> ux(-170, 170), uy(-125, 125), uz(-160, 160);
    int64_t crowded = 0, outside = 0, hits = 0;
    for (int n = 0; n < 400000; ++n) {
        const Vec3d x{ux(rng), uy(rng), uz(rng)};
        int near = 0;
        for (const Shape& s : inner)
            if (s.signedDistanceMm(x) < w) ++near;
        hits += near;
        if (near > 1) ++crowded;
        if (near > 0 && soft.signedDistanceMm(x) > -w) ++outside;
    }
    CHECK(hits > 10000);
    CHECK(crowded == 0);
    CHECK(outside == 0);
}

TEST_CASE("ct-torso: a tilted torso keeps the body inside the grid", "[synth][ct-torso][tilt]") {
    PhantomOptions o = defaultOptions("ct-torso");
    o.dims = {96, 96, 60};
    o.spacingMm = {4, 4, 5.3};
    o.tiltDegrees = 22;
    auto p = ctTorso(o);
    REQUIRE(p);
    CHECK(p.diagnostics().empty());
    std::mt19937 rng(1);
    for (int n = 0; n < 100; ++n) {
        const int64_t i = rng() % 96, j = rng() % 96, k = rng() % 60;
        const Vec3d x = p->volume.geometry.patientFromVoxel(double(i), double(j), double(k));
        CHECK(p->volume.value(i, j, k) == Approx(expectedValue(p->truth, x)).margin(0.5));
    }
}

TEST_CASE("ct-torso: 512x512x400 int16 is generated quickly", "[synth][ct-torso][.slow]") {
    PhantomOptions o = defaultOptions("ct-torso");
    o.dims = {512, 512, 400};
    o.spacingMm = {0.78, 0.78, 1.0};
    const auto start = std::chrono::steady_clock::now();
    auto p = ctTorso(o);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    REQUIRE(p);
    WARN("512x512x400 ct-torso in " << seconds << " s");
    CHECK(seconds < 60);
}

TEST_CASE("truth: JSON carries structures, object and geometry", "[synth][truth]") {
    PhantomOptions o;
    o.dims = {20, 20, 10};
    o.missingSlices = {4};
    o.tiltDegrees = 10;
    auto p = torus(o);
    REQUIRE(p);
    const auto j = nlohmann::json::parse(truthToJson(p->truth));
    CHECK(j["kind"] == "torus");
    CHECK(j["suggested_level"] == 500);
    CHECK(j["object"]["volume_mm3"].get<double>() == Approx(p->truth.volumeMm3));
    CHECK(j["structures"].size() == 1);
    CHECK(j["structures"][0]["parameters"]["major_radius_mm"].get<double>() > 0);
    CHECK(j["geometry"]["dims"][2] == 9);
    CHECK(j["geometry"]["full_dims"][2] == 10);
    CHECK(j["geometry"]["missing_slices"][0] == 4);
    CHECK(j["geometry"]["tilt_degrees"].get<double>() == Approx(10));
    CHECK(j["geometry"]["slice_positions_lps_mm"].size() == 9);
    auto torso = ctTorso([] { auto d = defaultOptions("ct-torso"); d.dims = {40, 40, 30}; d.spacingMm = {10, 10, 11}; return d; }());
    REQUIRE(torso);
    const auto tj = nlohmann::json::parse(truthToJson(torso->truth));
    bool heartNull = false;
    for (const auto& s : tj["structures"])
        if (s["name"] == "heart") heartNull = s["level"].is_null();
    CHECK(heartNull);
}

TEST_CASE("truthPathFor: beside the file, extension removed", "[synth][truth]") {
    CHECK(truthPathFor("out/ct.nii.gz") == std::filesystem::path("out/ct.truth.json"));
    CHECK(truthPathFor("a/b.nrrd") == std::filesystem::path("a/b.truth.json"));
    CHECK(truthPathFor("x.mhd") == std::filesystem::path("x.truth.json"));
    CHECK(truthPathFor("out/series/") == std::filesystem::path("out/series.truth.json"));
    CHECK(truthPathFor("out/series") == std::filesystem::path("out/series.truth.json"));
}
