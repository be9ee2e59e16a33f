// Golden files (tests/data, listed in golden.json): each is regenerated with the built programs
// and compared with the file in the tree under the tolerances of Golden.cpp. The comparisons are
// shown to fail on a golden file perturbed just past each tolerance (and to pass just inside it),
// and the app and the scene code read the golden session and scene back unchanged.
#include <catch2/catch.hpp>


#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "Golden.h"
#include "PngImage.h"
#include "TempDir.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/volume/VolumeIO.h"

#ifdef ISOLAB_GOLDEN_SESSION
#include "core/Session.h"
#endif

namespace fs = std::filesystem;
using namespace isolab;

namespace {

const fs::path kData = ISOLAB_TEST_DATA_DIR;

const std::vector<golden::Entry>& manifest() {
    static const auto entries = [] {
        auto read = golden::readManifest(kData / "golden.json");
        INFO(read.errorText());
        REQUIRE(read);
        return *read;
    }();
    return entries;
}

const golden::Entry& entry(const std::string& file) {
    for (const auto& e : manifest())
        if (e.file == file) return e;
    FAIL("no entry " << file << " in golden.json");
    return manifest().front();
}

std::string readText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// Writes a perturbed copy of a golden render.
void writePng(const fs::path& path, const test::PngImage& image) {
    std::string error;
    INFO(error);
    REQUIRE(test::writePngImage(path, image, error));
}

}  // namespace

TEST_CASE("golden files: every file of tests/data regenerates and matches", "[golden]") {
    test::TempDir temp;
    const golden::Folders folders{kData, temp / "new", temp / "work"};
    const golden::Programs programs{ISOLAB_SYNTH, ISOLAB_CLI, ISOLAB_PLUGIN_DIR};
    REQUIRE(manifest().size() >= 10);
    for (const auto& e : manifest()) {
        CAPTURE(e.file, e.about);
        if (e.kind == "session" && !golden::canWriteSessions()) {
            WARN(e.file << ": skipped, this build has no app");
            continue;
        }
        const auto made = golden::regenerate(e, folders, programs);
        INFO(made.errorText());
        REQUIRE(made);
        const auto result = golden::compare(e, kData / e.file, folders.out / e.file);
        INFO(result.summary);
        CHECK(result.match);
    }
}

TEST_CASE("golden files: tests/data holds the listed files and stays small", "[golden]") {
    CHECK(golden::unlistedFiles(kData, manifest()).empty());
    const std::string readme = readText(kData / "README.md");
    std::uintmax_t bytes = 0;
    for (const auto& e : manifest()) {
        CAPTURE(e.file);
        CHECK(fs::exists(kData / e.file));
        CHECK(readme.find("| `" + e.file + "` | " + e.kind + " |") != std::string::npos);  // the README's table describes it
        if (fs::exists(kData / e.file)) bytes += fs::file_size(kData / e.file);
    }
    CHECK(bytes < 3u * 1024 * 1024);
}

TEST_CASE("golden files: a mesh moved past the vertex tolerance differs, inside it matches", "[golden]") {
    const auto& e = entry("sphere-48.ply");
    test::TempDir dir;
    auto mesh = geom::readMesh(kData / e.file);
    REQUIRE(mesh);
    auto moved = *mesh;
    const auto path = dir / "moved.ply";
    moved.positions[100][0] += static_cast<float>(0.3 * e.tolerances.vertexMm);
    REQUIRE(geom::writeMesh(moved, path));
    CHECK(golden::compare(e, kData / e.file, path).match);
    moved.positions[100][0] += static_cast<float>(2 * e.tolerances.vertexMm);
    REQUIRE(geom::writeMesh(moved, path));
    const auto far = golden::compare(e, kData / e.file, path);
    INFO(far.summary);
    CHECK_FALSE(far.match);
    // One triangle turned over: same vertices, different faces.
    auto flipped = *mesh;
    std::swap(flipped.triangles[7][1], flipped.triangles[7][2]);
    REQUIRE(geom::writeMesh(flipped, path));
    CHECK_FALSE(golden::compare(e, kData / e.file, path).match);
    // Renumbered vertices (as another thread count might give) are no difference.
    auto renumbered = *mesh;
    std::reverse(renumbered.positions.begin(), renumbered.positions.end());
    std::reverse(renumbered.normals.begin(), renumbered.normals.end());
    const auto last = static_cast<std::uint32_t>(renumbered.positions.size() - 1);
    for (auto& t : renumbered.triangles)
        for (auto& v : t) v = last - v;
    REQUIRE(geom::writeMesh(renumbered, path));
    const auto same = golden::compare(e, kData / e.file, path);
    INFO(same.summary);
    CHECK(same.match);
}

TEST_CASE("golden files: an image off past the pixel tolerances differs, inside them matches", "[golden]") {
    const auto& e = entry("render-csg.png");
    const auto& t = e.tolerances;
    test::TempDir dir;
    test::PngImage image;
    std::string error;
    REQUIRE(test::readPngImage(kData / e.file, image, error));
    const auto path = dir / "changed.png";
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    const auto allowed = static_cast<std::size_t>(t.outlierShare * static_cast<double>(pixels));
    auto nudge = [](std::uint8_t v, int by) { return static_cast<std::uint8_t>(v + by <= 255 ? v + by : v - by); };

    auto everywhere = image;  // every pixel one level off: rounding, a match
    for (std::size_t i = 0; i < pixels; ++i) everywhere.rgba[i * 4] = nudge(everywhere.rgba[i * 4], t.pixelLevels);
    writePng(path, everywhere);
    CHECK(golden::compare(e, kData / e.file, path).match);

    auto outliers = image;  // as many outliers as allowed, each as large as allowed: a match
    for (std::size_t i = 0; i < allowed; ++i) outliers.rgba[i * 37 * 4 + 1] = nudge(outliers.rgba[i * 37 * 4 + 1], t.outlierMaxLevels);
    writePng(path, outliers);
    CHECK(golden::compare(e, kData / e.file, path).match);

    auto tooMany = outliers;  // one outlier more
    tooMany.rgba[(allowed * 37 + 5) * 4 + 2] = nudge(tooMany.rgba[(allowed * 37 + 5) * 4 + 2], t.pixelLevels + 1);
    writePng(path, tooMany);
    CHECK_FALSE(golden::compare(e, kData / e.file, path).match);

    auto tooFar = image;  // one pixel off by more than an antialiasing sample can make it
    tooFar.rgba[(60 * image.width + 80) * 4] = nudge(tooFar.rgba[(60 * image.width + 80) * 4], t.outlierMaxLevels + 1);
    writePng(path, tooFar);
    const auto far = golden::compare(e, kData / e.file, path);
    INFO(far.summary);
    CHECK_FALSE(far.match);
}

TEST_CASE("golden files: a scene or session with one value changed differs", "[golden]") {
    test::TempDir dir;
    for (const char* file : {"scene-primitives.json", "session-sphere.isolab.json"}) {
        CAPTURE(file);
        const auto& e = entry(file);
        auto doc = nlohmann::json::parse(readText(kData / file));
        const auto path = dir / file;
        writeText(path, doc.dump(1));  // other whitespace, same values
        CHECK(golden::compare(e, kData / file, path).match);
        nlohmann::json* number = nullptr;  // the first non-integer number, depth first
        std::function<void(nlohmann::json&)> find = [&](nlohmann::json& j) {
            if (number) return;
            if (j.is_number_float() && j.get<double>() != 0) number = &j;
            else if (j.is_structured())
                for (auto& child : j) find(child);
        };
        find(doc);
        REQUIRE(number);
        *number = number->get<double>() * (1 + 100 * e.tolerances.jsonRelative);
        writeText(path, doc.dump(1));
        const auto changed = golden::compare(e, kData / file, path);
        INFO(changed.summary);
        CHECK_FALSE(changed.match);
    }
}

TEST_CASE("golden files: a volume with voxels changed differs", "[golden]") {
    const auto& e = entry("sphere-48.nii.gz");
    test::TempDir dir;
    auto loaded = volume::readVolume(kData / e.file);
    REQUIRE(loaded);
    volume::Volume changed = loaded->volume;
    auto copy = volume::Volume::allocate(changed.dims(), changed.scalarType());
    REQUIRE(copy);
    std::memcpy(copy->data(), changed.data(), changed.sizeBytes());
    copy->geometry = changed.geometry;
    copy->dataAs<int16_t>()[copy->index(24, 24, 24)] += 2;
    const auto path = dir / "changed.nii.gz";
    REQUIRE(volume::writeVolume(*copy, path));
    const auto result = golden::compare(e, kData / e.file, path);
    INFO(result.summary);
    CHECK_FALSE(result.match);
}

TEST_CASE("golden files: the scene code loads the golden scene and saves it back unchanged", "[golden]") {
    auto scene = plugin::loadScene(kData / "scene-primitives.json");
    INFO(scene.errorText());
    REQUIRE(scene);
    CHECK(scene->findByType("primitive").size() == 3);
    test::TempDir dir;
    REQUIRE(plugin::saveScene(*scene, dir / "again.json"));
    const auto result = golden::compareJson(kData / "scene-primitives.json", dir / "again.json", {});
    INFO(result.summary);
    CHECK(result.match);
}

#ifdef ISOLAB_GOLDEN_SESSION
TEST_CASE("golden files: the app reads the golden version 1 session, writes it back unchanged, and migrates it to version 2", "[golden]") {
    auto session = app::readSessionFile(QString::fromStdString((kData / "session-sphere.isolab.json").string()));
    INFO(session.errorText());
    REQUIRE(session);
    // The file's relative dataPath is read relative to the session file's folder, tests/data.
    CHECK(session->dataPath == (kData / "sphere-48.nii.gz").lexically_normal().string());
    CHECK(fs::exists(session->dataPath));
    session->dataPath = "sphere-48.nii.gz";  // as the file has it, for the round trip
    CHECK(session->surfaces.size() == 1);
    CHECK(session->measurements.size() == 2);
    CHECK(session->measurements[0].value() == Approx(28));  // the diameter
    test::TempDir dir;
    CHECK_FALSE(session->scene);  // version 1 holds no scene
    REQUIRE(app::writeSessionV1File(*session, QString::fromStdString((dir / "again.isolab.json").string())));
    const auto result = golden::compareJson(kData / "session-sphere.isolab.json", dir / "again.isolab.json", {});
    INFO(result.summary);
    CHECK(result.match);

    // Saved again, it is version 2 (a scene file with the workspace); it reads back the same.
    session->dataPath = (kData / "sphere-48.nii.gz").lexically_normal().string();
    const QString migrated = QString::fromStdString((dir / "migrated.isolab.json").string());
    REQUIRE(app::writeSessionFile(*session, migrated));
    const auto v2 = app::readSessionFile(migrated);
    INFO(v2.errorText());
    REQUIRE(v2);
    REQUIRE(v2->scene);
    CHECK(v2->scene->findByType("volume").size() == 1);
    CHECK(v2->dataPath == session->dataPath);
    CHECK(v2->windowLevel == session->windowLevel);
    CHECK(v2->crosshairMm == session->crosshairMm);
    CHECK(v2->layout == session->layout);
    CHECK(v2->camera.position == session->camera.position);
    REQUIRE(v2->surfaces.size() == 1);
    CHECK(v2->surfaces[0].level == session->surfaces[0].level);
    CHECK(v2->surfaces[0].post == session->surfaces[0].post);
    CHECK_FALSE(v2->surfaces[0].mesh);  // extracted when the session is opened
    REQUIRE(v2->measurements.size() == 2);
    CHECK(v2->measurements[1].pointsMm == session->measurements[1].pointsMm);
}
#endif
