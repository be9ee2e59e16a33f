// The subdivision plugin through the real isolab-cli: face and vertex counts from Euler's formula,
// a cube with every edge infinitely sharp refines to itself (volume 8, area 24), the result stays
// in the cage's convex hull, a box primitive node becomes a quad cage (its 12 triangles joined
// into 6 quads), curve schemes against their closed forms, and bad input (Loop on quads, a
// missing crease edge, a non-manifold file, a level over the budget) refused with a message and
// nothing written.
#include <cmath>

#include "SpecPluginSupport.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/PolygonMesh.h"
#include "isolab/plugin/SceneFile.h"

using namespace isolab;
namespace fs = std::filesystem;

namespace {

/// The cube [-1, 1]^3 as six outward quads (OBJ, 1-based).
fs::path writeCube(const test::TempDir& dir) {
    const auto path = dir / "cube.obj";
    test::writeText(path, "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
                          "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
    return path;
}

}  // namespace

TEST_CASE("subdivide: Catmull-Clark of the cube, counts by Euler, inside the cage, quads kept in the file", "[plugins][subdivision]") {
    test::TempDir dir;
    const auto cube = writeCube(dir);
    for (int level = 1; level <= 4; ++level) {
        CAPTURE(level);
        const auto out = dir / ("cc" + std::to_string(level) + ".obj");
        const auto v = test::runVerb({"subdivide", cube.string(), "--levels", std::to_string(level), "-o", out.string()});
        REQUIRE(v.run.status == 0);
        // Every step splits each quad in four; a closed quad mesh of genus 0 has V = F + 2.
        const std::int64_t faces = 6 * (std::int64_t{1} << (2 * level));
        CHECK(v.report["faces"] == faces);
        CHECK(v.report["quads"] == faces);
        CHECK(v.report["vertices"] == faces + 2);
        CHECK(v.report["watertight"] == true);
        const auto back = geom::readPolygonMesh(out);
        REQUIRE(back);
        CHECK(back->allQuads());
        CHECK(back->faceCount() == static_cast<std::size_t>(faces));
        for (const auto& p : back->points) CHECK(std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) <= 1 + 1e-6);
    }
}

TEST_CASE("subdivide: a cube with every edge infinitely sharp is the cube", "[plugins][subdivision]") {
    test::TempDir dir;
    const auto cube = writeCube(dir);
    // The twelve edges of the cube (0-based vertex indices).
    const std::string creases = "0,1,10,2,3,10,4,5,10,6,7,10,0,2,10,1,3,10,4,6,10,5,7,10,0,4,10,1,5,10,2,6,10,3,7,10";
    for (const char* scheme : {"catmull-clark", "loop"}) {
        CAPTURE(scheme);
        const auto out = dir / (std::string(scheme) + ".ply");
        std::vector<std::string> args{"subdivide", cube.string(), "--scheme", scheme, "--levels", "3", "--creases", creases, "-o", out.string()};
        if (std::string(scheme) == "loop") {
            // Loop needs triangles: the cube as its triangulation.
            const auto tris = dir / "cube-tris.obj";
            auto quads = geom::readPolygonMesh(cube);
            REQUIRE(quads);
            REQUIRE(geom::writePolygonMesh(geom::polygonMeshFromTriangles(geom::triangulatePolygonMesh(*quads)), tris));
            args[1] = tris.string();
        }
        const auto v = test::runVerb(args);
        REQUIRE(v.run.status == 0);
        CHECK(v.report["volume_mm3"].get<double>() == Approx(8).epsilon(1e-9));
        CHECK(v.report["area_mm2"].get<double>() == Approx(24).epsilon(1e-9));
    }
}

TEST_CASE("subdivide: a box primitive node is refined as six quads and added to the scene", "[plugins][subdivision]") {
    test::TempDir dir;
    const auto doc = dir / "doc.json";
    REQUIRE(plugin::saveScene(plugin::Scene{}, doc));
    const auto box = test::runVerb({"primitive", "--kind", "box", "--size", "2,2,2", "--add-to-scene", "--scene", doc.string()});
    REQUIRE(box.run.status == 0);
    auto scene = plugin::loadScene(doc);
    REQUIRE(scene);
    const auto meshes = scene->findByType("primitive");
    REQUIRE(meshes.size() == 1);
    const auto v = test::runVerb({"subdivide", "--node", std::to_string(meshes[0]), "--levels", "2", "--add-to-scene", "--scene", doc.string()});
    REQUIRE(v.run.status == 0);
    CHECK(v.report["cage_faces"] == 6);  // 12 triangles joined back into the box's quads
    CHECK(v.report["faces"] == 96);
    CHECK(v.report["scene_changed"] == true);
    scene = plugin::loadScene(doc);
    REQUIRE(scene);
    CHECK(scene->findByType("mesh").size() == 1);
    // Without joining, the twelve triangles are the cage (each splits into three quads).
    const auto t = test::runVerb({"subdivide", "--node", std::to_string(meshes[0]), "--levels", "1", "--no-join-triangles", "-o",
                                  (dir / "t.obj").string(), "--scene", doc.string()});
    REQUIRE(t.run.status == 0);
    CHECK(t.report["cage_faces"] == 12);
    CHECK(t.report["faces"] == 36);
}

TEST_CASE("subdivide: adaptive refinement lies between the uniform levels and stays closed", "[plugins][subdivision]") {
    test::TempDir dir;
    const auto cube = writeCube(dir);
    // Three uniform levels first make regular regions away from the 8 valence-3 corners.
    const auto three = dir / "three.obj";
    REQUIRE(test::runVerb({"subdivide", cube.string(), "--levels", "2", "-o", three.string()}).run.status == 0);
    const auto a = test::runVerb({"subdivide", three.string(), "--levels", "4", "--regular-levels", "1", "-o", (dir / "a.obj").string()});
    REQUIRE(a.run.status == 0);
    CHECK(a.report["adaptive"] == true);
    CHECK(a.report["watertight"] == true);
    const std::int64_t faces = a.report["faces"];
    CHECK(faces > 96 * 4);        // more than uniform to 1 level
    CHECK(faces < 96 * 256);      // fewer than uniform to 4
    const auto back = geom::readPolygonMesh(dir / "a.obj");
    REQUIRE(back);
    CHECK(geom::checkPolygonMesh(*back));
    const auto bad = test::runVerb({"subdivide", three.string(), "--scheme", "loop", "--regular-levels", "1", "-o", (dir / "b.obj").string()});
    CHECK(bad.run.status != 0);
    CHECK_THAT(bad.run.err, Catch::Contains("regular-levels"));
}

TEST_CASE("subdivide-curve: Chaikin and the cubic rule against their closed forms", "[plugins][subdivision]") {
    // Chaikin on a closed square: n points become 2n per level, each new point 1/4 or 3/4 along an edge.
    const auto c = test::runVerb({"subdivide-curve", "--points", "0,0,0,4,0,0,4,4,0,0,4,0", "--closed", "--scheme", "chaikin", "--levels", "1"});
    REQUIRE(c.run.status == 0);
    CHECK(c.report["point_count"] == 8);
    const auto& p = c.report["points"];
    CHECK(p[0].get<double>() == Approx(1));  // 3/4 (0,0) + 1/4 (4,0)
    CHECK(p[3].get<double>() == Approx(3));  // 1/4 (0,0) + 3/4 (4,0)
    // The cubic rule's limit points of a closed square: (P[i-1] + 4 P[i] + P[i+1]) / 6.
    const auto l = test::runVerb({"subdivide-curve", "--points", "0,0,0,6,0,0,6,6,0,0,6,0", "--closed", "--limit"});
    REQUIRE(l.run.status == 0);
    REQUIRE(l.report["point_count"] == 4);
    CHECK(l.report["points"][0].get<double>() == Approx(1));  // (0 + 0 + 6) / 6 along x... (P3 + 4 P0 + P1) / 6 = (0 + 0 + 6) / 6
    CHECK(l.report["points"][1].get<double>() == Approx(1));  // y: (6 + 0 + 0) / 6
    // A mask that is not affine is refused, naming it.
    const auto bad = test::runVerb({"subdivide-curve", "--scheme", "mask", "--mask", "0.5,0.5,0.5", "--mask-first", "-1"});
    CHECK(bad.run.status != 0);
    CHECK_THAT(bad.run.err, Catch::Contains("mask"));
}

TEST_CASE("subdivide: bad input is refused with a message and nothing is written", "[plugins][subdivision]") {
    test::TempDir dir;
    const auto cube = writeCube(dir);
    const auto out = dir / "never.obj";
    const auto loop = test::runVerb({"subdivide", cube.string(), "--scheme", "loop", "-o", out.string()});
    CHECK(loop.run.status != 0);
    CHECK_THAT(loop.run.err, Catch::Contains("triangle mesh") && Catch::Contains("face 0"));
    const auto crease = test::runVerb({"subdivide", cube.string(), "--creases", "0,7,10", "-o", out.string()});
    CHECK(crease.run.status != 0);
    CHECK_THAT(crease.run.err, Catch::Contains("edge 0-7"));
    const auto range = test::runVerb({"subdivide", cube.string(), "--corners", "8,10", "-o", out.string()});
    CHECK(range.run.status != 0);
    CHECK_THAT(range.run.err, Catch::Contains("corners"));
    const auto budget = test::runVerb({"subdivide", cube.string(), "--levels", "11", "--max-memory", "64M", "-o", out.string()});
    CHECK(budget.run.status != 0);
    CHECK_THAT(budget.run.err, Catch::Contains("MiB") && Catch::Contains("budget"));
    // Three faces on one edge.
    const auto fin = dir / "fin.obj";
    test::writeText(fin, "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0.5\nv 0.5 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
    const auto nonManifold = test::runVerb({"subdivide", fin.string(), "-o", out.string()});
    CHECK(nonManifold.run.status != 0);
    CHECK_THAT(nonManifold.run.err, Catch::Contains("non-manifold") || Catch::Contains("inconsistent"));
    CHECK_FALSE(fs::exists(out));
}
