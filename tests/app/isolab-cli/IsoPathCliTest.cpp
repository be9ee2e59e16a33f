// isolab-cli iso --path dense|sparse|auto: the same triangles on every path, the report's "path"
// names the engine that ran and why, and the sparse path is refused where it cannot run.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "MeshCompare.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"

using namespace isolab;
using nlohmann::json;

TEST_CASE("isolab-cli iso --path: dense and sparse give the same mesh, auto says why it chose", "[cli][sparse]") {
    test::TempDir dir;
    const auto volumePath = dir / "torus.nii";
    REQUIRE(test::runProcess(ISOLAB_SYNTH, {"torus", "-o", volumePath.string(), "--dims", "72,64,40", "--spacing", "0.9,0.8,1.5"}).status == 0);
    std::map<std::string, json> reports;
    std::map<std::string, geom::TriangleMesh> meshes;
    for (const std::string path : {"auto", "dense", "sparse"}) {
        CAPTURE(path);
        const auto out = dir / (path + ".ply");
        const auto r = test::runProcess(ISOLAB_CLI, {"iso", volumePath.string(), "--level", "500", "--path", path, "-o", out.string()});
        REQUIRE(r.status == 0);
        reports[path] = json::parse(r.out);
        auto mesh = geom::readMesh(out);
        REQUIRE(mesh);
        meshes[path] = std::move(*mesh);
        CHECK(reports[path]["path"]["asked"] == path);
        CHECK_THAT(reports[path]["path"]["report"].get<std::string>(), Catch::StartsWith("isosurface path: "));
    }
    CHECK(reports["auto"]["path"]["taken"] == "dense");
    CHECK_THAT(reports["auto"]["path"]["report"].get<std::string>(), Catch::Contains("of 8³ bricks straddle the level"));
    CHECK(reports["dense"]["path"]["taken"] == "dense");
    CHECK(reports["sparse"]["path"]["taken"] == "sparse");
    CHECK(reports["sparse"]["path"]["grid_bytes"].get<uint64_t>() > 0);
    CHECK(reports["sparse"]["triangles"] == reports["dense"]["triangles"]);
    CHECK(reports["sparse"]["watertight"] == true);
    REQUIRE(meshes["dense"].triangleCount() > 1000);
    const auto diff = test::compareMeshes(meshes["dense"], meshes["sparse"]);
    INFO(diff.text());
    CHECK(diff.identical());
    CHECK(test::compareMeshes(meshes["dense"], meshes["auto"]).identical());

    // Refused with a message: a bad name (usage, 2), pieces on the sparse path (usage, 2), a file
    // over the memory budget (streamed) on the sparse path (invalid input, 3).
    auto bad = test::runProcess(ISOLAB_CLI, {"iso", volumePath.string(), "--level", "500", "--path", "vdb"});
    CHECK(bad.status == 2);
    CHECK_THAT(bad.err, Catch::Contains("path"));
    auto piece = test::runProcess(ISOLAB_CLI, {"iso", volumePath.string(), "--level", "500", "--path", "sparse", "--piece", "0/2", "-o",
                                               (dir / "p0.ply").string()});
    CHECK(piece.status == 2);
    CHECK_THAT(piece.err, Catch::Contains("dense engine"));
    auto streamed = test::runProcess(ISOLAB_CLI, {"iso", volumePath.string(), "--level", "500", "--path", "sparse", "--max-memory", "64K"});
    CHECK(streamed.status == 3);
    CHECK_THAT(streamed.err, Catch::Contains("sparse path needs the volume in memory"));
}
