// Colour DICOM images (PS3.3 C.7.6.3.1.2): RGB (both planar configurations), YBR_FULL,
// YBR_FULL_422 and palette colour, native and through every compression DCMTK's and GDCM's tools
// write, read with readVolume and compared with the RGB truth and with DCMTK's colour decoder
// (DicomImage with dcmimage's colour support) as the second reader.

#include <catch2/catch.hpp>


#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "DcmtkPeer.h"
#include "DicomTestFiles.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "isolab/volume/SliceImage.h"
#include "isolab/volume/SliceReslicer.h"
#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

namespace fs = std::filesystem;
using namespace isolab;
using namespace isolab::volume;
using isolab::test::dump2dcm;
using isolab::test::runTool;
using isolab::test::TempDir;

namespace {

constexpr int kColumns = 24, kRows = 20;
using Rgb = std::array<int, 3>;

/// The truth: smooth ramps (so that lossy JPEG stays close), different in each channel.
Rgb truth(int i, int j) { return {10 + i * 9, 20 + j * 11, 200 - (i + j) * 4}; }

uint8_t clampByte(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

std::string colourHeader(const std::string& photometric, int planar) {
    return "(0008,0016) UI =SecondaryCaptureImageStorage\n"
           "(0008,0018) UI [1.2.826.0.1.3680043.9.7.50.1]\n"
           "(0008,0060) CS [OT]\n"
           "(0020,000d) UI [1.2.826.0.1.3680043.9.7.50]\n"
           "(0020,000e) UI [1.2.826.0.1.3680043.9.7.51]\n"
           "(0028,0002) US 3\n"
           "(0028,0004) CS [" + photometric + "]\n"
           "(0028,0006) US " + std::to_string(planar) + "\n"
           "(0028,0010) US " + std::to_string(kRows) + "\n"
           "(0028,0011) US " + std::to_string(kColumns) + "\n"
           "(0028,0100) US 8\n"
           "(0028,0101) US 8\n"
           "(0028,0102) US 7\n"
           "(0028,0103) US 0\n";
}

/// One native colour file: RGB or YBR_FULL (each planar configuration) or YBR_FULL_422.
fs::path writeColour(const fs::path& folder, const std::string& photometric, int planar) {
    std::vector<std::array<uint8_t, 3>> samples;
    for (int j = 0; j < kRows; ++j)
        for (int i = 0; i < kColumns; ++i) {
            const Rgb c = truth(i, j);
            if (photometric == "RGB") {
                samples.push_back({static_cast<uint8_t>(c[0]), static_cast<uint8_t>(c[1]), static_cast<uint8_t>(c[2])});
            } else {
                // PS3.3 C.7.6.3.1.2, full range.
                const double y = 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
                const double cb = -0.168736 * c[0] - 0.331264 * c[1] + 0.5 * c[2] + 128;
                const double cr = 0.5 * c[0] - 0.418688 * c[1] - 0.081312 * c[2] + 128;
                samples.push_back({clampByte(y), clampByte(cb), clampByte(cr)});
            }
        }
    std::vector<uint8_t> bytes;
    if (photometric == "YBR_FULL_422") {
        // Y1 Y2 Cb Cr for each pair of pixels, the chroma of the pair averaged.
        for (std::size_t n = 0; n + 1 < samples.size(); n += 2) {
            bytes.insert(bytes.end(), {samples[n][0], samples[n + 1][0], static_cast<uint8_t>((samples[n][1] + samples[n + 1][1] + 1) / 2),
                                       static_cast<uint8_t>((samples[n][2] + samples[n + 1][2] + 1) / 2)});
        }
    } else if (planar == 1) {
        for (int c = 0; c < 3; ++c)
            for (const auto& s : samples) bytes.push_back(s[static_cast<std::size_t>(c)]);
    } else {
        for (const auto& s : samples) bytes.insert(bytes.end(), s.begin(), s.end());
    }
    const fs::path raw = folder / "pixels.raw";
    std::ofstream(raw, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    const std::string name = photometric + "-" + std::to_string(planar) + ".dcm";
    const fs::path file = dump2dcm(folder, name, colourHeader(photometric, planar), raw, "OB");
    fs::remove(raw);
    return file;
}

/// DCMTK's RGB reading of a colour file (8 bits a channel, interleaved).
std::vector<uint8_t> dcmtkRgb(const fs::path& file) {
    const auto image = isolab::test::dcmtkImage(file);
    REQUIRE_FALSE(image->isMonochrome());
    const auto* data = static_cast<const uint8_t*>(image->getOutputData(8));
    REQUIRE(data);
    return std::vector<uint8_t>(data, data + 3 * kColumns * kRows);
}

/// Largest channel difference between the volume's colour and `expected(i, j)`.
template <class Expected>
int maxColourError(const Volume& v, Expected&& expected) {
    REQUIRE(v.colour);
    int worst = 0;
    for (int j = 0; j < kRows; ++j)
        for (int i = 0; i < kColumns; ++i) {
            const Rgb want = expected(i, j);
            for (std::size_t c = 0; c < 3; ++c) {
                const int got = v.colour->rgb[c].dataAs<uint8_t>()[v.index(i, j, 0)];
                worst = std::max(worst, std::abs(got - want[c]));
            }
        }
    return worst;
}

int maxErrorAgainstDcmtk(const Volume& v, const fs::path& file) {
    const auto peer = dcmtkRgb(file);
    return maxColourError(v, [&](int i, int j) {
        const std::size_t n = 3 * static_cast<std::size_t>(j * kColumns + i);
        return Rgb{peer[n], peer[n + 1], peer[n + 2]};
    });
}

/// The luminance the scalar voxels must hold: BT.601 of the colour shown.
int maxLuminanceError(const Volume& v) {
    int worst = 0;
    for (int64_t n = 0; n < v.voxelCount(); ++n) {
        const double y = 0.299 * v.colour->rgb[0].dataAs<uint8_t>()[n] + 0.587 * v.colour->rgb[1].dataAs<uint8_t>()[n] +
                         0.114 * v.colour->rgb[2].dataAs<uint8_t>()[n];
        worst = std::max(worst, static_cast<int>(std::abs(std::lround(y) - v.dataAs<uint8_t>()[n])));
    }
    return worst;
}

Result<LoadedVolume> readAlone(const fs::path& file, const fs::path& folder) {
    fs::create_directories(folder);
    fs::copy_file(file, folder / file.filename(), fs::copy_options::overwrite_existing);
    return readVolume(folder);
}

}  // namespace

TEST_CASE("dicom colour: native RGB and YBR images read as the truth and as DCMTK reads them", "[libvolume][dicom][colour]") {
    TempDir dir;
    struct Case {
        const char* photometric;
        int planar;
        int truthTolerance;  // YBR rounds each sample once when written
    };
    for (const Case c : {Case{"RGB", 0, 0}, Case{"RGB", 1, 0}, Case{"YBR_FULL", 0, 2}, Case{"YBR_FULL", 1, 2}, Case{"YBR_FULL_422", 0, 8}}) {
        DYNAMIC_SECTION(c.photometric << " planar " << c.planar) {
            const fs::path file = writeColour(dir.path(), c.photometric, c.planar);
            auto loaded = readAlone(file, dir / "one");
            INFO((loaded ? "" : loaded.errorText()));
            REQUIRE(loaded);
            const Volume& v = loaded->volume;
            REQUIRE(v.dims() == Dims{kColumns, kRows, 1});
            REQUIRE(v.scalarType() == ScalarType::UInt8);
            const int error = maxColourError(v, truth);
            CHECK(error <= c.truthTolerance);
            if (std::string(c.photometric) == "RGB") {
                CHECK(maxErrorAgainstDcmtk(v, file) == 0);
            } else {
                // DCMTK's YBR transform centres the chroma at 127.5 (maxvalue / 2), not at 128 as
                // PS3.3 C.7.6.3.1.2 does, and truncates: it may differ by 2, and it is never
                // closer to the truth than the standard's transform used here.
                CHECK(maxErrorAgainstDcmtk(v, file) <= 2);
                const auto peer = dcmtkRgb(file);
                int peerError = 0;
                for (int j = 0; j < kRows; ++j)
                    for (int i = 0; i < kColumns; ++i)
                        for (std::size_t ch = 0; ch < 3; ++ch)
                            peerError = std::max(peerError, std::abs(peer[3 * static_cast<std::size_t>(j * kColumns + i) + ch] - truth(i, j)[ch]));
                CHECK(error <= peerError);
            }
            CHECK(maxLuminanceError(v) == 0);
            CHECK(v.colour->photometric == c.photometric);
            CHECK_FALSE(v.report.placedInPatientSpace);
        }
    }
}

TEST_CASE("dicom colour: compressed colour images decode like DCMTK's decoder", "[libvolume][dicom][colour]") {
    TempDir dir;
    const fs::path rgb = writeColour(dir.path(), "RGB", 0);
    const fs::path rgbPlanar = writeColour(dir.path(), "RGB", 1);
    struct Conversion {
        const char* name;
        const char* tool;
        std::vector<std::string> args;
        bool fromPlanar;
        int truthTolerance;   // lossless: 0
        bool dcmtkDecodes;
    };
    const std::vector<Conversion> conversions = {
        {"RLE", "dcmcrle", {}, false, 0, true},
        {"RLE from planar", "dcmcrle", {}, true, 0, true},
        {"JPEG lossless", "dcmcjpeg", {"+el"}, false, 0, true},
        {"JPEG lossless SV1", "dcmcjpeg", {"+e1"}, false, 0, true},
        {"JPEG baseline (YBR_FULL_422)", "dcmcjpeg", {"+eb"}, false, 12, true},
        {"JPEG baseline, no subsampling (YBR_FULL)", "dcmcjpeg", {"+eb", "+s4"}, false, 12, true},
        {"JPEG-LS lossless", "dcmcjpls", {"+el"}, false, 0, true},
        {"JPEG 2000 lossless (GDCM)", "gdcmconv", {"--j2k"}, false, 0, false},
        {"RLE (GDCM)", "gdcmconv", {"--rle"}, false, 0, false},
        {"JPEG-LS (GDCM)", "gdcmconv", {"--jpegls"}, false, 0, false},
    };
    for (const auto& c : conversions) {
        DYNAMIC_SECTION(c.name) {
            const fs::path out = dir / "converted.dcm";
            auto args = c.args;
            args.push_back((c.fromPlanar ? rgbPlanar : rgb).string());
            args.push_back(out.string());
            runTool(c.tool, args);
            auto loaded = readAlone(out, dir / "one");
            INFO((loaded ? "" : loaded.errorText()));
            REQUIRE(loaded);
            const Volume& v = loaded->volume;
            REQUIRE(v.dims() == Dims{kColumns, kRows, 1});
            CHECK(maxColourError(v, truth) <= c.truthTolerance);
            if (c.dcmtkDecodes) CHECK(maxErrorAgainstDcmtk(v, out) <= 1);
            CHECK(maxLuminanceError(v) == 0);
            fs::remove_all(dir / "one");
        }
    }
}

TEST_CASE("dicom colour: a palette colour image (dcmquant) reads like DCMTK's reading", "[libvolume][dicom][colour]") {
    TempDir dir;
    const fs::path rgb = writeColour(dir.path(), "RGB", 0);
    const fs::path palette = dir / "palette.dcm";
    runTool("dcmquant", {"--colors", "64", rgb.string(), palette.string()});
    auto loaded = readAlone(palette, dir / "one");
    INFO((loaded ? "" : loaded.errorText()));
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    REQUIRE(v.colour);
    CHECK(v.colour->photometric == "PALETTE COLOR");
    CHECK(maxErrorAgainstDcmtk(v, palette) <= 1);
    // 64 colours approximate the ramps.
    CHECK(maxColourError(v, truth) <= 40);
}

TEST_CASE("dicom colour: slices and PNG files of a colour image are in colour", "[libvolume][dicom][colour]") {
    TempDir dir;
    auto loaded = readAlone(writeColour(dir.path(), "RGB", 1), dir / "one");
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    // An unplaced image's grid is its pixel grid: axial pixel (x, y) is voxel (x, y).
    for (const bool fast : {false, true}) {
        auto slice = fast ? resliceFast(v, SliceAxis::Axial, 0) : reslice(v, SliceAxis::Axial, 0);
        REQUIRE(slice);
        REQUIRE(slice->width == kColumns);
        REQUIRE(slice->height == kRows);
        REQUIRE(slice->rgb.size() == 3u * kColumns * kRows);
        int worst = 0;
        for (int y = 0; y < kRows; ++y)
            for (int x = 0; x < kColumns; ++x)
                for (std::size_t c = 0; c < 3; ++c)
                    worst = std::max(worst, std::abs(slice->rgb[3 * static_cast<std::size_t>(y * kColumns + x) + c] - truth(x, y)[c]));
        CHECK(worst == 0);
        const fs::path png = dir / "slice.png";
        REQUIRE(writeSlicePng(*slice, 255, 127.5, png));
        std::ifstream in(png, std::ios::binary);
        std::vector<unsigned char> head(26);
        in.read(reinterpret_cast<char*>(head.data()), 26);
        CHECK(head[25] == 2);  // IHDR colour type: RGB
    }
}

TEST_CASE("dicom colour: unsupported or inconsistent colour headers are refused with the reason", "[libvolume][dicom][colour]") {
    // The last three made GDCM assert (found by fuzzing): checked before GDCM sees them.
    TempDir dir;
    const fs::path file = writeColour(dir.path(), "RGB", 0);
    struct Case {
        const char* what;
        std::string edit, expected;
        bool jpegLs;
    };
    for (const Case& c : {Case{"CMYK", "(0028,0004)=CMYK", "CMYK", false}, Case{"planar configuration 2", "(0028,0006)=2", "PlanarConfiguration 2", false},
                         Case{"BitsStored above BitsAllocated", "(0028,0101)=9", "BitsStored 9", false},
                         Case{"a JPEG-LS stream wider than the header says", "(0028,0011)=20", "JPEG-LS stream holds 24 x 20 x 3", true}}) {
        DYNAMIC_SECTION(c.what) {
            fs::path edited = dir / "edited.dcm";
            if (c.jpegLs) runTool("dcmcjpls", {"+el", file.string(), edited.string()});
            else fs::copy_file(file, edited, fs::copy_options::overwrite_existing);
            runTool("dcmodify", {"-nb", "-m", c.edit, edited.string()});
            auto loaded = readAlone(edited, dir / "one");
            REQUIRE_FALSE(loaded);
            CAPTURE(loaded.errorText());
            CHECK(loaded.errorText().find(c.expected) != std::string::npos);
        }
    }
}

TEST_CASE("dicom colour: a photograph wrapped by img2dcm (JPEG baseline as stored) reads like DCMTK's reading", "[libvolume][dicom][colour]") {
    // A JPEG that Debian ships (assimp-testmodels, installed by scripts/setup).
    const fs::path jpeg = "/usr/share/assimp/models/LWO/LWO2/MappingModes/earthSpherical.jpg";
    if (!fs::exists(jpeg)) FAIL("missing " << jpeg << " (scripts/setup installs assimp-testmodels)");
    TempDir dir;
    fs::create_directories(dir / "photo");
    const fs::path file = dir / "photo" / "earth.dcm";
    runTool("img2dcm", {jpeg.string(), file.string()});
    auto loaded = readVolume(dir / "photo");
    INFO((loaded ? "" : loaded.errorText()));
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    REQUIRE(v.colour);
    CHECK(v.colour->photometric == "YBR_FULL_422");
    CHECK_FALSE(v.report.placedInPatientSpace);
    const auto image = isolab::test::dcmtkImage(file);
    REQUIRE(static_cast<int64_t>(image->getWidth()) == v.dims()[0]);
    REQUIRE(static_cast<int64_t>(image->getHeight()) == v.dims()[1]);
    const auto* peer = static_cast<const uint8_t*>(image->getOutputData(8));
    REQUIRE(peer);
    int worst = 0;
    for (int64_t n = 0; n < v.voxelCount(); ++n)
        for (std::size_t c = 0; c < 3; ++c) worst = std::max(worst, std::abs(v.colour->rgb[c].dataAs<uint8_t>()[n] - peer[3 * n + c]));
    // Both decode with IJG's libjpeg (its own YCbCr to RGB); rounding may differ by one.
    CHECK(worst <= 1);
    CHECK(maxLuminanceError(v) == 0);
}

TEST_CASE("dicom colour: 16-bit RGB samples (12 stored) show by their top 8 bits, as DCMTK scales them", "[libvolume][dicom][colour]") {
    TempDir dir;
    // Each channel's 12-bit value is the 8-bit truth times 16 plus a low nibble that must not show.
    std::string bytes;
    for (int j = 0; j < kRows; ++j)
        for (int i = 0; i < kColumns; ++i)
            for (const int c : truth(i, j)) {
                const auto v = static_cast<uint16_t>(c * 16 + (i + j) % 16);
                bytes += {static_cast<char>(v & 0xff), static_cast<char>(v >> 8)};
            }
    test::writeBytes(dir / "px.raw", bytes);
    std::string header = colourHeader("RGB", 0);
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"(0028,0100) US 8", "(0028,0100) US 16"},
                                   {"(0028,0101) US 8", "(0028,0101) US 12"}, {"(0028,0102) US 7", "(0028,0102) US 11"}})
        header.replace(header.find(from), from.size(), to);
    fs::create_directories(dir / "one");
    const fs::path file = dump2dcm(dir / "one", "rgb16.dcm", header, dir / "px.raw", "OW");
    auto loaded = readVolume(dir / "one");
    INFO((loaded ? "" : loaded.errorText()));
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    REQUIRE(v.colour);
    CHECK(v.colour->storedBits == 12);
    CHECK(maxColourError(v, truth) == 0);
    // DCMTK rescales 0..4095 to 0..255 (rounding), which may differ by one from the top 8 bits.
    CHECK(maxErrorAgainstDcmtk(v, file) <= 1);
    CHECK(std::any_of(v.report.warnings.begin(), v.report.warnings.end(),
                      [](const std::string& w) { return w.find("12-bit samples shown by their top 8 bits") != std::string::npos; }));
}
