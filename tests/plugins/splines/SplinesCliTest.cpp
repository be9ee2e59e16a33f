// The splines plugin through the real isolab-cli: analytic truth for the exact NURBS shapes (a
// sphere's and a torus's volume and area within the tessellation's proven bound, a circle's
// length), STEP round trips of scene nodes, and bad input refused with the option or file named
// and the scene unchanged.
#include <cmath>
#include <numbers>

#include "SpecPluginSupport.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/Registry.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/splines/Exchange.h"

using namespace isolab;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;

std::string bytesOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path emptyScene(const test::TempDir& dir) {
    const auto doc = dir / "doc.json";
    REQUIRE(plugin::saveScene(plugin::Scene{}, doc));
    return doc;
}

/// The mesh's volume and area against the truth: a triangle within e of the surface moves the
/// volume by at most area * e and (for these convex-in-the-mean shapes) the area by a few e/r.
void checkClosedSurface(const json& report, const fs::path& mesh, double volume, double area) {
    CHECK(report["watertight"] == true);
    CHECK(report["manifold"] == true);
    const double e = report["error_bound_mm"].get<double>();
    CHECK(e <= 0.01);
    CHECK(e > 0);
    const double v = report["volume_mm3"].get<double>(), a = report["area_mm2"].get<double>();
    CHECK(std::abs(v - volume) <= area * e);
    CHECK(std::abs(a - area) <= area * 1e-3);
    auto m = geom::readMesh(mesh);
    REQUIRE(m);
    const auto topology = geom::analyseTopology(*m);
    CHECK(topology.watertight());
    CHECK(topology.manifold());
    CHECK(geom::enclosedVolumeMm3(*m) == Approx(v).epsilon(1e-6));
}

}  // namespace

TEST_CASE("isolab-cli plugins: splines loads with its verbs", "[splines][plugin]") {
    const auto r = test::runCli({"plugins"});
    REQUIRE(r.status == 0);
    const json j = json::parse(r.out);
    bool found = false;
    for (const auto& p : j["plugins"])
        if (p["name"] == "splines") {
            found = true;
            CHECK(p["verbs"] == json::array({"curve", "surface", "tessellate", "convert-splines", "evaluate", "insert-knot", "elevate-degree",
                                             "refine-knots"}));
        }
    CHECK(found);
    for (const auto& f : j["failed"]) CHECK(fs::path(f["path"].get<std::string>()).stem() != "splines");
}

TEST_CASE("surface: the exact NURBS sphere's tessellation holds 4/3 pi r^3 and 4 pi r^2 within its bound", "[splines][plugin]") {
    test::TempDir dir;
    const auto out = dir / "s.ply";
    const auto v = test::runVerb({"surface", "--shape", "sphere", "--radius", "10", "--tolerance", "0.01", "-o", out.string()});
    REQUIRE(v.run.status == 0);
    checkClosedSurface(v.report, out, 4.0 / 3.0 * kPi * 1000, 4 * kPi * 100);
    CHECK(v.report["rational"] == true);
}

TEST_CASE("surface: a torus by revolution of a circle, and the exact torus, hold 2 pi^2 R r^2 and 4 pi^2 R r", "[splines][plugin]") {
    test::TempDir dir;
    const auto out = dir / "t.ply";
    const double R = 20, r = 5;
    for (const std::vector<std::string>& shape :
         {std::vector<std::string>{"--shape", "revolve", "--profile-kind", "circle", "--profile-centre", "20,0,0", "--minor-radius", "5"},
          std::vector<std::string>{"--shape", "torus", "--radius", "20", "--minor-radius", "5"}}) {
        CAPTURE(shape);
        std::vector<std::string> args{"surface", "--tolerance", "0.01", "-o", out.string()};
        args.insert(args.end(), shape.begin(), shape.end());
        const auto v = test::runVerb(args);
        REQUIRE(v.run.status == 0);
        checkClosedSurface(v.report, out, 2 * kPi * kPi * R * r * r, 4 * kPi * kPi * R * r);
    }
}

TEST_CASE("curve: an exact circle's length is 2 pi r, an ellipse's bounds its axes", "[splines][plugin]") {
    test::TempDir dir;
    const auto v = test::runVerb({"curve", "--shape", "circle", "--radius", "10", "-o", (dir / "c.step").string()});
    REQUIRE(v.run.status == 0);
    CHECK(std::abs(v.report["length_mm"].get<double>() - 2 * kPi * 10) < 1e-9);
    CHECK(v.report["closed"] == true);
    CHECK(v.report["rational"] == true);
    auto back = splines::readStep(dir / "c.step");
    REQUIRE(back);
    REQUIRE(back->size() == 1);
    REQUIRE(back->front().isCurve());
    auto ev = geom::CurveEvaluator::create(back->front().curve());
    REQUIRE(ev);
    for (int k = 0; k <= 50; ++k) {
        const auto p = ev->point(ev->uMin() + (ev->uMax() - ev->uMin()) * k / 50);
        CHECK(std::abs(std::hypot(p.x, p.y) - 10) < 1e-9);
    }
    const auto e = test::runVerb({"curve", "--shape", "ellipse", "--radius", "10", "--minor-radius", "4", "-o", (dir / "e.igs").string()});
    REQUIRE(e.run.status == 0);
    const auto b = e.report["bounds"];
    CHECK(b[0].get<double>() == Approx(-10).margin(1e-5));
    CHECK(b[4].get<double>() == Approx(4).margin(1e-5));
    // Ramanujan's second approximation, good to ~1e-10 relative at this eccentricity.
    const double h = (10.0 - 4) * (10 - 4) / ((10.0 + 4) * (10 + 4));
    CHECK(e.report["length_mm"].get<double>() == Approx(kPi * 14 * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)))).epsilon(1e-8));
}

TEST_CASE("curve: interpolation passes through its points", "[splines][plugin]") {
    test::TempDir dir;
    const auto doc = emptyScene(dir);
    const std::string pts = "0,0,0,10,5,0,20,0,3,30,5,0,40,0,0";
    for (const char* p : {"chord", "centripetal", "uniform"}) {
        const auto v = test::runVerb({"curve", "--points", pts, "--fit", "interpolate", "--parameterisation", p, "--add-to-scene", "--scene", doc.string()});
        REQUIRE(v.run.status == 0);
    }
    auto scene = plugin::loadScene(doc);
    REQUIRE(scene);
    const auto curves = scene->findByType("curve");
    REQUIRE(curves.size() == 3);
    for (auto id : curves) {
        auto c = plugin::worldCurve(*scene, id);
        REQUIRE(c);
        CHECK(*plugin::textProperty(scene->node(id), "algorithm", "") == "splines.curve");
        for (const geom::Point3 q : {geom::Point3{0, 0, 0}, geom::Point3{20, 0, 3}, geom::Point3{40, 0, 0}}) {
            auto ev = geom::CurveEvaluator::create(c->curve);
            REQUIRE(ev);
            double best = 1e9;
            for (int k = 0; k <= 4000; ++k) best = std::min(best, length(ev->point(ev->uMin() + (ev->uMax() - ev->uMin()) * k / 4000) - q));
            CHECK(best < 0.05);
        }
    }
}

TEST_CASE("surface: a node added to the scene exports to STEP and reads back within 1e-9", "[splines][plugin]") {
    test::TempDir dir;
    const auto doc = emptyScene(dir);
    const auto v = test::runVerb({"surface", "--shape", "torus", "--radius", "20", "--minor-radius", "5", "--add-to-scene", "--scene", doc.string()});
    REQUIRE(v.run.status == 0);
    CHECK(v.report["scene_changed"] == true);
    auto scene = plugin::loadScene(doc);
    REQUIRE(scene);
    const auto ids = scene->findByType("surface");
    REQUIRE(ids.size() == 1);
    auto desc = plugin::worldSurface(*scene, ids[0]);
    REQUIRE(desc);
    const auto step = dir / "torus.step";
    REQUIRE(splines::writeStep({{"torus", desc->surface}}, step));
    // And through the registry's exporter: the whole scene to STEP.
    const auto via = dir / "scene.stp";
    plugin::PluginHost host;
    REQUIRE(host.loadPlugin(ISOLAB_SPLINES_PLUGIN));
    const auto* exporter = host.registry().sceneExporterFor(via);
    REQUIRE(exporter);
    plugin::Context context({}, &*scene, &host.registry());
    REQUIRE(exporter->write(*scene, scene->rootId(), via, context));
    for (const auto& file : {step, via}) {
        auto back = splines::readStep(file);
        REQUIRE(back);
        REQUIRE(back->size() == 1);
        auto a = geom::SurfaceEvaluator::create(desc->surface), b = geom::SurfaceEvaluator::create(back->front().surface());
        REQUIRE(a);
        REQUIRE(b);
        double worst = 0;
        for (int i = 0; i <= 20; ++i)
            for (int j = 0; j <= 20; ++j) {
                const double u = a->uMin() + (a->uMax() - a->uMin()) * i / 20, w = a->vMin() + (a->vMax() - a->vMin()) * j / 20;
                const double ub = b->uMin() + (b->uMax() - b->uMin()) * i / 20, wb = b->vMin() + (b->vMax() - b->vMin()) * j / 20;
                worst = std::max(worst, length(a->point(u, w) - b->point(ub, wb)));
            }
        CHECK(worst < 1e-9);
    }
    // The importer reads it back as a group of surface nodes with meshes.
    const auto* importer = host.registry().sceneImporterFor(via);
    REQUIRE(importer);
    auto tree = importer->read(via, context);
    REQUIRE(tree);
    REQUIRE(tree->nodes.size() == 2);
    CHECK(tree->nodes[1].type == "surface");
    CHECK(tree->nodes[1].mesh);
}

TEST_CASE("tessellate, convert-splines and evaluate on a STEP file", "[splines][plugin]") {
    test::TempDir dir;
    const auto step = dir / "sphere.step", iges = dir / "sphere.igs", ply = dir / "sphere.ply";
    REQUIRE(test::runVerb({"surface", "--shape", "sphere", "--radius", "10", "-o", step.string()}).run.status == 0);
    const auto c = test::runVerb({"convert-splines", step.string(), "-o", iges.string()});
    REQUIRE(c.run.status == 0);
    CHECK(c.report["surfaces"] == 1);
    CHECK(c.report["curves"] == 0);
    const auto t = test::runVerb({"tessellate", iges.string(), "--tolerance", "0.01", "-o", ply.string()});
    REQUIRE(t.run.status == 0);
    CHECK(t.report["watertight"] == true);
    CHECK(std::abs(t.report["volume_mm3"].get<double>() - 4.0 / 3 * kPi * 1000) <= 4 * kPi * 100 * t.report["error_bound_mm"].get<double>());
    REQUIRE(t.report["per_surface"].size() == 1);
    CHECK(t.report["per_surface"][0]["bounds"][3].get<double>() == Approx(10).margin(1e-4));
    const auto e = test::runVerb({"evaluate", step.string(), "--u", "0.1,0.5", "--v", "0.3,0.7"});
    REQUIRE(e.run.status == 0);
    REQUIRE(e.report["points"].size() == 4);
    for (const auto& p : e.report["points"]) {
        const auto q = p["point"];
        CHECK(std::hypot(q[0].get<double>(), q[1].get<double>(), q[2].get<double>()) == Approx(10).epsilon(1e-12));
        CHECK(p["gaussian_curvature"].get<double>() == Approx(0.01).epsilon(1e-6));
    }
}

TEST_CASE("curve and surface: bad knots, weights and too few points name the option, exit 2, scene unchanged", "[splines][plugin]") {
    test::TempDir dir;
    const auto doc = emptyScene(dir);
    const std::string before = bytesOf(doc);
    struct Case {
        std::vector<std::string> args;
        std::string option;
    };
    const std::vector<Case> cases{
        {{"curve", "--points", "0,0,0,10,5,0", "--degree", "3"}, "'points'"},
        {{"curve", "--points", "0,0,0,10,5,0,20,0,0,30,5,0", "--knots", "0,0,0,1,1,1"}, "'knots'"},
        {{"curve", "--points", "0,0,0,10,5,0,20,0,0,30,5,0", "--knots", "0,0,0,0,2,1,1,1,1"}, "'knots'"},
        {{"curve", "--kind", "nurbs", "--points", "0,0,0,10,5,0,20,0,0,30,5,0", "--weights", "1,1"}, "'weights'"},
        {{"curve", "--kind", "nurbs", "--points", "0,0,0,10,5,0,20,0,0,30,5,0", "--weights", "1,-1,1,1"}, "weights"},
        {{"curve", "--points", "0,0,0,10,5,0", "--fit", "interpolate"}, "'points'"},
        {{"surface", "--shape", "patch", "--points", "0,0,0,1,0,0,0,1,0"}, "'points'"},
        {{"surface", "--shape", "patch", "--count-u", "2", "--count-v", "2", "--degree-u", "1", "--degree-v", "1",
          "--points", "0,0,0,0,1,0,1,0,0,1,1,0", "--knots-u", "0,1"}, "'knots-u'"},
        {{"surface", "--shape", "torus", "--radius", "5", "--minor-radius", "6"}, "'minor-radius'"},
    };
    for (const auto& c : cases) {
        CAPTURE(c.args);
        auto args = c.args;
        args.insert(args.end(), {"--add-to-scene", "--scene", doc.string()});
        const auto r = test::runCli(args);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Catch::Contains(c.option));
        CHECK(bytesOf(doc) == before);
    }
}

TEST_CASE("tessellate: a garbage STEP file exits 3 naming the file", "[splines][plugin]") {
    test::TempDir dir;
    const auto bad = dir / "garbage.step";
    test::writeText(bad, "this is not a STEP file\n");
    const auto out = dir / "never.ply";
    for (const std::string verb : {"tessellate", "convert-splines", "evaluate"}) {
        CAPTURE(verb);
        std::vector<std::string> args{verb, bad.string()};
        if (verb != "evaluate") args.insert(args.end(), {"-o", verb == "tessellate" ? out.string() : (dir / "x.igs").string()});
        const auto r = test::runCli(args);
        CHECK(r.status == 3);
        CHECK_THAT(r.err, Catch::Contains("garbage.step"));
        CHECK_FALSE(fs::exists(out));
    }
}
