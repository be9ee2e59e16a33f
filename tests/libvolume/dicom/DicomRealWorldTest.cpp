// DICOM files as other toolkits write them: every file is made by DCMTK's and GDCM's own tools
// (dump2dcm, dcmconv, dcmcrle, dcmcjpeg, dcmcjpls, dcmodify, gdcmconv) from pixel values the test
// knows, then read with readVolume and compared with the analytic truth and with DCMTK's decoder
// (DicomImage) as the second reader. Broken files (truncated, wrong frame counts, non-standard VRs
// that make GDCM's typed API assert) must give a clear failure or a warned correction, never an
// abort.

#include <catch2/catch.hpp>


#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "DcmtkPeer.h"
#include "DicomTestFiles.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

namespace fs = std::filesystem;
using namespace isolab;
using namespace isolab::volume;
using isolab::test::dump2dcm;
using isolab::test::runProcess;
using isolab::test::runTool;
using isolab::test::TempDir;

namespace {

constexpr int64_t kColumns = 24, kRows = 20;

/// The truth: CT numbers -2000..1896, different in i, j and k.
int64_t truth(int64_t i, int64_t j, int64_t k) { return (i * 37 + j * 101 + k * 997) % 3897 - 2000; }

/// Writes frames x rows x columns 16-bit little-endian words made by `word(i, j, k)`.
void writeWords(const fs::path& path, int64_t frames, const std::function<uint16_t(int64_t, int64_t, int64_t)>& word) {
    std::ofstream out(path, std::ios::binary);
    for (int64_t k = 0; k < frames; ++k)
        for (int64_t j = 0; j < kRows; ++j)
            for (int64_t i = 0; i < kColumns; ++i) {
                const uint16_t w = word(i, j, k);
                const char bytes[2] = {static_cast<char>(w & 0xff), static_cast<char>(w >> 8)};
                out.write(bytes, 2);
            }
}

void run(const std::string& program, const std::vector<std::string>& args) { runTool(program, args); }

/// A dump2dcm text: one "(gggg,eeee) VR value" line per element.
std::string ctHeader(const std::string& seriesUid, const std::string& instance, double z, int bitsStored, int pixelRepresentation) {
    return "(0008,0016) UI =CTImageStorage\n"
           "(0008,0018) UI [" + instance + "]\n"
           "(0008,0060) CS [CT]\n"
           "(0010,0010) PN [Test^Patient]\n"
           "(0020,000d) UI [1.2.826.0.1.3680043.9.7.1]\n"
           "(0020,000e) UI [" + seriesUid + "]\n"
           "(0020,0032) DS [-12.5\\30\\" + std::to_string(z) + "]\n"
           "(0020,0037) DS [1\\0\\0\\0\\1\\0]\n"
           "(0028,0002) US 1\n"
           "(0028,0004) CS [MONOCHROME2]\n"
           "(0028,0010) US " + std::to_string(kRows) + "\n"
           "(0028,0011) US " + std::to_string(kColumns) + "\n"
           "(0028,0030) DS [0.7\\0.6]\n"
           "(0028,0100) US 16\n"
           "(0028,0101) US " + std::to_string(bitsStored) + "\n"
           "(0028,0102) US " + std::to_string(bitsStored - 1) + "\n"
           "(0028,0103) US " + std::to_string(pixelRepresentation) + "\n"
           "(0028,1052) DS [0]\n"
           "(0028,1053) DS [1]\n";
}

/// A three-slice CT series (12 bits stored, signed, 2.5 mm apart) in `folder`, native explicit LE.
/// The stored words carry garbage above HighBit (as overlays once did), which readers must ignore.
std::vector<fs::path> writeCtSeries(const fs::path& folder, bool garbageHighBits) {
    fs::create_directories(folder);
    std::vector<fs::path> files;
    for (int64_t k = 0; k < 3; ++k) {
        const fs::path raw = folder / ("slice" + std::to_string(k) + ".raw");
        writeWords(raw, 1, [&](int64_t i, int64_t j, int64_t) {
            const auto v = static_cast<uint16_t>(truth(i, j, k) & 0x0fff);
            return static_cast<uint16_t>(v | (garbageHighBits ? ((i + j) % 3 == 0 ? 0xa000 : 0x5000) : 0));
        });
        files.push_back(dump2dcm(folder, "ct" + std::to_string(k) + ".dcm",
                                 ctHeader("1.2.826.0.1.3680043.9.7.2", "1.2.826.0.1.3680043.9.7.2." + std::to_string(k + 1), 2.5 * static_cast<double>(k), 12, 1),
                                 raw));
        fs::remove(raw);
    }
    return files;
}

double voxelValue(const Volume& v, int64_t i, int64_t j, int64_t k) {
    return v.visit([&](const auto* data) { return static_cast<double>(data[v.index(i, j, k)]); });
}

/// Largest |volume - truth| over every voxel (slice k of the volume is truth's k).
double maxErrorAgainstTruth(const Volume& v, const std::function<double(int64_t, int64_t, int64_t)>& expected) {
    double worst = 0;
    for (int64_t k = 0; k < v.dims()[2]; ++k)
        for (int64_t j = 0; j < v.dims()[1]; ++j)
            for (int64_t i = 0; i < v.dims()[0]; ++i) worst = std::max(worst, std::abs(voxelValue(v, i, j, k) - expected(i, j, k)));
    return worst;
}

/// DCMTK's reading of one file (after its modality transform), frame by frame.
std::vector<double> dcmtkValues(const fs::path& file) {
    const auto image = isolab::test::dcmtkImage(file);
    const DiPixel* pixels = image->getInterData();
    REQUIRE(pixels);
    std::vector<double> values(pixels->getCount());
    const void* data = pixels->getData();
    for (std::size_t n = 0; n < values.size(); ++n) {
        switch (pixels->getRepresentation()) {
        case EPR_Uint8: values[n] = static_cast<const Uint8*>(data)[n]; break;
        case EPR_Sint8: values[n] = static_cast<const Sint8*>(data)[n]; break;
        case EPR_Uint16: values[n] = static_cast<const Uint16*>(data)[n]; break;
        case EPR_Sint16: values[n] = static_cast<const Sint16*>(data)[n]; break;
        case EPR_Uint32: values[n] = static_cast<const Uint32*>(data)[n]; break;
        case EPR_Sint32: values[n] = static_cast<const Sint32*>(data)[n]; break;
        }
    }
    return values;
}

/// Largest |volume - DCMTK's reading| over the slices, slice k read from files[k].
double maxErrorAgainstDcmtk(const Volume& v, const std::vector<fs::path>& files) {
    double worst = 0;
    for (std::size_t k = 0; k < files.size(); ++k) {
        const auto peer = dcmtkValues(files[k]);
        REQUIRE(peer.size() == static_cast<std::size_t>(kColumns * kRows));
        for (int64_t j = 0; j < kRows; ++j)
            for (int64_t i = 0; i < kColumns; ++i)
                worst = std::max(worst, std::abs(voxelValue(v, i, j, static_cast<int64_t>(k)) - peer[static_cast<std::size_t>(j * kColumns + i)]));
    }
    return worst;
}

bool hasWarning(const LoadedVolume& loaded, const std::string& part) {
    const auto& w = loaded.volume.report.warnings;
    return std::any_of(w.begin(), w.end(), [&](const std::string& s) { return s.find(part) != std::string::npos; });
}

std::string warningsText(const LoadedVolume& loaded) {
    std::string text;
    for (const auto& w : loaded.volume.report.warnings) text += w + " | ";
    return text;
}

}  // namespace

TEST_CASE("dicom: every transfer syntax decodes to the truth and to DCMTK's values", "[libvolume][dicom]") {
    TempDir dir;
    const auto source = writeCtSeries(dir / "source", true);

    // name, tool, arguments before the input and output files
    struct Conversion {
        const char* name;
        const char* tool;
        std::vector<std::string> args;
        bool dcmtkDecodes;
    };
    const std::vector<Conversion> conversions = {
        {"explicit little endian", "dcmconv", {"+te"}, true},
        {"explicit big endian", "dcmconv", {"+tb"}, true},
        {"implicit little endian", "dcmconv", {"+ti"}, true},
        {"deflated", "dcmconv", {"+td"}, true},
        {"RLE", "dcmcrle", {}, true},
        {"JPEG lossless SV1", "dcmcjpeg", {"+e1"}, true},
        {"JPEG lossless", "dcmcjpeg", {"+el"}, true},
        {"JPEG-LS lossless", "dcmcjpls", {"+el"}, true},
        {"JPEG 2000 lossless (GDCM)", "gdcmconv", {"--j2k"}, false},
        {"JPEG-LS (GDCM)", "gdcmconv", {"--jpegls"}, false},
        {"RLE (GDCM)", "gdcmconv", {"--rle"}, false},
    };
    for (const auto& c : conversions) {
        DYNAMIC_SECTION(c.name) {
            const fs::path folder = dir / "converted";
            fs::create_directories(folder);
            std::vector<fs::path> files;
            for (const auto& in : source) {
                const fs::path out = folder / in.filename();
                auto args = c.args;
                args.push_back(in.string());
                args.push_back(out.string());
                run(c.tool, args);
                files.push_back(out);
            }
            auto loaded = readVolume(folder);
            INFO((loaded ? warningsText(*loaded) : loaded.errorText()));
            REQUIRE(loaded);
            const Volume& v = loaded->volume;
            REQUIRE(v.dims() == Dims{kColumns, kRows, 3});
            CHECK(maxErrorAgainstTruth(v, [](int64_t i, int64_t j, int64_t k) { return static_cast<double>(truth(i, j, k)); }) == 0.0);
            CHECK(v.geometry.spacingMm[0] == Approx(0.6));
            CHECK(v.geometry.spacingMm[1] == Approx(0.7));
            CHECK(v.geometry.spacingMm[2] == Approx(2.5));
            if (c.dcmtkDecodes) CHECK(maxErrorAgainstDcmtk(v, files) == 0.0);
            fs::remove_all(folder);
        }
    }
}

TEST_CASE("dicom: JPEG baseline and extended (lossy) decode like DCMTK's decoder", "[libvolume][dicom]") {
    TempDir dir;
    const auto source = writeCtSeries(dir / "source", false);
    for (const std::string mode : {"+eb", "+ee"}) {
        DYNAMIC_SECTION(mode) {
            const fs::path folder = dir / "jpeg";
            fs::create_directories(folder);
            std::vector<fs::path> files;
            for (const auto& in : source) {
                files.push_back(folder / in.filename());
                run("dcmcjpeg", {mode, in.string(), files.back().string()});
            }
            auto loaded = readVolume(folder);
            INFO((loaded ? warningsText(*loaded) : loaded.errorText()));
            REQUIRE(loaded);
            // Both decoders are IJG's; a lossy image may differ by one unit of rounding at most.
            CHECK(maxErrorAgainstDcmtk(loaded->volume, files) <= 1.0);
            fs::remove_all(folder);
        }
    }
}

TEST_CASE("dicom: a JPEG 2000 codestream that stores signed values unsigned reads as two's complement", "[libvolume][dicom]") {
    TempDir dir;
    // The encoder got the 13-bit two's complement patterns as unsigned numbers (0..8191) ...
    const fs::path raw = dir / "px.raw";
    writeWords(raw, 1, [](int64_t i, int64_t j, int64_t) { return static_cast<uint16_t>(truth(i, j, 0) & 0x1fff); });
    const fs::path native = dump2dcm(dir.path(), "native.dcm", ctHeader("1.2.826.0.1.3680043.9.7.3", "1.2.826.0.1.3680043.9.7.3.1", 0, 13, 0), raw);
    fs::create_directories(dir / "j2k");
    const fs::path file = dir / "j2k" / "ct.dcm";
    run("gdcmconv", {"--j2k", native.string(), file.string()});
    // ... while the header says signed (GDCM's own ImageReader then gives 0..8191).
    run("dcmodify", {"-nb", "-m", "(0028,0103)=1", file.string()});

    auto loaded = readVolume(dir / "j2k");
    INFO((loaded ? warningsText(*loaded) : loaded.errorText()));
    REQUIRE(loaded);
    CHECK(maxErrorAgainstTruth(loaded->volume, [](int64_t i, int64_t j, int64_t) { return static_cast<double>(truth(i, j, 0)); }) == 0.0);
    CHECK(hasWarning(*loaded, "JPEG 2000 codestream is unsigned"));
    CHECK(loaded->volume.range()[0] < -1900);
}

TEST_CASE("dicom: NumberOfFrames with a non-standard VR never aborts the process", "[libvolume][dicom]") {
    // GDCM's typed Attribute API asserts on this (US instead of IS) and ends the process.
    TempDir dir;
    const fs::path raw = dir / "px.raw";
    writeWords(raw, 1, [](int64_t i, int64_t j, int64_t) { return static_cast<uint16_t>(truth(i, j, 0) + 2000); });
    for (const std::string vr : {"US 1", "UL 1", "SS 1", "FL 1", "OB 31", "SQ (Sequence with undefined length)\n(fffe,e0dd) na (SequenceDelimitationItem)"}) {
        DYNAMIC_SECTION(vr) {
            const fs::path folder = dir / "dose";
            fs::create_directories(folder);
            const std::string header = "(0008,0016) UI =RTDoseStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.4.1]\n(0008,0060) CS [RTDOSE]\n"
                                       "(0020,000e) UI [1.2.826.0.1.3680043.9.7.4]\n(0020,0032) DS [0\\0\\0]\n(0020,0037) DS [1\\0\\0\\0\\1\\0]\n"
                                       "(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n(0028,0008) " + vr + "\n"
                                       "(0028,0010) US 20\n(0028,0011) US 24\n(0028,0030) DS [2\\2]\n(0028,0100) US 16\n(0028,0101) US 16\n"
                                       "(0028,0102) US 15\n(0028,0103) US 0\n(3004,0002) CS [GY]\n(3004,000e) DS [0.001]\n";
            dump2dcm(folder, "dose.dcm", header, raw);
            auto loaded = readVolume(folder);  // reaching the next line is the test: no abort
            if (loaded) {
                CHECK(loaded->volume.dims() == Dims{kColumns, kRows, 1});
                CHECK(maxErrorAgainstTruth(loaded->volume, [](int64_t i, int64_t j, int64_t) { return (truth(i, j, 0) + 2000) * 0.001; }) <
                      1e-6);
                CHECK(hasWarning(*loaded, "NumberOfFrames"));
            } else {
                CHECK_THAT(loaded.errorText(), Catch::Contains("NumberOfFrames"));
            }
            fs::remove_all(folder);
        }
    }
}

TEST_CASE("dicom: an RT dose whose NumberOfFrames is not a number reads every frame the pixel data holds", "[libvolume][dicom]") {
    TempDir dir;
    const fs::path raw = dir / "px.raw";
    const int64_t frames = 15;
    writeWords(raw, frames, [](int64_t i, int64_t j, int64_t k) { return static_cast<uint16_t>(truth(i, j, k) + 2000); });
    std::string offsets;
    for (int64_t k = 0; k < frames; ++k) offsets += (k ? "\\" : "") + std::to_string(3 * k);
    const std::string header = "(0008,0016) UI =RTDoseStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.5.1]\n(0008,0060) CS [RTDOSE]\n"
                               "(0020,000e) UI [1.2.826.0.1.3680043.9.7.5]\n(0020,0032) DS [-20\\-10\\40]\n(0020,0037) DS [1\\0\\0\\0\\1\\0]\n"
                               "(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n(0028,0008) IS [1A]\n(0028,0009) AT (3004,000c)\n"
                               "(0028,0010) US 20\n(0028,0011) US 24\n(0028,0030) DS [2.5\\2]\n(0028,0100) US 16\n(0028,0101) US 16\n"
                               "(0028,0102) US 15\n(0028,0103) US 0\n(3004,0002) CS [GY]\n(3004,000c) DS [" + offsets + "]\n(3004,000e) DS [0.0025]\n";
    fs::create_directories(dir / "dose");
    dump2dcm(dir / "dose", "dose.dcm", header, raw);
    auto loaded = readVolume(dir / "dose");
    INFO((loaded ? warningsText(*loaded) : loaded.errorText()));
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    REQUIRE(v.dims() == Dims{kColumns, kRows, frames});
    CHECK(hasWarning(*loaded, "'1A'"));
    CHECK(maxErrorAgainstTruth(v, [](int64_t i, int64_t j, int64_t k) { return (truth(i, j, k) + 2000) * 0.0025; }) < 1e-5);
    // Grid Frame Offset Vector: 3 mm along the normal from (-20, -10, 40).
    CHECK(v.geometry.spacingMm[2] == Approx(3.0));
    const auto last = v.geometry.patientFromVoxel(0, 0, static_cast<double>(frames - 1));
    CHECK(last.x == Approx(-20));
    CHECK(last.y == Approx(-10));
    CHECK(last.z == Approx(40 + 3.0 * (frames - 1)));
    CHECK(loaded->volume.metadata.at("DoseUnits") == "GY");
}

TEST_CASE("dicom: truncated pixel data is refused with the number of bytes missing", "[libvolume][dicom]") {
    TempDir dir;
    const auto files = writeCtSeries(dir / "ct", false);
    SECTION("native: the file ends early") {
        fs::resize_file(files[1], fs::file_size(files[1]) - 100);
        auto loaded = readVolume(dir / "ct");
        REQUIRE_FALSE(loaded);
        CHECK_THAT(loaded.errorText(), Catch::Contains("truncated") && Catch::Contains("100 bytes missing") && Catch::Contains("ct1.dcm"));
    }
    SECTION("native: a single file") {
        fs::remove(files[0]);
        fs::remove(files[2]);
        fs::resize_file(files[1], fs::file_size(files[1]) - 7);
        auto loaded = readVolume(dir / "ct");
        REQUIRE_FALSE(loaded);
        CHECK_THAT(loaded.errorText(), Catch::Contains("7 bytes missing"));
    }
    SECTION("JPEG 2000: the codestream ends early") {
        fs::create_directories(dir / "j2k");
        const fs::path file = dir / "j2k" / "ct.dcm";
        run("gdcmconv", {"--j2k", files[0].string(), file.string()});
        fs::resize_file(file, fs::file_size(file) / 2);
        auto loaded = readVolume(dir / "j2k");
        REQUIRE_FALSE(loaded);
        CHECK_THAT(loaded.errorText(), Catch::Contains("ct.dcm"));
    }
}

TEST_CASE("dicom: files without preamble or file meta header read with a warning", "[libvolume][dicom]") {
    TempDir dir;
    const auto files = writeCtSeries(dir / "ct", false);
    for (const std::string syntax : {"+te", "+ti", "+tb"}) {
        DYNAMIC_SECTION(syntax) {
            const fs::path folder = dir / "bare";
            fs::create_directories(folder);
            for (const auto& f : files) run("dcmconv", {"-F", syntax, f.string(), (folder / f.filename()).string()});
            auto loaded = readVolume(folder);
            INFO((loaded ? warningsText(*loaded) : loaded.errorText()));
            REQUIRE(loaded);
            CHECK(maxErrorAgainstTruth(loaded->volume, [](int64_t i, int64_t j, int64_t k) { return static_cast<double>(truth(i, j, k)); }) == 0.0);
            CHECK(hasWarning(*loaded, "no preamble and no file meta header"));
            fs::remove_all(folder);
        }
    }
}

TEST_CASE("dicom: an enhanced CT (one multi-frame file) has the geometry of the same single-frame series", "[libvolume][dicom]") {
    TempDir dir;
    const int64_t frames = 4;
    const fs::path raw = dir / "px.raw";
    // Frames stored in the order 2, 0, 3, 1 along z: the reader must sort by position.
    const std::vector<int64_t> order = {2, 0, 3, 1};
    writeWords(raw, frames, [&](int64_t i, int64_t j, int64_t k) { return static_cast<uint16_t>(truth(i, j, order[static_cast<std::size_t>(k)])); });
    std::string perFrame;
    for (int64_t k = 0; k < frames; ++k)
        perFrame += "(fffe,e000) na (Item)\n(0020,9113) SQ (Sequence)\n(fffe,e000) na (Item)\n(0020,0032) DS [-12.5\\30\\" +
                    std::to_string(1.25 * static_cast<double>(order[static_cast<std::size_t>(k)])) +
                    "]\n(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n(fffe,e00d) na (ItemDelimitationItem)\n";
    const std::string header =
        "(0008,0016) UI =EnhancedCTImageStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.6.1]\n(0008,0060) CS [CT]\n"
        "(0020,000e) UI [1.2.826.0.1.3680043.9.7.6]\n(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n(0028,0008) IS [4]\n"
        "(0028,0010) US 20\n(0028,0011) US 24\n(0028,0100) US 16\n(0028,0101) US 16\n(0028,0102) US 15\n(0028,0103) US 1\n"
        "(5200,9229) SQ (Sequence)\n(fffe,e000) na (Item)\n"
        "(0028,9110) SQ (Sequence)\n(fffe,e000) na (Item)\n(0028,0030) DS [0.7\\0.6]\n(0018,0050) DS [1.25]\n(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n"
        "(0020,9116) SQ (Sequence)\n(fffe,e000) na (Item)\n(0020,0037) DS [1\\0\\0\\0\\1\\0]\n(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n"
        "(0028,9145) SQ (Sequence)\n(fffe,e000) na (Item)\n(0028,1052) DS [-1024]\n(0028,1053) DS [1]\n(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n"
        "(fffe,e00d) na (ItemDelimitationItem)\n(fffe,e0dd) na (SequenceDelimitationItem)\n"
        "(5200,9230) SQ (Sequence)\n" + perFrame + "(fffe,e0dd) na (SequenceDelimitationItem)\n";
    fs::create_directories(dir / "enhanced");
    dump2dcm(dir / "enhanced", "enhanced.dcm", header, raw);

    SECTION("native") {}
    SECTION("JPEG-LS compressed") { run("dcmcjpls", {"+el", (dir / "enhanced" / "enhanced.dcm").string(), (dir / "enhanced" / "enhanced.dcm").string()}); }
    auto loaded = readVolume(dir / "enhanced");
    INFO((loaded ? warningsText(*loaded) : loaded.errorText()));
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    REQUIRE(v.dims() == Dims{kColumns, kRows, frames});
    CHECK(maxErrorAgainstTruth(v, [](int64_t i, int64_t j, int64_t k) { return static_cast<double>(truth(i, j, k) - 1024); }) == 0.0);
    CHECK(v.geometry.spacingMm[0] == Approx(0.6));
    CHECK(v.geometry.spacingMm[1] == Approx(0.7));
    CHECK(v.geometry.spacingMm[2] == Approx(1.25));
    const auto origin = v.geometry.patientFromVoxel(0, 0, 0);
    CHECK(origin.x == Approx(-12.5));
    CHECK(origin.y == Approx(30));
    CHECK(origin.z == Approx(0).margin(1e-9));
    CHECK(v.report.uniform);
}

TEST_CASE("dicom: a secondary capture without position opens as a 2-D image, marked as not placed", "[libvolume][dicom]") {
    TempDir dir;
    const fs::path raw = dir / "px.raw";
    writeWords(raw, 1, [](int64_t i, int64_t j, int64_t) { return static_cast<uint16_t>(truth(i, j, 0) + 2000); });
    const std::string header = "(0008,0016) UI =SecondaryCaptureImageStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.7.1]\n(0008,0060) CS [OT]\n"
                               "(0020,000e) UI [1.2.826.0.1.3680043.9.7.7]\n(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n"
                               "(0028,0010) US 20\n(0028,0011) US 24\n(0018,1164) DS [0.2\\0.3]\n(0028,0100) US 16\n(0028,0101) US 16\n"
                               "(0028,0102) US 15\n(0028,0103) US 0\n";
    fs::create_directories(dir / "sc");
    dump2dcm(dir / "sc", "sc.dcm", header, raw);
    auto loaded = readVolume(dir / "sc");
    INFO((loaded ? warningsText(*loaded) : loaded.errorText()));
    REQUIRE(loaded);
    CHECK_FALSE(loaded->volume.report.placedInPatientSpace);
    CHECK(hasWarning(*loaded, "not placed in patient space"));
    CHECK(loaded->volume.geometry.spacingMm[0] == Approx(0.3));  // ImagerPixelSpacing: rows 0.2, columns 0.3
    CHECK(loaded->volume.geometry.spacingMm[1] == Approx(0.2));
    CHECK(maxErrorAgainstTruth(loaded->volume, [](int64_t i, int64_t j, int64_t) { return static_cast<double>(truth(i, j, 0) + 2000); }) == 0.0);
}

TEST_CASE("dicom: one folder, many objects: each listed with what it is and why it cannot open, the CT opens", "[libvolume][dicom]") {
    TempDir dir;
    const fs::path folder = dir / "mixed";
    writeCtSeries(folder, false);
    // An RT dose that aborted GDCM's ImageReader (NumberOfFrames as US), truncated.
    const fs::path raw = dir / "px.raw";
    writeWords(raw, 1, [](int64_t, int64_t, int64_t) { return uint16_t{7}; });
    const std::string dose = "(0008,0016) UI =RTDoseStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.8.1]\n(0008,0060) CS [RTDOSE]\n"
                             "(0020,000e) UI [1.2.826.0.1.3680043.9.7.8]\n(0020,0032) DS [0\\0\\0]\n(0020,0037) DS [1\\0\\0\\0\\1\\0]\n"
                             "(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n(0028,0008) US 1\n(0028,0010) US 20\n(0028,0011) US 24\n"
                             "(0028,0100) US 16\n(0028,0101) US 16\n(0028,0102) US 15\n(0028,0103) US 0\n";
    const fs::path doseFile = dump2dcm(folder, "zz-dose.dcm", dose, raw);
    fs::resize_file(doseFile, fs::file_size(doseFile) - 40);
    std::ofstream(folder / "rtstruct.dump") << "(0008,0016) UI =RTStructureSetStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.9.1]\n"
                                                "(0008,0060) CS [RTSTRUCT]\n(0020,000e) UI [1.2.826.0.1.3680043.9.7.9]\n";
    run("dump2dcm", {"-q", (folder / "rtstruct.dump").string(), (folder / "rtstruct.dcm").string()});
    fs::remove(folder / "rtstruct.dump");
    std::ofstream(folder / "notes.txt") << "not a DICOM file\n";
    std::ofstream(folder / "broken.dcm", std::ios::binary) << std::string(128, '\0') << "DICM" << std::string(50, '\xff');

    auto series = listDicomSeries(folder);
    REQUIRE(series);
    std::map<std::string, DicomSeriesInfo> byKind;
    for (const auto& s : *series) byKind[s.kind] = s;
    REQUIRE(byKind.count("image"));
    CHECK(byKind["image"].openable);
    CHECK(byKind["image"].slices == 3);
    REQUIRE(byKind.count("RT dose"));
    CHECK_FALSE(byKind["RT dose"].openable);
    CHECK_THAT(byKind["RT dose"].reason, Catch::Contains("zz-dose.dcm") && Catch::Contains("40 bytes missing"));
    REQUIRE(byKind.count("RT structure set"));
    CHECK_FALSE(byKind["RT structure set"].openable);
    REQUIRE(byKind.count("unreadable DICOM"));
    CHECK(series->front().kind == "image");  // the one that opens comes first

    auto loaded = readVolume(folder);
    INFO((loaded ? warningsText(*loaded) : loaded.errorText()));
    REQUIRE(loaded);
    CHECK(loaded->selectedSeries == "1.2.826.0.1.3680043.9.7.2");
    CHECK(maxErrorAgainstTruth(loaded->volume, [](int64_t i, int64_t j, int64_t k) { return static_cast<double>(truth(i, j, k)); }) == 0.0);
    CHECK(hasWarning(*loaded, "not DICOM"));
    CHECK(hasWarning(*loaded, "cannot be read"));

    // Asking for the broken dose says why it cannot open.
    ReadOptions options;
    options.seriesUid = "1.2.826.0.1.3680043.9.7.8";
    auto dose2 = readVolume(folder, options);
    REQUIRE_FALSE(dose2);
    CHECK_THAT(dose2.errorText(), Catch::Contains("missing"));
}
