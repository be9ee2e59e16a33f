#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>

#include "MeshCompare.h"
#include "TestSupport.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/StreamedIso.h"
#include "isolab/volume/VolumeIO.h"

using namespace isolab;
using geom::Vec3d;
using volume::ScalarType;

namespace {

/// Two overlapping blobs and a small separate one: several components, saddles, surface on many
/// slices. Geometry from the arguments; values from the patient position.
template <class T>
volume::Volume blobs(volume::Dims dims, std::array<double, 3> spacing, const geom::Mat3d& direction, Vec3d origin) {
    auto v = volume::Volume::allocate(dims, volume::ScalarTypeOf<T>::value);
    REQUIRE(v);
    v->geometry.spacingMm = spacing;
    v->geometry.direction = direction;
    v->geometry.originMm = origin;
    const Vec3d centre = v->geometry.patientFromVoxel(double(dims[0] - 1) / 2, double(dims[1] - 1) / 2, double(dims[2] - 1) / 2);
    const double extent = std::min({double(dims[0]) * spacing[0], double(dims[1]) * spacing[1], double(dims[2]) * spacing[2]});
    const Vec3d a = centre + Vec3d{-0.15, 0.05, 0.1} * extent, b = centre + Vec3d{0.15, -0.05, -0.1} * extent, c = centre + Vec3d{0.3, 0.3, 0.3} * extent;
    test::fillFromPatient<T>(*v, [&](const Vec3d& p) {
        auto blob = [&](const Vec3d& q, double r) { return std::exp(-geom::dot(p - q, p - q) / (r * r)); };
        return 1000.0 * (blob(a, 0.25 * extent) + blob(b, 0.22 * extent) + blob(c, 0.08 * extent));
    });
    return std::move(*v);
}

geom::Mat3d rotated30() {
    const double c = std::cos(geom::kPi / 6), s = std::sin(geom::kPi / 6);
    return geom::Mat3d::fromColumns({c, s, 0}, {-s, c, 0}, {0, 0, 1});
}

/// Tilted (sheared) grid: the slice step leans 20 degrees off the slice normal.
geom::Mat3d tilted() {
    const double t = geom::kPi / 9;
    return geom::Mat3d::fromColumns({1, 0, 0}, {0, 1, 0}, {0, std::sin(t), std::cos(t)});
}

template <class T>
std::string rawBytes(const volume::Volume& v, bool bigEndian) {
    std::string bytes(static_cast<const char*>(v.data()), v.sizeBytes());
    if (bigEndian && sizeof(T) > 1)
        for (std::size_t i = 0; i < bytes.size(); i += sizeof(T)) std::reverse(bytes.begin() + long(i), bytes.begin() + long(i + sizeof(T)));
    return bytes;
}

std::string vectorText(const Vec3d& v) {
    char buffer[128];
    std::snprintf(buffer, sizeof buffer, "(%.17g,%.17g,%.17g)", v.x, v.y, v.z);
    return buffer;
}

/// A NRRD header with space directions (LPS), attached (.nrrd) or detached (.nhdr + .raw) raw data.
template <class T>
std::filesystem::path writeNrrd(const volume::Volume& v, const std::filesystem::path& path, bool bigEndian) {
    const char* type = std::is_same_v<T, int16_t> ? "short" : std::is_same_v<T, uint16_t> ? "ushort" : std::is_same_v<T, float> ? "float" : "uchar";
    const auto& g = v.geometry;
    std::string h = "NRRD0004\n# written by StreamedIsoTest\ntype: " + std::string(type) + "\ndimension: 3\nspace: left-posterior-superior\nsizes: " +
                    std::to_string(v.dims()[0]) + " " + std::to_string(v.dims()[1]) + " " + std::to_string(v.dims()[2]) + "\nspace directions:";
    for (int a = 0; a < 3; ++a) {
        h += ' ';
        h += vectorText(g.direction.column(a) * g.spacingMm[std::size_t(a)]);
    }
    h += "\nkinds: domain domain domain\nendian: " + std::string(bigEndian ? "big" : "little") + "\nencoding: raw\nspace origin: " + vectorText(g.originMm) + "\n";
    const bool detached = path.extension() == ".nhdr";
    if (detached) {
        h += "data file: " + path.stem().string() + ".raw\n";
        test::writeBytes(path.parent_path() / (path.stem().string() + ".raw"), rawBytes<T>(v, bigEndian));
        test::writeBytes(path, h);
    } else {
        test::writeBytes(path, h + "\n" + rawBytes<T>(v, bigEndian));
    }
    return path;
}

/// A MetaImage .mha with LOCAL data and a TransformMatrix.
template <class T>
std::filesystem::path writeMha(const volume::Volume& v, const std::filesystem::path& path, bool bigEndian) {
    const char* type = std::is_same_v<T, int16_t> ? "MET_SHORT" : std::is_same_v<T, uint16_t> ? "MET_USHORT" : std::is_same_v<T, float> ? "MET_FLOAT" : "MET_UCHAR";
    const auto& g = v.geometry;
    char buffer[1024];
    std::snprintf(buffer, sizeof buffer,
                  "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = %s\nCompressedData = False\n"
                  "TransformMatrix = %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\nOffset = %.17g %.17g %.17g\n"
                  "CenterOfRotation = 0 0 0\nAnatomicalOrientation = RAI\nElementSpacing = %.17g %.17g %.17g\nDimSize = %lld %lld %lld\n"
                  "ElementType = %s\nElementDataFile = LOCAL\n",
                  bigEndian ? "True" : "False", g.direction(0, 0), g.direction(1, 0), g.direction(2, 0), g.direction(0, 1), g.direction(1, 1),
                  g.direction(2, 1), g.direction(0, 2), g.direction(1, 2), g.direction(2, 2), g.originMm.x, g.originMm.y, g.originMm.z, g.spacingMm[0],
                  g.spacingMm[1], g.spacingMm[2], (long long)v.dims()[0], (long long)v.dims()[1], (long long)v.dims()[2], type);
    test::writeBytes(path, std::string(buffer) + rawBytes<T>(v, bigEndian));
    return path;
}

geom::TriangleMesh inCore(const std::filesystem::path& path, double level, volume::IsoMethod method, volume::IsoStatistics* statistics) {
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    volume::IsoOptions options;
    options.level = level;
    options.method = method;
    options.threads = 1;
    options.statistics = statistics;
    auto mesh = volume::extractIsosurface(loaded->volume, options);
    REQUIRE(mesh);
    return std::move(*mesh);
}

/// For each method (MC33, the default, and the reference), slabs of every size from one cube layer
/// to the whole volume give the in-core extractIsosurface surface: same vertices (by position),
/// triangles and normals.
void checkStreamedEqualsInCore(const std::filesystem::path& path, double level, bool saddleRich = false) {
    const auto method = GENERATE(volume::IsoMethod::MC33, volume::IsoMethod::MarchingCubes);
    volume::IsoStatistics inCoreStatistics;
    const auto reference = inCore(path, level, method, &inCoreStatistics);
    REQUIRE(reference.triangleCount() > 100);
    const int64_t layers = GENERATE(1, 2, 3, 7, 1000);
    const int threads = GENERATE(1, 2);
    CAPTURE(path.filename().string(), method == volume::IsoMethod::MC33 ? "MC33" : "MC", layers, threads);
    volume::IsoOptions options;
    options.level = level;
    options.method = method;
    options.threads = threads;
    volume::IsoStatistics streamedStatistics;
    options.statistics = &streamedStatistics;
    options.budget.bytes = 64ull << 20;
    volume::StreamingReport report;
    auto streamed = volume::streamedIsosurface(path, options, {.slabLayers = layers}, &report);
    REQUIRE(streamed);
    const auto diff = test::compareMeshes(reference, *streamed);
    INFO(diff.text());
    CHECK(diff.identical());
    CHECK(diff.maxNormalDifference < 1e-5);
    CHECK(streamed->hasNormals());
    CHECK(geom::analyseTopology(*streamed).degenerateTriangles == 0);
    CHECK(geom::surfaceAreaMm2(*streamed) == Approx(geom::surfaceAreaMm2(reference)).epsilon(1e-6));
    CHECK(geom::enclosedVolumeMm3(*streamed) == Approx(geom::enclosedVolumeMm3(reference)).epsilon(1e-6));
    if (layers < 1000) CHECK(report.plan.slabCount > 1);
    if (method == volume::IsoMethod::MC33) {
        // Every cell is extracted once: the engine meets the same ambiguous cells and tubes.
        if (saddleRich) CHECK(inCoreStatistics.ambiguousCells > 100);
        CHECK(streamedStatistics.ambiguousCells == inCoreStatistics.ambiguousCells);
        CHECK(streamedStatistics.tunnels == inCoreStatistics.tunnels);
        CHECK(streamedStatistics.interiorVertices == inCoreStatistics.interiorVertices);
    }
}

}  // namespace

TEST_CASE("streamedIsosurface: NIfTI .nii streamed in slabs equals the in-core surface", "[libvolume][iso][stream]") {
    test::TempDir dir;
    auto v = blobs<int16_t>({23, 19, 26}, {0.7, 0.9, 2.5}, rotated30(), {-40.5, 12.25, 300});
    const auto path = dir / "blobs.nii";
    REQUIRE(volume::writeVolume(v, path));
    checkStreamedEqualsInCore(path, 400);
}

TEST_CASE("streamedIsosurface: NRRD raw (attached, detached, big-endian, tilted) equals the in-core surface", "[libvolume][iso][stream]") {
    test::TempDir dir;
    SECTION("attached little-endian int16, anisotropic and rotated") {
        auto v = blobs<int16_t>({21, 24, 20}, {0.6, 0.8, 2.0}, rotated30(), {10, -20, -900});
        checkStreamedEqualsInCore(writeNrrd<int16_t>(v, dir / "a.nrrd", false), 350);
    }
    SECTION("detached big-endian uint16 on a tilted grid") {
        auto v = blobs<uint16_t>({20, 22, 19}, {0.9, 0.9, 1.7}, tilted(), {-100, 50, 20});
        checkStreamedEqualsInCore(writeNrrd<uint16_t>(v, dir / "b.nhdr", true), 420);
    }
    SECTION("attached float32 on a tilted grid") {
        auto v = blobs<float>({17, 18, 21}, {1.1, 0.7, 1.9}, tilted(), {0, 0, 0});
        checkStreamedEqualsInCore(writeNrrd<float>(v, dir / "c.nrrd", false), 333.3);
    }
}

TEST_CASE("streamedIsosurface: MetaImage raw (.mha LOCAL, .mhd + raw) equals the in-core surface", "[libvolume][iso][stream]") {
    test::TempDir dir;
    SECTION(".mha LOCAL, big-endian int16, rotated") {
        auto v = blobs<int16_t>({22, 20, 19}, {0.75, 0.8, 2.2}, rotated30(), {5, 6, 7});
        checkStreamedEqualsInCore(writeMha<int16_t>(v, dir / "a.mha", true), 380);
    }
    SECTION(".mhd + .raw written by ITK, tilted") {
        auto v = blobs<uint16_t>({19, 21, 23}, {0.8, 0.6, 1.5}, tilted(), {-3, 4, -5});
        const auto path = dir / "b.mhd";
        REQUIRE(volume::writeVolume(v, path));
        checkStreamedEqualsInCore(path, 410);
    }
}

TEST_CASE("streamedIsosurface: a saddle-rich volume, where MC33 and the reference differ, equals the in-core surface", "[libvolume][iso][stream]") {
    // Many ambiguous faces and interior tests, some of them on slab seams for every slab size.
    test::TempDir dir;
    auto v = volume::Volume::allocate({26, 23, 21}, ScalarType::Int16);
    REQUIRE(v);
    v->geometry.spacingMm = {0.7, 0.9, 2.1};
    v->geometry.direction = rotated30();
    v->geometry.originMm = {-30, 40, 120};
    int16_t* data = v->dataAs<int16_t>();
    for (int64_t k = 0; k < 21; ++k)
        for (int64_t j = 0; j < 23; ++j)
            for (int64_t i = 0; i < 26; ++i)
                data[v->index(i, j, k)] = static_cast<int16_t>(std::lround(
                    1000 * std::sin(0.9 * double(i)) * std::sin(0.8 * double(j)) * std::sin(0.75 * double(k) + 0.3) + 37 * std::cos(0.31 * double(i + j + k))));
    const auto path = dir / "saddles.nii";
    REQUIRE(volume::writeVolume(*v, path));
    checkStreamedEqualsInCore(path, 60, true);
}

TEST_CASE("readRawVolumeLayout: geometry and type agree with readVolume", "[libvolume][io][stream]") {
    test::TempDir dir;
    auto v = blobs<uint16_t>({9, 8, 7}, {0.8, 0.6, 1.5}, tilted(), {-3, 4, -5});
    const auto path = writeNrrd<uint16_t>(v, dir / "g.nhdr", true);
    auto layout = volume::readRawVolumeLayout(path);
    REQUIRE(layout);
    auto loaded = volume::readVolume(path);
    REQUIRE(loaded);
    CHECK(layout->dims == loaded->volume.dims());
    CHECK(layout->volumeType == loaded->volume.scalarType());
    CHECK(layout->bigEndian);
    for (int a = 0; a < 3; ++a) {
        CHECK(layout->geometry.spacingMm[std::size_t(a)] == Approx(loaded->volume.geometry.spacingMm[std::size_t(a)]).epsilon(1e-12));
        CHECK(layout->geometry.originMm[a] == Approx(loaded->volume.geometry.originMm[a]).margin(1e-12));
        for (int r = 0; r < 3; ++r) CHECK(layout->geometry.direction(r, a) == Approx(loaded->volume.geometry.direction(r, a)).margin(1e-12));
    }
    auto slab = volume::readRawSlab(*layout, 2, 3);
    REQUIRE(slab);
    CHECK(std::memcmp(slab->data(), static_cast<const uint16_t*>(loaded->volume.data()) + 2 * 9 * 8, slab->sizeBytes()) == 0);
    const Vec3d o = slab->geometry.patientFromVoxel(1, 2, 0), e = loaded->volume.geometry.patientFromVoxel(1, 2, 2);
    CHECK(geom::norm(o - e) < 1e-9);
}

TEST_CASE("streamedIsosurface: a budget below two slices names the size it needs", "[libvolume][iso][stream]") {
    test::TempDir dir;
    auto v = blobs<int16_t>({64, 64, 12}, {1, 1, 1}, {}, {});
    const auto path = dir / "small.nii";
    REQUIRE(volume::writeVolume(v, path));
    volume::IsoOptions options;
    options.level = 400;
    options.threads = 1;
    options.budget.bytes = 40000;  // two 64x64 int16 slices are 16 KiB; with halos and working memory more
    auto mesh = volume::streamedIsosurface(path, options);
    REQUIRE_FALSE(mesh);
    CHECK_THAT(mesh.errorText(), Catch::Contains("streaming needs at least") && Catch::Contains("KiB") && Catch::Contains("small.nii") &&
                                     Catch::Contains("budget"));
    // Enough for the slabs but not for the mesh: fails naming the mesh, returns nothing partial.
    auto layout = volume::readRawVolumeLayout(path);
    REQUIRE(layout);
    auto plan = volume::planStreaming(*layout, options);
    REQUIRE_FALSE(plan);
    options.budget.bytes = 2 * 64 * 64 * 2 + 2 * 64 * 64 * 2 + 20 * 64 * 64 + 2048;
    plan = volume::planStreaming(*layout, options);
    REQUIRE(plan);
    CHECK(plan->slabLayers == 1);
    mesh = volume::streamedIsosurface(path, options);
    REQUIRE_FALSE(mesh);
    CHECK_THAT(mesh.errorText(), Catch::Contains("isosurface mesh"));
}

TEST_CASE("needsStreaming: true over the budget, false within it, fails for what cannot stream", "[libvolume][iso][stream]") {
    test::TempDir dir;
    auto v = blobs<int16_t>({32, 32, 32}, {1, 1, 1}, {}, {});
    const auto path = dir / "n.nii";
    REQUIRE(volume::writeVolume(v, path));
    auto big = volume::needsStreaming(path, volume::MemoryBudget{32 * 1024}, 1);
    REQUIRE(big);
    CHECK(*big);
    auto small = volume::needsStreaming(path, volume::MemoryBudget{64ull << 20}, 1);
    REQUIRE(small);
    CHECK_FALSE(*small);
    REQUIRE(volume::writeVolume(v, dir / "n.nii.gz"));
    auto gz = volume::needsStreaming(dir / "n.nii.gz", volume::MemoryBudget{32 * 1024}, 1);
    REQUIRE_FALSE(gz);
    CHECK_THAT(gz.errorText(), Catch::Contains("compressed"));
}

TEST_CASE("streamedIsosurface: a file truncated after its header was read fails mid-stream, naming the slice", "[libvolume][iso][stream]") {
    test::TempDir dir;
    auto v = blobs<int16_t>({20, 20, 30}, {1, 1, 1}, {}, {});
    const auto path = writeNrrd<int16_t>(v, dir / "t.nrrd", false);
    auto layout = volume::readRawVolumeLayout(path);
    REQUIRE(layout);
    std::filesystem::resize_file(path, layout->dataOffset + 20 * 20 * 2 * 17 + 100);
    volume::IsoOptions options;
    options.level = 400;
    options.budget.bytes = 16ull << 20;
    auto mesh = volume::streamedIsosurface(*layout, options, {.slabLayers = 4});
    REQUIRE_FALSE(mesh);
    CHECK_THAT(mesh.errorText(), Catch::Contains("truncated") && Catch::Contains("slice 17"));
    // Probing the truncated file again rejects it before streaming.
    auto again = volume::readRawVolumeLayout(path);
    REQUIRE_FALSE(again);
    CHECK_THAT(again.errorText(), Catch::Contains("truncated"));
}

TEST_CASE("streamedIsosurface: level outside the data range and NaN-only data fail like marchingCubes", "[libvolume][iso][stream]") {
    test::TempDir dir;
    auto v = blobs<float>({10, 10, 10}, {1, 1, 1}, {}, {});
    const auto path = dir / "r.nii";
    REQUIRE(volume::writeVolume(v, path));
    volume::IsoOptions options;
    options.level = 5000;
    auto mesh = volume::streamedIsosurface(path, options, {.slabLayers = 2});
    REQUIRE_FALSE(mesh);
    CHECK_THAT(mesh.errorText(), Catch::Contains("outside the data range"));
    std::fill_n(v.dataAs<float>(), v.voxelCount(), std::numeric_limits<float>::quiet_NaN());
    REQUIRE(volume::writeVolume(v, dir / "nan.nii"));
    options.level = 1;
    mesh = volume::streamedIsosurface(dir / "nan.nii", options, {.slabLayers = 2});
    REQUIRE_FALSE(mesh);
    CHECK_THAT(mesh.errorText(), Catch::Contains("NaN"));
}

TEST_CASE("readRawVolumeLayout: bad headers are rejected with a message", "[libvolume][io][stream]") {
    test::TempDir dir;
    const std::string data(2 * 4 * 4 * 4, '\0');
    auto nrrd = [&](const std::string& fields) {
        const auto path = dir / "h.nrrd";
        test::writeBytes(path, "NRRD0004\n" + fields + "\n" + data);
        return volume::readRawVolumeLayout(path);
    };
    const std::string good = "type: short\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: raw\nspacings: 1 1 1\n";
    REQUIRE(nrrd(good));
    struct Case {
        std::string fields, message;
    };
    const std::vector<Case> nrrdCases{
        {"type: short\ndimension: 3\nsizes: 4 0 4\nendian: little\nencoding: raw\n", "dims must be positive"},
        {"type: short\ndimension: 3\nsizes: 4 -3 4\nendian: little\nencoding: raw\n", "dims must be positive"},
        {"type: short\ndimension: 3\nsizes: 4 4 99999999999\nendian: little\nencoding: raw\n", "too large"},
        {"type: short\ndimension: 3\nsizes: 2000000 2000000 2000000\nendian: little\nencoding: raw\n", "too large"},
        {"type: quaternion\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: raw\n", "type 'quaternion' is not supported"},
        {"type: short\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: gzip\n", "cannot be streamed"},
        {"type: short\ndimension: 4\nsizes: 4 4 4 2\nendian: little\nencoding: raw\n", "only 3-D"},
        {"type: short\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n", "endian"},
        {"type: short\ndimension: 3\nsizes: 4 4\nendian: little\nencoding: raw\n", "sizes"},
        {"type: short\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: raw\nspacings: 1 0 1\n", "spacing"},
        {"type: short\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: raw\nspace: left-posterior-superior\nspace directions: (1,0,0) (0,1,0)\n", "3 vectors"},
        {"type: short\ndimension: 3\nsizes: 8 8 8\nendian: little\nencoding: raw\n", "truncated"},
        {"type: short\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: raw\ndata file: LIST\n", "several files"},
    };
    for (const auto& c : nrrdCases) {
        CAPTURE(c.fields);
        auto r = nrrd(c.fields);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains(c.message) && Catch::Contains("h.nrrd"));
    }
    auto mha = [&](const std::string& fields) {
        const auto path = dir / "h.mha";
        test::writeBytes(path, fields + "ElementDataFile = LOCAL\n" + data);
        return volume::readRawVolumeLayout(path);
    };
    const std::string mhaGood = "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\n";
    REQUIRE(mha(mhaGood));
    const std::vector<Case> mhaCases{
        {"ObjectType = Image\nNDims = 3\nDimSize = 4 0 4\nElementType = MET_SHORT\n", "dims must be positive"},
        {"ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_LONG_LONG\n", "not supported"},
        {"ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nCompressedData = True\n", "compressed"},
        {"ObjectType = Image\nNDims = 2\nDimSize = 4 4\nElementType = MET_SHORT\n", "only 3-D"},
        {"ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nElementSpacing = 1 nan 1\n", "ElementSpacing"},
        {"ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nElementNumberOfChannels = 3\n", "channels"},
        {"ObjectType = Image\nNDims = 3\nDimSize = 9 9 9\nElementType = MET_SHORT\n", "truncated"},
    };
    for (const auto& c : mhaCases) {
        CAPTURE(c.fields);
        auto r = mha(c.fields);
        REQUIRE_FALSE(r);
        CHECK_THAT(r.errorText(), Catch::Contains(c.message) && Catch::Contains("h.mha"));
    }
    // Random bytes under each extension.
    for (const char* name : {"r.nrrd", "r.nhdr", "r.mha", "r.mhd", "r.nii"}) {
        for (unsigned seed = 1; seed <= 20; ++seed) {
            CAPTURE(name, seed);
            test::writeBytes(dir / name, test::randomBytes(64 + seed * 37, seed));
            auto r = volume::readRawVolumeLayout(dir / name);
            REQUIRE_FALSE(r);
            CHECK_FALSE(r.errorText().empty());
        }
    }
    // Compressed NIfTI cannot be streamed.
    auto v = blobs<int16_t>({4, 4, 4}, {1, 1, 1}, {}, {});
    REQUIRE(volume::writeVolume(v, dir / "z.nii.gz"));
    auto gz = volume::readRawVolumeLayout(dir / "z.nii.gz");
    REQUIRE_FALSE(gz);
    CHECK_THAT(gz.errorText(), Catch::Contains("compressed"));
}
