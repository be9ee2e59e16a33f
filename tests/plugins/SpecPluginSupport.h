#pragma once
// Shared by the primitives and sweeps plugin tests: run a verb of the real isolab-cli (the plugins
// load from the build tree's plugin folder), parse its JSON report, read back its mesh.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "PluginTestSupport.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"

namespace isolab::test {

struct VerbRun {
    CliRun run;
    nlohmann::json report;  ///< the printed report (null unless the exit status is 0)
};

inline VerbRun runVerb(const std::vector<std::string>& args) {
    VerbRun v{runCli(args), nullptr};
    INFO("isolab-cli stderr: " << v.run.err);
    if (v.run.status == 0) v.report = nlohmann::json::parse(v.run.out);
    return v;
}

/// The area of the regular n-gon inscribed in a circle of radius r.
inline double ngonArea(double r, int n) { return n * r * r * std::sin(2 * std::numbers::pi / n) / 2; }

inline void writeText(const std::filesystem::path& file, const std::string& text) {
    std::ofstream out(file);
    out << text;
}

/// The number of lines in @p text (a trailing newline does not start one).
inline std::size_t lineCount(const std::string& text) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < text.size(); ++i)
        if (text[i] == '\n' || i + 1 == text.size()) ++n;
    return n;
}

/// `isolab-cli VERB SPEC -o OUT` on the bad spec text @p specText (written to @p dir) exits 3 with
/// one line on stderr naming the JSON path @p path, and writes nothing.
inline void checkBadSpecRefused(const std::string& verb, const std::string& specText, const std::string& path,
                                const std::filesystem::path& dir) {
    CAPTURE(specText);
    const auto spec = dir / "bad.json";
    const auto out = dir / "never.ply";
    writeText(spec, specText);
    const auto r = runCli({verb, spec.string(), "-o", out.string()});
    CHECK(r.status == 3);
    CHECK_THAT(r.err, Catch::Contains(": " + path));
    CHECK(lineCount(r.err) == 1);
    CHECK_FALSE(std::filesystem::exists(out));
}

}  // namespace isolab::test
