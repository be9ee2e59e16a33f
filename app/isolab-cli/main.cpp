// isolab-cli: the headless front end (DESIGN.md, "Headless contract").
// Exit status: 0 success, 2 usage error, 3 unreadable or invalid input. JSON on stdout.
//
// CLI11 parses the fixed top level (--help, --version, help VERB, plugins, run ALGORITHM) and one
// subcommand per registered algorithm: its verb, and its id under `run`, both made from the
// algorithm's parameter table by AlgorithmCommand (CommandLine.h).
#include <exception>
#include <iostream>
#include <list>

#include <CLI/CLI.hpp>

#include "AlgorithmVerb.h"
#include "CommandLine.h"

namespace {

using namespace isolab;
using namespace isolab::cli;

/// The whole command line: the fixed verbs and every algorithm's subcommands.
struct CommandLine {
    CLI::App app{"Isolab's command line: the same algorithms as the application, with JSON on stdout.", "isolab-cli"};
    CLI::Option* help = nullptr;
    CLI::Option* version = nullptr;
    CLI::App* helpVerb = nullptr;
    CLI::App* plugins = nullptr;
    CLI::Option* pluginsHelpFlag = nullptr;
    CLI::App* run = nullptr;
    CLI::Option* runHelp = nullptr;
    std::list<AlgorithmCommand> verbs, runs;  // AlgorithmCommand stays put: CLI11 holds its options

    CommandLine() {
        const auto& registry = loadedHost().registry();
        app.set_help_flag();
        help = app.add_flag("-h,--help");
        version = app.add_flag("--version");
        app.allow_extras();
        app.require_subcommand(0, 1);  // one verb; after it, a verb's name is an ordinary word
        helpVerb = app.add_subcommand("help", "Prints a verb's help: help VERB")->allow_extras();
        helpVerb->set_help_flag();
        plugins = app.add_subcommand("plugins", "")->allow_extras();
        plugins->set_help_flag();
        pluginsHelpFlag = plugins->add_flag("-h,--help");
        run = app.add_subcommand("run", "")->allow_extras();
        run->set_help_flag();
        runHelp = run->add_flag("-h,--help");
        run->require_subcommand(0, 1);
        for (const plugin::Algorithm* a : registry.algorithms()) {
            const std::string owner = registry.ownerOf("algorithm", a->info().id);
            verbs.emplace_back(app, *a, owner, false);
            runs.emplace_back(*run, *a, owner, true);
        }
    }

    const AlgorithmCommand* find(const std::list<AlgorithmCommand>& list, const std::string& name) const {
        for (const auto& c : list)
            if (c.app()->get_name() == name) return &c;
        return nullptr;
    }

    void printHelp() const {
        std::cout << "usage: isolab-cli VERB [ARGS...]\n\n" << app.get_description() << "\n\nverbs:\n";
        auto line = [](const std::string& verb, const std::string& summary) {
            std::string name = "  " + verb;
            name += name.size() < 12 ? std::string(12 - name.size(), ' ') : std::string("  ");
            std::cout << name << summary << "\n";
        };
        bool fixedShown = false;
        for (const auto& v : verbs) {
            // The built-in algorithm verbs first, then the fixed ones, then the plugins' verbs.
            if (!fixedShown && v.summary().find("[built-in: ") == std::string::npos) {
                line("plugins", "Lists the loaded plugins (name, version, API version, verbs, algorithms) and those skipped, as JSON.");
                line("run", "Runs any registered algorithm by its id: run ALGORITHM --NAME=VALUE ... ('run --help' lists them)");
                fixedShown = true;
            }
            line(v.app()->get_name(), v.summary());
        }
        std::cout << "\nRun 'isolab-cli VERB --help' for a verb's options.\n"
                     "Exit status: 0 success, 2 usage error, 3 unreadable or invalid input.\n";
    }

    /// The help of `help TOPIC...` (a verb, "run", "run ID", "plugins"); nullopt when there is none.
    std::optional<std::string> helpOf(const std::vector<std::string>& topic) const {
        if (topic.empty()) return std::nullopt;
        if (topic[0] == "plugins") return pluginsHelp();
        if (topic[0] == "run") {
            if (topic.size() < 2) return runListing();
            if (const auto* c = find(runs, topic[1])) return c->help();
            return std::nullopt;
        }
        if (const auto* c = find(verbs, topic[0])) return c->help();
        return std::nullopt;
    }
};

/// CLI11's message in our words where it has its own ("--level: 1 required X missing").
std::string parseErrorText(const CLI::ParseError& e) {
    const std::string what = e.what();
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) && what.find(" required ") != std::string::npos)
        return "option '" + what.substr(0, what.find(':')) + "' needs a value";
    return what;
}

int dispatch(CommandLine& cl, const std::vector<std::string>& args) {
    if (args.empty()) {
        cl.printHelp();
        return ExitUsage;
    }
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes the words last first
    try {
        cl.app.parse(reversed);
    } catch (const CLI::ParseError& e) {
        // The words CLI11 refuses itself (an option without its value); the rest are ours to report.
        const AlgorithmCommand* at = nullptr;
        for (const auto& c : cl.verbs)
            if (c.parsed()) at = &c;
        for (const auto& c : cl.runs)
            if (c.parsed()) at = &c;
        return usageError(parseErrorText(e), at ? at->usage() : std::string());
    }
    if (cl.version->count()) {
        std::cout << "isolab-cli " << ISOLAB_VERSION << "\n";
        return ExitOk;
    }
    if (cl.helpVerb->parsed()) {
        const auto topic = cl.helpVerb->remaining();
        if (topic.empty()) {
            cl.printHelp();
            return ExitOk;
        }
        if (auto text = cl.helpOf(topic)) {
            std::cout << *text;
            return ExitOk;
        }
        fail("unknown verb '" + topic[0] + "'; run 'isolab-cli --help' for the list");
        return ExitUsage;
    }
    const bool help = cl.help->count() > 0;  // `isolab-cli --help VERB` is `isolab-cli VERB --help`
    if (cl.plugins->parsed()) {
        if (help || cl.pluginsHelpFlag->count()) return std::cout << pluginsHelp(), ExitOk;
        if (!cl.plugins->remaining().empty()) return usageError("unexpected argument '" + cl.plugins->remaining().front() + "'", "plugins");
        return runPluginsVerb();
    }
    if (cl.run->parsed()) {
        for (const auto& c : cl.runs)
            if (c.parsed()) {
                if (help || c.helpWanted()) return std::cout << c.help(), ExitOk;
                if (auto problem = c.unrecognised()) return usageError(*problem, c.usage());
                return runAlgorithmCommand(c);
            }
        const auto extras = cl.run->remaining();
        const bool listing = help || cl.runHelp->count();
        if (listing || extras.empty()) {
            std::cout << runListing();
            return listing ? ExitOk : ExitUsage;
        }
        fail("run: no registered algorithm '" + extras.front() + "'");
        std::cerr << "run 'isolab-cli run --help' for the list\n";
        return ExitUsage;
    }
    for (const auto& c : cl.verbs)
        if (c.parsed()) {
            if (help || c.helpWanted()) return std::cout << c.help(), ExitOk;
            if (auto problem = c.unrecognised()) return usageError(*problem, c.usage());
            return runAlgorithmCommand(c);
        }
    if (help) {
        cl.printHelp();
        return ExitOk;
    }
    const auto extras = cl.app.remaining();
    const std::string word = extras.empty() ? std::string() : extras.front();
    fail((looksLikeOption(word) ? "unknown option '" : "unknown verb '") + word + "'; run 'isolab-cli --help' for the list");
    return ExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        CommandLine commandLine;  // loads the plugins first: they add verbs; a failing plugin is only listed
        return dispatch(commandLine, std::vector<std::string>(argv + 1, argv + argc));
    } catch (const std::bad_alloc&) {
        std::cerr << "isolab-cli: out of memory\n";
        return ExitInvalidInput;
    } catch (const std::exception& e) {
        std::cerr << "isolab-cli: " << e.what() << "\n";
        return ExitInvalidInput;
    }
}
