// example.scale-mesh through the registry (as the GUI runs it): analytic vertices, volume and area,
// cancel leaves no output, bad input is a diagnostic, the optional document change is a command.
#include <catch2/catch.hpp>

#include <filesystem>

#include "PluginTestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/plugin/PluginHost.h"

using namespace isolab;
using namespace isolab::plugin;
namespace fs = std::filesystem;

namespace {
struct Fixture {
    PluginHost host;
    const Algorithm* algorithm = nullptr;
    test::TempDir dir;
    fs::path input;
    Fixture() {
        REQUIRE(host.loadPlugin(ISOLAB_EXAMPLE_PLUGIN));
        algorithm = host.registry().algorithm("example.scale-mesh");
        REQUIRE(algorithm);
        input = dir / "tetra.ply";
        REQUIRE(geom::writeMesh(test::tetrahedron(), input));
    }
};
}  // namespace

TEST_CASE("example.scale-mesh: vertices move to c + f (p - c), volume scales by f^3", "[plugins][example]") {
    Fixture f;
    const double factor = GENERATE(0.5, 2.0, 3.0);
    const std::string about = GENERATE(std::string("centroid"), std::string("origin"), std::string("bounds"));
    CAPTURE(factor, about);
    const auto output = f.dir / "scaled.ply";  // PLY keeps the vertex order
    Context context({}, nullptr, &f.host.registry());
    auto r = runAlgorithm(*f.algorithm,
                          {{"input", Value(f.input.string())}, {"output", Value(output.string())}, {"factor", Value(factor)},
                           {"about", Value(about)}},
                          context);
    REQUIRE(r);
    // Analytic centres of the tetrahedron.
    const geom::Vec3d centre = about == "centroid" ? geom::Vec3d{0.75, 1.5, 2.25}
                               : about == "bounds" ? geom::Vec3d{1.5, 3.0, 4.5}
                                                   : geom::Vec3d{0, 0, 0};
    auto scaled = geom::readMesh(output);
    REQUIRE(scaled);
    const auto original = test::tetrahedron();
    REQUIRE(scaled->positions.size() == 4);
    for (std::size_t i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c) {
            const double expected = centre[c] + factor * (original.positions[i][static_cast<std::size_t>(c)] - centre[c]);
            CHECK(scaled->positions[i][static_cast<std::size_t>(c)] == Approx(expected).margin(1e-5));
        }
    CHECK(geom::enclosedVolumeMm3(*scaled) == Approx(27.0 * factor * factor * factor).epsilon(1e-5));
    CHECK(std::get<double>(r->report.at("volume_before_mm3")) == Approx(27.0));
    CHECK(std::get<double>(r->report.at("volume_after_mm3")) == Approx(27.0 * factor * factor * factor).epsilon(1e-5));
    const double area = std::get<double>(r->report.at("area_before_mm2"));
    CHECK(std::get<double>(r->report.at("area_after_mm2")) == Approx(area * factor * factor).epsilon(1e-5));
    const Vec3 reported = std::get<Vec3>(r->report.at("centre_mm"));
    CHECK(reported[0] == Approx(centre.x));
    CHECK(reported[2] == Approx(centre.z));
    CHECK(r->command == nullptr);
}

TEST_CASE("example.scale-mesh: cancel stops the run and writes nothing", "[plugins][example]") {
    Fixture f;
    const auto output = f.dir / "never.ply";
    int calls = 0;
    Context context([&](double, std::string_view) { return ++calls < 1; }, nullptr, &f.host.registry());
    auto r = runAlgorithm(*f.algorithm, {{"input", Value(f.input.string())}, {"output", Value(output.string())}}, context);
    REQUIRE_FALSE(r);
    CHECK(r.errorText() == "example.scale-mesh: cancelled");
    CHECK_FALSE(fs::exists(output));
}

TEST_CASE("example.scale-mesh: bad input and bad parameters are diagnostics", "[plugins][example]") {
    Fixture f;
    Context context({}, nullptr, &f.host.registry());
    auto missing = runAlgorithm(*f.algorithm,
                                {{"input", Value((f.dir / "nope.ply").string())}, {"output", Value((f.dir / "o.ply").string())}}, context);
    REQUIRE_FALSE(missing);
    CHECK_THAT(missing.errorText(), Catch::Contains("nope.ply"));
    auto zero = runAlgorithm(*f.algorithm,
                             {{"input", Value(f.input.string())}, {"output", Value((f.dir / "o.ply").string())}, {"factor", Value(0.0)}},
                             context);
    REQUIRE_FALSE(zero);
    CHECK(zero.errorText() == "example.scale-mesh: parameter 'factor' 0 is outside the range (0, 1e+06]");
    CHECK_FALSE(fs::exists(f.dir / "o.ply"));
}

TEST_CASE("example.scale-mesh: add-to-scene returns a command the host applies with undo", "[plugins][example]") {
    Fixture f;
    Scene scene;
    scene.setNodeTypes(&f.host.registry().nodeTypes());
    Context context({}, &scene, &f.host.registry());
    auto r = runAlgorithm(*f.algorithm,
                          {{"input", Value(f.input.string())}, {"output", Value((f.dir / "big.obj").string())},
                           {"add-to-scene", Value(true)}},
                          context);
    REQUIRE(r);
    REQUIRE(r->command);
    CHECK(scene.size() == 1);  // the algorithm itself changed nothing
    UndoStack undo(scene);
    REQUIRE(undo.push(std::move(r->command)));
    const auto meshes = scene.findByType("mesh");
    REQUIRE(meshes.size() == 1);
    CHECK(scene.node(meshes[0]).name == "big");
    CHECK(geom::enclosedVolumeMm3(*scene.node(meshes[0]).mesh) == Approx(216.0).epsilon(1e-5));
    REQUIRE(undo.undo());
    CHECK(scene.size() == 1);
}
