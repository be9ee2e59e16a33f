// plugins/shared: the one spec reader (JSON pointers in every message, unknown keys refused) and the
// one transform dialect (every form places a point where the transforms it means do; the old
// variants still read; malformed transforms fail at the pointer of the bad value).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "isolab/spec/SpecReader.h"
#include "isolab/spec/SpecTransform.h"

using namespace isolab;
using nlohmann::json;

namespace {

geom::Point3 place(const std::string& transform, geom::Point3 p = {1, 2, 3}) {
    return spec::readTransform(json::parse(transform), "/transform")(p);
}

void checkNear(const geom::Point3& a, const geom::Point3& b) {
    CAPTURE(a.x, a.y, a.z, b.x, b.y, b.z);
    CHECK(std::abs(a.x - b.x) < 1e-12);
    CHECK(std::abs(a.y - b.y) < 1e-12);
    CHECK(std::abs(a.z - b.z) < 1e-12);
}

std::string errorOf(const std::string& transform) {
    try {
        spec::readTransform(json::parse(transform), "/objects/0/transform");
    } catch (const spec::SpecError& e) {
        return spec::displayPath(e.path) + ": " + e.message;
    }
    return "no error";
}

}  // namespace

TEST_CASE("spec reader: errors name the JSON pointer of the value, escaped", "[plugins][spec]") {
    const json j = json::parse(R"({"operands": [{}, {}, {"radius": -1}], "a/b": {"c~d": "x"}, "extra": 1})");
    try {
        spec::ObjectReader r(j.at("/operands/2"_json_pointer), "/operands/2");
        r.number("radius", std::nullopt, spec::Range::positive());
        FAIL("no error");
    } catch (const spec::SpecError& e) {
        CHECK(spec::specDiagnostic("spec.json", e).text() == "spec.json: /operands/2/radius: must be positive (got -1)");
    }
    try {
        spec::ObjectReader r(j.at("a/b"), spec::childPath("", "a/b"));
        r.number("c~d");
        FAIL("no error");
    } catch (const spec::SpecError& e) {
        CHECK(e.path == "/a~1b/c~0d");
        CHECK(e.message == "must be a number, not a string");
        CHECK(j.at(json::json_pointer(e.path)) == "x");  // the pointer finds the value
    }
    try {
        spec::ObjectReader r(j, "");
        r.has("operands");
        r.has("a/b");
        r.finish();
        FAIL("no error");
    } catch (const spec::SpecError& e) {
        CHECK(e.path == "/extra");
        CHECK_THAT(e.message, Catch::StartsWith("unknown key"));
    }
    try {
        spec::ObjectReader r(json::parse(R"({"center": [0, 0, 0]})"), "/sources/0");
        r.allowOnly({"centre", "radius"});
        FAIL("no error");
    } catch (const spec::SpecError& e) {
        CHECK(e.path == "/sources/0/center");
        CHECK_THAT(e.message, Catch::Contains("did you mean \"centre\"?"));
    }
    try {
        spec::ObjectReader r(json::array(), "");
        FAIL("no error");
    } catch (const spec::SpecError& e) {
        CHECK(spec::specDiagnostic("spec.json", e).text() == "spec.json: /: must be an object, not an array");
    }
}

TEST_CASE("spec transform: scale, then rotate, then translate, arrays apply the first first", "[plugins][spec]") {
    // (1, 2, 3) scaled by 2 is (2, 4, 6); 90 degrees about +z gives (-4, 2, 6); then + (10, 0, 0).
    const geom::Point3 expected{6, 2, 6};
    checkNear(place(R"({"scale": 2, "rotate": {"axis": [0, 0, 1], "angle_deg": 90}, "translate": [10, 0, 0]})"), expected);
    checkNear(place(R"({"translate": [10, 0, 0], "scale": [2, 2, 2], "rotate": [0, 0, 90]})"), expected);  // key order is not order
    checkNear(place(R"([{"scale": 2}, {"rotate": [0, 0, 90]}, {"translate": [10, 0, 0]}])"), expected);
    checkNear(place(R"({"matrix": [0, -2, 0, 10,  2, 0, 0, 0,  0, 0, 2, 0,  0, 0, 0, 1]})"), expected);
    // An array in another order means another placement: translate first, then rotate.
    checkNear(place(R"([{"translate": [10, 0, 0]}, {"rotate": [0, 0, 90]}])"), {-2, 11, 3});
    // Euler angles: about x first, then y, then z (fixed axes).
    checkNear(place(R"({"rotate": [90, 90, 0]})", {0, 1, 0}), {1, 0, 0});
    checkNear(place(R"({})"), {1, 2, 3});
    checkNear(place(R"([])"), {1, 2, 3});
}

TEST_CASE("spec transform: the old variants still read", "[plugins][spec]") {
    // The CSG spec's list of axis-angle rotations (first acts first), and the JSON scene's 12-number matrix.
    checkNear(place(R"({"rotate": [{"axis": [1, 0, 0], "angle_deg": 90}, {"axis": [0, 1, 0], "angle_deg": 90}]})", {0, 1, 0}), {1, 0, 0});
    checkNear(place(R"([{"matrix": [1, 0, 0, 5,  0, 1, 0, 6,  0, 0, 1, 7]}])"), {6, 8, 10});
}

TEST_CASE("spec transform: malformed transforms fail at the pointer of the bad value", "[plugins][spec]") {
    CHECK(errorOf(R"({"scale": 0})") == "/objects/0/transform/scale: factors must not be zero");
    CHECK(errorOf(R"([{"scale": [1, 0, 1]}])") == "/objects/0/transform/0/scale: factors must not be zero");
    CHECK_THAT(errorOf(R"({"rotate": {"axis": [0, 0, 1]}})"), Catch::StartsWith("/objects/0/transform/rotate: missing required key \"angle_deg\""));
    CHECK(errorOf(R"({"rotate": {"axis": [0, 0, 0], "angle_deg": 5}})") == "/objects/0/transform/rotate/axis: must not be the zero vector");
    CHECK_THAT(errorOf(R"({"rotate": 90})"), Catch::StartsWith("/objects/0/transform/rotate: must be {\"axis\""));
    CHECK(errorOf(R"({"rotate": [0, 90]})") == "/objects/0/transform/rotate: must have 3 numbers (got 2)");
    CHECK(errorOf(R"({"translate": [0, "x", 0]})") == "/objects/0/transform/translate/1: must be a number, not a string");
    CHECK_THAT(errorOf(R"({"shear": 1})"), Catch::StartsWith("/objects/0/transform/shear: unknown key"));
    CHECK_THAT(errorOf(R"({"matrix": [1, 0, 0, 0]})"), Catch::StartsWith("/objects/0/transform/matrix: must be 16 numbers"));
    CHECK(errorOf(R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]})") ==
          "/objects/0/transform/matrix/12: the last row must be 0, 0, 0, 1 (an affine transform)");
    CHECK(errorOf(R"({"matrix": [1,0,0,0, 0,0,0,0, 0,0,1,0, 0,0,0,1]})") == "/objects/0/transform/matrix: is singular (no inverse)");
    CHECK_THAT(errorOf(R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], "translate": [1, 0, 0]})"),
               Catch::StartsWith("/objects/0/transform/matrix: cannot be combined"));
    CHECK_THAT(errorOf(R"([{"translate": [1, 0, 0]}, "identity"])"), Catch::StartsWith("/objects/0/transform/1: must be an object"));
    CHECK_THAT(errorOf(R"("identity")"), Catch::StartsWith("/objects/0/transform: must be an object"));
    const auto r = spec::parseTransform(json::parse(R"({"scale": 0})"), "");
    REQUIRE_FALSE(r);
    CHECK(r.diagnostics().front().location == "/scale");
}
