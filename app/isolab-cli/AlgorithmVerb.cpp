// isolab-cli's algorithm verbs: every registered algorithm (the built-in volume ones and each
// plugin's) runs the same way, from its parameter table, so `isolab-cli VERB --param value` and
// `isolab-cli run ID --param=value` run exactly what a panel runs. Exit status as everywhere: 2 for
// a bad parameter, 3 when the run fails on its input.
#include "AlgorithmVerb.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <sstream>

#include "isolab/builtin/BuiltinAlgorithms.h"
#include "isolab/plugin/Json.h"
#include "isolab/plugin/SceneFile.h"

namespace isolab::cli {

using nlohmann::json;
using namespace isolab::plugin;

namespace {

/// Progress on stderr, only when it is a terminal.
Context::ProgressFn terminalProgress() {
    if (!isatty(STDERR_FILENO)) return {};
    return [](double fraction, std::string_view stage) {
        const std::string name = stage.empty() ? "running" : std::string(stage);
        std::fprintf(stderr, "\r%-12s %3d%%", name.c_str(), static_cast<int>(fraction * 100));
        if (fraction >= 1.0) std::fprintf(stderr, "\r%-20s\r", "");
        std::fflush(stderr);
        return true;
    };
}

/// Whether every error is about one of the algorithm's parameter values: parameterError's form at
/// the algorithm's id (a scene file's node property errors read the same, located at the file).
bool allParameterErrors(const std::vector<Diagnostic>& diagnostics, const std::string& algorithmId) {
    bool any = false;
    for (const auto& d : diagnostics) {
        if (d.severity != Severity::Error) continue;
        if (!isParameterError(d) || d.location != algorithmId) return false;
        any = true;
    }
    return any;
}

}  // namespace

PluginHost& loadedHost() {
    PluginHost& host = sharedPluginHost();
    static const bool loaded = [&] {
        builtin::addBuiltinAlgorithms(host);
        host.loadDefaultPlugins();
        return true;
    }();
    (void)loaded;
    return host;
}

int runAlgorithmCommand(const AlgorithmCommand& command) {
    PluginHost& host = loadedHost();
    const Algorithm& algorithm = command.algorithm();
    auto validated = command.values();
    if (!validated) {
        for (const auto& d : validated.diagnostics()) fail(d.text());
        std::cerr << "run 'isolab-cli " << command.usage() << " --help' for usage\n";
        return ExitUsage;
    }

    std::optional<Scene> scene;
    const auto scenePath = command.scenePath();
    if (scenePath) {
        auto loaded = loadScene(*scenePath, &host.registry().nodeTypes());
        if (!loaded) {
            fail(loaded.errorText());
            return ExitInvalidInput;
        }
        for (const auto& d : loaded.diagnostics()) fail("warning: " + d.text());
        scene = std::move(*loaded);
        scene->setNodeTypes(&host.registry().nodeTypes());
    }
    Context context(terminalProgress(), scene ? &*scene : nullptr, &host.registry());
    auto result = runAlgorithm(algorithm, *validated, context);
    for (const auto& d : result.diagnostics())
        if (d.severity == Severity::Warning) fail("warning: " + d.text());
    if (!result) {
        for (const auto& d : result.diagnostics())
            if (d.severity == Severity::Error) fail(d.text());
        // A value the table could not check (a memory size) is a usage error, as validation's are.
        if (allParameterErrors(result.diagnostics(), algorithm.info().id)) {
            std::cerr << "run 'isolab-cli " << command.usage() << " --help' for usage\n";
            return ExitUsage;
        }
        return ExitInvalidInput;
    }
    // A nested report (the built-in volume verbs) is printed as it is; a flat one with scene_changed.
    const bool nested = !context.reportJson().empty();
    json out = nested ? json::parse(context.reportJson()) : reportToJson(result->report);
    if (!nested) out["scene_changed"] = false;
    if (result->command && scene) {
        UndoStack undo(*scene);
        if (auto ok = undo.push(std::move(result->command)); !ok) {
            fail(*scenePath + ": " + ok.errorText());
            return ExitInvalidInput;
        }
        if (auto ok = saveScene(*scene, *scenePath); !ok) {
            fail(ok.errorText());
            return ExitInvalidInput;
        }
        out["scene_changed"] = true;
    }
    std::cout << out.dump(2) << std::endl;
    return ExitOk;
}

int runPluginsVerb() {
    std::cout << pluginReportJson(loadedHost()).dump(2) << std::endl;
    return ExitOk;
}

std::string pluginsHelp() {
    return "usage: isolab-cli plugins\n\n"
           "Lists the loaded plugins (name, version, API version, verbs, algorithms) and those skipped, as JSON.\n\n"
           "JSON keys: api_version, search_path, builtin {algorithms [{id, verb, parameters}], verbs, node_types, importers,\n"
           "exporters}, plugins [{name, version, api_version, path, description, verbs, algorithms [{id, verb, parameters}],\n"
           "node_types, importers, exporters, renderers, video_exporters}], failed [{path, name, reason}].\n"
           "Plugins are searched in $ISOLAB_PLUGIN_PATH (colon-separated), ~/.local/share/isolab/plugins and\n"
           "<install prefix>/lib/isolab/plugins.\n";
}

std::string runListing() {
    std::ostringstream out;
    out << "usage: isolab-cli run ALGORITHM [--NAME=VALUE ...]\n\n"
           "Runs any registered algorithm by its id, every parameter an option (--NAME=VALUE or --NAME VALUE;\n"
           "a flag for a boolean that is off by default, --no-NAME for one that is on). The options and\n"
           "their help come from the algorithm's parameter table, the same table the application's panel\n"
           "is made from, so both run the same thing. Run 'isolab-cli run ALGORITHM --help' for its options.\n\n"
           "algorithms:\n";
    for (const Algorithm* a : loadedHost().registry().algorithms()) {
        const AlgorithmInfo info = a->info();
        std::string name = "  " + info.id;
        name += name.size() < 24 ? std::string(24 - name.size(), ' ') : std::string("  ");
        out << name << info.summary << " (verb '" << info.verb << "')\n";
    }
    return out.str();
}

}  // namespace isolab::cli
