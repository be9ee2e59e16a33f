// DICOM series: write with writeDicomSeries, read back with readVolume / listDicomSeries, and check
// values, order and geometry against what was written (the analytic truth).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "isolab/volume/Volume.h"
#include "isolab/volume/VolumeIO.h"

namespace fs = std::filesystem;
using namespace isolab;
using namespace isolab::volume;

namespace {

/// A fresh folder under the system temp folder, removed with everything in it at scope exit.
class TempDir {
public:
    TempDir() {
        std::random_device device;
        m_path = fs::temp_directory_path() / ("isolab-dicom-test-" + std::to_string(device()) + std::to_string(device()));
        fs::create_directories(m_path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(m_path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const fs::path& path() const { return m_path; }
    fs::path operator/(const std::string& name) const { return m_path / name; }

private:
    fs::path m_path;
};

/// The analytic test pattern: every voxel differs from its neighbours in i, j and k.
int64_t pattern(int64_t i, int64_t j, int64_t k) { return (i * 7 + j * 13 + k * 101) % 4000; }

template <class T>
Volume makeVolume(const Dims& dims, int64_t offset, const VolumeGeometry& geometry = {}) {
    auto allocated = Volume::allocate(dims, ScalarTypeOf<T>::value);
    REQUIRE(allocated);
    Volume volume = std::move(*allocated);
    T* data = volume.dataAs<T>();
    for (int64_t k = 0; k < dims[2]; ++k)
        for (int64_t j = 0; j < dims[1]; ++j)
            for (int64_t i = 0; i < dims[0]; ++i) data[volume.index(i, j, k)] = static_cast<T>(pattern(i, j, k) + offset);
    volume.geometry = geometry;
    return volume;
}

VolumeGeometry simpleGeometry() {
    VolumeGeometry g;
    g.spacingMm = {0.7, 0.8, 2.5};
    g.originMm = {-10.5, 20.25, 30};
    return g;
}

/// Number of voxels whose value differs from pattern + offset.
int64_t mismatches(const Volume& volume, int64_t offset) {
    int64_t wrong = 0;
    const auto& d = volume.dims();
    for (int64_t k = 0; k < d[2]; ++k)
        for (int64_t j = 0; j < d[1]; ++j)
            for (int64_t i = 0; i < d[0]; ++i)
                if (volume.value(i, j, k) != static_cast<double>(pattern(i, j, k) + offset)) ++wrong;
    return wrong;
}

std::vector<fs::path> filesIn(const fs::path& folder) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

std::string fileBytes(const fs::path& path) {
    std::string bytes(static_cast<std::size_t>(fs::file_size(path)), '\0');
    std::ifstream in(path, std::ios::binary);
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return bytes;
}

void requireWritten(const Volume& volume, const fs::path& folder, const DicomWriteOptions& options = {}) {
    const Status written = writeDicomSeries(volume, folder, options);
    INFO(written.errorText());
    REQUIRE(written);
}

std::string errorOf(const Result<LoadedVolume>& result) {
    REQUIRE_FALSE(result);
    return result.errorText();
}

void checkClose(const Vec3d& a, const Vec3d& b, double tolerance = 1e-6) {
    CAPTURE(a.x, a.y, a.z, b.x, b.y, b.z);
    CHECK(std::abs(a.x - b.x) < tolerance);
    CHECK(std::abs(a.y - b.y) < tolerance);
    CHECK(std::abs(a.z - b.z) < tolerance);
}

}  // namespace

TEST_CASE("readDicomSeries: int16 with intercept -1024 round-trips exactly, geometry kept", "[libvolume][dicom]") {
    TempDir dir;
    const Volume written = makeVolume<int16_t>({16, 12, 6}, -1024, simpleGeometry());
    DicomWriteOptions options;
    options.rescaleIntercept = -1024;
    options.patientName = "Test^Patient";
    options.seriesDescription = "round trip";
    requireWritten(written, dir / "series", options);

    // The files themselves: PixelSpacing is [between rows, between columns] = [sy, sx]; Rows = 12.
    const auto files = filesIn(dir / "series");
    REQUIRE(files.size() == 6);
    CHECK(files.front().filename() == "slice-0001.dcm");
    const std::string bytes = fileBytes(files.front());
    CHECK(bytes.find("0.8\\0.7") != std::string::npos);
    const std::string rowsTag("\x28\x00\x10\x00US\x02\x00\x0c\x00", 10);
    CHECK(bytes.find(rowsTag) != std::string::npos);

    const auto loaded = readVolume(dir / "series");
    INFO(loaded.errorText());
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    CHECK(loaded->format == VolumeFormat::DicomSeries);
    REQUIRE(loaded->series.size() == 1);
    CHECK(loaded->series[0].slices == 6);
    CHECK(loaded->series[0].rows == 12);
    CHECK(loaded->series[0].columns == 16);
    CHECK(loaded->series[0].description == "round trip");
    CHECK(loaded->selectedSeries == loaded->series[0].uid);
    CHECK(v.scalarType() == ScalarType::Int16);
    CHECK(v.dims() == Dims{16, 12, 6});
    CHECK(mismatches(v, -1024) == 0);
    CHECK(v.geometry.isAffine());
    CHECK(v.geometry.spacingMm[0] == Approx(0.7));
    CHECK(v.geometry.spacingMm[1] == Approx(0.8));
    CHECK(v.geometry.spacingMm[2] == Approx(2.5));
    checkClose(v.geometry.originMm, {-10.5, 20.25, 30});
    checkClose(v.geometry.direction.column(0), {1, 0, 0});
    checkClose(v.geometry.direction.column(1), {0, 1, 0});
    checkClose(v.geometry.direction.column(2), {0, 0, 1});
    CHECK(v.report.uniform);
    CHECK(v.report.tiltDegrees == Approx(0).margin(1e-6));
    CHECK(v.metadata.at("PatientName") == "Test^Patient");
    CHECK(v.metadata.at("Modality") == "CT");
    CHECK(v.metadata.at("SeriesInstanceUID") == loaded->selectedSeries);
    CHECK(std::stod(v.metadata.at("SliceThickness")) == Approx(2.5));
}

TEST_CASE("readDicomSeries: output type follows the rescale, values exact", "[libvolume][dicom]") {
    TempDir dir;
    SECTION("slope 0.5 gives float32") {
        const Volume written = makeVolume<int16_t>({9, 7, 4}, -1024, simpleGeometry());
        DicomWriteOptions options;
        options.rescaleSlope = 0.5;
        options.rescaleIntercept = -1024;
        requireWritten(written, dir / "s", options);
        const auto loaded = readVolume(dir / "s");
        REQUIRE(loaded);
        CHECK(loaded->volume.scalarType() == ScalarType::Float32);
        CHECK(mismatches(loaded->volume, -1024) == 0);
    }
    SECTION("no rescale keeps uint16 and uint8") {
        const Volume wide = makeVolume<uint16_t>({9, 7, 4}, 30000, simpleGeometry());
        requireWritten(wide, dir / "u16");
        const auto loadedWide = readVolume(dir / "u16");
        REQUIRE(loadedWide);
        CHECK(loadedWide->volume.scalarType() == ScalarType::UInt16);
        CHECK(mismatches(loadedWide->volume, 30000) == 0);

        auto narrow = Volume::allocate({5, 4, 3}, ScalarType::UInt8);
        REQUIRE(narrow);
        for (int64_t n = 0; n < narrow->voxelCount(); ++n) narrow->dataAs<uint8_t>()[n] = static_cast<uint8_t>(n * 3);
        requireWritten(*narrow, dir / "u8");
        const auto loadedNarrow = readVolume(dir / "u8");
        REQUIRE(loadedNarrow);
        CHECK(loadedNarrow->volume.scalarType() == ScalarType::UInt8);
        CHECK(loadedNarrow->volume.value(4, 3, 2) == 3.0 * 59);
    }
    SECTION("uint16 stored with intercept -1024 gives int16 when every value fits") {
        const Volume written = makeVolume<uint16_t>({9, 7, 4}, 1024, simpleGeometry());
        DicomWriteOptions options;
        options.rescaleIntercept = -1024;  // stored = value + 1024, unsigned
        requireWritten(written, dir / "s", options);
        const auto loaded = readVolume(dir / "s");
        REQUIRE(loaded);
        CHECK(loaded->volume.scalarType() == ScalarType::Int16);
        CHECK(mismatches(loaded->volume, 1024) == 0);
    }
    SECTION("values beyond int16 after the rescale fall back to float32, exactly") {
        const Volume written = makeVolume<uint16_t>({9, 7, 4}, 60000, simpleGeometry());
        DicomWriteOptions options;
        options.rescaleIntercept = -1024;
        requireWritten(written, dir / "s", options);
        const auto loaded = readVolume(dir / "s");
        REQUIRE(loaded);
        CHECK(loaded->volume.scalarType() == ScalarType::Float32);
        CHECK(mismatches(loaded->volume, 60000) == 0);
    }
}

TEST_CASE("readDicomSeries: shuffled file names and InstanceNumbers do not change the order", "[libvolume][dicom]") {
    TempDir dir;
    const Volume written = makeVolume<int16_t>({8, 6, 12}, -500, simpleGeometry());
    DicomWriteOptions options;
    options.shuffleFileNames = true;
    options.shuffleSeed = 7;
    requireWritten(written, dir / "s", options);
    const auto files = filesIn(dir / "s");
    REQUIRE(files.size() == 12);
    CHECK(std::none_of(files.begin(), files.end(), [](const fs::path& p) { return p.filename() == "slice-0001.dcm"; }));

    for (const int threads : {1, 3}) {
        CAPTURE(threads);
        ReadOptions read;
        read.threads = threads;
        const auto loaded = readVolume(dir / "s", read);
        INFO(loaded.errorText());
        REQUIRE(loaded);
        CHECK(mismatches(loaded->volume, -500) == 0);
        checkClose(loaded->volume.geometry.originMm, written.geometry.originMm);
        CHECK(loaded->volume.geometry.isAffine());
    }
}

TEST_CASE("readDicomSeries: the largest series is the default, --series picks another", "[libvolume][dicom]") {
    TempDir dir;
    const Volume big = makeVolume<int16_t>({8, 8, 10}, 0, simpleGeometry());
    const Volume small = makeVolume<int16_t>({6, 5, 3}, 100, simpleGeometry());
    DicomWriteOptions bigOptions;
    bigOptions.seriesUid = "1.2.826.0.1.3680043.2.1125.1.100";
    bigOptions.seriesDescription = "big";
    DicomWriteOptions smallOptions;
    smallOptions.seriesUid = "1.2.826.0.1.3680043.2.1125.1.200";
    smallOptions.seriesDescription = "small";
    smallOptions.modality = "MR";
    smallOptions.shuffleFileNames = true;  // no name clashes with the big series
    requireWritten(big, dir / "both", bigOptions);
    requireWritten(small, dir / "small", smallOptions);
    for (const auto& file : filesIn(dir / "small")) fs::copy_file(file, dir / "both" / file.filename());

    const auto listed = listDicomSeries(dir / "both");
    REQUIRE(listed);
    REQUIRE(listed->size() == 2);
    CHECK((*listed)[0].uid == bigOptions.seriesUid);
    CHECK((*listed)[0].slices == 10);
    CHECK((*listed)[1].uid == smallOptions.seriesUid);
    CHECK((*listed)[1].slices == 3);
    CHECK((*listed)[1].modality == "MR");
    CHECK((*listed)[1].description == "small");
    CHECK((*listed)[1].rows == 5);
    CHECK((*listed)[1].columns == 6);

    const auto byDefault = readVolume(dir / "both");
    REQUIRE(byDefault);
    CHECK(byDefault->selectedSeries == bigOptions.seriesUid);
    CHECK(byDefault->series.size() == 2);
    CHECK(byDefault->volume.dims() == Dims{8, 8, 10});
    CHECK(mismatches(byDefault->volume, 0) == 0);

    ReadOptions pick;
    pick.seriesUid = smallOptions.seriesUid;
    const auto chosen = readVolume(dir / "both", pick);
    REQUIRE(chosen);
    CHECK(chosen->selectedSeries == smallOptions.seriesUid);
    CHECK(chosen->volume.dims() == Dims{6, 5, 3});
    CHECK(mismatches(chosen->volume, 100) == 0);

    ReadOptions unknown;
    unknown.seriesUid = "1.2.3.4.5";
    const std::string error = errorOf(readVolume(dir / "both", unknown));
    CHECK_THAT(error, Catch::Contains("1.2.3.4.5") && Catch::Contains(bigOptions.seriesUid) &&
                          Catch::Contains(smallOptions.seriesUid) && Catch::Contains((dir / "both").string()));
}

TEST_CASE("readDicomSeries: a 15 degree gantry tilt is measured and kept exactly", "[libvolume][dicom]") {
    TempDir dir;
    const double tilt = geom::radiansFromDegrees(15);
    VolumeGeometry g;
    g.spacingMm = {0.6, 0.9, 3.0};
    g.originMm = {-40, 12, -100};
    // Slices are tilted about the x axis (column direction leaves the y axis), the table steps along z.
    g.direction = Mat3d::fromColumns({1, 0, 0}, {0, std::cos(tilt), -std::sin(tilt)}, {0, 0, 1});
    const Volume written = makeVolume<int16_t>({10, 8, 7}, -1024, g);
    DicomWriteOptions options;
    options.rescaleIntercept = -1024;
    requireWritten(written, dir / "tilt", options);

    const auto loaded = readVolume(dir / "tilt");
    INFO(loaded.errorText());
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    CHECK(v.report.tiltDegrees == Approx(15).margin(0.01));
    CHECK_FALSE(v.report.uniform);
    CHECK(v.geometry.tiltDegrees() == Approx(15).margin(0.01));
    CHECK(v.geometry.isAffine());
    CHECK(v.geometry.spacingMm[2] == Approx(3.0));
    CHECK(mismatches(v, -1024) == 0);
    for (const auto& [i, j, k] : std::vector<std::array<double, 3>>{{0, 0, 0}, {9, 0, 0}, {0, 7, 0}, {9, 7, 6}, {3, 5, 4}, {2.5, 1.5, 3.5}})
        checkClose(v.geometry.patientFromVoxel(i, j, k), written.geometry.patientFromVoxel(i, j, k), 1e-4);
    // GantryDetectorTilt was written consistently: no warning about it.
    CHECK(std::none_of(v.report.warnings.begin(), v.report.warnings.end(),
                       [](const std::string& w) { return w.find("GantryDetectorTilt") != std::string::npos; }));
}

TEST_CASE("readDicomSeries: a tilted series with a gap keeps every position and the step length", "[libvolume][dicom]") {
    TempDir dir;
    const double tilt = geom::radiansFromDegrees(20);
    VolumeGeometry g;
    g.spacingMm = {0.5, 0.5, 2.0};
    g.originMm = {5, -7, 40};
    g.direction = Mat3d::fromColumns({1, 0, 0}, {0, std::cos(tilt), -std::sin(tilt)}, {0, 0, 1});
    const Volume written = makeVolume<int16_t>({6, 5, 8}, 0, g);
    requireWritten(written, dir / "s");
    fs::remove(dir / "s" / "slice-0004.dcm");

    const auto loaded = readVolume(dir / "s");
    INFO(loaded.errorText());
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    REQUIRE(v.dims()[2] == 7);
    CHECK_FALSE(v.geometry.isAffine());
    CHECK(v.report.tiltDegrees == Approx(20).margin(0.01));
    CHECK(v.report.nominalSliceSpacingMm == Approx(2.0 * std::cos(tilt)));
    CHECK(v.geometry.spacingMm[2] == Approx(2.0));  // along the step direction, not the normal
    checkClose(v.geometry.direction.column(2), {0, 0, 1});
    const std::vector<int64_t> kept{0, 1, 2, 4, 5, 6, 7};
    for (std::size_t n = 0; n < kept.size(); ++n)
        checkClose(v.geometry.slicePosition(static_cast<int64_t>(n), 7), written.geometry.slicePosition(kept[n], 8), 1e-6);
    checkClose(v.geometry.patientFromVoxel(5, 4, 3), written.geometry.patientFromVoxel(5, 4, 4), 1e-6);
}

TEST_CASE("readDicomSeries: a single slice takes its thickness from SliceThickness", "[libvolume][dicom]") {
    TempDir dir;
    VolumeGeometry g = simpleGeometry();
    g.spacingMm[2] = 3.25;
    requireWritten(makeVolume<int16_t>({7, 5, 1}, -3, g), dir / "one");
    const auto loaded = readVolume(dir / "one");
    REQUIRE(loaded);
    CHECK(loaded->volume.dims() == Dims{7, 5, 1});
    CHECK(loaded->volume.geometry.spacingMm[2] == Approx(3.25));
    checkClose(loaded->volume.geometry.direction.column(2), {0, 0, 1});
    CHECK(mismatches(loaded->volume, -3) == 0);
}

TEST_CASE("readDicomSeries: missing slices keep their true positions", "[libvolume][dicom]") {
    TempDir dir;
    const Volume written = makeVolume<int16_t>({6, 6, 10}, 0, simpleGeometry());
    requireWritten(written, dir / "gap");
    fs::remove(dir / "gap" / "slice-0005.dcm");
    fs::remove(dir / "gap" / "slice-0006.dcm");

    const auto loaded = readVolume(dir / "gap");
    INFO(loaded.errorText());
    REQUIRE(loaded);
    const Volume& v = loaded->volume;
    REQUIRE(v.dims()[2] == 8);
    CHECK_FALSE(v.geometry.isAffine());
    REQUIRE(v.geometry.slicePositionsMm.size() == 8);
    const std::vector<int64_t> kept{0, 1, 2, 3, 6, 7, 8, 9};
    for (std::size_t n = 0; n < kept.size(); ++n) {
        CAPTURE(n);
        checkClose(v.geometry.slicePositionsMm[n], written.geometry.slicePosition(kept[n], 10), 1e-6);
        for (int64_t j = 0; j < 6; ++j)
            for (int64_t i = 0; i < 6; ++i)
                REQUIRE(v.value(i, j, static_cast<int64_t>(n)) == static_cast<double>(pattern(i, j, kept[n])));
    }
    CHECK_FALSE(v.report.uniform);
    REQUIRE(v.report.gaps.size() == 1);
    CHECK(v.report.gaps[0].afterSlice == 3);
    CHECK(v.report.gaps[0].spacingMm == Approx(7.5));
    CHECK(v.report.gaps[0].missingSlices == Approx(2));
    CHECK(v.geometry.spacingMm[2] == Approx(2.5));
}

TEST_CASE("readDicomSeries: bad folders fail with a message naming the problem", "[libvolume][dicom]") {
    TempDir dir;
    SECTION("empty folder") {
        fs::create_directories(dir / "empty");
        CHECK_THAT(errorOf(readVolume(dir / "empty")), Catch::Contains("no DICOM images found"));
    }
    SECTION("only random bytes") {
        fs::create_directories(dir / "noise");
        std::mt19937 random(3);
        for (int f = 0; f < 3; ++f) {
            std::ofstream out(dir / "noise" / ("file" + std::to_string(f) + ".dcm"), std::ios::binary);
            for (int n = 0; n < 4096; ++n) out.put(static_cast<char>(random()));
        }
        std::ofstream(dir / "noise" / "DICMish", std::ios::binary) << std::string(128, '\0') << "DICM" << std::string(200, '\x7f');
        CHECK_THAT(errorOf(readVolume(dir / "noise")), Catch::Contains("no DICOM images found"));
    }
    SECTION("one slice with a different size") {
        DicomWriteOptions options;
        options.seriesUid = "1.2.826.0.1.3680043.2.1125.1.300";
        requireWritten(makeVolume<int16_t>({8, 8, 5}, 0, simpleGeometry()), dir / "s", options);
        VolumeGeometry other = simpleGeometry();
        other.originMm.z += 100;
        requireWritten(makeVolume<int16_t>({10, 8, 1}, 0, other), dir / "other", options);
        fs::copy_file(dir / "other" / "slice-0001.dcm", dir / "s" / "slice-0003.dcm", fs::copy_options::overwrite_existing);
        const std::string error = errorOf(readVolume(dir / "s"));
        CHECK_THAT(error, Catch::Contains("slice-0003.dcm") && Catch::Contains("10x8 differs from the series' 8x8"));
    }
    SECTION("one slice with a different orientation") {
        DicomWriteOptions options;
        options.seriesUid = "1.2.826.0.1.3680043.2.1125.1.301";
        requireWritten(makeVolume<int16_t>({8, 8, 5}, 0, simpleGeometry()), dir / "s", options);
        VolumeGeometry rotated = simpleGeometry();
        rotated.direction = Mat3d::fromColumns({0, 1, 0}, {-1, 0, 0}, {0, 0, 1});
        requireWritten(makeVolume<int16_t>({8, 8, 1}, 0, rotated), dir / "other", options);
        fs::copy_file(dir / "other" / "slice-0001.dcm", dir / "s" / "slice-0002.dcm", fs::copy_options::overwrite_existing);
        const std::string error = errorOf(readVolume(dir / "s"));
        CHECK_THAT(error, Catch::Contains("slice-0002.dcm") && Catch::Contains("ImageOrientationPatient"));
    }
    SECTION("a duplicated slice") {
        requireWritten(makeVolume<int16_t>({8, 8, 5}, 0, simpleGeometry()), dir / "s");
        fs::copy_file(dir / "s" / "slice-0002.dcm", dir / "s" / "copy.dcm");
        const std::string error = errorOf(readVolume(dir / "s"));
        CHECK_THAT(error, Catch::Contains("duplicate"));
    }
    SECTION("a memory budget too small") {
        requireWritten(makeVolume<int16_t>({16, 16, 8}, 0, simpleGeometry()), dir / "s");
        ReadOptions options;
        options.budget.bytes = 1000;
        const std::string error = errorOf(readVolume(dir / "s", options));
        CHECK_THAT(error, Catch::Contains("budget"));
    }
    SECTION("cancelled through progress") {
        requireWritten(makeVolume<int16_t>({16, 16, 8}, 0, simpleGeometry()), dir / "s");
        ReadOptions options;
        int calls = 0;
        options.progress = [&calls](double, const char*) { return ++calls < 3; };
        const std::string error = errorOf(readVolume(dir / "s", options));
        CHECK_THAT(error, Catch::Contains("cancelled"));
    }
}

TEST_CASE("writeDicomSeries: refuses what it cannot write and never leaves a partial folder", "[libvolume][dicom]") {
    TempDir dir;
    SECTION("non-empty target") {
        fs::create_directories(dir / "full");
        std::ofstream(dir / "full" / "keep.txt") << "precious";
        const Status written = writeDicomSeries(makeVolume<int16_t>({4, 4, 2}, 0), dir / "full");
        REQUIRE_FALSE(written);
        CHECK_THAT(written.errorText(), Catch::Contains("exists and is not empty"));
        CHECK(filesIn(dir / "full").size() == 1);
    }
    SECTION("float volumes") {
        auto volume = Volume::allocate({4, 4, 2}, ScalarType::Float32);
        REQUIRE(volume);
        const Status written = writeDicomSeries(*volume, dir / "float");
        REQUIRE_FALSE(written);
        CHECK_THAT(written.errorText(), Catch::Contains("float32"));
    }
    SECTION("values that do not fit the stored type after the rescale") {
        DicomWriteOptions options;
        options.rescaleSlope = 0.001;
        const Status written = writeDicomSeries(makeVolume<int16_t>({4, 4, 2}, 1000), dir / "overflow", options);
        REQUIRE_FALSE(written);
        CHECK_THAT(written.errorText(), Catch::Contains("does not fit"));
    }
    CHECK(filesIn(dir.path()).size() <= 1);  // no temporary folder left behind
}
