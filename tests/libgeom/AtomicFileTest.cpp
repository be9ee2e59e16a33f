#include <catch2/catch.hpp>

#include <cstring>
#include <string>

#include <unistd.h>

#include "TestMeshes.h"
#include "isolab/geom/AtomicFile.h"

using isolab::AtomicFile;
using isolab::geom::test::readFileBytes;
using isolab::geom::test::TempFolder;
namespace fs = std::filesystem;

TEST_CASE("AtomicFile: the temporary file sits beside the target until commit renames it", "[libgeom][atomicfile]") {
    TempFolder folder;
    const fs::path target = folder / "data.bin";
    AtomicFile file(target);
    REQUIRE(file.open());
    const std::string name = file.temporaryPath().filename().string();
    CHECK(file.temporaryPath().parent_path() == folder.path());
    CHECK_THAT(name, Catch::StartsWith(".data.bin.tmp-" + std::to_string(::getpid()) + "-"));
    CHECK(fs::exists(file.temporaryPath()));
    CHECK_FALSE(fs::exists(target));
    CHECK(file.write("hello", 5));
    CHECK(file.write(" world", 6));
    REQUIRE(file.commit());
    CHECK(readFileBytes(target) == "hello world");
    CHECK_FALSE(fs::exists(file.temporaryPath()));
}

TEST_CASE("AtomicFile: without commit the temporary file is removed and the target kept", "[libgeom][atomicfile]") {
    TempFolder folder;
    const fs::path target = folder / "keep.txt";
    isolab::geom::test::writeFileBytes(target, "original");
    fs::path temporary;
    {
        AtomicFile file(target);
        REQUIRE(file.open());
        temporary = file.temporaryPath();
        CHECK(file.write("replacement", 11));
    }
    CHECK_FALSE(fs::exists(temporary));
    CHECK(readFileBytes(target) == "original");
}

TEST_CASE("AtomicFile: two writers to one target get different temporary names", "[libgeom][atomicfile]") {
    TempFolder folder;
    AtomicFile a(folder / "x"), b(folder / "x");
    REQUIRE(a.open());
    REQUIRE(b.open());
    CHECK(a.temporaryPath() != b.temporaryPath());
}

TEST_CASE("AtomicFile: open in a missing folder fails naming the target and the reason", "[libgeom][atomicfile]") {
    TempFolder folder;
    AtomicFile file(folder / "no" / "such" / "file.ply");
    const auto status = file.open();
    REQUIRE_FALSE(status);
    CHECK_THAT(status.errorText(), Catch::Contains("file.ply") && Catch::Contains("No such file or directory"));
    CHECK_FALSE(file.write("x", 1));
    CHECK_FALSE(file.commit());
}
