#pragma once
#include <string>
#include <vector>

#include "Args.h"

namespace isolab::cli {

enum ExitCode { ExitOk = 0, ExitUsage = 2, ExitInvalidInput = 3 };

struct Verb {
    VerbSpec spec;
    int (*run)(const ParsedArgs& args);
};

const std::vector<Verb>& verbs();

}  // namespace isolab::cli

namespace isolab::cli {
/// Runs a verb, turning usage errors inside it into exit status 2.
int runVerb(const Verb& verb, const ParsedArgs& args);
}  // namespace isolab::cli
