// isolab-cli render (the real binary, the raytracer plugin loaded like a user's): a JSON scene to a
// PNG of the requested size, the object's colour at the centre and the background in the corner,
// the report's figures, and strict scene validation with JSON paths.
#include <catch2/catch.hpp>

#include <fstream>

#include <nlohmann/json.hpp>

#include "RunProcess.h"
#include "SceneJson.h"
#include "TempDir.h"
#include "isolab/geom/PngFile.h"

using nlohmann::json;
using namespace isolab;

namespace {

const char* kScene = R"({
  "camera": {"location": [0, 0, -6], "look_at": [0, 0, 0], "angle": 40},
  "background": [0, 0, 1],
  "lights": [{"location": [0, 0, -10]}],
  "objects": [
    {"type": "difference", "children": [
      {"type": "sphere", "radius": 1.2, "material": {"colour": [1, 0, 0], "ambient": 1, "diffuse": 0}},
      {"type": "box", "min": [-3, 1, -3], "max": [3, 3, 3]}]},
    {"type": "torus", "major_radius": 2, "minor_radius": 0.2, "transform": [{"rotate": [90, 0, 0]}, {"translate": [0, 0, 2]}]}
  ]
})";

}  // namespace

TEST_CASE("render verb: writes the PNG at the requested size with the object at the centre", "[raytracer][cli]") {
    test::TempDir dir;
    const auto scenePath = dir / "scene.json";
    std::ofstream(scenePath) << kScene;
    const auto out = dir / "out.png";
    const auto r = test::runProcess(ISOLAB_CLI, {"render", scenePath.string(), "-o", out.string(), "--width", "48", "--height", "32", "--aa", "2", "--threads", "2"},
                                    {{"ISOLAB_PLUGIN_PATH", ISOLAB_RAYTRACER_PLUGIN_DIR}});
    INFO(r.out << r.err);
    REQUIRE(r.status == 0);
    const json report = json::parse(r.out);
    CHECK(report["rays"].get<std::int64_t>() >= 48 * 32 * 4);
    CHECK(report["seconds"].get<double>() > 0);
    CHECK(report["mrays_per_s"].get<double>() > 0);
    REQUIRE(std::filesystem::exists(out));
    const auto png = geom::readPng(out);
    REQUIRE(png);
    REQUIRE(png->channels == 3);
    REQUIRE(png->width == 48);
    REQUIRE(png->height == 32);
    auto pixel = [&](int x, int y) {
        const std::uint8_t* p = png->at(x, y);
        return std::array<int, 3>{p[0], p[1], p[2]};
    };
    CHECK(pixel(24, 16) == std::array<int, 3>{255, 0, 0});  // ambient 1, red: exact after sRGB
    CHECK(pixel(0, 0) == std::array<int, 3>{0, 0, 255});
}

TEST_CASE("scene json: invalid scenes are rejected with the JSON path of the fault", "[raytracer][scene]") {
    auto bad = [](const std::string& text) { return raytracer::parseSceneJson(text, "."); };
    const std::string cam = R"("camera": {"location": [0, 0, -5]})";
    auto r = bad("{" + cam + R"(, "objects": [{"type": "sphere", "radius": -1}]})");
    REQUIRE_FALSE(r);
    CHECK(r.diagnostics().front().location == "/objects/0/radius");
    r = bad("{" + cam + R"(, "objects": [{"type": "sphere", "radius": 1, "colour": [1, 0, 0]}]})");
    REQUIRE_FALSE(r);
    CHECK(r.diagnostics().front().location == "/objects/0/colour");
    r = bad("{" + cam + R"(, "objects": [{"type": "union", "children": [{"type": "sphere", "radius": 1}, {"type": "disc", "radius": 1}]}]})");
    REQUIRE_FALSE(r);
    CHECK(r.diagnostics().front().location == "/objects/0/children/1/type");
    r = bad("{" + cam + R"(, "objects": [{"type": "teapot"}]})");
    REQUIRE_FALSE(r);
    CHECK(r.diagnostics().front().location == "/objects/0/type");
    r = bad("{" + cam + R"(, "objects": [{"type": "sphere", "radius": 1, "transform": [{"scale": [1, 0, 1]}]}]})");
    REQUIRE_FALSE(r);
    CHECK(r.diagnostics().front().location == "/objects/0/transform/0/scale");
    CHECK(bad("{" + cam + R"(, "objects": [{"type": "cone", "base": [0,0,0], "cap": [0,1,0], "base_radius": 1, "cap_radius": 0}]})"));
}
