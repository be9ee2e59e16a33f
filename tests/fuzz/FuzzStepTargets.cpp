// The STEP/IGES fuzz target (fuzz_step): the splines plugin's exchange readers (OCCT 7.6 behind
// isolab::splines_exchange). The first byte picks STEP (even) or IGES (odd); the rest is the file.
// A failure must name the file; a success must hold only valid splines, which the writer of the
// same format accepts again. OCCT's own crashes are contained by the reader's child process and
// come back as failures; a child that dies while converting shapes to NURBS (our code, after
// OCCT's transfer) is a finding.
#include <cstdio>
#include <cstdlib>

#include "FuzzTargets.h"
#include "isolab/splines/Exchange.h"

namespace isolab::fuzz {
namespace fs = std::filesystem;

namespace {
[[noreturn]] void violation(const std::string& detail) {
    std::fprintf(stderr, "fuzz contract violation: STEP/IGES reader: %s\n", detail.c_str());
    std::abort();
}
}  // namespace

std::string stepFileNameFor(uint8_t selector) { return selector % 2 ? "in.igs" : "in.step"; }

int runStepOne(const uint8_t* data, std::size_t size, const fs::path& scratchDir) {
    if (size == 0) return 0;
    const bool step = data[0] % 2 == 0;
    const fs::path path = writeFuzzInput(data, size, scratchDir, stepFileNameFor(data[0]));
    // A short limit: AFL's own (-t) must be longer, so a slow input shows as a failure here.
    const splines::ReadOptions options{.isolate = true, .timeoutSeconds = 5};
    const auto result = step ? splines::readStep(path, options) : splines::readIges(path, options);
    if (!result) {
        const std::string text = result.errorText();
        if (text.find(path.filename().string()) == std::string::npos) violation("message does not name the file: " + text);
        if (text.find("converting the shapes to NURBS") != std::string::npos && text.find("reader") != std::string::npos)
            violation("the reader process died in our conversion: " + text);
        return 0;
    }
    if (result->empty()) violation("success without shapes");
    for (const auto& d : result.diagnostics())
        if (d.severity == Severity::Error) violation("success with an error: " + d.text());
    for (const auto& s : *result) {
        const Status valid = s.isCurve() ? geom::checkNurbsCurve(s.curve()) : geom::checkNurbsSurface(s.surface());
        if (!valid) violation("invalid spline '" + s.name + "': " + valid.errorText());
    }
    const fs::path again = scratchDir / (step ? "again.step" : "again.igs");
    const Status written = step ? splines::writeStep(*result, again) : splines::writeIges(*result, again);
    if (!written) violation("the writer refuses what the reader returned: " + written.errorText());
    return 0;
}

}  // namespace isolab::fuzz
