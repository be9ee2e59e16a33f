// Fuzzer entry point (ISOLAB_FUZZ=ON): AFL++ through libAFLDriver, or clang libFuzzer. See CMakeLists.txt.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "FuzzTargets.h"

// fuzz_readers runs runOne, fuzz_meshes runMeshOne (tests/fuzz/CMakeLists.txt).
#ifndef ISOLAB_FUZZ_TARGET
#define ISOLAB_FUZZ_TARGET isolab::fuzz::runOne
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::filesystem::path scratch =
        std::filesystem::temp_directory_path() / ("isolab-fuzz-" + std::to_string(::getpid()));
    return ISOLAB_FUZZ_TARGET(data, size, scratch);
}
