// Fuzzer entry point (ISOLAB_FUZZ=ON): AFL++ through libAFLDriver, or clang libFuzzer. See CMakeLists.txt.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::filesystem::path scratch =
        std::filesystem::temp_directory_path() / ("isolab-fuzz-" + std::to_string(::getpid()));
    return isolab::fuzz::runOne(data, size, scratch);
}
