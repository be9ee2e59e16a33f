#pragma once
// Command-line parsing for isolab-cli: declarative option specs per verb, so --help text and
// parsing come from one table (the plugin host will generate verbs from parameter specs the same way).
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace isolab::cli {

struct OptionSpec {
    std::string name;        ///< long name without dashes, e.g. "level"
    char shortName = 0;      ///< e.g. 'o'
    bool takesValue = true;
    std::string valueName;   ///< e.g. "L"
    std::string help;
    bool required = false;
};

struct VerbSpec {
    std::string name;
    std::string summary;
    std::vector<std::string> positionals;  ///< names, all required
    std::vector<OptionSpec> options;
    std::string details;
};

struct ParsedArgs {
    std::vector<std::string> positionals;
    std::map<std::string, std::string> values;  ///< option name → value ("" for flags)
    bool help = false;

    bool has(const std::string& name) const { return values.count(name) != 0; }
    std::optional<std::string> get(const std::string& name) const {
        auto it = values.find(name);
        return it == values.end() ? std::nullopt : std::optional<std::string>(it->second);
    }
};

/// Parses args (after the verb). On a usage error returns nullopt and sets error.
std::optional<ParsedArgs> parseArgs(const VerbSpec& spec, const std::vector<std::string>& args, std::string& error);

/// The --help text of a verb.
std::string verbHelp(const VerbSpec& spec);

}  // namespace isolab::cli
