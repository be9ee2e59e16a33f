#pragma once
#include <chrono>
#include <string>
#include <vector>

#include "Args.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::cli {

enum ExitCode { ExitOk = 0, ExitUsage = 2, ExitInvalidInput = 3 };

/// Thrown inside a verb for a bad option value; runVerb turns it into exit status 2.
struct UsageError {
    std::string message;
};

// Shared by the verbs (also those in other files).
void fail(const std::string& message);  ///< "isolab-cli: message" on stderr
double parseNumber(const ParsedArgs& args, const std::string& name, double fallback);
int parseThreads(const ParsedArgs& args);
volume::MemoryBudget parseBudget(const ParsedArgs& args);
volume::ProgressFn terminalProgress();  ///< empty unless stderr is a terminal
volume::ReadOptions readOptions(const ParsedArgs& args);  ///< --series, --threads, --max-memory
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t);
/// Options shared by verbs that read a volume (functions, so registrations in other files can use
/// them during static initialisation).
inline OptionSpec seriesOption() {
    return {"series", 0, true, "UID", "DICOM folder: the SeriesInstanceUID to read (default: the series with most slices)"};
}
inline OptionSpec threadsOption() { return {"threads", 0, true, "N", "worker threads (default 0: all cores)"}; }
inline OptionSpec maxMemoryOption() {
    return {"max-memory", 0, true, "SIZE", "memory budget, e.g. 2G or 512M (default: available physical memory)"};
}

struct Verb {
    VerbSpec spec;
    int (*run)(const ParsedArgs& args);
};

/// Every verb: the built-in ones (Commands.cpp) and those registered from other files, by name.
std::vector<Verb> verbs();

/// Registers a verb from its own file:  static const VerbRegistration reg{{spec...}, &run};
struct VerbRegistration {
    explicit VerbRegistration(Verb verb);
};

}  // namespace isolab::cli

namespace isolab::cli {
/// Runs a verb, turning usage errors inside it into exit status 2.
int runVerb(const Verb& verb, const ParsedArgs& args);
}  // namespace isolab::cli
