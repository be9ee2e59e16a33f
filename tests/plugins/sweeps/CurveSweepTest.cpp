// sweeps.curves (verb sweep-curves) through the real isolab-cli on scene files holding curve nodes:
// a circle along a straight polyline encloses the inscribed n-gon's area times the length, along a
// NURBS circle the Pappus torus 2 pi^2 R r^2; section curve nodes (a NURBS circle, a square) are
// read in their own z = 0 plane; the exact NURBS surface lies on the torus within its reported
// error; bad nodes are refused naming the parameter and the node, the scene file untouched.
#include <cmath>
#include <numbers>

#include "SpecPluginSupport.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"

using namespace isolab;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;

using test::ngonArea;

/// Meshes hold float positions (TriangleMesh.h): each coordinate is rounded by up to 2^-24 of its
/// size, which moves the volumes and areas below (coordinates up to 15 mm, sections of 2 mm and
/// more) by up to a few 1e-7 relative. A section or path sampled wrongly (one point more or less,
/// a stretched joint) is off by 1e-4 or more.
constexpr double kFloatRounding = 1e-6;

std::string bytesOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The "transform" property of a translation (row-major 4 x 4).
plugin::Value translation(double x, double y, double z) { return std::vector<double>{1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1}; }

/// A scene file under construction: add nodes, then save.
struct SceneFile {
    plugin::Scene scene;
    plugin::NodeId add(std::string type, std::string name, std::map<std::string, plugin::Value> properties) {
        plugin::NodeTree tree = plugin::singleNode(std::move(type), std::move(name), std::move(properties));
        scene.assignIds(tree);
        const plugin::NodeId id = tree.nodes[0].id;
        REQUIRE(scene.insertTree(std::move(tree), scene.rootId()));
        return id;
    }
    plugin::NodeId polyline(std::string name, std::vector<double> points, bool closed = false) {
        return add("curve", std::move(name), {{"kind", std::string("polyline")}, {"points", std::move(points)}, {"closed", closed}});
    }
    /// A NURBS curve node (kind nurbs, its points and knots in full), optionally moved by @p transform.
    plugin::NodeId nurbs(std::string name, const geom::NurbsCurve& curve, std::optional<plugin::Value> transform = std::nullopt) {
        auto properties = plugin::curveProperties(curve);
        if (transform) properties["transform"] = *transform;
        return add("curve", std::move(name), std::move(properties));
    }
    fs::path save(const test::TempDir& dir) const {
        const auto doc = dir / "doc.json";
        REQUIRE(plugin::saveScene(scene, doc));
        return doc;
    }
};

geom::NurbsCurve circle(double radius) {
    auto c = geom::nurbsCircle({0, 0, 0}, radius);
    REQUIRE(c);
    return *c;
}

std::vector<std::string> sweepArgs(const fs::path& doc, plugin::NodeId path, std::vector<std::string> more) {
    std::vector<std::string> args{"sweep-curves", "--scene", doc.string(), "--path", std::to_string(path)};
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

/// The enclosed volume of the mesh written to @p file, which must be watertight.
/// The scene file @p doc reloaded, and its one node of @p type.
std::pair<plugin::Scene, plugin::NodeId> onlyNodeOf(const fs::path& doc, const std::string& type) {
    auto scene = plugin::loadScene(doc);
    REQUIRE(scene);
    const auto found = scene->findByType(type);
    REQUIRE(found.size() == 1);
    return {std::move(*scene), found[0]};
}

double watertightVolume(const fs::path& file) {
    auto mesh = geom::readMesh(file);
    REQUIRE(mesh);
    CHECK(geom::analyseTopology(*mesh).watertight());
    return geom::enclosedVolumeMm3(*mesh);
}

}  // namespace

TEST_CASE("sweep-curves: a circle along a straight polyline encloses the inscribed n-gon's area times L", "[plugins][sweeps]") {
    test::TempDir dir;
    SceneFile file;
    const auto path = file.polyline("rod", {1, 2, 3, 4, 6, 15});  // (3, 4, 12): L = 13
    const auto doc = file.save(dir);
    const int n = GENERATE(3, 7, 48);
    const double r = 2.5, L = 13;
    CAPTURE(n);
    const auto out = dir / "rod.ply";
    const auto v = test::runVerb(sweepArgs(doc, path, {"--radius", "2.5", "--section-samples", std::to_string(n), "-o", out.string()}));
    REQUIRE(v.run.status == 0);
    CHECK(v.report["kind"] == "mesh");
    CHECK(v.report["watertight"] == true);
    CHECK(v.report["boundary_edges"] == 0);
    CHECK(v.report["scene_changed"] == false);
    CHECK(v.report["volume_mm3"].get<double>() == Approx(ngonArea(r, n) * L).epsilon(kFloatRounding));
    CHECK(watertightVolume(out) == Approx(ngonArea(r, n) * L).epsilon(kFloatRounding));
}

TEST_CASE("sweep-curves: a circle along a NURBS circle is Pappus' torus 2 pi^2 R r^2", "[plugins][sweeps]") {
    test::TempDir dir;
    SceneFile file;
    const double R = 20, r = 3;
    // The path moved by its transform: read in scene coordinates, which do not change the volume.
    const auto path = file.nurbs("ring", circle(R), translation(5, -3, 7));
    const auto doc = file.save(dir);
    const auto out = dir / "torus.ply";
    const auto v = test::runVerb(sweepArgs(doc, path, {"--radius", "3", "--section-samples", "64", "-o", out.string()}));
    REQUIRE(v.run.status == 0);
    CHECK(v.report["watertight"] == true);
    // The mesh is an inscribed 64-gon (area short of pi r^2 by (2 pi / 64)^2 / 6 = 1.6e-3 relative)
    // swept with mitred joints along an inscribed polygon of the path (Pappus holds exactly for it,
    // the section's centroid on the path; its perimeter is short of 2 pi R by less than the
    // chordal 1e-3 relative the path is sampled to): below the truth, by less than 0.5 %.
    const double truth = 2 * kPi * kPi * R * r * r;
    const double volume = watertightVolume(out);
    CHECK(volume < truth);
    CHECK(volume > truth * (1 - 0.005));
    // Pappus for the mesh itself: volume = section polygon area x the path polygon's perimeter P,
    // the same P whatever the section (the path is sampled the same way), and P inscribed in the
    // circle, short of 2 pi R by the chordal sampling only.
    const auto fine = test::runVerb(sweepArgs(doc, path, {"--radius", "3", "--section-samples", "512", "-o", (dir / "fine.ply").string()}));
    REQUIRE(fine.run.status == 0);
    const double perimeter = volume / ngonArea(r, 64);
    CHECK(fine.report["volume_mm3"].get<double>() / ngonArea(r, 512) == Approx(perimeter).epsilon(kFloatRounding));
    CHECK(perimeter < 2 * kPi * R);
    CHECK(perimeter > 2 * kPi * R * (1 - 2e-3));
}

TEST_CASE("sweep-curves: section curve nodes are read in their own z = 0 plane", "[plugins][sweeps]") {
    test::TempDir dir;
    SceneFile file;
    const auto path = file.polyline("rod", {0, 0, 0, 3, 4, 12});
    const double L = 13;
    // Their transforms place them in the scene, not in the section's plane: ignored.
    const auto square = file.add("curve", "square", {{"kind", std::string("polyline")}, {"points", std::vector<double>{0, 0, 0, 4, 0, 0, 4, 4, 0, 0, 4, 0}},
                                                     {"closed", true}, {"transform", translation(50, 0, 0)}});
    const auto round = file.nurbs("round", circle(2.5), translation(0, 60, 0));
    const auto doc = file.save(dir);

    SECTION("a closed square polyline: its vertices exactly, area 16") {
        const auto v = test::runVerb(sweepArgs(doc, path, {"--section", std::to_string(square), "--section-samples", "5", "-o", (dir / "bar.ply").string()}));
        REQUIRE(v.run.status == 0);
        CHECK(v.report["watertight"] == true);
        CHECK(v.report["vertices"] == 8);
        CHECK(v.report["volume_mm3"].get<double>() == Approx(16 * L).epsilon(kFloatRounding));
    }
    SECTION("a NURBS circle: the polygon of its points uniform in parameter, close to the radius option's") {
        const int n = 40;
        const auto v = test::runVerb(sweepArgs(doc, path, {"--section", std::to_string(round), "--section-samples", std::to_string(n), "-o", (dir / "c.ply").string()}));
        REQUIRE(v.run.status == 0);
        CHECK(v.report["watertight"] == true);
        // The shoelace area of C(u_i), u_i uniform over the closed curve's parameter range.
        auto c = geom::CurveEvaluator::create(circle(2.5));
        REQUIRE(c);
        double area = 0;
        for (int i = 0; i < n; ++i) {
            const auto p = c->point(c->uMin() + (c->uMax() - c->uMin()) * i / n), q = c->point(c->uMin() + (c->uMax() - c->uMin()) * (i + 1) / n);
            area += (p.x * q.y - q.x * p.y) / 2;
        }
        CHECK(v.report["volume_mm3"].get<double>() == Approx(area * L).epsilon(kFloatRounding));
        // Inscribed polygons of a circle, both within (2 pi / n)^2 / 6 = 4e-3 of pi r^2 (a little more
        // for the NURBS circle's uneven parameter speed): within 1 % of each other.
        const auto option = test::runVerb(sweepArgs(doc, path, {"--radius", "2.5", "--section-samples", std::to_string(n), "-o", (dir / "o.ply").string()}));
        REQUIRE(option.run.status == 0);
        CHECK(v.report["volume_mm3"].get<double>() == Approx(option.report["volume_mm3"].get<double>()).epsilon(0.01));
        CHECK(v.report["volume_mm3"].get<double>() == Approx(kPi * 2.5 * 2.5 * L).epsilon(0.01));
    }
    SECTION("an open section gives an open surface") {
        const auto arc = file.polyline("arc", {0, 0, 0, 2, 0, 0, 2, 2, 0});
        const auto doc2 = file.save(dir);
        const auto v = test::runVerb(sweepArgs(doc2, path, {"--section", std::to_string(arc), "-o", (dir / "open.ply").string()}));
        REQUIRE(v.run.status == 0);
        CHECK(v.report["watertight"] == false);
        CHECK(v.report["area_mm2"].get<double>() == Approx(4 * L).epsilon(kFloatRounding));
    }
}

TEST_CASE("sweep-curves: --add-to-scene adds a mesh node to the scene file", "[plugins][sweeps]") {
    test::TempDir dir;
    SceneFile file;
    const auto path = file.polyline("rod", {0, 0, 0, 0, 0, 10});
    const auto doc = file.save(dir);
    const auto v = test::runVerb(sweepArgs(doc, path, {"--add-to-scene"}));
    REQUIRE(v.run.status == 0);
    CHECK(v.report["scene_changed"] == true);
    const auto [scene, node] = onlyNodeOf(doc, "mesh");
    auto mesh = plugin::worldMesh(scene, node);
    REQUIRE(mesh);
    CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(ngonArea(2, 48) * 10).epsilon(kFloatRounding));
}

TEST_CASE("sweep-curves --exact: the NURBS surface lies on the torus within its estimated error", "[plugins][sweeps]") {
    test::TempDir dir;
    SceneFile file;
    const double R = 20, r = 3;
    const geom::Point3 centre{5, -3, 7};
    const auto path = file.nurbs("ring", circle(R), translation(centre.x, centre.y, centre.z));
    const auto section = file.nurbs("round", circle(r));
    const auto doc = file.save(dir);
    const bool withSection = GENERATE(false, true);
    CAPTURE(withSection);
    std::vector<std::string> more{"--exact", "--sections", "64", "--add-to-scene", "-o", (dir / "exact.ply").string()};
    if (withSection) more.insert(more.end(), {"--section", std::to_string(section)});
    else more.insert(more.end(), {"--radius", "3"});
    const auto v = test::runVerb(sweepArgs(doc, path, more));
    REQUIRE(v.run.status == 0);
    CHECK(v.report["kind"] == "surface");
    CHECK(v.report["scene_changed"] == true);
    const double error = v.report["estimated_error_mm"].get<double>();
    CHECK(error >= 0);
    CHECK(error < 0.01 * r);
    CHECK(fs::exists(dir / "exact.ply"));
    const auto [scene, node] = onlyNodeOf(doc, "surface");
    auto desc = plugin::worldSurface(scene, node);
    REQUIRE(desc);
    CHECK(v.report["control_points_u"] == desc->surface.countU);
    CHECK(v.report["control_points_v"] == desc->surface.countV);
    auto s = geom::SurfaceEvaluator::create(desc->surface);
    REQUIRE(s);
    // Distance to the path circle (radius R about the centre, in its z plane) is r on the torus.
    for (int i = 0; i <= 12; ++i)
        for (int j = 0; j <= 40; ++j) {
            const double u = s->uMin() + (s->uMax() - s->uMin()) * i / 12, w = s->vMin() + (s->vMax() - s->vMin()) * j / 40;
            const geom::Point3 p = s->point(u, w);
            const double dx = p.x - centre.x, dy = p.y - centre.y, dz = p.z - centre.z;
            const double d = std::hypot(std::hypot(dx, dy) - R, dz);
            CAPTURE(u, w, d);
            CHECK(std::abs(d - r) <= error + 1e-9);
        }
}

TEST_CASE("sweep-curves: bad nodes are refused naming the parameter and the node, the scene unchanged", "[plugins][sweeps]") {
    test::TempDir dir;
    SceneFile file;
    const auto path = file.polyline("rod", {0, 0, 0, 0, 0, 10});
    const auto group = file.add("group", "Box", {});
    auto lifted = circle(2);
    lifted.points[3].z = 0.5;
    const auto tilted = file.nurbs("tilted", lifted);
    const auto doc = file.save(dir);
    const std::string before = bytesOf(doc);
    const auto out = dir / "never.ply";

    const auto refused = [&](std::vector<std::string> args, std::vector<std::string> words) {
        CAPTURE(args);
        args.insert(args.end(), {"--add-to-scene", "-o", out.string()});
        const auto r = test::runCli(args);
        CHECK(r.status != 0);
        for (const auto& w : words) CHECK_THAT(r.err, Catch::Contains(w));
        CHECK(bytesOf(doc) == before);
        CHECK_FALSE(fs::exists(out));
    };
    refused(sweepArgs(doc, group, {}), {"path", "group 'Box' (node " + std::to_string(group) + ")", "not a curve"});
    refused(sweepArgs(doc, 999, {}), {"path", "999", "no such node"});
    refused(sweepArgs(doc, path, {"--section", std::to_string(group)}), {"section", "group 'Box'"});
    refused(sweepArgs(doc, path, {"--section", std::to_string(tilted)}), {"section", "curve 'tilted' (node " + std::to_string(tilted) + ")", "points", "z = 0"});
    refused(sweepArgs(doc, path, {"--section", std::to_string(tilted), "--exact"}), {"section", "curve 'tilted'", "points"});
    refused({"sweep-curves", "--scene", doc.string()}, {"path"});
    refused(sweepArgs(doc, path, {"--exact", "--twist", "30"}), {"twist", "--exact"});
    // Without a document there is nothing to refer to; with nothing to make, nothing to do.
    const auto noScene = test::runCli({"sweep-curves", "--path", std::to_string(path), "-o", out.string()});
    CHECK(noScene.status != 0);
    CHECK_THAT(noScene.err, Catch::Contains("--scene"));
    const auto idle = test::runCli(sweepArgs(doc, path, {}));
    CHECK(idle.status != 0);
    CHECK_THAT(idle.err, Catch::Contains("nothing to do"));
    CHECK(bytesOf(doc) == before);
}
