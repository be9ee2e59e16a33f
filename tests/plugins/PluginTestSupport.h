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

#include "RunProcess.h"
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

using CliRun = ProcessRun;

/// Runs isolab-cli with HOME and XDG_DATA_HOME in a scratch folder and ISOLAB_PLUGIN_PATH as given.
inline CliRun runCli(const std::vector<std::string>& args, const std::string& pluginPath = "") {
    static TempDir home;
    return runProcess(ISOLAB_CLI, args,
                      {{"HOME", home.path().string()}, {"XDG_DATA_HOME", (home / "xdg").string()}, {"ISOLAB_PLUGIN_PATH", pluginPath}});
}

}  // namespace isolab::test
