// isolab-cli: the headless front end (DESIGN.md, "Headless contract").
// Exit status: 0 success, 2 usage error, 3 unreadable or invalid input. JSON on stdout.
#include <cstdio>
#include <exception>
#include <iostream>

#include "Commands.h"
#include "PluginsCommand.h"

namespace {
void printHelp() {
    std::cout << "usage: isolab-cli VERB [ARGS...]\n\n"
                 "Isolab's command line: the same algorithms as the application, with JSON on stdout.\n\n"
                 "verbs:\n";
    for (const auto& v : isolab::cli::verbs()) {
        std::string name = "  " + v.spec.name;
        name.resize(12, ' ');
        std::cout << name << v.spec.summary << "\n";
    }
    std::cout << "  run         Runs any registered algorithm by its id: run ALGORITHM --NAME=VALUE ... ('run --help' lists them)\n";
    for (const auto& spec : isolab::cli::pluginVerbSpecs()) {
        std::string name = "  " + spec.name;
        name += name.size() < 12 ? std::string(12 - name.size(), ' ') : std::string("  ");
        std::cout << name << spec.summary << "\n";
    }
    std::cout << "\nRun 'isolab-cli VERB --help' for a verb's options.\n"
                 "Exit status: 0 success, 2 usage error, 3 unreadable or invalid input.\n";
}
}  // namespace

int main(int argc, char** argv) {
    try {
        std::vector<std::string> args(argv + 1, argv + argc);
        isolab::cli::loadPlugins();  // before dispatch: plugins add verbs; a failing plugin is only listed
        if (args.empty()) {
            printHelp();
            return isolab::cli::ExitUsage;
        }
        if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
            if (args.size() > 1) args = {args[1], "--help"};
            else {
                printHelp();
                return isolab::cli::ExitOk;
            }
        }
        if (args[0] == "--version") {
            std::cout << "isolab-cli " << ISOLAB_VERSION << "\n";
            return isolab::cli::ExitOk;
        }
        if (auto status = isolab::cli::runPluginVerb(args)) return *status;
        for (const auto& verb : isolab::cli::verbs()) {
            if (verb.spec.name != args[0]) continue;
            std::string error;
            auto parsed = isolab::cli::parseArgs(verb.spec, {args.begin() + 1, args.end()}, error);
            if (!parsed) {
                std::cerr << "isolab-cli: " << error << "\nrun 'isolab-cli " << verb.spec.name << " --help' for usage\n";
                return isolab::cli::ExitUsage;
            }
            if (parsed->help) {
                std::cout << isolab::cli::verbHelp(verb.spec);
                return isolab::cli::ExitOk;
            }
            return isolab::cli::runVerb(verb, *parsed);
        }
        std::cerr << "isolab-cli: unknown verb '" << args[0] << "'; run 'isolab-cli --help' for the list\n";
        return isolab::cli::ExitUsage;
    } catch (const std::bad_alloc&) {
        std::cerr << "isolab-cli: out of memory\n";
        return isolab::cli::ExitInvalidInput;
    } catch (const std::exception& e) {
        std::cerr << "isolab-cli: " << e.what() << "\n";
        return isolab::cli::ExitInvalidInput;
    }
}
