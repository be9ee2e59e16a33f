// `isolab-cli plugins` and the plugin verbs: each algorithm's parameter table becomes a verb's
// options (its positionals first), so `isolab-cli VERB --param value` runs exactly what the panel
// runs. Exit status as everywhere: 2 for a bad parameter, 3 when the run fails on its input.
#include "PluginsCommand.h"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <sstream>

#include "Commands.h"
#include "isolab/plugin/Json.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/SceneFile.h"

namespace isolab::cli {

using nlohmann::json;
using namespace isolab::plugin;

namespace {

PluginHost& host() { return sharedPluginHost(); }

std::string valueName(const ParameterSpec& spec) {
    switch (spec.type) {
        case ParameterType::Bool: return "";
        case ParameterType::Int: return "N";
        case ParameterType::Double: return "X";
        case ParameterType::String: return "TEXT";
        case ParameterType::Enum: {
            std::string s;
            for (const auto& c : spec.choices) s += (s.empty() ? "" : "|") + c;
            return s;
        }
        case ParameterType::Path: return spec.pathRole == PathRole::Folder ? "DIR" : "PATH";
        case ParameterType::Vector3: return "X,Y,Z";
        case ParameterType::DoubleList: return "X,...";
        case ParameterType::NodeRef: return "NODE";
    }
    return "VALUE";
}

std::string optionHelp(const ParameterSpec& spec) {
    std::string help = spec.help;
    auto add = [&](const std::string& s) {
        if (!s.empty()) help += (help.empty() ? "" : "; ") + s;
    };
    if (spec.type != ParameterType::Enum) add(describeConstraints(spec));
    if (!spec.units.empty()) add("in " + spec.units);
    if (spec.defaultValue && spec.type != ParameterType::Bool) add("default " + formatValue(*spec.defaultValue));
    return help;
}

bool isFlagWithDefaultTrue(const ParameterSpec& spec) {
    return spec.type == ParameterType::Bool && spec.defaultValue && std::get<bool>(*spec.defaultValue);
}

/// The parameters a verb takes as positionals: the algorithm's own for its verb, none for
/// `isolab-cli run ID`, where every parameter is an option (--name=value).
std::vector<std::string> positionalsOf(const AlgorithmInfo& info, bool asRun) { return asRun ? std::vector<std::string>{} : info.positionals; }

/// A bool defaulting to false is a flag (--name); one defaulting to true is turned off with --no-name.
VerbSpec verbSpecFor(const Algorithm& algorithm, bool asRun = false) {
    AlgorithmInfo info = algorithm.info();
    info.positionals = positionalsOf(info, asRun);
    const auto parameters = algorithm.parameters();
    VerbSpec spec;
    spec.name = asRun ? "run " + info.id : info.verb;
    spec.summary = info.summary + " [plugin " + host().registry().ownerOf("algorithm", info.id) + ": " + info.id + "]";
    for (const auto& p : info.positionals) {
        const ParameterSpec* param = findParameter(parameters, p);
        std::string name = param ? param->name : p;
        for (auto& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        spec.positionals.push_back(name);
    }
    for (const auto& p : parameters) {
        if (std::find(info.positionals.begin(), info.positionals.end(), p.name) != info.positionals.end()) continue;
        if (p.type == ParameterType::Bool) {
            if (isFlagWithDefaultTrue(p)) spec.options.push_back({"no-" + p.name, 0, false, "", p.help + " (turns it off)"});
            else spec.options.push_back({p.name, p.shortName, false, "", p.help});
            continue;
        }
        spec.options.push_back({p.name, p.shortName, true, valueName(p), optionHelp(p), p.required()});
    }
    spec.options.push_back({"scene", 0, true, "SCENE.json",
                            "the document: node references resolve in it, and a change the algorithm makes is saved to it"});
    std::ostringstream details;
    if (!info.positionals.empty()) {
        details << "Arguments:\n";
        for (const auto& p : info.positionals)
            if (const ParameterSpec* param = findParameter(parameters, p)) details << "  " << p << ": " << optionHelp(*param) << "\n";
        details << "\n";
    }
    details << info.details << (info.details.empty() ? "" : "\n") << "Prints the run's report as JSON; warnings go to stderr.";
    spec.details = details.str();
    return spec;
}

int runAlgorithmVerb(const Algorithm& algorithm, const ParsedArgs& args, bool asRun) {
    AlgorithmInfo info = algorithm.info();
    info.positionals = positionalsOf(info, asRun);
    const std::string usage = asRun ? "run " + info.id : info.verb;
    const auto parameters = algorithm.parameters();
    ParameterValues given;
    auto parse = [&](const ParameterSpec& spec, const std::string& text) {
        auto value = parseParameterValue(spec, text);
        if (!value) throw UsageError{value.errorText()};
        given.set(spec.name, std::move(*value));
    };
    for (std::size_t i = 0; i < info.positionals.size(); ++i)
        if (const ParameterSpec* spec = findParameter(parameters, info.positionals[i])) parse(*spec, args.positionals.at(i));
    for (const auto& p : parameters) {
        if (p.type == ParameterType::Bool) {
            if (isFlagWithDefaultTrue(p)) {
                if (args.has("no-" + p.name)) given.set(p.name, false);
            } else if (args.has(p.name)) {
                given.set(p.name, true);
            }
        } else if (auto text = args.get(p.name)) {
            parse(p, *text);
        }
    }
    auto validated = validateParameters(parameters, given, info.id);
    if (!validated) {
        for (const auto& d : validated.diagnostics()) fail(d.text());
        std::cerr << "run 'isolab-cli " << usage << " --help' for usage\n";
        return ExitUsage;
    }

    std::optional<Scene> scene;
    if (auto scenePath = args.get("scene")) {
        auto loaded = loadScene(*scenePath, &host().registry().nodeTypes());
        if (!loaded) {
            fail(loaded.errorText());
            return ExitInvalidInput;
        }
        for (const auto& d : loaded.diagnostics()) fail("warning: " + d.text());
        scene = std::move(*loaded);
        scene->setNodeTypes(&host().registry().nodeTypes());
    }
    Context::ProgressFn progress;
    if (auto terminal = terminalProgress())
        progress = [terminal](double f, std::string_view stage) { return terminal(f, stage.empty() ? "running" : std::string(stage).c_str()); };
    Context context(progress, scene ? &*scene : nullptr, &host().registry());
    auto result = runAlgorithm(algorithm, *validated, context);
    for (const auto& d : result.diagnostics())
        if (d.severity == Severity::Warning) fail("warning: " + d.text());
    if (!result) {
        for (const auto& d : result.diagnostics())
            if (d.severity == Severity::Error) fail(d.text());
        return ExitInvalidInput;
    }
    json out = reportToJson(result->report);
    out["scene_changed"] = false;
    if (result->command && scene) {
        UndoStack undo(*scene);
        if (auto ok = undo.push(std::move(result->command)); !ok) {
            fail(*args.get("scene") + ": " + ok.errorText());
            return ExitInvalidInput;
        }
        if (auto ok = saveScene(*scene, *args.get("scene")); !ok) {
            fail(ok.errorText());
            return ExitInvalidInput;
        }
        out["scene_changed"] = true;
    }
    std::cout << out.dump(2) << std::endl;
    return ExitOk;
}

int runPlugins(const ParsedArgs&) {
    std::cout << pluginReportJson(host()).dump(2) << std::endl;
    return ExitOk;
}

const VerbRegistration pluginsVerb{
    {{"plugins", "Lists the loaded plugins (name, version, API version, verbs, algorithms) and those skipped, as JSON.",
      {}, {},
      "JSON keys: api_version, search_path, builtin {node_types, importers, exporters},\n"
      "plugins [{name, version, api_version, path, description, verbs, algorithms [{id, verb, parameters}], node_types,\n"
      "importers, exporters, renderers}], failed [{path, name, reason}].\n"
      "Plugins are searched in $ISOLAB_PLUGIN_PATH (colon-separated), ~/.local/share/isolab/plugins and\n"
      "<install prefix>/lib/isolab/plugins."},
     &runPlugins}};

}  // namespace

void loadPlugins() {
    static bool loaded = false;
    if (loaded) return;
    loaded = true;
    std::vector<std::string> builtIn{"help", "plugins", "run"};
    for (const auto& v : verbs()) builtIn.push_back(v.spec.name);
    host().registry().reserveVerbs(builtIn);
    host().loadDefaultPlugins();
}

std::vector<VerbSpec> pluginVerbSpecs() {
    std::vector<VerbSpec> out;
    for (const Algorithm* a : host().registry().algorithms()) out.push_back(verbSpecFor(*a));
    return out;
}

namespace {

/// `isolab-cli run` without an algorithm, or with --help: the algorithms and how to run them.
std::string runListing() {
    std::ostringstream out;
    out << "usage: isolab-cli run ALGORITHM [--NAME=VALUE ...]\n\n"
           "Runs any registered algorithm by its id, every parameter an option (--NAME=VALUE or --NAME VALUE;\n"
           "a flag for a boolean that is off by default, --no-NAME for one that is on). The options and\n"
           "their help come from the algorithm's parameter table, the same table the application's panel\n"
           "is made from, so both run the same thing. Run 'isolab-cli run ALGORITHM --help' for its options.\n\n"
           "algorithms:\n";
    for (const Algorithm* a : host().registry().algorithms()) {
        const AlgorithmInfo info = a->info();
        std::string name = "  " + info.id;
        name += name.size() < 24 ? std::string(24 - name.size(), ' ') : std::string("  ");
        out << name << info.summary << " (verb '" << info.verb << "')\n";
    }
    return out.str();
}

}  // namespace

std::optional<int> runPluginVerb(const std::vector<std::string>& allArgs) {
    if (allArgs.empty()) return std::nullopt;
    const bool asRun = allArgs[0] == "run";
    std::vector<std::string> args = allArgs;
    const Algorithm* algorithm = nullptr;
    if (asRun) {
        if (args.size() < 2 || args[1] == "--help" || args[1] == "-h") {
            std::cout << runListing();
            return args.size() < 2 ? ExitUsage : ExitOk;
        }
        algorithm = host().registry().algorithm(args[1]);
        if (!algorithm) {
            fail("run: no registered algorithm '" + args[1] + "'");
            std::cerr << "run 'isolab-cli run --help' for the list\n";
            return ExitUsage;
        }
        args.erase(args.begin());  // args[0] is the algorithm now, as it is the verb for a verb
    } else {
        algorithm = host().registry().algorithmForVerb(args[0]);
        if (!algorithm) return std::nullopt;
    }
    const VerbSpec spec = verbSpecFor(*algorithm, asRun);
    std::string error;
    auto parsed = parseArgs(spec, {args.begin() + 1, args.end()}, error);
    if (!parsed) {
        fail(error);
        std::cerr << "run 'isolab-cli " << spec.name << " --help' for usage\n";
        return ExitUsage;
    }
    if (parsed->help) {
        std::cout << verbHelp(spec);
        return ExitOk;
    }
    try {
        return runAlgorithmVerb(*algorithm, *parsed, asRun);
    } catch (const UsageError& e) {
        fail(e.message);
        std::cerr << "run 'isolab-cli " << spec.name << " --help' for usage\n";
        return ExitUsage;
    }
}

}  // namespace isolab::cli
