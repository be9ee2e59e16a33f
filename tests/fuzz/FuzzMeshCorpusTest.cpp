// Replays the mesh fuzz corpus (tests/fuzz/corpus-mesh) through fuzz_meshes' target: every input
// must be read (with faces, indices in range) or rejected with a message naming the file.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <vector>

#include "FuzzTargets.h"
#include "TempDir.h"

TEST_CASE("fuzz mesh corpus: every stored input is read or rejected with a message", "[fuzz]") {
    const std::filesystem::path corpus = std::filesystem::path(ISOLAB_FUZZ_MESH_CORPUS);
    REQUIRE(std::filesystem::is_directory(corpus));
    isolab::test::TempDir scratch;
    std::size_t inputs = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
        if (!entry.is_regular_file()) continue;
        std::ifstream in(entry.path(), std::ios::binary);
        const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
        CAPTURE(entry.path().filename().string());
        CHECK(isolab::fuzz::runMeshOne(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), scratch / "work") == 0);
        ++inputs;
    }
    CHECK(inputs >= 10);
}
