// Damaged headers that make GDCM's parser assert (and so end the process in Debian's build), found
// by fuzzing the DICOM reader (tests/fuzz): each must be refused with a message naming the damage.
// Reaching the checks at all is the first half of each test.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "DicomTestFiles.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "isolab/volume/VolumeIO.h"

namespace fs = std::filesystem;
using namespace isolab;
using namespace isolab::volume;
using isolab::test::TempDir;

namespace {

/// A small CT image, explicit VR little endian, as DCMTK's dump2dcm writes it (with a file meta
/// header holding ImplementationClassUID (0002,0012) and ImplementationVersionName (0002,0013)).
std::string writeGoodFile(const fs::path& folder) {
    fs::create_directories(folder);
    test::writeBytes(folder / "px.raw", std::string(2 * 4 * 3, '\x01'));
    test::dump2dcm(folder, "good.dcm",
                   "(0008,0016) UI =CTImageStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.95.1]\n(0008,0060) CS [CT]\n"
                   "(0020,000e) UI [1.2.826.0.1.3680043.9.7.95]\n(0020,0032) DS [0\\0\\0]\n(0020,0037) DS [1\\0\\0\\0\\1\\0]\n"
                   "(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n(0028,0010) US 3\n(0028,0011) US 4\n(0028,0100) US 16\n"
                   "(0028,0101) US 16\n(0028,0102) US 15\n(0028,0103) US 0\n",
                   folder / "px.raw");
    fs::remove(folder / "px.raw");
    return test::readText(folder / "good.dcm");
}

/// The byte offset of element (group, element) with the given explicit VR, little endian.
std::size_t find(const std::string& bytes, uint16_t group, uint16_t element, const std::string& vr) {
    const std::string tag{static_cast<char>(group & 0xff), static_cast<char>(group >> 8), static_cast<char>(element & 0xff),
                          static_cast<char>(element >> 8)};
    const auto at = bytes.find(tag + vr);
    REQUIRE(at != std::string::npos);
    return at;
}

std::string readDamaged(const fs::path& folder, const std::string& bytes) {
    fs::remove(folder / "good.dcm");
    test::writeBytes(folder / "damaged.dcm", bytes);
    auto loaded = readVolume(folder);
    REQUIRE_FALSE(loaded);
    return loaded.errorText();
}

}  // namespace

TEST_CASE("dicom: headers that make GDCM assert are refused with the damage named", "[libvolume][dicom]") {
    TempDir dir;
    const fs::path folder = dir / "one";
    std::string bytes = writeGoodFile(folder);
    REQUIRE(readVolume(folder));

    SECTION("a file meta element whose VR is not a DICOM VR") {
        bytes.replace(find(bytes, 0x0002, 0x0012, "UI") + 4, 2, "II");
        CHECK_THAT(readDamaged(folder, bytes), Catch::Contains("'II', which is not a DICOM VR"));
    }
    SECTION("a file meta element after the data set began") {
        // (0002,0012) becomes (001e,0012): the meta group ends there, (0002,0013) follows inside the data set.
        bytes[find(bytes, 0x0002, 0x0012, "UI")] = '\x1e';
        CHECK_THAT(readDamaged(folder, bytes), Catch::Contains("file meta element (0002,0013) inside the data set"));
    }
    SECTION("an element without a VR after elements with one") {
        bytes.replace(find(bytes, 0x0028, 0x0101, "US") + 4, 2, "\x01U");
        CHECK_THAT(readDamaged(folder, bytes), Catch::Contains("(0028,0101) has no valid VR"));
    }
    SECTION("a first element without a VR whose implicit length runs past the file") {
        // GDCM reads such a data set as implicit VR and allocates the length (here 2 GiB) first.
        const std::size_t at = find(bytes, 0x0008, 0x0016, "UI");
        bytes.replace(at + 4, 4, std::string("\x16\x00\x00\x80", 4));
        CHECK_THAT(readDamaged(folder, bytes), Catch::Contains("truncated") && Catch::Contains("(0008,0016)"));
    }
}
