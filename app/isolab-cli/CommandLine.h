#pragma once
// The one generator of isolab-cli's command line: an algorithm's parameter table (plugin::ParameterSpec)
// becomes a CLI11 subcommand, its positionals and options; after CLI11 has split the words, each
// value's text is typed and checked by parseParameterValue and the whole set by validateParameters,
// the checks every front end shares. --help text comes from the same table.
//
//   isolab-cli VERB POSITIONALS... --NAME VALUE | --NAME=VALUE | -X VALUE | --FLAG | --no-FLAG
//
// A bool parameter defaulting to false is a flag (--name); one defaulting to true is turned off with
// --no-name. Nothing is required at the CLI11 level: a missing value is validation's "parameter
// 'level' is required", so --help always works and every usage error reads the same.
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "isolab/plugin/Algorithm.h"

namespace isolab::cli {

enum ExitCode { ExitOk = 0, ExitUsage = 2, ExitInvalidInput = 3 };

/// "isolab-cli: message" on stderr.
void fail(const std::string& message);
/// A usage error: "isolab-cli: message", "run 'isolab-cli USAGE --help' for usage"; returns ExitUsage.
int usageError(const std::string& message, const std::string& usage);

/// One algorithm as a subcommand of @p parent: named by its verb, or by its id under `run` (@p asRun:
/// every parameter an option, no positionals).
class AlgorithmCommand {
public:
    AlgorithmCommand(CLI::App& parent, const plugin::Algorithm& algorithm, const std::string& owner, bool asRun);
    AlgorithmCommand(const AlgorithmCommand&) = delete;
    AlgorithmCommand& operator=(const AlgorithmCommand&) = delete;

    const plugin::Algorithm& algorithm() const { return m_algorithm; }
    CLI::App* app() const { return m_app; }
    bool parsed() const { return m_app->parsed(); }
    /// "iso" or "run volume.iso": how usage messages name it.
    const std::string& usage() const { return m_usage; }

    /// After a parse: --help was given.
    bool helpWanted() const { return m_help->count() > 0; }
    /// After a parse: the first word CLI11 did not take ("unknown option '--x' for 'iso'"), or nullopt.
    std::optional<std::string> unrecognised() const;
    /// After a parse: the values, typed and validated against the table (defaults filled in), or
    /// the problems (usage errors).
    Result<plugin::ParameterValues> values() const;
    /// After a parse: --scene, when given.
    std::optional<std::string> scenePath() const;

    /// The --help text: usage line, summary, options with constraints, units and defaults, details.
    std::string help() const;
    /// The one-line summary, tagged with where the algorithm comes from ("[plugin example: example.scale-mesh]").
    std::string summary() const;

private:
    struct Bound {
        plugin::ParameterSpec spec;
        CLI::Option* option = nullptr;
        bool negated = false;  ///< a --no-NAME flag
        bool positional = false;
    };
    const plugin::Algorithm& m_algorithm;
    plugin::AlgorithmInfo m_info;
    std::string m_owner, m_usage;
    CLI::App* m_app = nullptr;
    CLI::Option* m_help = nullptr;
    CLI::Option* m_scene = nullptr;
    std::vector<Bound> m_bound;
};

/// Whether a word CLI11 left over reads as an option ("--x", "-x"; not "-5", a number).
bool looksLikeOption(const std::string& word);

}  // namespace isolab::cli
