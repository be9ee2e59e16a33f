#pragma once
/// @file Algorithm.h
/// @brief What a plugin computes: an Algorithm declares its parameters and runs on validated values
/// with a Context (progress, cancel, read access to the scene). It returns a report, the files it
/// wrote, and optionally a Command that the host applies to the document on success. Compute code
/// never opens dialogs and never changes the document itself: the CLI runs the same code.

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/Parameter.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

class Registry;

/// Progress reporting and cancellation for one run. Thread-compatible: the algorithm calls
/// progress() from its thread, the host may call cancel() from another.
class Context {
public:
    /// fraction in [0, 1] and a short stage name; returns false to ask the algorithm to stop.
    using ProgressFn = std::function<bool(double fraction, std::string_view stage)>;

    Context() = default;
    explicit Context(ProgressFn progress, const Scene* scene = nullptr, const Registry* registry = nullptr)
        : m_progress(std::move(progress)), m_scene(scene), m_registry(registry) {}

    /// Reports progress; false when the run was cancelled (the algorithm then returns
    /// cancelledFailure() promptly, leaving no partial output).
    bool progress(double fraction, std::string_view stage = {});
    bool cancelled() const { return m_cancelled.load(); }
    void cancel() { m_cancelled.store(true); }

    /// The document (read-only), or nullptr when there is none (e.g. a CLI run without --scene).
    const Scene* scene() const { return m_scene; }
    /// The registry (importers, exporters, node types), or nullptr.
    const Registry* registry() const { return m_registry; }

    /// A warning to show with the result (also when it succeeds).
    void warn(std::string message, std::string location = {});
    const std::vector<Diagnostic>& warnings() const { return m_warnings; }

    /// A report with nested objects and lists, as the text of one JSON object, for an algorithm
    /// whose figures do not fit the flat RunOutput::report (the built-in volume verbs: info's
    /// geometry, iso's seconds {load, extract, write}). isolab-cli prints it in place of the flat
    /// report; empty (the default): none. API 1.2.
    void setReportJson(std::string jsonObject) { m_reportJson = std::move(jsonObject); }
    const std::string& reportJson() const { return m_reportJson; }

private:
    ProgressFn m_progress;
    const Scene* m_scene = nullptr;
    const Registry* m_registry = nullptr;
    std::atomic<bool> m_cancelled{false};
    std::vector<Diagnostic> m_warnings;
    std::string m_reportJson;  // last, so the members before it keep their place (API 1.2)
};

/// The diagnostic an algorithm returns when Context::progress() said stop.
Diagnostic cancelledDiagnostic(const std::string& algorithmId);

/// What a successful run produced.
struct RunOutput {
    /// Figures for the user: the CLI prints them as a JSON object, the GUI in its panel.
    /// Keys in snake_case with units ("volume_mm3").
    std::map<std::string, Value> report;
    /// Files written (atomically).
    std::vector<std::filesystem::path> files;
    /// A document change to apply on success (nullptr: none).
    std::unique_ptr<Command> command;
};

struct AlgorithmInfo {
    std::string id;        ///< "plugin.name", unique, e.g. "example.scale-mesh"
    std::string label;     ///< menu and panel title
    std::string summary;   ///< one sentence (CLI verb list, tooltips)
    std::string category;  ///< menu group, e.g. "Mesh"
    std::string verb;      ///< the isolab-cli verb (GUI/CLI parity: every algorithm has one)
    /// Parameters given positionally on the CLI, in order (e.g. {"input"}).
    std::vector<std::string> positionals;
    std::string details;   ///< extra --help text (the report's keys, ...)
};

class Algorithm {
public:
    virtual ~Algorithm() = default;
    virtual AlgorithmInfo info() const = 0;
    virtual std::vector<ParameterSpec> parameters() const = 0;
    /// Runs on validated values (every parameter with a default is present and typed). Bad input
    /// (files, meshes) is a failed Result with diagnostics, never an exception or a dialog.
    virtual Result<RunOutput> run(const ParameterValues& values, Context& context) const = 0;
};

/// An algorithm from a table and a function (for plugins that need no class of their own).
std::unique_ptr<Algorithm> makeAlgorithm(AlgorithmInfo info, std::vector<ParameterSpec> parameters,
                                         std::function<Result<RunOutput>(const ParameterValues&, Context&)> run);

/// What hosts call: validates @p given (unknown names, types, ranges; defaults), runs, turns an
/// escaping exception into a diagnostic, and appends the context's warnings to the result.
Result<RunOutput> runAlgorithm(const Algorithm& algorithm, const ParameterValues& given, Context& context);

}  // namespace isolab::plugin
