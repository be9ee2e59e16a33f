#pragma once
/// @file Result.h
/// @brief Bad input is a value, not a crash: Result<T> carries a value or diagnostics (and warnings
/// even on success). Programming errors use ISOLAB_CHECK instead (DESIGN.md, "Errors").

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace isolab {

enum class Severity { Warning, Error };

/// One message about the input: what is wrong and where (file, JSON path, slice, face index...).
struct Diagnostic {
    Severity severity = Severity::Error;
    std::string message;
    std::string location;

    /// "location: message", or the message alone when there is no location.
    std::string text() const { return location.empty() ? message : location + ": " + message; }
};

/// A value or the reasons there is none. Warnings may accompany a value.
template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : m_value(std::move(value)) {}  // NOLINT: implicit on purpose
    Result(T value, std::vector<Diagnostic> warnings) : m_value(std::move(value)), m_diagnostics(std::move(warnings)) {}

    static Result failure(std::string message, std::string location = {}) {
        Result r;
        r.m_diagnostics.push_back({Severity::Error, std::move(message), std::move(location)});
        return r;
    }
    static Result failure(std::vector<Diagnostic> diagnostics) {
        Result r;
        r.m_diagnostics = std::move(diagnostics);
        return r;
    }
    /// Propagates the diagnostics of a failed result of another type.
    template <class U>
    static Result failureFrom(const Result<U>& other) { return failure(other.diagnostics()); }

    explicit operator bool() const { return m_value.has_value(); }
    bool ok() const { return m_value.has_value(); }

    T& operator*() & { return *m_value; }
    const T& operator*() const& { return *m_value; }
    T&& operator*() && { return std::move(*m_value); }
    T* operator->() { return &*m_value; }
    const T* operator->() const { return &*m_value; }
    T& value() { return *m_value; }
    const T& value() const { return *m_value; }

    const std::vector<Diagnostic>& diagnostics() const { return m_diagnostics; }
    void addWarning(std::string message, std::string location = {}) {
        m_diagnostics.push_back({Severity::Warning, std::move(message), std::move(location)});
    }
    /// The first error's text, for one-line reports.
    std::string errorText() const {
        for (const auto& d : m_diagnostics)
            if (d.severity == Severity::Error) return d.text();
        return m_diagnostics.empty() ? std::string("unknown error") : m_diagnostics.front().text();
    }

private:
    Result() = default;
    std::optional<T> m_value;
    std::vector<Diagnostic> m_diagnostics;
};

/// A status without a value.
struct Ok {};
using Status = Result<Ok>;

[[noreturn]] inline void checkFailed(const char* expr, const char* file, int line) {
    std::fprintf(stderr, "isolab: internal error: check '%s' failed at %s:%d\n", expr, file, line);
    std::abort();
}

}  // namespace isolab

/// A contract check (a bug if it fails), active in every build type.
#define ISOLAB_CHECK(expr) ((expr) ? void(0) : ::isolab::checkFailed(#expr, __FILE__, __LINE__))
