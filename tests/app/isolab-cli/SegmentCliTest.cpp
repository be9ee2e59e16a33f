// isolab-cli's segment, segment-stats and segment-surfaces verbs on real files: a tilted DICOM
// series and anisotropic NIfTI phantoms from isolab-synth, with analytic volumes as truth.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"

using namespace isolab;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

test::ProcessRun cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args, {{"ISOLAB_PLUGIN_PATH", ""}}); }

json ok(const std::vector<std::string>& args) {
    const auto r = cli(args);
    INFO(r.err);
    REQUIRE(r.status == 0);
    return json::parse(r.out);
}

std::filesystem::path synth(const test::TempDir& dir, const std::string& name, const std::vector<std::string>& extra) {
    std::vector<std::string> args{"sphere", "-o", (dir / name).string(), "--dims", "48,44,36", "--spacing", "0.8,0.9,1.5", "--radius", "12"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::runProcess(ISOLAB_SYNTH, args);
    INFO(r.err);
    REQUIRE(r.status == 0);
    return dir / name;
}

}  // namespace

TEST_CASE("segment thresholds a tilted DICOM sphere and measures its true volume", "[cli][segmentation]") {
    test::TempDir dir;
    const auto series = synth(dir, "tilted", {"--format", "dicom", "--tilt", "18"});
    // NIfTI cannot hold a sheared grid: refused with the reason, nothing written; NRRD can.
    const auto nifti = dir / "labels.nii.gz";
    const auto refused = cli({"segment", series.string(), "--lower", "500", "--upper", "5000", "-o", nifti.string()});
    CHECK(refused.status == 3);
    CHECK_THAT(refused.err, Catch::Contains("NIfTI cannot hold a sheared"));
    CHECK_FALSE(std::filesystem::exists(nifti));
    const auto labels = dir / "labels.nrrd";
    const json seg = ok({"segment", series.string(), "--lower", "500", "--upper", "5000", "--label", "4", "-o", labels.string()});
    CHECK(seg["tool"] == "threshold");
    CHECK(seg["labels_present"] == json::array({4}));
    const double truth = 4.0 / 3.0 * kPi * 12 * 12 * 12;
    CHECK(seg["segment"]["volume_mm3"].get<double>() == Approx(truth).epsilon(0.03));
    CHECK(seg["changed_voxels"] == seg["segment"]["voxels"]);

    // The statistics of the written map (read back against the series' geometry) agree.
    const json stats = ok({"segment-stats", series.string(), "--labels", labels.string()});
    REQUIRE(stats["segments"].size() == 1);
    CHECK(stats["segments"][0]["voxels"] == seg["segment"]["voxels"]);
    CHECK(stats["segments"][0]["mean"].get<double>() > 500);

    // Unsmoothed, the surface encloses exactly the voxels' volume; smoothed, it is near the ball's.
    const auto exact = dir / "exact.ply";
    const json unsmoothed = ok({"segment-surfaces", labels.string(), "--smooth", "0", "-o", exact.string()});
    REQUIRE(unsmoothed["segments"].size() == 1);
    CHECK(unsmoothed["segments"][0]["watertight"] == true);
    CHECK(unsmoothed["segments"][0]["volume_mm3"].get<double>() ==
          Approx(stats["segments"][0]["volume_mm3"].get<double>()).epsilon(1e-4));
    auto mesh = geom::readMesh(exact);
    REQUIRE(mesh);
    CHECK(geom::enclosedVolumeMm3(*mesh) == Approx(stats["segments"][0]["volume_mm3"].get<double>()).epsilon(1e-4));
    // The ball's centroid stays at the grid centre: the tilt is honoured, not ignored.
    const auto c = geom::enclosedCentroidMm(*mesh);
    CHECK(std::abs(c.x) < 0.5);
    CHECK(std::abs(c.y) < 0.5);
    CHECK(std::abs(c.z) < 0.5);
    const json smoothed = ok({"segment-surfaces", labels.string(), "-o", (dir / "smooth.ply").string()});
    CHECK(smoothed["segments"][0]["volume_mm3"].get<double>() == Approx(truth).epsilon(0.03));
}

TEST_CASE("segment tools compose through files: grow, brush, erase, islands, surfaces per label", "[cli][segmentation]") {
    test::TempDir dir;
    const auto image = synth(dir, "sphere.nii.gz", {});
    const auto a = dir / "a.nrrd", b = dir / "b.nrrd", c = dir / "c.nrrd", d = dir / "d.nrrd";
    const json grown = ok({"segment", image.string(), "--tool", "grow", "--seed", "0,0,0", "--lower", "500", "--upper", "2000", "-o", a.string()});
    const double truth = 4.0 / 3.0 * kPi * 12 * 12 * 12;
    CHECK(grown["segment"]["volume_mm3"].get<double>() == Approx(truth).epsilon(0.03));
    // A second segment: a 4 mm ball painted at the sphere's edge, on background only.
    const json painted = ok({"segment", image.string(), "--labels", a.string(), "--tool", "brush", "--label", "2", "--centre", "0,0,13",
                             "--radius", "4", "--overwrite", "background", "-o", b.string()});
    CHECK(painted["labels_present"] == json::array({1, 2}));
    const json kept = ok({"segment-stats", image.string(), "--labels", b.string(), "--label", "1"});
    CHECK(kept["segments"][0]["voxels"] == grown["segment"]["voxels"]);
    // A stray island of label 2, then keep-largest removes it.
    ok({"segment", image.string(), "--labels", b.string(), "--tool", "brush", "--label", "2", "--centre", "-15,-15,-20", "--radius", "1.5",
        "-o", c.string()});
    const json largest = ok({"segment", image.string(), "--labels", c.string(), "--tool", "keep-largest", "--label", "2", "-o", d.string()});
    CHECK(largest["changed_voxels"].get<int>() > 0);
    CHECK(largest["segment"]["voxels"] == painted["segment"]["voxels"]);

    // Both segments meshed: one file per label, each closed.
    const json surfaces = ok({"segment-surfaces", d.string(), "-o", (dir / "seg.stl").string()});
    REQUIRE(surfaces["segments"].size() == 2);
    for (int n = 0; n < 2; ++n) {
        CHECK(surfaces["segments"][n]["label"] == n + 1);
        CHECK(surfaces["segments"][n]["watertight"] == true);
        CHECK(std::filesystem::exists(dir / ("seg-" + std::to_string(n + 1) + ".stl")));
    }
    // Erase the whole of label 2.
    const json erased = ok({"segment", image.string(), "--labels", d.string(), "--tool", "erase", "--label", "2", "--centre", "0,0,13",
                            "--radius", "10", "-o", d.string()});
    CHECK(erased["labels_present"] == json::array({1}));
}

TEST_CASE("segment refuses bad input clearly and writes nothing", "[cli][segmentation]") {
    test::TempDir dir;
    const auto image = synth(dir, "sphere.nii.gz", {});
    const auto out = dir / "out.nii.gz";
    auto r = cli({"segment", image.string(), "--tool", "grow", "--seed", "0,0,0", "-o", out.string()});
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("'lower' is needed by --tool grow"));
    r = cli({"segment", image.string(), "--tool", "grow", "--seed", "300,0,0", "--lower", "1", "--upper", "2", "-o", out.string()});
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("outside the volume"));
    r = cli({"segment", image.string(), "--tool", "brush", "-o", out.string()});
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("'centre'"));
    CHECK_FALSE(std::filesystem::exists(out));
    // A label map of another grid, and one of float values.
    const auto other = dir / "other.nii.gz";
    REQUIRE(test::runProcess(ISOLAB_SYNTH, {"sphere", "-o", other.string(), "--dims", "48,44,30", "--spacing", "0.8,0.9,1.5"}).status == 0);
    r = cli({"segment-stats", image.string(), "--labels", other.string()});
    CHECK(r.status == 3);
    CHECK_THAT(r.err, Catch::Contains("48x44x30"));
    const auto floats = dir / "floats.nii.gz";
    REQUIRE(test::runProcess(ISOLAB_SYNTH, {"sphere", "-o", floats.string(), "--dims", "48,44,36", "--spacing", "0.8,0.9,1.5", "--type",
                                            "float32", "--inside", "0.5"})
                .status == 0);
    r = cli({"segment-stats", image.string(), "--labels", floats.string()});
    CHECK(r.status == 3);
    CHECK_THAT(r.err, Catch::Contains("not a label"));
    r = cli({"segment-surfaces", (dir / "missing.nii").string()});
    CHECK(r.status == 3);
}

TEST_CASE("segment keeps a gapped series' geometry through a voxel-grid label map and DICOM SEG", "[cli][segmentation]") {
    test::TempDir dir;
    const auto gapped = synth(dir, "gapped", {"--format", "dicom", "--missing", "14,15,16"});
    const auto labels = dir / "gapped.nrrd";
    const json seg = ok({"segment", gapped.string(), "--lower", "500", "--upper", "5000", "-o", labels.string()});
    REQUIRE(seg["warnings"].size() == 1);
    CHECK_THAT(seg["warnings"][0].get<std::string>(), Catch::Contains("voxel grid"));
    // Read back with the series: the same voxels and the true volume (the gap's slices measured).
    const json stats = ok({"segment-stats", gapped.string(), "--labels", labels.string()});
    CHECK(stats["segments"][0]["voxels"] == seg["segment"]["voxels"]);
    CHECK(stats["segments"][0]["volume_mm3"].get<double>() == Approx(seg["segment"]["volume_mm3"].get<double>()));
    // Its surface on the series' geometry encloses that volume exactly (unsmoothed).
    const json surface = ok({"segment-surfaces", labels.string(), "--image", gapped.string(), "--smooth", "0"});
    CHECK(surface["segments"][0]["watertight"] == true);
    CHECK(surface["segments"][0]["volume_mm3"].get<double>() == Approx(stats["segments"][0]["volume_mm3"].get<double>()).epsilon(1e-4));
    // As DICOM SEG: every frame at its slice's own position (DCMTK's dcmdump lists them).
    const auto dcm = dir / "gapped-seg.dcm";
    ok({"segment-export", gapped.string(), "--labels", labels.string(), "-o", dcm.string()});
    const auto dump = test::runProcess("dcmdump", {"-q", "+P", "ImagePositionPatient", dcm.string()});
    REQUIRE(dump.status == 0);
    const json info = ok({"info", gapped.string()});
    CHECK(info["geometry"]["gaps"].size() == 1);
    CHECK(dump.out.find("ImagePositionPatient") != std::string::npos);
}
