// The built-in verbs are registered algorithms (volume.info, volume.iso, volume.slice,
// volume.implicit): `isolab-cli run ID` gives what the verb gives, every algorithm's --help lists
// its whole parameter table, and the values are typed and checked by that table (negative numbers,
// enums naming their choices, sizes). Runs the real binaries on data-synth phantoms.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "RunProcess.h"
#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"

using namespace isolab;
using nlohmann::json;

namespace {

test::ProcessRun cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args, {{"ISOLAB_PLUGIN_PATH", ""}}); }

std::string bytesOf(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// isolab-synth's sphere of radius 12 mm on a 0.8 x 0.9 x 1.5 mm grid, inside @p inside, outside 0.
std::filesystem::path synthSphere(const test::TempDir& dir, int inside) {
    const auto path = dir / ("sphere" + std::to_string(inside) + ".nii.gz");
    const auto r = test::runProcess(ISOLAB_SYNTH, {"sphere", "-o", path.string(), "--dims", "48,44,30", "--spacing", "0.8,0.9,1.5",
                                                   "--radius", "12", "--inside", std::to_string(inside), "--outside", "0"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    return path;
}

json withoutTimes(json j) {
    j.erase("seconds");
    j.erase("output");
    return j;
}

}  // namespace

TEST_CASE("isolab-cli run volume.iso: the same JSON and mesh bytes as iso", "[cli][builtin]") {
    test::TempDir dir;
    const auto volume = synthSphere(dir, 1000);
    const auto a = dir / "verb.ply", b = dir / "run.ply";
    const auto verb = cli({"iso", volume.string(), "--level", "500", "-o", a.string(), "--smooth", "3"});
    const auto run = cli({"run", "volume.iso", "--input=" + volume.string(), "--level=500", "--output=" + b.string(), "--smooth=3"});
    INFO(verb.err << run.err);
    REQUIRE(verb.status == 0);
    REQUIRE(run.status == 0);
    const json v = json::parse(verb.out), r = json::parse(run.out);
    CHECK(v["triangles"].get<long long>() > 1000);
    CHECK(v["area_mm2"].get<double>() == Approx(4 * geom::kPi * 12 * 12).epsilon(0.02));
    CHECK(v["postprocess"]["smooth"]["iterations"] == 3);
    CHECK(v["output"] == a.string());
    CHECK(withoutTimes(v) == withoutTimes(r));
    CHECK(bytesOf(a) == bytesOf(b));

    // info and slice the same way.
    const auto infoVerb = cli({"info", volume.string()});
    const auto infoRun = cli({"run", "volume.info", "--input", volume.string()});
    REQUIRE(infoVerb.status == 0);
    CHECK(json::parse(infoVerb.out) == json::parse(infoRun.out));
    CHECK(json::parse(infoVerb.out)["dims"] == json::array({48, 44, 30}));
    const auto pa = dir / "verb.png", pb = dir / "run.png";
    REQUIRE(cli({"slice", volume.string(), "-o", pa.string(), "--axis", "coronal"}).status == 0);
    REQUIRE(cli({"run", "volume.slice", "--input=" + volume.string(), "--output=" + pb.string(), "--axis=coronal"}).status == 0);
    CHECK(bytesOf(pa) == bytesOf(pb));
}

TEST_CASE("isolab-cli: negative numbers are values, --level -500 and --level=-500 alike", "[cli][builtin]") {
    test::TempDir dir;
    const auto volume = synthSphere(dir, -1000);
    const auto spaced = cli({"iso", volume.string(), "--level", "-500"});
    const auto joined = cli({"iso", volume.string(), "--level=-500"});
    const auto run = cli({"run", "volume.iso", "--level", "-500", "--input", volume.string()});
    INFO(spaced.err << joined.err << run.err);
    REQUIRE(spaced.status == 0);
    REQUIRE(joined.status == 0);
    REQUIRE(run.status == 0);
    const json s = json::parse(spaced.out);
    CHECK(s["level"] == -500.0);
    CHECK(s["area_mm2"].get<double>() == Approx(4 * geom::kPi * 12 * 12).epsilon(0.02));
    CHECK(withoutTimes(s) == withoutTimes(json::parse(joined.out)));
    CHECK(withoutTimes(s) == withoutTimes(json::parse(run.out)));
    // A negative value where the table forbids it is a usage error naming the range.
    const auto negative = cli({"info", volume.string(), "--volume", "-1"});
    CHECK(negative.status == 2);
    CHECK_THAT(negative.err, Catch::Contains("parameter 'volume' -1 is outside the range [0, inf)"));
}

TEST_CASE("isolab-cli: bad values of the built-in verbs exit 2 naming the parameter and what it takes", "[cli][builtin]") {
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const auto c = GENERATE(Case{{"iso", "x.nii", "--level", "1", "--method", "flying"}, "parameter 'method' 'flying' is not one of mc33, mc"},
                            Case{{"slice", "x.nii", "-o", "x.png", "--axis", "oblique"}, "'oblique' is not one of axial, coronal, sagittal"},
                            Case{{"slice", "x.nii", "-o", "x.jpg"}, "parameter 'output' 'x.jpg' needs the extension .png"},
                            Case{{"iso", "x.nii", "--level", "1", "--smooth", "2.5"}, "parameter 'smooth' needs a whole number, not '2.5'"},
                            Case{{"iso", "x.nii", "--level", "1", "--smooth", "10001"}, "is outside the range [0, 10000]"},
                            Case{{"iso", "x.nii", "--level", "1", "--decimate", "0"}, "parameter 'decimate' 0 is outside the range (0, 1]"},
                            Case{{"info", "x.nii", "--threads", "2000"}, "parameter 'threads' 2000 is outside the range [0, 1024]"},
                            Case{{"info", "x.nii", "--max-memory", "lots"}, "parameter 'max-memory' 'lots' is not a memory size"},
                            Case{{"run", "volume.info", "--input=x.nii", "--max-memory=lots"}, "parameter 'max-memory'"},
                            Case{{"implicit", "s.json", "--resolution", "0"}, "parameter 'resolution' 0 is outside the range (0, inf)"},
                            Case{{"iso", "x.nii"}, "parameter 'level' is required"},
                            Case{{"iso", "x.nii", "--level"}, "--level"},
                            Case{{"iso", "x.nii", "y.nii", "--level", "1"}, "unexpected argument 'y.nii'"},
                            Case{{"slice", "x.nii", "-o", "x.png", "--axes", "axial"}, "unknown option '--axes' for 'slice'"});
    CAPTURE(c.args);
    const auto r = cli(c.args);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::StartsWith("isolab-cli: ") && Catch::Contains(c.message));
    CHECK_THAT(r.err, Catch::Contains("for usage"));
    CHECK(r.out.empty());
}

TEST_CASE("isolab-cli: every registered algorithm's --help lists each of its parameters", "[cli][builtin]") {
    const auto plugins = cli({"plugins"});
    REQUIRE(plugins.status == 0);
    const json listed = json::parse(plugins.out);
    std::vector<json> algorithms(listed["builtin"]["algorithms"].begin(), listed["builtin"]["algorithms"].end());
    std::vector<std::string> builtinIds;
    for (const auto& a : algorithms) builtinIds.push_back(a["id"]);
    // The volume algorithms first; the segmentation and DICOM network ones follow (their own files).
    REQUIRE(builtinIds.size() >= 4);
    CHECK(std::vector<std::string>(builtinIds.begin(), builtinIds.begin() + 4) ==
          std::vector<std::string>{"volume.info", "volume.iso", "volume.slice", "volume.implicit"});
    const json verbs = listed["builtin"]["verbs"];
    REQUIRE(verbs.size() == builtinIds.size());
    CHECK(json(std::vector<json>(verbs.begin(), verbs.begin() + 4)) == json::array({"info", "iso", "slice", "implicit"}));
    for (const auto& plugin : listed["plugins"])
        for (const auto& a : plugin["algorithms"]) algorithms.push_back(a);
    const auto top = cli({"--help"});
    REQUIRE(top.status == 0);
    const auto list = cli({"run", "--help"});
    REQUIRE(list.status == 0);
    for (const auto& algorithm : algorithms) {
        const std::string id = algorithm["id"], verb = algorithm["verb"];
        CAPTURE(id);
        CHECK_THAT(top.out, Catch::Contains("\n  " + verb + " "));
        CHECK_THAT(list.out, Catch::Contains("  " + id + " "));
        const auto byVerb = cli({verb, "--help"});
        const auto byRun = cli({"run", id, "--help"});
        CHECK(byVerb.status == 0);
        CHECK(byRun.status == 0);
        CHECK(cli({"help", verb}).out == byVerb.out);
        CHECK(cli({"help", "run", id}).out == byRun.out);
        const auto& positionals = algorithm["positionals"];
        for (const auto& p : algorithm["parameters"]) {
            const std::string name = p["name"];
            const bool onByDefault = p["type"] == "bool" && p.contains("default") && p["default"] == true;
            const std::string option = "--" + std::string(onByDefault ? "no-" : "") + name;
            CHECK_THAT(byRun.out, Catch::Contains(option));
            std::string upper = name;
            for (auto& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
            const bool positional = std::find(positionals.begin(), positionals.end(), name) != positionals.end();
            CHECK_THAT(byVerb.out, Catch::Contains(positional ? " " + upper : option));
            if (p.contains("choices"))
                for (const auto& choice : p["choices"]) CHECK_THAT(byVerb.out, Catch::Contains(choice.get<std::string>()));
        }
    }
}
