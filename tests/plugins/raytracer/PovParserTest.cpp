// The POV-Ray subset (docs/raytracer-pov-subset.md): each construct translates to the expected JSON
// objects, transforms and materials; a .pov scene and its JSON twin render to identical pixels;
// faults are reported at their line:column, and the CLI refuses them with exit 3 and no output.
#include <catch2/catch.hpp>

#include <fstream>

#include <nlohmann/json.hpp>

#include "PovParser.h"
#include "RunProcess.h"
#include "SceneJson.h"
#include "TempDir.h"

using nlohmann::json;
using namespace isolab;
using namespace isolab::raytracer;

namespace {

json translated(const std::string& text) {
    auto r = translatePov(text);
    INFO((r ? std::string() : r.diagnostics().front().text()));
    REQUIRE(r);
    return r->scene;
}

/// The first diagnostic's "location: message" for a scene that must fail.
std::string fault(const std::string& text) {
    auto r = parseScenePov(text, ".");
    REQUIRE_FALSE(r);
    return r.diagnostics().front().text();
}

json black(json extra = json::object()) {
    json m = {{"colour", {0, 0, 0}}};
    for (const auto& [k, v] : extra.items()) m[k] = v;
    return m;
}

}  // namespace

TEST_CASE("pov: primitives translate with POV-Ray's argument order", "[raytracer][pov]") {
    const json s = translated(R"(
        sphere { <1, 2, 3>, 0.5 }
        plane { <0, 1, 0>, -1 }
        box { <1, 1, 1>, <-1, 0, 2> }
        cylinder { <0, 0, 0>, <0, 2, 0>, 0.3 open }
        cone { <0, 0, 0>, 1, <0, 1, 0>, 0 }
        torus { 2, 0.25 }
        disc { <0, 0, 0>, <0, 0, 1>, 1, 0.5 }
        polygon { 5, <0, 0>, <1, 0>, <1, 1>, <0, 1>, <0, 0> }
    )");
    const json& o = s["objects"];
    REQUIRE(o.size() == 8);
    CHECK(o[0] == json({{"type", "sphere"}, {"centre", {1, 2, 3}}, {"radius", 0.5}, {"material", black()}}));
    CHECK(o[1]["type"] == "plane");
    CHECK(o[1]["normal"] == json({0, 1, 0}));
    CHECK(o[1]["distance"] == -1);
    CHECK(o[2]["min"] == json({-1, 0, 1}));
    CHECK(o[2]["max"] == json({1, 1, 2}));
    CHECK(o[3]["base"] == json({0, 0, 0}));
    CHECK(o[3]["cap"] == json({0, 2, 0}));
    CHECK(o[3]["radius"] == 0.3);
    CHECK(o[3]["open"] == true);
    CHECK(o[4]["base_radius"] == 1);
    CHECK(o[4]["cap_radius"] == 0);
    CHECK_FALSE(o[4].contains("open"));
    CHECK(o[5]["major_radius"] == 2);
    CHECK(o[5]["minor_radius"] == 0.25);
    CHECK(o[6]["normal"] == json({0, 0, 1}));
    CHECK(o[6]["hole_radius"] == 0.5);
    CHECK(o[7]["points"] == json({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));  // the closing point dropped
    REQUIRE(parseScenePov("camera { location <0, 0, -5> } sphere { 0, 1 } torus { 2, 0.25 } polygon { 3, <0,0,0>, <1,0,0>, <0,1,0> }", "."));
}

TEST_CASE("pov: transforms keep their order, CSG nests and merge stays a merge", "[raytracer][pov]") {
    const json s = translated(R"(
        difference {
          sphere { <0, 0, 0>, 1 }
          merge { box { <-2, -0.2, -2>, <2, 0.2, 2> } cylinder { <0, -2, 0>, <0, 2, 0>, 0.3 } }
          rotate <10, 20, 30> translate <1, 0, 0>
        }
        union { sphere { <0, 0, 0>, 1 } scale 2 }
    )");
    const json& d = s["objects"][0];
    CHECK(d["type"] == "difference");
    REQUIRE(d["children"].size() == 2);
    CHECK(d["children"][1]["type"] == "merge");
    CHECK(d["children"][1]["children"].size() == 2);
    CHECK(d["transform"] == json::parse(R"([{"rotate": [10, 20, 30]}, {"translate": [1, 0, 0]}])"));
    CHECK_FALSE(d.contains("material"));
    // a one-object union is that object, with the union's transform after its own
    const json& u = s["objects"][1];
    CHECK(u["type"] == "sphere");
    CHECK(u["transform"] == json::parse(R"([{"scale": [2, 2, 2]}])"));
}

TEST_CASE("pov: pigment, finish and interior make the material, a CSG parent's items reach children", "[raytracer][pov]") {
    const json s = translated(R"(
        sphere { 0, 1
          pigment { color rgbf <1, 0.5, 0.25, 0.4> }
          finish { ambient 0.2 diffuse 0.7 phong 0.9 phong_size 60 reflection 0.3 }
          interior { ior 1.5 } }
        sphere { 0, 1 pigment { color red 1 green 0.5 } finish { specular 0.6 roughness 0.02 } }
        union {
          sphere { 0, 1 pigment { rgb <0, 1, 0> } }
          sphere { x, 1 }
          pigment { color rgb 1 } finish { ambient 0.5 } }
    )");
    const json& o = s["objects"];
    CHECK(o[0]["material"] == json({{"colour", {1, 0.5, 0.25}}, {"transmit", 0.4}, {"filter", 0.4}, {"ambient", 0.2}, {"diffuse", 0.7}, {"phong", 0.9},
                                    {"phong_size", 60}, {"reflection", 0.3}, {"ior", 1.5}}));
    CHECK(o[1]["material"] == json({{"colour", {1, 0.5, 0}}, {"transmit", 0}, {"specular", 0.6}, {"roughness", 0.02}}));
    const json& c = o[2]["children"];
    CHECK(c[0]["material"] == json({{"colour", {0, 1, 0}}, {"transmit", 0}, {"ambient", 0.5}}));  // its own pigment wins
    CHECK(c[1]["material"] == json({{"colour", {1, 1, 1}}, {"transmit", 0}, {"ambient", 0.5}}));
    CHECK(c[1]["centre"] == json({1, 0, 0}));
}

TEST_CASE("pov: #declare of numbers, vectors, colours and objects, with arithmetic", "[raytracer][pov]") {
    const json s = translated(R"(
        #version 3.7;
        #declare R = 0.5 * (1 + 1) / 4;   // 0.25
        #declare C = <1, 2, 3> * 2 - <0, 1, 0>;
        #declare Red = color rgb <1, 0, 0>;
        #declare Ball = sphere { C, R * 4 pigment { Red } }
        /* a /* nested */ comment */
        object { Ball translate -y*2 }
        object { Ball pigment { color Red * 0.5 } }
    )");
    const json& o = s["objects"];
    REQUIRE(o.size() == 2);
    CHECK(o[0]["centre"] == json({2, 3, 6}));
    CHECK(o[0]["radius"] == 1);
    CHECK(o[0]["material"]["colour"] == json({1, 0, 0}));
    CHECK(o[0]["transform"] == json::parse(R"([{"translate": [0, -2, 0]}])"));
    CHECK(o[1]["material"]["colour"] == json({0.5, 0, 0}));
    CHECK_FALSE(o[1].contains("transform"));  // the declaration is not changed by its use
}

TEST_CASE("pov: camera, lights and global settings", "[raytracer][pov]") {
    json s = translated(R"(
        global_settings { assumed_gamma 1.0 max_trace_level 7 }
        background { color rgb <0, 0, 1> }
        camera { location <0, 2, -6> look_at <0, 0, 0> angle 50 up <0, 1, 0> right <1.33, 0, 0> }
        light_source { <5, 10, -5> color rgb <1, 0.9, 0.8> }
        light_source { <0, 1, 0>, color rgb 0.5 }
    )");
    CHECK(s["camera"] == json({{"location", {0, 2, -6}}, {"look_at", {0, 0, 0}}, {"angle", 50}, {"up", {0, 1, 0}}}));
    CHECK(s["max_trace_level"] == 7);
    CHECK(s["background"] == json({0, 0, 1}));
    REQUIRE(s["lights"].size() == 2);
    CHECK(s["lights"][0] == json({{"location", {5, 10, -5}}, {"colour", {1, 0.9, 0.8}}}));
    CHECK(s["lights"][1]["colour"] == json({0.5, 0.5, 0.5}));
    // POV-Ray's default camera: at the origin looking along +z, right <1.33, 0, 0>: 2·atan(1.33/2) = 67.25° wide
    s = translated("sphere { <0, 0, 5>, 1 }");
    CHECK(s["camera"]["location"] == json({0, 0, 0}));
    CHECK(s["camera"]["look_at"] == json({0, 0, 1}));
    CHECK(s["camera"]["angle"].get<double>() == Approx(67.25).margin(0.01));
    // Without look_at it looks along +z from its location; with look_at up's direction is ignored
    // (POV-Ray rolls by sky, y), without look_at it is kept.
    s = translated("camera { location <1, 2, -6> up <0.6, 0.8, 0> }");
    CHECK(s["camera"]["look_at"] == json({1, 2, -5}));
    CHECK(s["camera"]["up"] == json({0.6, 0.8, 0}));
    s = translated("camera { location <1, 2, -6> look_at 0 up <0.6, 0.8, 0> }");
    CHECK(s["camera"]["up"] == json({0, 1, 0}));
}

TEST_CASE("pov: a .pov scene and its JSON twin render identical pixels", "[raytracer][pov]") {
    const std::string pov = R"(
        global_settings { max_trace_level 4 }
        camera { location <0, 2, -6> look_at <0, 0, 0> angle 50 }
        light_source { <5, 10, -5> color rgb <1, 1, 1> }
        plane { y, -1 pigment { color rgb <0.8, 0.8, 0.8> } finish { reflection 0.2 } }
        difference {
          sphere { 0, 1 pigment { color rgb <1, 0.2, 0.2> } finish { phong 0.8 } }
          cylinder { <0, 0, -2>, <0, 0, 2>, 0.4 pigment { color rgb 1 } }
        }
        torus { 1.5, 0.2 rotate <20, 0, 0> pigment { color rgb <0.2, 0.2, 1> } }
        cone { <-2, -1, 0>, 0.5, <-2, 0.5, 0>, 0.1 open pigment { color rgb <0, 1, 0> } }
        disc { <2, 0, 0>, <0, 0, -1>, 0.6, 0.2 pigment { color rgb <1, 1, 0> } }
    )";
    const std::string js = R"({
      "max_trace_level": 4,
      "camera": {"location": [0, 2, -6], "look_at": [0, 0, 0], "angle": 50},
      "lights": [{"location": [5, 10, -5], "colour": [1, 1, 1]}],
      "objects": [
        {"type": "plane", "normal": [0, 1, 0], "distance": -1, "material": {"colour": [0.8, 0.8, 0.8], "reflection": 0.2}},
        {"type": "difference", "children": [
          {"type": "sphere", "radius": 1, "material": {"colour": [1, 0.2, 0.2], "phong": 0.8}},
          {"type": "cylinder", "base": [0, 0, -2], "cap": [0, 0, 2], "radius": 0.4}]},
        {"type": "torus", "major_radius": 1.5, "minor_radius": 0.2, "transform": [{"rotate": [20, 0, 0]}], "material": {"colour": [0.2, 0.2, 1]}},
        {"type": "cone", "base": [-2, -1, 0], "base_radius": 0.5, "cap": [-2, 0.5, 0], "cap_radius": 0.1, "open": true, "material": {"colour": [0, 1, 0]}},
        {"type": "disc", "centre": [2, 0, 0], "normal": [0, 0, -1], "radius": 0.6, "hole_radius": 0.2, "material": {"colour": [1, 1, 0]}}]})";
    auto a = parseScenePov(pov, ".");
    INFO((a ? std::string() : a.diagnostics().front().text()));
    REQUIRE(a);
    auto b = parseSceneJson(js, ".");
    REQUIRE(b);
    RenderOptions options;
    options.width = 40;
    options.height = 30;
    options.threads = 1;
    RenderStats sa, sb;
    const Image ia = render(**a, options, sa), ib = render(**b, options, sb);
    REQUIRE(ia.pixels.size() == ib.pixels.size());
    int differing = 0, lit = 0;
    for (std::size_t i = 0; i < ia.pixels.size(); ++i) {
        const Rgb& p = ia.pixels[i];
        const Rgb& q = ib.pixels[i];
        differing += (p.r != q.r || p.g != q.g || p.b != q.b) ? 1 : 0;
        lit += (p.r + p.g + p.b > 0) ? 1 : 0;
    }
    CHECK(differing == 0);
    CHECK(lit > 100);
    CHECK(sa.rays == sb.rays);
}

TEST_CASE("pov: faults are reported at their line and column", "[raytracer][pov]") {
    CHECK(fault("sphere { 0, 1\n    texture { pigment { color rgb 1 } } }") ==
          "2:5: 'texture' is not supported (supported: translate, rotate, scale, pigment, finish, interior)");
    CHECK(fault("camera { location <0,0,-5> }\nblob { }").rfind("2:1: 'blob' is not supported (supported: camera,", 0) == 0);
    CHECK(fault("camera { location <0,0,-5> fisheye }") == "1:28: 'fisheye' is not supported (supported: location, look_at, angle, right, up)");
    CHECK(fault("sphere { 0, 1 finish { brilliance 2 } }").rfind("1:24: 'brilliance' is not supported", 0) == 0);
    CHECK(fault("sphere { 0, 1 finish { roughness 0 } }") == "1:24: roughness must be > 0");
    CHECK(fault("sphere { 0, 1 pigment { checker } }").rfind("1:25: 'checker' is not supported (supported: color rgb", 0) == 0);
    CHECK(fault("box { <0,0,0>, <1,1,1> open }").rfind("1:24: 'open' is not supported", 0) == 0);
    CHECK(fault("#include \"colors.inc\"").rfind("1:1: '#include' is not supported", 0) == 0);
    // the lexer
    CHECK(fault("sphere { 0, 1 }\n  /* never closed") == "2:3: unterminated /* comment");
    CHECK(fault("#declare S = \"abc") == "1:14: unterminated string");
    CHECK(fault("sphere { 0, 1 } @") == "1:17: unexpected character '@'");
    // syntax: braces and argument counts
    CHECK(fault("sphere { 0, 1") == "1:1: 'sphere' is not closed: '}' missing");
    CHECK(fault("sphere { 0, 1 } }") == "1:17: expected a statement, found '}'");
    CHECK(fault("sphere { <0, 0, 0> }") == "1:20: expected ',' between the arguments of 'sphere', found '}'");
    CHECK(fault("sphere { <0, 0>, 1 }") == "1:10: the sphere centre must be a 3-component vector <x, y, z>");
    CHECK(fault("cone { <0,0,0>, 1, <0,1,0> }") == "1:28: expected ',' between the arguments of 'cone', found '}'");
    CHECK(fault("polygon { 4, <0,0>, <1,0>, <1,1> }") == "1:34: expected ',' before polygon point 4 of 4, found '}'");
    CHECK(fault("sphere { (1 + 2, 1 }") == "1:16: expected ')' to close '(', found ','");
    CHECK(fault("difference { sphere { 0, 1 } }") == "1:1: 'difference' needs at least two objects");
    // identifiers
    CHECK(fault("sphere { 0, Radius }") == "1:13: undeclared identifier 'Radius'");
    CHECK(fault("object { Ball }") == "1:10: undeclared identifier 'Ball'");
    CHECK(fault("#declare R = 1;\nobject { R }") == "2:10: 'R' is not an object");
    CHECK(fault("global_settings { assumed_gamma 2.2 }").rfind("1:19: only assumed_gamma 1.0", 0) == 0);
    // the JSON reader's checks, reported at the POV object
    CHECK(fault("camera { location <0,0,-5> }\n\n  sphere { 0, -1 }") == "3:3: radius: must be > 0.000000");
    CHECK(fault("union { sphere { 0, 1 } disc { 0, y, 1 } }") == "1:25: type: a CSG operand must be a solid (not a disc, polygon or open surface)");
}

TEST_CASE("render verb: a .pov scene renders, a faulty one exits 3 with its line:column and no PNG", "[raytracer][pov][cli]") {
    test::TempDir dir;
    const auto good = dir / "scene.pov";
    std::ofstream(good) << "camera { location <0, 0, -6> look_at 0 angle 40 }\nbackground { color rgb <0, 0, 1> }\n"
                           "sphere { 0, 1.2 pigment { color rgb <1, 0, 0> } finish { ambient 1 diffuse 0 } }\n";
    const auto out = dir / "out.png";
    const std::vector<std::pair<std::string, std::string>> env{{"ISOLAB_PLUGIN_PATH", ISOLAB_RAYTRACER_PLUGIN_DIR}};
    auto r = test::runProcess(ISOLAB_CLI, {"render", good.string(), "-o", out.string(), "--width", "24", "--height", "16", "--threads", "1"}, env);
    INFO(r.out << r.err);
    CHECK(r.status == 0);
    CHECK(std::filesystem::exists(out));

    const auto bad = dir / "bad.pov";
    std::ofstream(bad) << "camera { location <0, 0, -6> }\nsphere { 0, 1\n    texture { } }\n";
    const auto badOut = dir / "bad.png";
    r = test::runProcess(ISOLAB_CLI, {"render", bad.string(), "-o", badOut.string(), "--width", "24", "--height", "16"}, env);
    INFO(r.out << r.err);
    CHECK(r.status == 3);
    CHECK((r.out + r.err).find(bad.string() + ":3:5: 'texture' is not supported") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(badOut));
}
