// Replays the stored fuzz corpus (tests/fuzz/corpus) through the same target libFuzzer runs: every
// input must be read or rejected with a message naming the file; a crash or abort fails the test.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <vector>

#include "FuzzTargets.h"
#include "TestSupport.h"

TEST_CASE("fuzz corpus: every stored input is read or rejected with a message", "[fuzz]") {
    const std::filesystem::path corpus = std::filesystem::path(ISOLAB_FUZZ_CORPUS);
    REQUIRE(std::filesystem::is_directory(corpus));
    isolab::test::TempDir scratch;
    std::size_t inputs = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
        if (!entry.is_regular_file()) continue;
        std::ifstream in(entry.path(), std::ios::binary);
        const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
        CAPTURE(entry.path().filename().string());
        CHECK(isolab::fuzz::runOne(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), scratch / "work") == 0);
        ++inputs;
    }
    CHECK(inputs >= 10);
}
