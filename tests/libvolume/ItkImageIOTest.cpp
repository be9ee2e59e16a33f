#include <catch2/catch.hpp>

#include <cstring>

#include "TestSupport.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using geom::Vec3d;

namespace {

template <class T>
volume::Volume rampVolume(volume::Dims dims) {
    auto v = volume::Volume::allocate(dims, volume::ScalarTypeOf<T>::value);
    REQUIRE(v);
    T* p = v->template dataAs<T>();
    for (int64_t n = 0; n < v->voxelCount(); ++n) p[n] = static_cast<T>((n * 37) % 251 - (std::is_signed_v<T> ? 100 : 0) + (std::is_floating_point_v<T> ? 0.25 : 0.0));
    v->geometry.spacingMm = {0.6, 0.7, 2.5};
    v->geometry.originMm = {-31.5, 12.25, 100.0};
    // An oblique orientation: rotated 30 degrees about S.
    const double c = std::cos(geom::kPi / 6), s = std::sin(geom::kPi / 6);
    v->geometry.direction = geom::Mat3d::fromColumns({c, s, 0}, {-s, c, 0}, {0, 0, 1});
    return std::move(*v);
}

template <class T>
void checkSame(const volume::Volume& a, const volume::Volume& b) {
    REQUIRE(b.dims() == a.dims());
    REQUIRE(b.scalarType() == a.scalarType());
    CHECK(std::memcmp(a.data(), b.data(), a.sizeBytes()) == 0);
    for (int d = 0; d < 3; ++d) {
        CHECK(b.geometry.spacingMm[d] == Approx(a.geometry.spacingMm[d]).epsilon(1e-6));
        CHECK(b.geometry.originMm[d] == Approx(a.geometry.originMm[d]).margin(1e-4));
        for (int r = 0; r < 3; ++r) CHECK(b.geometry.direction(r, d) == Approx(a.geometry.direction(r, d)).margin(1e-6));
    }
}

/// A NIfTI-1 single-file header (348 bytes + 4-byte extension flag) for int16 data.
std::string niftiHeader(std::array<int16_t, 3> dims, std::array<float, 3> pixdim) {
    std::string h(352, '\0');
    auto put = [&](std::size_t offset, auto value) { std::memcpy(h.data() + offset, &value, sizeof value); };
    put(0, int32_t(348));
    put(40, int16_t(3));
    put(42, dims[0]);
    put(44, dims[1]);
    put(46, dims[2]);
    put(48, int16_t(1));
    put(70, int16_t(4));   // DT_INT16
    put(72, int16_t(16));  // bitpix
    put(76, 1.0f);         // qfac
    put(80, pixdim[0]);
    put(84, pixdim[1]);
    put(88, pixdim[2]);
    put(108, 352.0f);      // vox_offset
    put(112, 1.0f);        // scl_slope
    put(252, int16_t(1));  // qform_code: scanner
    std::memcpy(h.data() + 344, "n+1\0", 4);
    return h;
}

}  // namespace

TEMPLATE_TEST_CASE("writeVolume/readVolume: round trips keep voxels and geometry exactly", "[libvolume][io]", uint8_t, int16_t, uint16_t, float) {
    test::TempDir dir;
    const auto original = rampVolume<TestType>({17, 13, 7});
    for (const char* name : {"v.nii", "v.nii.gz", "v.nrrd", "v.nhdr", "v.mha", "w.mhd"}) {
        CAPTURE(name);
        const auto path = dir / name;
        REQUIRE(volume::writeVolume(original, path));
        auto loaded = volume::readVolume(path);
        REQUIRE(loaded);
        checkSame<TestType>(original, loaded->volume);
        CHECK(loaded->volume.report.uniform);
        CHECK(loaded->volume.report.nominalSliceSpacingMm == Approx(2.5));
    }
}

TEST_CASE("writeVolume: a sheared (tilted) grid survives NRRD and MetaImage, NIfTI refuses it", "[libvolume][io]") {
    test::TempDir dir;
    auto v = rampVolume<int16_t>({8, 9, 6});
    const double t = geom::radiansFromDegrees(15);
    v.geometry.direction = geom::Mat3d::fromColumns({1, 0, 0}, {0, std::cos(t), -std::sin(t)}, {0, 0, 1});
    for (const char* name : {"tilted.nrrd", "tilted.mha"}) {
        CAPTURE(name);
        REQUIRE(volume::writeVolume(v, dir / name));
        auto loaded = volume::readVolume(dir / name);
        REQUIRE(loaded);
        checkSame<int16_t>(v, loaded->volume);
        CHECK(loaded->volume.report.tiltDegrees == Approx(15).margin(1e-4));
        CHECK_FALSE(loaded->volume.report.uniform);
    }
    auto nifti = volume::writeVolume(v, dir / "tilted.nii");
    REQUIRE_FALSE(nifti);
    CHECK_THAT(nifti.errorText(), Catch::Contains("sheared"));
    CHECK_FALSE(std::filesystem::exists(dir / "tilted.nii"));
}

TEST_CASE("writeVolume: a failed write leaves the existing file untouched", "[libvolume][io]") {
    test::TempDir dir;
    const auto path = dir / "keep.nii";
    test::writeBytes(path, "precious");
    auto gapped = rampVolume<int16_t>({4, 4, 3});
    gapped.geometry.slicePositionsMm = {{0, 0, 0}, {0, 0, 1}, {0, 0, 5}};
    REQUIRE_FALSE(volume::writeVolume(gapped, path));
    std::ifstream in(path);
    std::string content((std::istreambuf_iterator<char>(in)), {});
    CHECK(content == "precious");
    // Nothing else was left in the folder.
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), {}) == 1);
}

TEST_CASE("readVolume: bad files are rejected with a message, never a crash", "[libvolume][io]") {
    test::TempDir dir;
    struct Bad {
        std::string name, bytes, expected;
    };
    const std::string header = niftiHeader({8, 8, 8}, {1, 1, 1});
    std::vector<Bad> cases{
        {"empty.nii", "", "empty"},
        {"random.nii", test::randomBytes(4000, 1), "NIfTI"},
        {"random.nii.gz", test::randomBytes(4000, 2), "nifti"},
        {"random.nrrd", test::randomBytes(4000, 3), "nrrd"},
        {"random.mha", test::randomBytes(4000, 4), "metaimage"},
        {"truncated.nii", header + std::string(100, '\1'), "truncated"},
        {"huge.nii", niftiHeader({32767, 32767, 32767}, {1, 1, 1}), "budget"},
        {"negative-dims.nii", niftiHeader({-5, 8, 8}, {1, 1, 1}), ""},
        {"zero-dims.nii", niftiHeader({0, 8, 8}, {1, 1, 1}), ""},
        {"nan-spacing.nii", niftiHeader({8, 8, 8}, {1, std::nanf(""), 1}) + std::string(1024, '\0'), "spacing"},
        {"negative-spacing.nii", niftiHeader({8, 8, 8}, {1, 1, -2}) + std::string(1024, '\0'), "spacing"},
        {"zero-spacing.nii", niftiHeader({8, 8, 8}, {0, 1, 1}) + std::string(1024, '\0'), "spacing"},
        {"text.mhd", "NDims = 3\nDimSize = 10 10 10\nElementType = MET_SHORT\nElementDataFile = missing.raw\n", "missing.raw"},
        {"unknown.xyz", "hello", "unknown volume format"},
    };
    for (const auto& c : cases) {
        CAPTURE(c.name);
        const auto path = dir / c.name;
        test::writeBytes(path, c.bytes);
        auto r = volume::readVolume(path, [] { volume::ReadOptions o; o.budget.bytes = 1ull << 30; return o; }());
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains(c.name));
        if (!c.expected.empty()) CHECK_THAT(r.errorText(), Catch::Contains(c.expected, Catch::CaseSensitive::No));
    }
    auto missing = volume::readVolume(dir / "nothing-here.nii");
    REQUIRE_FALSE(missing);
    CHECK_THAT(missing.errorText(), Catch::Contains("no such file"));
}

TEST_CASE("readVolume: truncated files of every format are rejected, not zero-filled", "[libvolume][io]") {
    test::TempDir dir;
    const auto v = rampVolume<int16_t>({20, 16, 10});
    for (const std::string name : {"t.nii", "t.nii.gz", "t.nrrd", "t.mha", "t.nhdr", "u.mhd"}) {
        CAPTURE(name);
        const auto path = dir / name;
        REQUIRE(volume::writeVolume(v, path));
        // Cut the file holding the voxels in half: the volume itself, or its detached data file.
        std::filesystem::path data = path;
        for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
            if (entry.path().stem() == path.stem() && entry.path().extension() == ".raw") data = entry.path();
        const auto size = std::filesystem::file_size(data);
        std::filesystem::resize_file(data, size / 2);
        auto r = volume::readVolume(path);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains(path.filename().string()));
        std::filesystem::remove(data);
        if (data != path) std::filesystem::remove(path);
    }
}

TEST_CASE("writeVolume: a detached header never overwrites another volume's data file", "[libvolume][io]") {
    test::TempDir dir;
    const auto v = rampVolume<int16_t>({6, 5, 4});
    REQUIRE(volume::writeVolume(v, dir / "same.mhd"));
    const auto before = std::filesystem::file_size(dir / "same.raw");
    auto clash = volume::writeVolume(rampVolume<int16_t>({9, 9, 9}), dir / "same.nhdr");
    REQUIRE_FALSE(clash);
    CHECK_THAT(clash.errorText(), Catch::Contains("same.raw"));
    CHECK(std::filesystem::file_size(dir / "same.raw") == before);
    REQUIRE(volume::readVolume(dir / "same.mhd"));
}
