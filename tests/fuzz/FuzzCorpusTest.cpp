// Replays the stored fuzz corpora through the targets the fuzzers run: tests/fuzz/corpus through
// fuzz_readers' runOne, tests/fuzz/corpus-mesh through fuzz_meshes' runMeshOne. Every input must be
// read or rejected with a message naming the file; a crash, an abort or a contract violation fails.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <vector>

#include "FuzzTargets.h"
#include "TestSupport.h"

namespace {

using Target = int (*)(const uint8_t*, std::size_t, const std::filesystem::path&);

void replayCorpus(const std::filesystem::path& corpus, Target target) {
    REQUIRE(std::filesystem::is_directory(corpus));
    isolab::test::TempDir scratch;
    std::size_t inputs = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
        if (!entry.is_regular_file()) continue;
        std::ifstream in(entry.path(), std::ios::binary);
        const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
        CAPTURE(entry.path().filename().string());
        CHECK(target(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), scratch / "work") == 0);
        ++inputs;
    }
    CHECK(inputs >= 10);
}

}  // namespace

TEST_CASE("fuzz corpus: every stored input is read or rejected with a message", "[fuzz]") {
    replayCorpus(ISOLAB_FUZZ_CORPUS, isolab::fuzz::runOne);
}

TEST_CASE("fuzz mesh corpus: every stored input is read or rejected with a message", "[fuzz]") {
    replayCorpus(ISOLAB_FUZZ_MESH_CORPUS, isolab::fuzz::runMeshOne);
}

TEST_CASE("fuzz scene corpus: every stored input is read or rejected with a message naming the file or node", "[fuzz]") {
    replayCorpus(ISOLAB_FUZZ_SCENE_CORPUS, isolab::fuzz::runSceneOne);
}

TEST_CASE("fuzz STEP/IGES corpus: every stored input is read or rejected with a message naming the file", "[fuzz]") {
    replayCorpus(ISOLAB_FUZZ_STEP_CORPUS, isolab::fuzz::runStepOne);
}

TEST_CASE("fuzz BVH corpus: every stored input is read or rejected with a message naming the file", "[fuzz]") {
    replayCorpus(ISOLAB_FUZZ_BVH_CORPUS, isolab::fuzz::runBvhOne);
}

TEST_CASE("fuzz DICOMweb corpus: every multipart body and QIDO-RS answer is parsed or refused with a message", "[fuzz]") {
    replayCorpus(ISOLAB_FUZZ_NET_CORPUS, isolab::fuzz::runNetOne);
}

TEST_CASE("fuzz piece corpus: every stored piece file is read or rejected with a message naming the file", "[fuzz]") {
    replayCorpus(ISOLAB_FUZZ_PIECE_CORPUS, isolab::fuzz::runPieceOne);
}
