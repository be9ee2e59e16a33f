// Running algorithms: validation first, exceptions turned into diagnostics, warnings collected.
#include "isolab/plugin/Algorithm.h"

#include <cctype>
#include <exception>
#include <new>

namespace isolab::plugin {

bool Context::progress(double fraction, std::string_view stage) {
    if (m_cancelled.load()) return false;
    if (m_progress && !m_progress(fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction), stage)) m_cancelled.store(true);
    return !m_cancelled.load();
}

void Context::warn(std::string message, std::string location) {
    m_warnings.push_back({Severity::Warning, std::move(message), std::move(location)});
}

Diagnostic cancelledDiagnostic(const std::string& algorithmId) { return {Severity::Error, "cancelled", algorithmId}; }

namespace {
class FunctionAlgorithm : public Algorithm {
public:
    FunctionAlgorithm(AlgorithmInfo info, std::vector<ParameterSpec> parameters,
                      std::function<Result<RunOutput>(const ParameterValues&, Context&)> run)
        : m_info(std::move(info)), m_parameters(std::move(parameters)), m_run(std::move(run)) {}
    AlgorithmInfo info() const override { return m_info; }
    std::vector<ParameterSpec> parameters() const override { return m_parameters; }
    Result<RunOutput> run(const ParameterValues& values, Context& context) const override { return m_run(values, context); }

private:
    AlgorithmInfo m_info;
    std::vector<ParameterSpec> m_parameters;
    std::function<Result<RunOutput>(const ParameterValues&, Context&)> m_run;
};
}  // namespace

std::unique_ptr<Algorithm> makeAlgorithm(AlgorithmInfo info, std::vector<ParameterSpec> parameters,
                                         std::function<Result<RunOutput>(const ParameterValues&, Context&)> run) {
    ISOLAB_CHECK(static_cast<bool>(run));
    return std::make_unique<FunctionAlgorithm>(std::move(info), std::move(parameters), std::move(run));
}

Result<RunOutput> runAlgorithm(const Algorithm& algorithm, const ParameterValues& given, Context& context) {
    const std::string id = algorithm.info().id;
    auto values = validateParameters(algorithm.parameters(), given, id);
    if (!values) return Result<RunOutput>::failureFrom(values);
    std::vector<Diagnostic> diagnostics;
    std::optional<Result<RunOutput>> result;
    try {
        result.emplace(algorithm.run(*values, context));
    } catch (const std::bad_alloc&) {
        return Result<RunOutput>::failure("out of memory", id);
    } catch (const std::exception& e) {
        return Result<RunOutput>::failure(std::string("internal error: ") + e.what(), id);
    } catch (...) {
        return Result<RunOutput>::failure("internal error (unknown exception)", id);
    }
    if (!*result) {
        diagnostics = context.warnings();
        diagnostics.insert(diagnostics.end(), result->diagnostics().begin(), result->diagnostics().end());
        return Result<RunOutput>::failure(std::move(diagnostics));
    }
    diagnostics = context.warnings();
    diagnostics.insert(diagnostics.end(), result->diagnostics().begin(), result->diagnostics().end());
    return Result<RunOutput>(std::move(**result), std::move(diagnostics));
}

}  // namespace isolab::plugin
