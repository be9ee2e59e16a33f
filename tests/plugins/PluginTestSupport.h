#pragma once
// Shared by the plugin tests: an analytic tetrahedron, and running isolab-cli with a clean plugin
// environment (no user folder, the fixture plugins on ISOLAB_PLUGIN_PATH when asked).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "TempDir.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::test {

/// The tetrahedron (0,0,0), (3,0,0), (0,6,0), (0,0,9), outward winding: volume 27 mm³, solid
/// centroid (0.75, 1.5, 2.25).
inline geom::TriangleMesh tetrahedron() {
    geom::TriangleMesh m;
    m.positions = {{0, 0, 0}, {3, 0, 0}, {0, 6, 0}, {0, 0, 9}};
    m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    return m;
}

struct CliRun {
    int status = -1;
    std::string out, err;
};

inline std::string shellQuote(const std::string& s) {
    std::string q(1, '\'');
    for (char c : s) {
        if (c == '\'') q.append("'\\''");
        else q.push_back(c);
    }
    q.push_back('\'');
    return q;
}

/// Runs isolab-cli with HOME and XDG_DATA_HOME in a scratch folder and ISOLAB_PLUGIN_PATH as given.
inline CliRun runCli(const std::vector<std::string>& args, const std::string& pluginPath = "") {
    static TempDir scratch;
    static int counter = 0;
    const auto errFile = scratch / ("stderr-" + std::to_string(counter++));
    std::string cmd = "env HOME=" + shellQuote(scratch.path().string()) + " XDG_DATA_HOME=" +
                      shellQuote((scratch / "xdg").string()) + " ISOLAB_PLUGIN_PATH=" + shellQuote(pluginPath) + " " +
                      shellQuote(ISOLAB_CLI);
    for (const auto& a : args) cmd.append(" ").append(shellQuote(a));
    cmd.append(" 2>").append(shellQuote(errFile.string())).append(" </dev/null");
    CliRun r;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buffer{};
    std::size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
    const int status = pclose(pipe);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::ifstream e(errFile);
    r.err.assign(std::istreambuf_iterator<char>(e), {});
    return r;
}

}  // namespace isolab::test
