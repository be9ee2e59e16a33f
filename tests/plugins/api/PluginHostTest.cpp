// The loader: the example plugin by path through the same host users get; broken plugins (wrong
// API version, no entry point, exception during registration, invalid registration, not a shared
// library) each skipped with the reason while the others load.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

#include "isolab/plugin/Version.h"
#include "PluginTestSupport.h"
#include "isolab/plugin/Json.h"
#include "isolab/plugin/Plugin.h"
#include "isolab/plugin/PluginHost.h"

using namespace isolab;
using namespace isolab::plugin;
namespace fs = std::filesystem;

namespace {
void writeFile(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
}
const FailedPlugin* failureFor(const PluginHost& host, const std::string& fileStem) {
    for (const auto& f : host.failed())
        if (f.path.stem().string() == fileStem) return &f;
    return nullptr;
}
}  // namespace

TEST_CASE("PluginHost: the example plugin loads by path and registers its algorithm and verb", "[plugins][host]") {
    PluginHost host;
    REQUIRE(host.loadPlugin(ISOLAB_EXAMPLE_PLUGIN));
    REQUIRE(host.loaded().size() == 1);
    const LoadedPlugin& p = host.loaded().front();
    CHECK(p.name == "example");
    CHECK(p.version == "1.0.0");
    CHECK(p.apiVersionMajor == kApiVersionMajor);
    CHECK(p.contribution.algorithms == std::vector<std::string>{"example.scale-mesh"});
    CHECK(p.contribution.verbs == std::vector<std::string>{"scale-mesh"});
    const Algorithm* a = host.registry().algorithmForVerb("scale-mesh");
    REQUIRE(a != nullptr);
    CHECK(a->info().id == "example.scale-mesh");
    CHECK(host.registry().ownerOf("algorithm", "example.scale-mesh") == "example");
    CHECK(host.failed().empty());

    // Loading the same file again is not a second plugin.
    CHECK(host.loadPlugin(ISOLAB_EXAMPLE_PLUGIN));
    CHECK(host.loaded().size() == 1);
}

TEST_CASE("PluginHost: broken plugins are skipped with the reason and the others load", "[plugins][host]") {
    PluginHost host;
    host.loadFolders({ISOLAB_FIXTURE_PLUGIN_DIR, fs::path(ISOLAB_EXAMPLE_PLUGIN).parent_path()});

    std::vector<std::string> loaded;
    for (const auto& p : host.loaded()) loaded.push_back(p.name);
    std::sort(loaded.begin(), loaded.end());
    // The fixtures' good plugin and the example load; the project's other real plugins in the same
    // folder may load too, but no broken fixture does.
    CHECK(std::find(loaded.begin(), loaded.end(), "example") != loaded.end());
    CHECK(std::find(loaded.begin(), loaded.end(), "fixture-good") != loaded.end());
    for (const auto& name : loaded) CHECK((name.rfind("fixture-", 0) != 0 || name == "fixture-good"));
    CHECK(host.registry().algorithm("fixture-good.add") != nullptr);
    CHECK(host.registry().nodeTypes().find("fixture-good.marker") != nullptr);
    CHECK(host.registry().algorithm("example.scale-mesh") != nullptr);

    const FailedPlugin* wrongApi = failureFor(host, "fixture_wrong_api");
    REQUIRE(wrongApi != nullptr);
    CHECK_THAT(wrongApi->reason, Catch::Contains("plugin API 2.0") && Catch::Contains("major versions must match"));

    const FailedPlugin* noEntry = failureFor(host, "fixture_no_entry");
    REQUIRE(noEntry != nullptr);
    CHECK_THAT(noEntry->reason, Catch::Contains("no entry point isolab_plugin_entry"));

    const FailedPlugin* throws = failureFor(host, "fixture_throws");
    REQUIRE(throws != nullptr);
    CHECK(throws->name == "fixture-throws");
    CHECK_THAT(throws->reason, Catch::Contains("registration failed: fixture: registration fails on purpose"));
    // All or nothing: the algorithm it added before throwing is not registered.
    CHECK(host.registry().algorithm("fixture-throws.half") == nullptr);

    const FailedPlugin* invalid = failureFor(host, "fixture_invalid");
    REQUIRE(invalid != nullptr);
    CHECK_THAT(invalid->reason, Catch::Contains("parameter 'level' has an invalid default"));
    CHECK(host.registry().algorithm("fixture-invalid.bad") == nullptr);

    CHECK(host.failed().size() == 4);
    const std::string report = pluginReport(host);
    CHECK_THAT(report, Catch::Contains("example 1.0.0 (API " + isolab::plugin::apiVersionText(isolab::plugin::kApiVersionMajor, isolab::plugin::kApiVersionMinor) + ")") && Catch::Contains("fixture_wrong_api.so: built for plugin API 2.0"));
}

TEST_CASE("PluginHost: a file that is not a shared library is reported by dlopen's reason", "[plugins][host]") {
    test::TempDir dir;
    std::mt19937 rng(7);
    std::string garbage(512, '\0');
    for (auto& c : garbage) c = static_cast<char>(rng() & 0xff);
    writeFile(dir / "garbage.so", garbage);
    writeFile(dir / "companion.ui.so", "ignored: panels are loaded by the application only");
    PluginHost host;
    host.loadFolders({dir.path(), dir / "missing-folder"});
    REQUIRE(host.failed().size() == 1);
    CHECK(host.failed().front().path.filename() == "garbage.so");
    CHECK_THAT(host.failed().front().reason, Catch::Contains("cannot load:"));
    CHECK(host.loaded().empty());
    CHECK(host.searchedFolders().size() == 2);
}

TEST_CASE("PluginHost: a second plugin of the same name is skipped as a duplicate", "[plugins][host]") {
    test::TempDir dir;
    fs::copy_file(ISOLAB_EXAMPLE_PLUGIN, dir / "example-copy.so");
    PluginHost host;
    REQUIRE(host.loadPlugin(ISOLAB_EXAMPLE_PLUGIN));
    CHECK_FALSE(host.loadPlugin(dir / "example-copy.so"));
    REQUIRE(host.failed().size() == 1);
    CHECK_THAT(host.failed().front().reason, Catch::Contains("a plugin named 'example' is already loaded"));
}

TEST_CASE("PluginHost: the search path puts ISOLAB_PLUGIN_PATH first, then the user and install folders", "[plugins][host]") {
    ::setenv("ISOLAB_PLUGIN_PATH", "/a/one::/b/two", 1);
    ::setenv("XDG_DATA_HOME", "/xdg", 1);
    const auto path = defaultPluginSearchPath();
    ::unsetenv("ISOLAB_PLUGIN_PATH");
    ::unsetenv("XDG_DATA_HOME");
    REQUIRE(path.size() == 4);
    CHECK(path[0] == "/a/one");
    CHECK(path[1] == "/b/two");
    CHECK(path[2] == "/xdg/isolab/plugins");
    CHECK(path[3].filename() == "plugins");
    CHECK(path[3].parent_path().filename() == "isolab");
}

TEST_CASE("PluginHost: the core registers the scene node types and OBJ/PLY/STL IO", "[plugins][host]") {
    PluginHost host;
    const std::vector<std::string> core{"group", "volume", "overlay", "labelmap", "mesh", "primitive", "csg", "sweep", "curve", "surface", "light", "camera", "animation", "material"};
    for (const std::string& type : core) CHECK(host.registry().nodeTypes().find(type) != nullptr);
    CHECK(host.registry().meshImporterFor("a/b.PLY") != nullptr);
    CHECK(host.registry().meshExporterFor("x.stl") != nullptr);
    CHECK(host.registry().meshImporterFor("x.vtk") == nullptr);
    const auto j = pluginReportJson(host);
    CHECK(j["builtin"]["node_types"].size() == core.size());
    CHECK(j["plugins"].empty());
}

TEST_CASE("Registry: clashing ids and verbs are refused as a whole", "[plugins][registry]") {
    Registry registry;
    registry.reserveVerbs({"iso"});
    auto algorithm = [](std::string id, std::string verb) {
        return makeAlgorithm({std::move(id), "", "", "", std::move(verb), {}, ""}, {},
                             [](const ParameterValues&, Context&) -> Result<RunOutput> { return RunOutput{}; });
    };
    Registrar first("one");
    first.addAlgorithm(algorithm("one.a", "do-a"));
    REQUIRE(registry.add(std::move(first)));

    Registrar second("two");
    second.addAlgorithm(algorithm("two.ok", "do-ok"));
    second.addAlgorithm(algorithm("one.a", "do-b"));   // id taken
    second.addAlgorithm(algorithm("two.c", "do-a"));   // verb taken
    second.addAlgorithm(algorithm("two.d", "iso"));    // built-in verb
    auto status = registry.add(std::move(second));
    REQUIRE_FALSE(status);
    CHECK(status.diagnostics().size() == 3);
    CHECK(registry.algorithm("two.ok") == nullptr);
    CHECK(registry.algorithms().size() == 1);
}
