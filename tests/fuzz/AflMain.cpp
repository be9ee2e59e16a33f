// AFL++ entry point (ISOLAB_FUZZ=ON with afl-g++): fuzz_readers FILE runs one input, as in
// `afl-fuzz ... -- fuzz_readers @@`. See CMakeLists.txt.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "FuzzTargets.h"

// fuzz_readers runs runOne, fuzz_meshes runMeshOne (tests/fuzz/CMakeLists.txt).
#ifndef ISOLAB_FUZZ_TARGET
#define ISOLAB_FUZZ_TARGET isolab::fuzz::runOne
#endif

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: fuzz_readers|fuzz_meshes INPUT_FILE\n");
        return 2;
    }
    std::ifstream in(argv[1], std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    const auto scratch = std::filesystem::temp_directory_path() / ("isolab-fuzz-" + std::to_string(::getpid()));
    const int status = ISOLAB_FUZZ_TARGET(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), scratch);
    std::error_code ec;
    std::filesystem::remove_all(scratch, ec);
    // Leave without static destructors: OpenVDB's log4cplus starts a thread pool at load time, so
    // AFL's fork server forks a threaded process, and in the forked child log4cplus's destructor
    // waits for pool threads that do not exist there (every input "hangs").
    std::fflush(nullptr);
    ::_exit(status);
}
