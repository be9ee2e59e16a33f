// The radiosity model: conforming refinement of patches into elements (every edge at most the
// element size, shared by exactly two elements inside a closed surface, area kept), materials and
// meshes checked with clear failures, the memory budget, and the document scene read as surfaces.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "RadiosityModel.h"
#include "Visibility.h"
#include "isolab/geom/Primitives.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Scene.h"

using namespace isolab;
using namespace isolab::radiosity;

namespace {

Surface boxSurface(double size, Rgb rho = {0.5, 0.5, 0.5}) {
    Surface s;
    s.name = "box";
    s.reflectance = rho;
    s.mesh = geom::box({.halfX = size / 2, .halfY = size / 2, .halfZ = size / 2});
    return s;
}

double totalArea(const Model& m) {
    double a = 0;
    for (const auto& e : m.elements) a += e.area;
    return a;
}

}  // namespace

TEST_CASE("Refinement keeps every element edge within the element size and the surface conforming", "[radiosity][model]") {
    auto model = buildModel({boxSurface(100)}, {}, {.maxElementSize = 12});
    REQUIRE(model);
    CHECK(totalArea(*model) == Approx(6 * 100.0 * 100.0).epsilon(1e-9));
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    double longest = 0;
    for (const auto& e : model->elements) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = e.v[static_cast<std::size_t>(k)], b = e.v[static_cast<std::size_t>((k + 1) % 3)];
            longest = std::max(longest, distance(model->points[a], model->points[b]));
            ++edges[{std::min(a, b), std::max(a, b)}];
        }
        CHECK(e.area > 0);
    }
    CHECK(longest <= 12.0 + 1e-9);
    // Closed and conforming: no T-junctions, so every edge has exactly two elements.
    for (const auto& [edge, count] : edges) CHECK(count == 2);
}

TEST_CASE("Splitting elements keeps the mesh conforming and reports each new element's parent", "[radiosity][model]") {
    auto built = buildModel({boxSurface(10)}, {}, {.maxElementSize = 0});
    REQUIRE(built);
    Model model = *built;
    const std::size_t before = model.size();
    const double area = totalArea(model);
    const auto parents = splitElements(model, {0, 3});
    CHECK(model.size() > before);
    REQUIRE(parents.size() == model.size());
    CHECK(totalArea(model) == Approx(area).epsilon(1e-12));
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const auto& e : model.elements)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = e.v[static_cast<std::size_t>(k)], b = e.v[static_cast<std::size_t>((k + 1) % 3)];
            ++edges[{std::min(a, b), std::max(a, b)}];
        }
    for (const auto& [edge, count] : edges) CHECK(count == 2);
    // Element 0 became four pieces whose areas sum to its own.
    double fromFirst = 0;
    for (std::size_t i = 0; i < parents.size(); ++i)
        if (parents[i] == 0) fromFirst += model.elements[i].area;
    CHECK(fromFirst == Approx(built->elements[0].area).epsilon(1e-12));
}

TEST_CASE("Bad materials and meshes fail naming the surface", "[radiosity][model][bad-input]") {
    auto s = boxSurface(1, {0.5, 1.0, 0.5});
    auto full = buildModel({s}, {}, {});
    REQUIRE_FALSE(full);
    CHECK_THAT(full.errorText(), Catch::Contains("outside [0, 1)") && Catch::Contains("box"));
    s.reflectance = {0.5, std::nan(""), 0.5};
    CHECK_FALSE(buildModel({s}, {}, {}));
    s = boxSurface(1);
    s.emission = {-1, 0, 0};
    CHECK_THAT(buildModel({s}, {}, {}).errorText(), Catch::Contains("non-negative"));
    s = boxSurface(1);
    s.mesh.positions[0][1] = std::numeric_limits<float>::infinity();
    CHECK_THAT(buildModel({s}, {}, {}).errorText(), Catch::Contains("non-finite"));
    s = boxSurface(1);
    s.mesh.triangles[0][2] = 99;
    CHECK_THAT(buildModel({s}, {}, {}).errorText(), Catch::Contains("vertex index"));
    // All degenerate: nothing left to light.
    Surface flat;
    flat.name = "sliver";
    flat.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    flat.mesh.triangles = {{0, 1, 2}};
    CHECK_THAT(buildModel({flat}, {}, {}).errorText(), Catch::Contains("no triangle with an area") && Catch::Contains("sliver"));
    // Some degenerate: left out with a warning.
    s = boxSurface(1);
    s.mesh.triangles.push_back({0, 0, 1});
    auto partly = buildModel({s}, {}, {});
    REQUIRE(partly);
    CHECK(partly->size() == 12);
    REQUIRE(partly.diagnostics().size() == 1);
    CHECK_THAT(partly.diagnostics()[0].message, Catch::Contains("1 of its 13 triangles have no area"));
    CHECK_FALSE(buildModel({boxSurface(1)}, {}, {.maxElementSize = -1}));
}

TEST_CASE("A model beyond the memory budget is refused with its estimate", "[radiosity][model][bad-input]") {
    auto r = buildModel({boxSurface(1000)}, {}, {.maxElementSize = 0.5, .memoryBudgetBytes = 64u << 20});
    REQUIRE_FALSE(r);
    CHECK_THAT(r.errorText(), Catch::Contains("elements") && Catch::Contains("MiB") && Catch::Contains("budget"));
    // A small budget in KiB, not "0 MiB".
    auto small = buildModel({boxSurface(1000)}, {}, {.maxElementSize = 60, .memoryBudgetBytes = 100 << 10});
    REQUIRE_FALSE(small);
    CHECK_THAT(small.errorText(), Catch::Contains("MiB, beyond the memory budget of 100.0 KiB") && !Catch::Contains("about 0 MiB"));
}

TEST_CASE("Visibility sees past the end points' own triangles and is blocked between", "[radiosity][visibility]") {
    const std::vector<Triangle> tris{{{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}}, {{-1, -1, 1}, {1, -1, 1}, {0, 1, 1}}, {{-1, -1, 2}, {1, -1, 2}, {0, 1, 2}}};
    Visibility vis(tris);
    CHECK(vis.visible({0, 0, 0}, {0, 0, 0.5}));
    CHECK_FALSE(vis.visible({0, 0, 0}, {0, 0, 2}));
    CHECK(vis.visible({0, 0, 1}, {0, 0, 2}));  // the end points lie on triangles 1 and 2
    CHECK(vis.visible({5, 0, 0}, {5, 0, 2}));
    auto hit = vis.intersect({{0, 0, -1}, {0, 0, 1}});
    REQUIRE(hit);
    CHECK(hit->element == 0);
    CHECK(hit->t == Approx(1));
}
