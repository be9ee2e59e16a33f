// `isolab-cli run ALGORITHM --name=value`: every registered algorithm runs by its id, its options
// and --help made from its parameter table (the table the application's panels are made from), and
// gives what its own verb gives.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "PluginTestSupport.h"

using namespace isolab;
using nlohmann::json;

namespace {

std::string bytesOf(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("isolab-cli run: every registered algorithm, its options from its parameter table", "[plugins][cli][run]") {
    const auto plugins = test::runCli({"plugins"});
    REQUIRE(plugins.status == 0);
    const json listed = json::parse(plugins.out);
    const auto list = test::runCli({"run", "--help"});
    REQUIRE(list.status == 0);
    int algorithms = 0;
    for (const auto& plugin : listed["plugins"])
        for (const auto& algorithm : plugin["algorithms"]) {
            const std::string id = algorithm["id"];
            CAPTURE(id);
            ++algorithms;
            CHECK_THAT(list.out, Catch::Contains("  " + id));
            const auto help = test::runCli({"run", id, "--help"});
            CHECK(help.status == 0);
            CHECK_THAT(help.out, Catch::Contains("isolab-cli run " + id));
            for (const auto& p : algorithm["parameters"]) {
                const std::string name = p["name"];
                const bool onByDefault = p["type"] == "bool" && p.contains("default") && p["default"] == true;
                CHECK_THAT(help.out, Catch::Contains("--" + std::string(onByDefault ? "no-" : "") + name));
            }
        }
    CHECK(algorithms >= 7);  // example, primitives (2), sweeps (3), ray tracer (1)
    CHECK(test::runCli({"run"}).status == 2);
}

TEST_CASE("isolab-cli run: the same mesh and report as the algorithm's verb, bad ids and options are usage errors", "[plugins][cli][run]") {
    test::TempDir dir;
    const auto a = dir / "run.ply", b = dir / "verb.ply";
    const auto byRun = test::runCli({"run", "primitives.primitive", "--kind=torus", "--major=20", "--minor=5", "--output=" + a.string()});
    const auto byVerb = test::runCli({"primitive", "--kind", "torus", "--major", "20", "--minor", "5", "-o", b.string()});
    REQUIRE(byRun.status == 0);
    REQUIRE(byVerb.status == 0);
    json runReport = json::parse(byRun.out), verbReport = json::parse(byVerb.out);
    CHECK(runReport["triangles"].get<long long>() > 0);
    runReport.erase("output");
    verbReport.erase("output");
    for (auto* r : {&runReport, &verbReport}) r->erase("seconds");
    CHECK(runReport == verbReport);
    CHECK(bytesOf(a) == bytesOf(b));

    const auto unknown = test::runCli({"run", "primitives.nosuch"});
    CHECK(unknown.status == 2);
    CHECK_THAT(unknown.err, Catch::Contains("no registered algorithm 'primitives.nosuch'"));
    const auto badOption = test::runCli({"run", "primitives.primitive", "--bogus=1"});
    CHECK(badOption.status == 2);
    CHECK_THAT(badOption.err, Catch::Contains("--bogus") && Catch::Contains("run primitives.primitive --help"));
    const auto badValue = test::runCli({"run", "primitives.primitive", "--kind=torus", "--major=20", "--minor=30", "--output=" + a.string()});
    CHECK(badValue.status != 0);
    CHECK_THAT(badValue.err, Catch::Contains("minor radius must be smaller than the major radius"));
}
