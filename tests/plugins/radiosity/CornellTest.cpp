// The Cornell box (published geometry, reflectances from its measured spectra): energy balance in
// the closed box, the red and green walls' radiosity in the order of their reflectances, no light
// leaks under the blocks, the data-synth scene file made from the same data, and what the final
// gather renders.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "Bake.h"
#include "CornellBox.h"
#include "FinalGather.h"
#include "FormFactors.h"
#include "RadiosityModel.h"
#include "Solver.h"
#include "Visibility.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab;
using namespace isolab::radiosity;

namespace {

/// The mean radiosity of the named surface's elements, weighted by area.
Rgb surfaceMean(const Model& model, const Solution& s, const std::string& name) {
    Rgb sum;
    double area = 0;
    for (std::size_t e = 0; e < model.size(); ++e)
        if (model.surfaces[model.elements[e].surface].name == name) {
            sum += s.displayed(e, model) * model.elements[e].area;
            area += model.elements[e].area;
        }
    return sum / area;
}

/// Whether (x, z) lies inside the convex quad (counter-clockwise or not) by at least @p margin.
bool insideFootprint(double x, double z, const std::array<std::array<double, 2>, 4>& quad, double margin) {
    int sign = 0;
    for (int k = 0; k < 4; ++k) {
        const auto& a = quad[static_cast<std::size_t>(k)];
        const auto& b = quad[static_cast<std::size_t>((k + 1) % 4)];
        const double ex = b[0] - a[0], ez = b[1] - a[1], len = std::hypot(ex, ez);
        const double d = (ex * (z - a[1]) - ez * (x - a[0])) / len;  // signed distance to the edge's line
        const int s = d > 0 ? 1 : -1;
        if (sign == 0) sign = s;
        if (s != sign || std::abs(d) < margin) return false;
    }
    return true;
}

struct Solved {
    Model model;
    std::unique_ptr<Visibility> visibility;
    Solution solution;
};

const Solved& closedBox() {
    static const Solved solved = [] {
        Solved s;
        s.model = *buildModel(cornellBox({.closedFront = true}), {}, {.maxElementSize = 80});
        s.visibility = std::make_unique<Visibility>(s.model);
        SolveOptions options;
        options.method = SolverMethod::Progressive;
        // The unshot power (the residual) is light not yet absorbed: 0.3 % keeps the balance well within 1 %.
        options.tolerance = 3e-3;
        options.raySamples = 4;
        options.ambient = false;
        s.solution = *solve(s.model, *s.visibility, options);
        return s;
    }();
    return solved;
}

}  // namespace

TEST_CASE("The closed Cornell box absorbs what it emits", "[radiosity][cornell]") {
    const Solved& s = closedBox();
    REQUIRE(s.solution.converged);
    // The black front wall reflects nothing: its irradiance is gathered from the solution.
    std::vector<Rgb> black(s.model.size());
    for (std::size_t i = 0; i < s.model.size(); ++i) {
        if (s.model.reflectance(i).maxComponent() > 0) continue;
        const Element& e = s.model.elements[i];
        for (std::size_t j = 0; j < s.model.size(); ++j)
            if (j != i)
                black[i] += s.solution.radiosity[j] * pointToTriangleRayCast(e.centre, e.normal, s.model.triangle(j), 4, s.visibility.get(), i * 7919 + j);
    }
    const auto energy = energyBalance(s.model, sourceTerm(s.model, *s.visibility), s.solution, black);
    INFO("emitted " << energy.emitted << ", shots " << s.solution.iterations << ", absorbed " << energy.absorbed << ", " << s.model.size() << " elements");
    CHECK(energy.absorbed == Approx(energy.emitted).epsilon(0.01));
}

TEST_CASE("The red and green walls' radiosity follows their reflectances", "[radiosity][cornell]") {
    const Solved& s = closedBox();
    const Rgb red = surfaceMean(s.model, s.solution, "left wall (red)"), green = surfaceMean(s.model, s.solution, "right wall (green)");
    // rho red (0.63, 0.065, 0.05), green (0.14, 0.45, 0.091): red over green is > 1 in red, < 1 in green and blue.
    CHECK(red.r / green.r > 1);
    CHECK(red.g / green.g < 1);
    CHECK(red.b / green.b < 1);
    // Colour bleeding: the white floor's red share is larger next to the red wall than next to the green one.
    Rgb nearRed, nearGreen;
    for (std::size_t e = 0; e < s.model.size(); ++e) {
        if (s.model.surfaces[s.model.elements[e].surface].name != "floor") continue;
        const Point3& c = s.model.elements[e].centre;
        if (c.z < 450 || c.z > 540) continue;  // along the back, clear of the blocks
        if (c.x > 500) nearRed += s.solution.radiosity[e];
        if (c.x < 50) nearGreen += s.solution.radiosity[e];
    }
    CHECK(nearRed.r / nearRed.g > nearGreen.r / nearGreen.g);
}

TEST_CASE("No light leaks under the blocks", "[radiosity][cornell]") {
    const Solved& s = closedBox();
    const std::array<std::array<double, 2>, 4> shortBlock{{{130, 65}, {82, 225}, {240, 272}, {290, 114}}};
    const std::array<std::array<double, 2>, 4> tallBlock{{{423, 247}, {265, 296}, {314, 456}, {472, 406}}};
    double floorMean = 0, area = 0;
    int under = 0;
    for (std::size_t e = 0; e < s.model.size(); ++e) {
        if (s.model.surfaces[s.model.elements[e].surface].name != "floor") continue;
        floorMean += luminance(s.solution.radiosity[e]) * s.model.elements[e].area;
        area += s.model.elements[e].area;
    }
    floorMean /= area;
    for (std::size_t e = 0; e < s.model.size(); ++e) {
        if (s.model.surfaces[s.model.elements[e].surface].name != "floor") continue;
        const Triangle t = s.model.triangle(e);
        bool inShort = true, inTall = true;
        for (const Point3& p : {t.a, t.b, t.c}) {
            inShort = inShort && insideFootprint(p.x, p.z, shortBlock, 1);
            inTall = inTall && insideFootprint(p.x, p.z, tallBlock, 1);
        }
        if (!inShort && !inTall) continue;
        ++under;
        CHECK(luminance(s.solution.radiosity[e]) < 0.01 * floorMean);
    }
    CHECK(under > 10);
}

TEST_CASE("The data-synth Cornell box scene is the published box", "[radiosity][cornell]") {
    const std::filesystem::path file = std::filesystem::path(ISOLAB_SOURCE_DIR) / "data-synth/scenes/cornell-box.scene.json";
    const std::string expected = plugin::sceneToJson(cornellBoxScene());
    if (std::getenv("ISOLAB_REGENERATE_SCENES")) {
        std::ofstream(file, std::ios::binary) << expected;
    }
    std::ifstream in(file, std::ios::binary);
    REQUIRE(in);
    std::stringstream text;
    text << in.rdbuf();
    INFO("regenerate with ISOLAB_REGENERATE_SCENES=1 test_radiosity \"The data-synth Cornell box scene*\"");
    CHECK(text.str() == expected);
    auto scene = plugin::loadScene(file);
    REQUIRE(scene);
    plugin::Context context;
    auto model = modelFromScene(*scene, {.maxElementSize = 0}, context);
    REQUIRE(model);
    CHECK(model->surfaces.size() == 8);
    CHECK(model->emittedPower().r == Approx(130.0 * 105.0));
}

TEST_CASE("The final gather renders the lit box: brighter where the light falls, coloured walls, black background", "[radiosity][cornell][render]") {
    // The open box, as published: the camera looks in through the missing front.
    Solved s;
    s.model = *buildModel(cornellBox(), {}, {.maxElementSize = 70});
    s.visibility = std::make_unique<Visibility>(s.model);
    SolveOptions solveOptions;
    solveOptions.method = SolverMethod::Progressive;
    solveOptions.tolerance = 0.02;
    s.solution = *solve(s.model, *s.visibility, solveOptions);
    const CornellCamera c;
    plugin::RenderView view{{c.position.x, c.position.y, c.position.z}, {c.target.x, c.target.y, c.target.z}, {0, 1, 0}, c.verticalFovDegrees};
    GatherOptions options;
    options.width = 48;
    options.height = 48;
    options.gatherRays = 16;
    options.tone = autoToneMap(s.model, s.solution, 0);
    auto image = renderFinalGather(s.model, *s.visibility, s.solution, view, options);
    REQUIRE(image);
    const auto px = [&](int x, int y) {
        const std::size_t o = (static_cast<std::size_t>(y) * 48 + static_cast<std::size_t>(x)) * 4;
        return std::array<int, 4>{image->rgba[o], image->rgba[o + 1], image->rgba[o + 2], image->rgba[o + 3]};
    };
    // The red wall (x = 552.8) is on the left of the right-handed view along +z, the green on the right.
    const auto left = px(2, 24), right = px(45, 24), centre = px(24, 24);
    CHECK(left[3] == 255);
    CHECK(left[0] > left[1]);    // red
    CHECK(right[1] > right[0]);  // green
    CHECK(centre[0] > 20);       // the lit back wall
    // The light, seen from below, is the brightest thing in view (tone-mapped white).
    int brightest = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) brightest = std::max(brightest, px(x, y)[1]);
    CHECK(brightest == 255);
}
