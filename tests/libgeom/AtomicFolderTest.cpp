// AtomicFolder: files written into a temporary folder beside the target, moved in on commit;
// a discard takes away everything the open made, the target's missing parents included.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "TestMeshes.h"
#include "isolab/geom/AtomicFolder.h"

using isolab::AtomicFolder;
using isolab::geom::test::readFileBytes;
using isolab::geom::test::TempFolder;
namespace fs = std::filesystem;

namespace {
void writeText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }
std::size_t entries(const fs::path& folder) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++n;
    return n;
}
}  // namespace

TEST_CASE("AtomicFolder: the files appear in the target only on commit, beside the files already there", "[libgeom][atomicfile]") {
    TempFolder folder;
    const fs::path target = folder / "frames";
    fs::create_directory(target);
    writeText(target / "frame_0000.png", "old");
    writeText(target / "notes.txt", "kept");
    AtomicFolder frames(target);
    REQUIRE(frames.open());
    CHECK(frames.temporaryPath().parent_path() == folder.path());
    CHECK_THAT(frames.temporaryPath().filename().string(), Catch::StartsWith(".frames.partial-"));
    writeText(frames.temporaryPath() / "frame_0000.png", "new 0");
    writeText(frames.temporaryPath() / "frame_0001.png", "new 1");
    CHECK(readFileBytes(target / "frame_0000.png") == "old");
    REQUIRE(frames.commit());
    CHECK(readFileBytes(target / "frame_0000.png") == "new 0");
    CHECK(readFileBytes(target / "frame_0001.png") == "new 1");
    CHECK(readFileBytes(target / "notes.txt") == "kept");
    CHECK(entries(folder.path()) == 1);  // the temporary folder is gone
}

TEST_CASE("AtomicFolder: a discarded folder leaves nothing, not even the parents it made", "[libgeom][atomicfile]") {
    TempFolder folder;
    {
        AtomicFolder frames(folder / "a" / "b" / "frames");
        REQUIRE(frames.open());
        writeText(frames.temporaryPath() / "frame_0000.png", "partial");
        CHECK(fs::exists(folder / "a" / "b"));
    }  // never committed
    CHECK(entries(folder.path()) == 0);
    // A commit makes the target and its parents for good.
    {
        AtomicFolder frames(folder / "c" / "frames");
        REQUIRE(frames.open());
        writeText(frames.temporaryPath() / "frame_0000.png", "done");
        REQUIRE(frames.commit());
    }
    CHECK(readFileBytes(folder / "c" / "frames" / "frame_0000.png") == "done");
}

TEST_CASE("AtomicFolder: a file in the way fails naming the target, and nothing is made", "[libgeom][atomicfile]") {
    TempFolder folder;
    writeText(folder / "file", "in the way");
    AtomicFolder isFile(folder / "file");
    const auto refused = isFile.open();
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("file: is a file, not a folder"));
    AtomicFolder under(folder / "file" / "frames");
    const auto blocked = under.open();
    REQUIRE_FALSE(blocked);
    CHECK_THAT(blocked.errorText(), Catch::Contains("cannot make a folder for the files"));
    CHECK(entries(folder.path()) == 1);
}
