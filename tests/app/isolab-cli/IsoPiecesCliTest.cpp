// isolab-cli iso --piece I/N and isolab-cli merge, as a farm runs them: one process per piece,
// then one merge, against one `iso` run of the same volume (an independent peer: the in-core
// engine). The merged mesh has the same vertices and triangles, volume and area; bad piece
// specifications and incomplete or damaged piece sets fail with a message and a non-zero exit.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "MeshCompare.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"

using namespace isolab;
using nlohmann::json;
using Catch::Matchers::Contains;

namespace {

test::ProcessRun cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args); }

json runOk(const std::vector<std::string>& args) {
    const auto r = cli(args);
    INFO(r.err);
    REQUIRE(r.status == 0);
    return json::parse(r.out);
}

}  // namespace

TEST_CASE("isolab-cli iso --piece + merge: the pieces of a raw NIfTI and of a gapped tilted DICOM series merge to the iso mesh", "[cli][pieces]") {
    test::TempDir dir;
    const bool dicom = GENERATE(false, true);
    CAPTURE(dicom);
    const auto volume = dicom ? dir / "torus-dicom" : dir / "torus.nii";
    std::vector<std::string> synth{"torus", "-o", volume.string(), "--dims", "48,44,30", "--spacing", "0.9,0.8,1.6"};
    if (dicom) synth.insert(synth.end(), {"--format", "dicom", "--tilt", "12", "--missing", "9,10,21"});
    const auto made = test::runProcess(ISOLAB_SYNTH, synth);
    INFO(made.err);
    REQUIRE(made.status == 0);
    const std::string level = std::to_string(json::parse(made.out)["suggested_level"].get<double>());

    const auto whole = runOk({"iso", volume.string(), "--level", level, "-o", (dir / "whole.ply").string()});
    const int count = 4;
    std::filesystem::create_directories(dir / "pieces");
    int64_t layersSeen = 0;
    for (int i = 0; i < count; ++i) {
        const auto piece = runOk({"iso", volume.string(), "--level", level, "--piece", std::to_string(i) + "/" + std::to_string(count), "-o",
                                  (dir / "pieces" / ("piece-" + std::to_string(i) + ".ply")).string()});
        CHECK(piece["piece"]["index"] == i);
        CHECK(piece["layers"][0] == layersSeen);
        layersSeen = piece["layers"][1].get<int64_t>();
    }
    CHECK(layersSeen == (dicom ? 26 : 29));
    const auto merged = runOk({"merge", (dir / "pieces").string(), "-o", (dir / "merged.ply").string()});
    CHECK(merged["pieces"] == count);
    CHECK(merged["triangles"] == whole["triangles"]);
    CHECK(merged["vertices"] == whole["vertices"]);
    CHECK(merged["watertight"] == true);
    CHECK(merged["volume_mm3"].get<double>() == Approx(whole["volume_mm3"].get<double>()).epsilon(1e-9));
    CHECK(merged["area_mm2"].get<double>() == Approx(whole["area_mm2"].get<double>()).epsilon(1e-9));
    auto a = geom::readMesh(dir / "whole.ply"), b = geom::readMesh(dir / "merged.ply");
    REQUIRE(a);
    REQUIRE(b);
    const auto difference = test::compareMeshes(*a, *b, 1e-6);
    INFO(difference.text());
    CHECK(difference.identical());
    CHECK(difference.maxNormalDifference == 0);

    // A quoted pattern, and the other mesh formats.
    for (const char* out : {"merged.stl", "merged.obj"}) {
        const auto again = runOk({"merge", (dir / "pieces" / "piece-*.ply").string(), "-o", (dir / out).string()});
        CHECK(again["triangles"] == whole["triangles"]);
        CHECK(std::filesystem::file_size(dir / out) > 0);
    }
}

TEST_CASE("isolab-cli iso --piece: a bad piece, too many pieces or a wrong output fail with a message", "[cli][pieces]") {
    test::TempDir dir;
    const auto volume = dir / "sphere.nii";
    const auto made = test::runProcess(ISOLAB_SYNTH, {"sphere", "-o", volume.string(), "--dims", "20,20,12"});
    REQUIRE(made.status == 0);
    const auto out = (dir / "p.ply").string();
    struct Case {
        std::vector<std::string> extra;
        int status;
        std::string message;
    };
    const std::vector<Case> cases{
        {{"--piece", "1-4", "-o", out}, 2, "is not I/N"},
        {{"--piece", "4/4", "-o", out}, 2, "numbered 0 to 3"},
        {{"--piece", "0/0", "-o", out}, 2, "at least 1"},
        {{"--piece", "0/12", "-o", out}, 3, "only 11 cube layers"},
        {{"--piece", "0/2"}, 2, "-o PIECE.ply"},
        {{"--piece", "0/2", "-o", (dir / "p.stl").string()}, 2, "a piece file is a .ply file"},
        {{"--piece", "0/2", "--method", "mc", "-o", out}, 2, "mc33"},
        {{"--piece", "0/2", "--smooth", "3", "-o", out}, 2, "after 'merge'"},
    };
    for (const auto& c : cases) {
        std::vector<std::string> args{"iso", volume.string(), "--level", "500"};
        args.insert(args.end(), c.extra.begin(), c.extra.end());
        CAPTURE(c.extra);
        const auto r = cli(args);
        CHECK(r.status == c.status);
        CHECK_THAT(r.err, Contains(c.message));
        CHECK(r.out.empty());
    }
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("isolab-cli merge: a missing, foreign or truncated piece fails naming it", "[cli][pieces]") {
    test::TempDir dir;
    const auto volume = dir / "sphere.nii";
    REQUIRE(test::runProcess(ISOLAB_SYNTH, {"sphere", "-o", volume.string(), "--dims", "20,20,12"}).status == 0);
    std::filesystem::create_directories(dir / "pieces");
    for (int i = 0; i < 3; ++i)
        runOk({"iso", volume.string(), "--level", "500", "--piece", std::to_string(i) + "/3", "-o", (dir / "pieces" / ("p" + std::to_string(i) + ".ply")).string()});
    const auto merge = [&](const std::string& input) { return cli({"merge", input, "-o", (dir / "out.ply").string()}); };
    REQUIRE(merge((dir / "pieces").string()).status == 0);
    std::filesystem::remove(dir / "out.ply");
    {
        const auto r = merge((dir / "pieces" / "p[02].ply").string());
        CHECK(r.status == 3);
        CHECK_THAT(r.err, Contains("pieces are missing (piece 1)"));
    }
    {
        // Piece 1 of another level beside the others.
        runOk({"iso", volume.string(), "--level", "400", "--piece", "1/3", "-o", (dir / "other.ply").string()});
        std::filesystem::copy_file(dir / "other.ply", dir / "pieces" / "p1.ply", std::filesystem::copy_options::overwrite_existing);
        const auto r = merge((dir / "pieces").string());
        CHECK(r.status == 3);
        CHECK_THAT(r.err, Contains("different levels"));
    }
    {
        const std::string bytes = test::readText(dir / "other.ply");
        test::writeBytes(dir / "pieces" / "p1.ply", bytes.substr(0, bytes.size() - 5));
        const auto r = merge((dir / "pieces").string());
        CHECK(r.status == 3);
        CHECK_THAT(r.err, Contains("p1.ply"));
        CHECK_THAT(r.err, Contains("truncated"));
    }
    {
        const auto r = merge((dir / "empty").string());
        CHECK(r.status == 3);
        CHECK_THAT(r.err, Contains("empty"));
    }
    CHECK_FALSE(std::filesystem::exists(dir / "out.ply"));
}
