// 4-D DICOM series: several single-frame images at each slice position (4-D CT of breathing
// phases, cardiac MR), told apart by TemporalPositionIdentifier, TriggerTime or AcquisitionNumber.
// Each phase reads as its own volume with --volume N (ReadOptions::volumeIndex); without it the
// read is refused naming the phase count, like a 4-D NIfTI file.

#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "DicomTestFiles.h"
#include "TempDir.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

namespace fs = std::filesystem;
using namespace isolab;
using namespace isolab::volume;
using isolab::test::dump2dcm;
using isolab::test::TempDir;

namespace {

constexpr int kColumns = 6, kRows = 5, kSlices = 4, kPhases = 3;
const std::string kSeries = "1.2.826.0.1.3680043.9.7.80";

/// The value of voxel (i, j) of slice k in phase p.
int16_t truth(int i, int j, int k, int p) { return test::fourDTestValue(i, j, k, p); }

void writeFourD(const fs::path& folder, const std::string& key) {
    test::writeFourDSeries(folder, key, kSeries, kColumns, kRows, kSlices, kPhases);
}

/// Volume @p phase of the 4-D series in @p folder; the test fails (naming the reason) if it cannot be read.
Volume readPhase(const fs::path& folder, int phase) {
    ReadOptions options;
    options.volumeIndex = phase;
    auto loaded = readVolume(folder, options);
    INFO((loaded ? "" : loaded.errorText()));
    REQUIRE(loaded);
    return std::move(loaded->volume);
}

}  // namespace

TEST_CASE("dicom 4-D: phases told apart by TemporalPositionIdentifier or TriggerTime read one at a time", "[libvolume][dicom]") {
    for (const std::string key : {"TemporalPositionIdentifier", "TriggerTime"}) {
        DYNAMIC_SECTION(key) {
            TempDir dir;
            writeFourD(dir / "4d", key);
            // Without a phase: refused with the count (as a 4-D NIfTI is).
            auto refused = readVolume(dir / "4d");
            REQUIRE_FALSE(refused);
            CHECK(refused.errorText().find("3 phases") != std::string::npos);
            CHECK(refused.errorText().find("--volume") != std::string::npos);
            // The folder lists one series of 3 volumes.
            auto listed = listDicomSeries(dir / "4d");
            REQUIRE(listed);
            REQUIRE(listed->size() == 1);
            CHECK(listed->front().volumes == kPhases);
            CHECK(listed->front().openable);
            for (int p = 0; p < kPhases; ++p) {
                const Volume v = readPhase(dir / "4d", p);
                REQUIRE(v.dims() == Dims{kColumns, kRows, kSlices});
                CHECK(v.report.volumeCount == kPhases);
                CHECK(v.report.volumeIndex == p);
                CHECK(v.geometry.spacingMm[2] == Approx(3.0));
                int wrong = 0;
                for (int k = 0; k < kSlices; ++k)
                    for (int j = 0; j < kRows; ++j)
                        for (int i = 0; i < kColumns; ++i) wrong += v.value(i, j, k) != truth(i, j, k, p);
                CHECK(wrong == 0);
            }
            ReadOptions beyond;
            beyond.volumeIndex = kPhases;
            auto missing = readVolume(dir / "4d", beyond);
            REQUIRE_FALSE(missing);
            CHECK(missing.errorText().find("phase 3 does not exist") != std::string::npos);
        }
    }
}

TEST_CASE("dicom 4-D: frames sharing positions with nothing to tell them apart are refused as duplicates", "[libvolume][dicom]") {
    TempDir dir;
    writeFourD(dir / "dup", "");
    ReadOptions options;
    options.volumeIndex = 0;
    auto loaded = readVolume(dir / "dup", options);
    REQUIRE_FALSE(loaded);
    CHECK(loaded.errorText().find("duplicate slice") != std::string::npos);
    CHECK(loaded.errorText().find("tells the phases apart") != std::string::npos);
    // A 3-D series has no volume 1.
    TempDir other;
    writeFourD(other / "one", "TriggerTime");
    for (const auto& entry : fs::directory_iterator(other / "one"))
        if (entry.path().filename().string().find("-") != std::string::npos) {
            // keep one phase only: drop files whose instance is not 1 mod 3
            const std::string name = entry.path().filename().string();
            const int instance = std::stoi(name.substr(name.find('-') + 1));
            if (instance % kPhases != 1) fs::remove(entry.path());
        }
    ReadOptions second;
    second.volumeIndex = 1;
    auto single = readVolume(other / "one", second);
    REQUIRE_FALSE(single);
    CHECK(single.errorText().find("one 3-D volume") != std::string::npos);
    second.volumeIndex = 0;
    CHECK(readVolume(other / "one", second));
}

TEST_CASE("dicom 4-D: an enhanced multi-frame file with two temporal positions reads one phase at a time", "[libvolume][dicom]") {
    TempDir dir;
    // Frames in the file: (position, phase) = (1,0), (0,1), (0,0), (1,1); TemporalPositionIndex from 1.
    const std::vector<std::pair<int, int>> frames = {{1, 0}, {0, 1}, {0, 0}, {1, 1}};
    const auto word = [](int i, int j, int position, int phase) { return static_cast<uint16_t>(100 * position + 10 * phase + (i + j) % 5); };
    {
        std::ofstream out(dir / "px.raw", std::ios::binary);
        for (const auto& [position, phase] : frames)
            for (int j = 0; j < kRows; ++j)
                for (int i = 0; i < kColumns; ++i) {
                    const uint16_t w = word(i, j, position, phase);
                    const char bytes[2] = {static_cast<char>(w & 0xff), static_cast<char>(w >> 8)};
                    out.write(bytes, 2);
                }
    }
    std::string perFrame;
    for (const auto& [position, phase] : frames)
        perFrame += "(fffe,e000) na (Item)\n(0020,9111) SQ (Sequence)\n(fffe,e000) na (Item)\n(0020,9128) UL " + std::to_string(phase + 1) +
                    "\n(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n"
                    "(0020,9113) SQ (Sequence)\n(fffe,e000) na (Item)\n(0020,0032) DS [0\\0\\" + std::to_string(4 * position) +
                    "]\n(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n(fffe,e00d) na (ItemDelimitationItem)\n";
    const std::string header =
        "(0008,0016) UI =EnhancedMRImageStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.85.1]\n(0008,0060) CS [MR]\n"
        "(0020,000e) UI [1.2.826.0.1.3680043.9.7.85]\n(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n(0028,0008) IS [4]\n"
        "(0028,0010) US " + std::to_string(kRows) + "\n(0028,0011) US " + std::to_string(kColumns) + "\n"
        "(0028,0100) US 16\n(0028,0101) US 16\n(0028,0102) US 15\n(0028,0103) US 0\n"
        "(5200,9229) SQ (Sequence)\n(fffe,e000) na (Item)\n"
        "(0028,9110) SQ (Sequence)\n(fffe,e000) na (Item)\n(0028,0030) DS [1\\1]\n(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n"
        "(0020,9116) SQ (Sequence)\n(fffe,e000) na (Item)\n(0020,0037) DS [1\\0\\0\\0\\1\\0]\n(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n"
        "(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n"
        "(5200,9230) SQ (Sequence)\n" + perFrame + "(fffe,e0dd) na (SequenceDelimitationItem)\n";
    fs::create_directories(dir / "mr");
    dump2dcm(dir / "mr", "enhanced.dcm", header, dir / "px.raw");
    for (int phase = 0; phase < 2; ++phase) {
        const Volume v = readPhase(dir / "mr", phase);
        REQUIRE(v.dims() == Dims{kColumns, kRows, 2});
        CHECK(v.report.volumeCount == 2);
        CHECK(v.geometry.spacingMm[2] == Approx(4));
        int wrong = 0;
        for (int k = 0; k < 2; ++k)
            for (int j = 0; j < kRows; ++j)
                for (int i = 0; i < kColumns; ++i) wrong += v.value(i, j, k) != word(i, j, k, phase);
        CHECK(wrong == 0);
    }
}
