// NIfTI-1, NIfTI-2 and Analyze 7.5 read as the standards say (nifti1.h, nifti2.h): sform when
// sform_code > 0, else qform, else method 1; RAS → LPS; shear kept; pairs; both byte orders; every
// supported type; .gz; 4-D files one volume at a time. Files are written byte by byte by the tests
// (StandardFiles.h); expectations come from the standard's formulas and from ITK where it follows them.
#include <catch2/catch.hpp>

#include <cmath>

#include "ItkPeer.h"
#include "StandardFiles.h"
#include "TestSupport.h"
#include "isolab/volume/RawVolumeFile.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using geom::Mat3d;
using geom::Vec3d;
using test::NiftiSpec;
using test::NiftiVersion;

namespace {

/// Rotation by `degrees` about the unit axis (Rodrigues), not the quaternion formula the reader uses.
Mat3d rotation(Vec3d axis, double degrees) {
    axis = geom::normalized(axis);
    const double t = degrees * geom::kPi / 180, c = std::cos(t), s = std::sin(t);
    Mat3d r;
    const double x = axis.x, y = axis.y, z = axis.z;
    r(0, 0) = c + x * x * (1 - c), r(0, 1) = x * y * (1 - c) - z * s, r(0, 2) = x * z * (1 - c) + y * s;
    r(1, 0) = y * x * (1 - c) + z * s, r(1, 1) = c + y * y * (1 - c), r(1, 2) = y * z * (1 - c) - x * s;
    r(2, 0) = z * x * (1 - c) - y * s, r(2, 1) = z * y * (1 - c) + x * s, r(2, 2) = c + z * z * (1 - c);
    return r;
}

/// The quaternion (b, c, d) of that rotation (a = cos(θ/2) ≥ 0).
std::array<double, 3> quaternion(Vec3d axis, double degrees) {
    axis = geom::normalized(axis);
    const double h = std::sin(degrees * geom::kPi / 360);
    return {axis.x * h, axis.y * h, axis.z * h};
}

Vec3d lps(const Vec3d& ras) { return {-ras.x, -ras.y, ras.z}; }

/// The standard's method 3: RAS = srow · (i, j, k, 1).
Vec3d sformRas(const NiftiSpec& s, double i, double j, double k) {
    Vec3d p;
    for (int r = 0; r < 3; ++r) {
        const auto& row = s.srow[static_cast<std::size_t>(r)];
        p[r] = row[0] * i + row[1] * j + row[2] * k + row[3];
    }
    return p;
}

const std::array<Vec3d, 4> kProbeVoxels{Vec3d{0, 0, 0}, Vec3d{3, 0, 0}, Vec3d{1, 4, 2}, Vec3d{3, 4, 5}};

void checkNear(const Vec3d& a, const Vec3d& b, double tol = 1e-4) {
    CAPTURE(a.x, a.y, a.z, b.x, b.y, b.z);
    CHECK(geom::norm(a - b) < tol);
}

/// readVolume and the streamed layout of the same file place every probe voxel the same way.
void checkStreamedAgrees(const std::filesystem::path& path, const volume::Volume& v, int volumeIndex = -1) {
    auto layout = volume::readRawVolumeLayout(path, volumeIndex);
    REQUIRE(layout);
    for (const auto& p : kProbeVoxels) checkNear(layout->geometry.patientFromVoxel(p.x, p.y, p.z), v.geometry.patientFromVoxel(p.x, p.y, p.z), 1e-9);
    CHECK(layout->orientationSource == v.report.orientationSource);
    CHECK(layout->warnings.size() <= v.report.warnings.size());
    auto slab = volume::readRawSlab(*layout, 0, layout->dims[2]);
    REQUIRE(slab);
    for (const auto& p : kProbeVoxels) CHECK(slab->value(int64_t(p.x), int64_t(p.y), int64_t(p.z)) == v.value(int64_t(p.x), int64_t(p.y), int64_t(p.z)));
}

bool hasWarning(const volume::Volume& v, const std::string& text) {
    for (const auto& w : v.report.warnings)
        if (w.find(text) != std::string::npos) return true;
    return false;
}

NiftiSpec qformSpec() {
    NiftiSpec s;
    s.pixdim = {-1, 0.8, 0.9, 2.5, 1, 1, 1, 1};  // qfac -1: k runs against the rotated z
    s.qformCode = 1;
    s.quatern = quaternion({1, 2, 3}, 30);
    s.qoffset = {10, -20, 30};
    return s;
}

/// The standard's method 2 by hand: RAS = R · (pixdim1·i, pixdim2·j, qfac·pixdim3·k) + qoffset.
Vec3d qformRas(const NiftiSpec& s, double i, double j, double k) {
    const Mat3d r = rotation({1, 2, 3}, 30);
    const double qfac = s.pixdim[0] < 0 ? -1 : 1;
    return r * Vec3d{s.pixdim[1] * i, s.pixdim[2] * j, qfac * s.pixdim[3] * k} + Vec3d{s.qoffset[0], s.qoffset[1], s.qoffset[2]};
}

}  // namespace

TEST_CASE("readVolume: NIfTI qform (method 2) gives the standard's positions in LPS, as ITK does", "[libvolume][io][nifti]") {
    const auto version = GENERATE(NiftiVersion::Nifti1, NiftiVersion::Nifti2);
    const bool swapped = GENERATE(false, true);
    CAPTURE(int(version), swapped);
    test::TempDir dir;
    NiftiSpec s = qformSpec();
    s.version = version;
    s.swapped = swapped;
    const auto path = dir / "q.nii";
    test::writeNifti(path, s);
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    const auto& v = loaded->volume;
    CHECK(v.report.orientationSource == "qform");
    CHECK_FALSE(hasWarning(v, "sform"));  // (qfac -1 makes the grid left-handed: the report says so)
    for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), lps(qformRas(s, p.x, p.y, p.z)));
    if (version == NiftiVersion::Nifti1) {
        const auto itk = test::itkHeader(path, "nifti");
        for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), test::itkPatientFromVoxel(itk, p.x, p.y, p.z));
    }
    checkStreamedAgrees(path, v);
}

TEST_CASE("readVolume: NIfTI sform wins over a disagreeing qform, with a warning", "[libvolume][io][nifti]") {
    const auto version = GENERATE(NiftiVersion::Nifti1, NiftiVersion::Nifti2);
    CAPTURE(int(version));
    test::TempDir dir;
    NiftiSpec s = qformSpec();
    s.version = version;
    s.sformCode = 2;
    // A 10° rotation about y, spacing 0.8/0.9/2.5, another origin: far from the qform.
    const Mat3d r = rotation({0, 1, 0}, 10);
    const std::array<double, 3> sp{0.8, 0.9, 2.5};
    for (int row = 0; row < 3; ++row)
        s.srow[static_cast<std::size_t>(row)] = {r(row, 0) * sp[0], r(row, 1) * sp[1], r(row, 2) * sp[2], row == 0 ? -50.0 : row == 1 ? 60.0 : -70.0};
    const auto path = dir / "sq.nii";
    test::writeNifti(path, s);
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    const auto& v = loaded->volume;
    CHECK(v.report.orientationSource == "sform");
    CHECK(hasWarning(v, "qform and the sform disagree"));
    for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), lps(sformRas(s, p.x, p.y, p.z)));
    checkStreamedAgrees(path, v);

    SECTION("a qform that agrees within 0.1 mm and 0.1 degrees gives no warning") {
        NiftiSpec same = s;
        same.quatern = quaternion({0, 1, 0}, 10);
        same.qoffset = {-50, 60, -70};
        same.pixdim[0] = 1;
        same.srow[0][3] += 0.05;  // 0.05 mm: within the tolerance
        const auto p2 = dir / "agree.nii";
        test::writeNifti(p2, same);
        auto l2 = volume::readVolume(p2);
        REQUIRE(l2);
        CHECK(l2->volume.report.orientationSource == "sform");
        CHECK(l2->volume.report.warnings.empty());
    }
}

TEST_CASE("readVolume: a sheared NIfTI sform is kept exactly, with a warning, NIfTI cannot write it back", "[libvolume][io][nifti]") {
    test::TempDir dir;
    NiftiSpec s;
    s.sformCode = 1;
    s.pixdim = {1, 0.7, 0.7, 2.0, 1, 1, 1, 1};
    // Columns i = (0.7, 0, 0), j = (0, 0.7, 0), k = (0, 0.5, 2): k leans 14° towards j (gantry-tilt-like shear).
    s.srow = {{{0.7, 0, 0, 5}, {0, 0.7, 0.5, -6}, {0, 0, 2.0, 7}}};
    const auto path = dir / "shear.nii";
    test::writeNifti(path, s);
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    const auto& v = loaded->volume;
    CHECK(hasWarning(v, "shear"));
    for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), lps(sformRas(s, p.x, p.y, p.z)), 1e-5);
    CHECK(v.geometry.tiltDegrees() == Approx(std::atan(0.5 / 2.0) * 180 / geom::kPi).epsilon(1e-4));
    CHECK(v.geometry.spacingMm[2] == Approx(std::hypot(0.5, 2.0)));
    checkStreamedAgrees(path, v);
    // Holding it elsewhere: NRRD keeps it, NIfTI (qform-based writer) refuses with a message.
    CHECK(volume::writeVolume(v, dir / "shear.nrrd"));
    const auto back = volume::writeVolume(v, dir / "again.nii");
    REQUIRE_FALSE(back);
    CHECK_THAT(back.errorText(), Catch::Contains("sheared"));
}

TEST_CASE("readVolume: NIfTI with qform_code = sform_code = 0 uses method 1 and warns that the orientation is unknown", "[libvolume][io][nifti]") {
    test::TempDir dir;
    NiftiSpec s;
    s.pixdim = {1, 0.6, 0.7, 2.5, 1, 1, 1, 1};
    s.srow = {{{9, 9, 9, 9}, {9, 9, 9, 9}, {9, 9, 9, 9}}};  // ignored: sform_code is 0
    const auto path = dir / "m1.nii";
    test::writeNifti(path, s);
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    const auto& v = loaded->volume;
    CHECK(v.report.orientationSource == "none (NIfTI method 1)");
    CHECK(hasWarning(v, "orientation is unknown"));
    // x = pixdim1·i, y = pixdim2·j, z = pixdim3·k in RAS → LPS (-x, -y, z).
    // (ITK 5.2 is no peer here: it gives method-1 files an identity LPS direction, i towards the
    // patient's left, which is the mirror image of the standard's RAS x = pixdim1·i.)
    for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), Vec3d{-0.6 * p.x, -0.7 * p.y, 2.5 * p.z});
    checkStreamedAgrees(path, v);
}

TEMPLATE_TEST_CASE_SIG("readVolume: every NIfTI voxel type, both byte orders, plain and .gz, NIfTI-1 and -2", "[libvolume][io][nifti]",
                       ((int16_t Code), Code), 2, 256, 4, 512, 8, 768, 16, 64) {
    const auto version = GENERATE(NiftiVersion::Nifti1, NiftiVersion::Nifti2);
    const bool swapped = GENERATE(false, true);
    const bool gz = GENERATE(false, true);
    CAPTURE(Code, int(version), swapped, gz);
    test::TempDir dir;
    NiftiSpec s;
    s.version = version;
    s.swapped = swapped;
    s.datatype = Code;
    s.qformCode = 1;
    const auto path = dir / (gz ? "t.nii.gz" : "t.nii");
    test::writeNifti(path, s);
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    const auto& v = loaded->volume;
    CHECK(v.dims() == volume::Dims{4, 5, 6});
    for (int64_t k = 0; k < 6; ++k)
        for (int64_t j = 0; j < 5; ++j)
            for (int64_t i = 0; i < 4; ++i) REQUIRE(v.value(i, j, k) == test::niftiTestValue(i, j, k, 0, Code));
    if (!gz) checkStreamedAgrees(path, v);
}

TEST_CASE("readVolume: scl_slope/scl_inter apply to big-endian NIfTI-2 as to NIfTI-1", "[libvolume][io][nifti]") {
    const auto version = GENERATE(NiftiVersion::Nifti1, NiftiVersion::Nifti2);
    test::TempDir dir;
    NiftiSpec s;
    s.version = version;
    s.swapped = true;
    s.sclSlope = 0.5;
    s.sclInter = -3;
    const auto path = dir / "scaled.nii";
    test::writeNifti(path, s);
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    CHECK(loaded->volume.scalarType() == volume::ScalarType::Float32);
    CHECK(loaded->volume.value(3, 4, 5) == Approx(0.5 * test::niftiTestValue(3, 4, 5, 0, 4) - 3));
    checkStreamedAgrees(path, loaded->volume);
}

TEST_CASE("readVolume: .hdr/.img pairs (ni1, ni2, Analyze 7.5), by either name, plain and .gz", "[libvolume][io][nifti]") {
    const auto version = GENERATE(NiftiVersion::Nifti1, NiftiVersion::Nifti2, NiftiVersion::Analyze75);
    const bool swapped = GENERATE(false, true);
    const bool gz = GENERATE(false, true);
    CAPTURE(int(version), swapped, gz);
    test::TempDir dir;
    NiftiSpec s = qformSpec();
    s.version = version;
    s.swapped = swapped;
    s.pair = true;
    const auto hdr = dir / (gz ? "pair.hdr.gz" : "pair.hdr");
    test::writeNifti(hdr, s);
    for (const auto& path : {hdr, dir / (gz ? "pair.img.gz" : "pair.img")}) {
        CAPTURE(path);
        auto loaded = volume::readVolume(path);
        REQUIRE(loaded);
        const auto& v = loaded->volume;
        CHECK(v.value(3, 4, 5) == test::niftiTestValue(3, 4, 5, 0, 4));
        if (version == NiftiVersion::Analyze75) {
            CHECK(v.report.orientationSource == "none (Analyze 7.5)");
            CHECK(hasWarning(v, "orientation is unknown"));
            for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), Vec3d{-0.8 * p.x, -0.9 * p.y, 2.5 * p.z});
        } else {
            CHECK(v.report.orientationSource == "qform");
            for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), lps(qformRas(s, p.x, p.y, p.z)));
        }
        if (!gz) checkStreamedAgrees(path, v);
    }
    if (version == NiftiVersion::Nifti1 && !gz) {
        const auto itk = test::itkHeader(hdr, "nifti");
        auto loaded = volume::readVolume(hdr);
        REQUIRE(loaded);
        for (const auto& p : kProbeVoxels) checkNear(loaded->volume.geometry.patientFromVoxel(p.x, p.y, p.z), test::itkPatientFromVoxel(itk, p.x, p.y, p.z));
    }
}

TEST_CASE("readVolume: 4-D NIfTI needs a volume index, names the count, reads the one asked for", "[libvolume][io][nifti][4d]") {
    const auto version = GENERATE(NiftiVersion::Nifti1, NiftiVersion::Nifti2);
    const bool gz = GENERATE(false, true);
    CAPTURE(int(version), gz);
    test::TempDir dir;
    NiftiSpec s = qformSpec();
    s.version = version;
    s.dims = {4, 5, 6, 7};
    const auto path = dir / (gz ? "fmri.nii.gz" : "fmri.nii");
    test::writeNifti(path, s);
    auto refused = volume::readVolume(path);
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("7 volumes") && Catch::Contains("--volume"));
    volume::ReadOptions options;
    options.volumeIndex = 5;
    auto loaded = volume::readVolume(path, options);
    REQUIRE(loaded);
    const auto& v = loaded->volume;
    CHECK(v.dims() == volume::Dims{4, 5, 6});
    CHECK(v.report.volumeCount == 7);
    CHECK(v.report.volumeIndex == 5);
    for (int64_t k = 0; k < 6; ++k)
        for (int64_t j = 0; j < 5; ++j)
            for (int64_t i = 0; i < 4; ++i) REQUIRE(v.value(i, j, k) == test::niftiTestValue(i, j, k, 5, 4));
    for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), lps(qformRas(s, p.x, p.y, p.z)));
    if (!gz) {
        checkStreamedAgrees(path, v, 5);
        CHECK_FALSE(volume::readRawVolumeLayout(path));
    }
    options.volumeIndex = 7;
    auto outside = volume::readVolume(path, options);
    REQUIRE_FALSE(outside);
    CHECK_THAT(outside.errorText(), Catch::Contains("0 to 6"));
}

TEST_CASE("readVolume: bad NIfTI-2 and pair headers fail with one clear line", "[libvolume][io][nifti]") {
    test::TempDir dir;
    NiftiSpec s;
    s.version = NiftiVersion::Nifti2;
    std::string header = test::niftiHeader(s);
    auto expectFailure = [&](const std::filesystem::path& path, const char* text) {
        auto r = volume::readVolume(path);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains(text));
        CHECK(r.errorText().find('\n') == std::string::npos);
        CHECK_FALSE(volume::readRawVolumeLayout(path));
    };
    test::writeBytes(dir / "short.nii", header.substr(0, 400));
    expectFailure(dir / "short.nii", "truncated");
    std::string mangled = header;
    mangled[8] = '\n';  // "\r\n" → "\n\n": a text-mode transfer
    test::writeBytes(dir / "mangled.nii", mangled + std::string(4, '\0') + test::niftiVoxels(s));
    expectFailure(dir / "mangled.nii", "magic");
    test::writeBytes(dir / "cut.nii", header + std::string(4, '\0') + test::niftiVoxels(s).substr(0, 100));
    expectFailure(dir / "cut.nii", "truncated");
    NiftiSpec pair;
    pair.pair = true;
    test::writeBytes(dir / "lonely.hdr", test::niftiHeader(pair));
    expectFailure(dir / "lonely.hdr", ".img");
    NiftiSpec big = s;
    big.dims = {int64_t(1) << 40, 2, 2};
    test::writeBytes(dir / "huge.nii", test::niftiHeader(big) + std::string(4, '\0'));
    expectFailure(dir / "huge.nii", "too large");
    test::writeBytes(dir / "random.hdr", test::randomBytes(600, 7));
    test::writeBytes(dir / "random.img", test::randomBytes(600, 8));
    expectFailure(dir / "random.img", "not a NIfTI");
}
