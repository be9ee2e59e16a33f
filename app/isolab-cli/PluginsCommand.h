#pragma once
// Plugins in isolab-cli: `isolab-cli plugins` (the JSON list) and the verbs generated from the
// loaded algorithms' parameter tables (GUI/CLI parity).
#include <optional>
#include <string>
#include <vector>

#include "Args.h"

namespace isolab::cli {

/// Loads the plugins from the default search path (once), with the built-in verbs reserved.
void loadPlugins();
/// The verbs of the loaded algorithms, for the verb list in --help.
std::vector<VerbSpec> pluginVerbSpecs();
/// Runs args[0] when it is a plugin verb (its exit status); nullopt when it is not one.
std::optional<int> runPluginVerb(const std::vector<std::string>& args);

}  // namespace isolab::cli
