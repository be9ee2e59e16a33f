// NRRD spaces as teem's format description says: the position of sample (i, j, k) is
// space origin + i·dir_i + j·dir_j + k·dir_k in the named space, then converted to LPS. Checked in
// the in-core path (ITK decodes, our header gives the geometry) and the streamed one, and against
// ITK reading the same physical grid written as an LPS file. 4-D NRRD and MetaImage one volume at a time.
#include <catch2/catch.hpp>

#include <algorithm>
#include <sstream>

#include "ItkPeer.h"
#include "StandardFiles.h"
#include "TestSupport.h"
#include "isolab/volume/RawVolumeFile.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using geom::Vec3d;

namespace {

const std::array<Vec3d, 3> kDirections{Vec3d{0.9, 0.1, -0.05}, Vec3d{-0.2, 1.1, 0.3}, Vec3d{0.1, -0.4, 2.5}};
const Vec3d kOrigin{12.5, -30.25, 41};
const std::array<Vec3d, 4> kProbeVoxels{Vec3d{0, 0, 0}, Vec3d{2, 0, 0}, Vec3d{1, 3, 2}, Vec3d{2, 3, 4}};

std::string vec(const Vec3d& v) {
    std::ostringstream s;
    s.precision(17);
    s << "(" << v.x << "," << v.y << "," << v.z << ")";
    return s.str();
}

/// A 3×4×5 int16 NRRD (values i + 3j + 7k + 11t) in `space` with the given vectors.
void writeNrrd(const std::filesystem::path& path, const std::string& space, const std::array<Vec3d, 3>& dirs, const Vec3d& origin,
               const std::string& encoding = "raw", int volumes = 1, const std::string& fourthKind = "time") {
    std::ostringstream h;
    h << "NRRD0004\ntype: short\ndimension: " << (volumes > 1 ? 4 : 3) << "\nspace: " << space << "\nsizes: 3 4 5";
    if (volumes > 1) h << " " << volumes;
    h << "\nspace directions: " << vec(dirs[0]) << " " << vec(dirs[1]) << " " << vec(dirs[2]) << (volumes > 1 ? " none" : "") << "\n";
    if (volumes > 1) h << "kinds: domain domain domain " << fourthKind << "\n";
    h << "space origin: " << vec(origin) << "\nendian: little\nencoding: " << encoding << "\n\n";
    std::string data;
    for (int t = 0; t < volumes; ++t)
        for (int k = 0; k < 5; ++k)
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 3; ++i) {
                    const auto v = static_cast<int16_t>(i + 3 * j + 7 * k + 11 * t);
                    data.append(reinterpret_cast<const char*>(&v), 2);
                }
    if (encoding == "gzip") {
        test::writeBytes(path, h.str());
        const auto gz = path.string() + ".tmp.gz";
        test::writeMaybeGz(gz, data);
        data = test::readText(gz);
        std::filesystem::remove(gz);
    }
    test::writeBytes(path, h.str() + data);
}

/// The spec's LPS position of a voxel: toLps ⊙ (origin + Σ index·dir).
Vec3d specLps(const std::array<double, 3>& toLps, const Vec3d& p) {
    const Vec3d w = kOrigin + kDirections[0] * p.x + kDirections[1] * p.y + kDirections[2] * p.z;
    return {toLps[0] * w.x, toLps[1] * w.y, toLps[2] * w.z};
}

Vec3d flipped(const std::array<double, 3>& f, const Vec3d& v) { return {f[0] * v.x, f[1] * v.y, f[2] * v.z}; }

void checkNear(const Vec3d& a, const Vec3d& b, double tol = 1e-9) {
    CAPTURE(a.x, a.y, a.z, b.x, b.y, b.z);
    CHECK(geom::norm(a - b) < tol);
}

bool hasWarning(const volume::Volume& v, const std::string& text) {
    for (const auto& w : v.report.warnings)
        if (w.find(text) != std::string::npos) return true;
    return false;
}

/// Volume @p index of @p path read streamed (its raw layout, slices 0 to 5) is @p v, read in memory:
/// the same voxel (2, 3, 4) and the same patient positions at the probe voxels.
void checkStreamedAlike(const std::filesystem::path& path, int index, const volume::Volume& v) {
    auto layout = volume::readRawVolumeLayout(path, index);
    REQUIRE(layout);
    auto slab = volume::readRawSlab(*layout, 0, 5);
    REQUIRE(slab);
    CHECK(slab->value(2, 3, 4) == v.value(2, 3, 4));
    for (const auto& p : kProbeVoxels) checkNear(layout->geometry.patientFromVoxel(p.x, p.y, p.z), v.geometry.patientFromVoxel(p.x, p.y, p.z));
}

}  // namespace

TEST_CASE("readVolume: NRRD spaces (LPS, RAS, LAS, scanner-xyz, 3D-right-handed) follow the spec in both paths and agree with ITK", "[libvolume][io][nrrd]") {
    struct Case {
        const char* space;
        std::array<double, 3> toLps;
        bool anatomical;
    };
    const Case c = GENERATE(Case{"left-posterior-superior", {1, 1, 1}, true}, Case{"right-anterior-superior", {-1, -1, 1}, true},
                            Case{"left-anterior-superior", {1, -1, 1}, true}, Case{"LAS", {1, -1, 1}, true}, Case{"RAS", {-1, -1, 1}, true},
                            Case{"scanner-xyz", {1, 1, 1}, false}, Case{"3D-right-handed", {1, 1, 1}, false});
    const std::string encoding = GENERATE("raw", "gzip");
    CAPTURE(c.space, encoding);
    test::TempDir dir;
    const auto path = dir / "v.nrrd";
    writeNrrd(path, c.space, kDirections, kOrigin, encoding);
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    const auto& v = loaded->volume;
    for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), specLps(c.toLps, p));
    CHECK(v.value(2, 3, 4) == 2 + 9 + 28);
    CHECK(v.report.orientationSource.find("space directions") == 0);
    CHECK(hasWarning(v, "not anatomical") == !c.anatomical);
    if (encoding == "raw") {
        auto layout = volume::readRawVolumeLayout(path);
        REQUIRE(layout);
        for (const auto& p : kProbeVoxels) checkNear(layout->geometry.patientFromVoxel(p.x, p.y, p.z), v.geometry.patientFromVoxel(p.x, p.y, p.z));
        // The reader's warnings come first in readVolume's report (the slice analysis adds its own).
        REQUIRE(layout->warnings.size() <= v.report.warnings.size());
        CHECK(std::equal(layout->warnings.begin(), layout->warnings.end(), v.report.warnings.begin()));
    }
    // ITK's peer reading: the same physical grid written in LPS (converted by the spec), read by
    // itk::ImageFileReader + NrrdImageIO. (ITK 5.2 reads the LAS file itself mirrored left-right: it
    // negates x instead of y; that is the bug this test pins down.)
    const auto lpsPath = dir / "lps.nrrd";
    writeNrrd(lpsPath, "left-posterior-superior",
              {flipped(c.toLps, kDirections[0]), flipped(c.toLps, kDirections[1]), flipped(c.toLps, kDirections[2])}, flipped(c.toLps, kOrigin));
    const auto itk = test::itkHeader(lpsPath, "nrrd");
    for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), test::itkPatientFromVoxel(itk, p.x, p.y, p.z), 1e-6);
    if (std::string(c.space) != "left-anterior-superior" && std::string(c.space) != "LAS") {  // where ITK 5.2 is right, it agrees directly
        const auto direct = test::itkHeader(path, "nrrd");
        for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), test::itkPatientFromVoxel(direct, p.x, p.y, p.z), 1e-6);
    }
}

TEST_CASE("readVolume: a left-handed or unknown NRRD space is refused in both paths with a message", "[libvolume][io][nrrd]") {
    const std::string space = GENERATE("3D-left-handed", "left-posterior-inferior");
    test::TempDir dir;
    const auto path = dir / "bad.nrrd";
    writeNrrd(path, space, kDirections, kOrigin);
    auto loaded = volume::readVolume(path);
    REQUIRE_FALSE(loaded);
    CHECK_THAT(loaded.errorText(), Catch::Contains("space"));
    auto layout = volume::readRawVolumeLayout(path);
    REQUIRE_FALSE(layout);
    CHECK_THAT(layout.errorText(), Catch::Contains("NRRD space"));
}

TEST_CASE("readVolume: 4-D NRRD (time or list axis last) reads one volume, in memory and streamed", "[libvolume][io][nrrd][4d]") {
    const std::string kind = GENERATE("time", "list");
    const std::string encoding = GENERATE("raw", "gzip");
    CAPTURE(kind, encoding);
    test::TempDir dir;
    const auto path = dir / "series.nrrd";
    writeNrrd(path, "left-anterior-superior", kDirections, kOrigin, encoding, 6, kind);
    auto refused = volume::readVolume(path);
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("6 volumes") && Catch::Contains("--volume"));
    volume::ReadOptions options;
    options.volumeIndex = 4;
    auto loaded = volume::readVolume(path, options);
    if (kind == "time" && encoding == "gzip") {  // ITK 5.2 cannot decode it and it cannot be streamed: a clear refusal
        REQUIRE_FALSE(loaded);
        CHECK(loaded.errorText().find('\n') == std::string::npos);
        return;
    }
    REQUIRE(loaded);
    const auto& v = loaded->volume;
    CHECK(v.dims() == volume::Dims{3, 4, 5});
    CHECK(v.report.volumeCount == 6);
    CHECK(v.report.volumeIndex == 4);
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 3; ++i) REQUIRE(v.value(i, j, k) == i + 3 * j + 7 * k + 44);
    for (const auto& p : kProbeVoxels) checkNear(v.geometry.patientFromVoxel(p.x, p.y, p.z), specLps({1, -1, 1}, p));
    if (encoding == "raw") {
        checkStreamedAlike(path, 4, v);
    }
}

TEST_CASE("readVolume: 4-D MetaImage reads one volume, in memory (ITK) and streamed alike", "[libvolume][io][mha][4d]") {
    test::TempDir dir;
    const auto path = dir / "phases.mha";
    std::string header =
        "ObjectType = Image\nNDims = 4\nBinaryData = True\nBinaryDataByteOrderMSB = False\nCompressedData = False\n"
        "TransformMatrix = 0 1 0 0  -1 0 0 0  0 0 1 0  0 0 0 1\nOffset = 5 -6 7 0\nElementSpacing = 0.5 0.75 2 1\n"
        "DimSize = 3 4 5 3\nElementType = MET_SHORT\nElementDataFile = LOCAL\n";
    std::string data;
    for (int t = 0; t < 3; ++t)
        for (int k = 0; k < 5; ++k)
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 3; ++i) {
                    const auto v = static_cast<int16_t>(i + 3 * j + 7 * k + 11 * t);
                    data.append(reinterpret_cast<const char*>(&v), 2);
                }
    test::writeBytes(path, header + data);
    auto refused = volume::readVolume(path);
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("3 volumes"));
    volume::ReadOptions options;
    options.volumeIndex = 2;
    auto loaded = volume::readVolume(path, options);
    REQUIRE(loaded);
    const auto& v = loaded->volume;
    CHECK(v.report.volumeCount == 3);
    CHECK(v.value(2, 3, 4) == 2 + 9 + 28 + 22);
    // metaio: row a of TransformMatrix is the direction of axis a.
    checkNear(v.geometry.patientFromVoxel(1, 1, 1), Vec3d{5, -6, 7} + Vec3d{0, 1, 0} * 0.5 + Vec3d{-1, 0, 0} * 0.75 + Vec3d{0, 0, 1} * 2.0);
    checkStreamedAlike(path, 2, v);
}

TEST_CASE("readVolume: 2-D NRRD images read their geometry from the header (placed in 3-D space or by spacings)", "[libvolume][io][nrrd]") {
    test::TempDir dir;
    std::string pixels;
    for (int n = 0; n < 12; ++n) pixels.push_back(static_cast<char>(n));
    SECTION("space directions in a 3-D space (which ITK 5.2 refuses): the teem formula, the normal completing the frame") {
        const auto path = dir / "slice.nrrd";
        test::writeBytes(path, "NRRD0004\ntype: uchar\ndimension: 2\nspace: left-anterior-superior\nsizes: 4 3\n"
                               "space directions: (1,0,0) (0,2,0)\nspace origin: (10,20,30)\nencoding: raw\n\n" + pixels);
        auto loaded = volume::readVolume(path);
        INFO((loaded ? "" : loaded.errorText()));
        REQUIRE(loaded);
        const auto& v = loaded->volume;
        CHECK(v.dims() == volume::Dims{4, 3, 1});
        // LAS → LPS negates y: origin (10, -20, 30), j along -y (2 mm), the normal i × j = -z.
        checkNear(v.geometry.originMm, {10, -20, 30});
        checkNear(v.geometry.patientFromVoxel(3, 2, 0), {13, -24, 30});
        checkNear(v.geometry.direction.column(2), {0, 0, -1});
        CHECK(v.value(3, 2, 0) == 11);
        CHECK(v.report.orientationSource == "space directions (left-anterior-superior)");
    }
    SECTION("spacings only: orientation unknown, said so") {
        const auto path = dir / "plain.nrrd";
        test::writeBytes(path, "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 4 3\nspacings: 0.5 0.7\nencoding: raw\n\n" + pixels);
        auto loaded = volume::readVolume(path);
        REQUIRE(loaded);
        CHECK(loaded->volume.geometry.spacingMm[0] == Approx(0.5));
        CHECK(loaded->volume.geometry.spacingMm[1] == Approx(0.7));
        CHECK(loaded->volume.report.orientationSource == "none (NRRD spacings)");
        CHECK(std::any_of(loaded->volume.report.warnings.begin(), loaded->volume.report.warnings.end(),
                          [](const std::string& w) { return w.find("orientation is unknown") != std::string::npos; }));
        CHECK(loaded->volume.value(1, 2, 0) == 9);
    }
}
