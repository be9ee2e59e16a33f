#pragma once
// Running algorithms from isolab-cli: the one registry (the built-in volume algorithms, then the
// plugins), a verb's run (validated values, the optional --scene document, the report as JSON) and
// the listings of `isolab-cli plugins` and `isolab-cli run --help`.
#include <string>

#include "CommandLine.h"
#include "isolab/plugin/PluginHost.h"

namespace isolab::cli {

/// The process's host: the built-in algorithms registered and the built-in verbs reserved, then the
/// plugins of the default search path loaded (once; a failing plugin is only listed).
plugin::PluginHost& loadedHost();

/// Runs a parsed algorithm command: 0 with the report on stdout, 2 for bad parameters (validation or
/// a parameterError of the run), 3 when the run fails on its input.
int runAlgorithmCommand(const AlgorithmCommand& command);

/// `isolab-cli plugins`: the plugin report as JSON.
int runPluginsVerb();
/// Its --help text.
std::string pluginsHelp();
/// `isolab-cli run` without an algorithm, or with --help: the algorithms and how to run them.
std::string runListing();

}  // namespace isolab::cli
