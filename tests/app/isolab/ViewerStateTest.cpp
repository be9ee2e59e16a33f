// Viewer state without a window: measurements, window/level, sessions, and the fast reslicer
// against the reference volume::reslice.
#include <catch2/catch.hpp>

#include <cmath>

#include <fstream>

#include "TempDir.h"
#include "TestSupport.h"
#include "core/SceneDocument.h"
#include "isolab/plugin/SceneFile.h"
#include "core/Session.h"
#include "core/ViewerState.h"
#include "isolab/volume/SliceImage.h"
#include "isolab/volume/SliceReslicer.h"

using namespace isolab;
using namespace isolab::app;

TEST_CASE("Measurement: distance and angle in LPS mm", "[app][state]") {
    Measurement d{1, Measurement::Kind::Distance, {{0, 0, 0}, {3, 4, 12}}};
    CHECK(d.value() == Approx(13));
    CHECK(d.text() == "13.00 mm");
    Measurement a{2, Measurement::Kind::Angle, {{10, 0, 0}, {0, 0, 0}, {0, 0, 5}}};
    CHECK(a.value() == Approx(90));
    Measurement incomplete{3, Measurement::Kind::Angle, {{0, 0, 0}}};
    CHECK(std::isnan(incomplete.value()));
}

TEST_CASE("window/level: CT presets and drags", "[app][state]") {
    const auto& presets = ctWindowLevelPresets();
    REQUIRE(presets.size() == 4);
    CHECK(presets[0].value == WindowLevel{80, 40});
    CHECK(presets[2].value == WindowLevel{1500, -600});
    CHECK(presets[3].value == WindowLevel{1800, 400});
    const auto wl = dragWindowLevel({400, 40}, 100, -50, 500, 2000);
    CHECK(wl.window == Approx(800));
    CHECK(wl.level == Approx(-160));
    CHECK(dragWindowLevel({10, 0}, -1000, 0, 100, 100).window > 0);
}

TEST_CASE("session version 1: JSON round trip is exact, bad sessions are rejected with a message", "[app][state]") {
    SessionState s;
    s.dataPath = "/data/ct scan.nii.gz";
    s.windowLevel = {1800.5, 400.25};
    s.crosshairMm = {1.0 / 3.0, -2.5, 1e-7};
    s.layout = ViewLayout::OneByThree;
    s.focusView = 2;
    s.oblique = true;
    s.obliqueAnglesDegrees = {1.0 / 3.0, -45.5};
    s.camera = {{1, 2, 3}, {4, 5, 6}, {0, 0, 1}, 30, 12.5, true};
    SurfaceLayer layer;
    layer.name = "Bone";
    layer.level = 300.125;
    layer.colour = {0.1, 0.2, 0.3};
    layer.opacity = 0.45;
    s.surfaces = {layer};
    s.measurements = {Measurement{0, Measurement::Kind::Angle, {{1, 2, 3}, {0.1, 0.2, 0.3}, {-1, -2, -3.75}}}};
    const auto back = sessionV1FromJson(sessionV1ToJson(s));
    REQUIRE(back);
    CHECK(back->dataPath == s.dataPath);
    CHECK(back->windowLevel == s.windowLevel);
    CHECK(back->crosshairMm == s.crosshairMm);
    CHECK(back->layout == ViewLayout::OneByThree);
    CHECK(back->focusView == 2);
    CHECK(back->oblique);
    CHECK(back->obliqueAnglesDegrees == s.obliqueAnglesDegrees);
    CHECK(back->camera.position == s.camera.position);
    CHECK(back->camera.parallelScale == 12.5);
    REQUIRE(back->surfaces.size() == 1);
    CHECK(back->surfaces[0].level == 300.125);
    CHECK(back->surfaces[0].colour == layer.colour);
    REQUIRE(back->measurements.size() == 1);
    CHECK(back->measurements[0].pointsMm == s.measurements[0].pointsMm);

    CHECK_FALSE(sessionV1FromJson("{"));
    CHECK_THAT(sessionV1FromJson(R"({"format":"isolab-session","version":99,"dataPath":"x"})").errorText(), Catch::Contains("version 99"));
    CHECK_FALSE(sessionV1FromJson(R"({"format":"isolab-session","version":1})"));
}

TEST_CASE("session version 2: the scene with its meshes and the view state round trip, version 1 migrates, others are refused", "[app][state]") {
    test::TempDir dir;
    // A scene as the document holds it: the volume node, a layer with its mesh, a plugin primitive.
    plugin::Scene scene;
    plugin::NodeTree volume = volumeNodeTree("ct.nrrd", (dir / "ct.nrrd").string(), "1.2.3", 2);
    scene.assignIds(volume);
    const plugin::NodeId volumeId = volume.nodes[0].id;
    REQUIRE(scene.insertTree(std::move(volume), scene.rootId()));
    auto mesh = std::make_shared<geom::TriangleMesh>();
    mesh->positions = {{0.1f, 0.2f, 0.3f}, {1.0f / 3.0f, 0, 0}, {0, 1e-7f, 0}, {0, 0, 1}};
    mesh->triangles = {{0, 1, 2}, {0, 2, 3}};
    SurfaceLayer layer;
    layer.id = 40;
    layer.name = "Bone";
    layer.level = 301.25;
    layer.colour = {0.9, 0.5, 0.25};
    layer.opacity = 0.75;
    layer.post = {2, 0.5, true};
    layer.mesh = mesh;
    REQUIRE(scene.insertTree(layerTree(layer, 41), volumeId));
    plugin::NodeTree ball = plugin::singleNode("primitive", "ball", {{"shape", std::string("sphere")}});
    scene.assignIds(ball);
    REQUIRE(scene.insertTree(std::move(ball), scene.rootId()));

    SessionState s;
    s.windowLevel = {400, 40};
    s.crosshairMm = {1.5, -2, 3.25};
    s.layout = ViewLayout::OneByThree;
    s.focusView = 1;
    s.measurements = {Measurement{0, Measurement::Kind::Distance, {{0, 0, 0}, {3, 4, 0}}}};
    s.scene = std::make_shared<const plugin::Scene>(scene.detachedCopy());
    const auto path = dir / "s.isolab.json";
    const QString file = QString::fromStdString(path.string());
    REQUIRE(writeSessionFile(s, file));
    // A scene file (isolab-view and isolab-cli render read it), the mesh in the payload folder.
    const std::string text = test::readText(path);
    CHECK_THAT(text, Catch::Contains("\"format\": \"isolab-scene\"") && Catch::Contains("\"version\": 2") &&
                         Catch::Contains("\"session_version\":2") && Catch::Contains("s.isolab.json.payload/mesh-"));
    auto asScene = plugin::loadScene(path);
    REQUIRE(asScene);
    CHECK(asScene->node(40).mesh->positions == mesh->positions);

    auto back = readSessionFile(file);
    INFO(back.errorText());
    REQUIRE(back);
    {
        // Named relative to the working folder, as on a command line: the mesh files are found beside it.
        const auto before = std::filesystem::current_path();
        std::filesystem::current_path(dir.path());
        auto relative = readSessionFile(QStringLiteral("s.isolab.json"));
        std::filesystem::current_path(before);
        INFO(relative.errorText());
        REQUIRE(relative);
        REQUIRE(relative->surfaces.size() == 1);
        CHECK(relative->surfaces[0].mesh);
    }
    REQUIRE(back->scene);
    CHECK(back->scene->size() == scene.size());
    CHECK(back->dataPath == (dir / "ct.nrrd").string());
    CHECK(back->seriesUid == "1.2.3");
    CHECK(back->volumeIndex == 2);
    CHECK(back->windowLevel == s.windowLevel);
    CHECK(back->crosshairMm == s.crosshairMm);
    CHECK(back->layout == ViewLayout::OneByThree);
    CHECK(back->focusView == 1);
    REQUIRE(back->measurements.size() == 1);
    CHECK(back->measurements[0].value() == Approx(5));
    REQUIRE(back->surfaces.size() == 1);
    const SurfaceLayer& read = back->surfaces[0];
    CHECK(read.id == 40);
    CHECK(read.level == 301.25);
    CHECK(read.post == SurfacePostProcessing{2, 0.5, true});
    CHECK(read.opacity == Approx(0.75).margin(1e-12));
    for (std::size_t c = 0; c < 3; ++c) CHECK(read.colour[c] == Approx(layer.colour[c]).margin(1e-12));
    REQUIRE(read.mesh);
    CHECK(read.mesh->positions == mesh->positions);  // bit for bit, no re-extraction
    CHECK(read.mesh->triangles == mesh->triangles);

    // A relative volume path is the session folder's.
    {
        plugin::Scene moved = scene.detachedCopy();
        REQUIRE(moved.setProperty(volumeId, "path", plugin::Value(std::string("data/ct.nrrd"))));
        SessionState relative = s;
        relative.scene = std::make_shared<const plugin::Scene>(std::move(moved));
        const QString other = QString::fromStdString((dir / "relative.isolab.json").string());
        REQUIRE(writeSessionFile(relative, other));
        auto opened = readSessionFile(other);
        REQUIRE(opened);
        CHECK(opened->dataPath == (dir / "data" / "ct.nrrd").string());
    }
    // Version 1 migrates: the same view state, the layers' levels without meshes.
    {
        SessionState v1 = s;
        v1.scene.reset();
        v1.dataPath = (dir / "ct.nrrd").string();
        v1.surfaces = {layer};
        const QString old = QString::fromStdString((dir / "old.isolab.json").string());
        REQUIRE(writeSessionV1File(v1, old));
        auto migrated = readSessionFile(old);
        REQUIRE(migrated);
        CHECK_FALSE(migrated->scene);
        CHECK(migrated->windowLevel == s.windowLevel);
        REQUIRE(migrated->surfaces.size() == 1);
        CHECK(migrated->surfaces[0].level == 301.25);
        // Saved again it is version 2, its layer without a mesh (extracted when opened).
        REQUIRE(writeSessionFile(*migrated, old));
        auto again = readSessionFile(old);
        REQUIRE(again);
        REQUIRE(again->scene);
        REQUIRE(again->surfaces.size() == 1);
        CHECK(again->surfaces[0].level == 301.25);
        CHECK_FALSE(again->surfaces[0].mesh);
    }
    // Other versions are refused, naming the version; nothing is guessed.
    const auto refusedWith = [&](std::string json, const std::string& from, const std::string& to) {
        const auto at = json.find(from);
        REQUIRE(at != std::string::npos);
        json.replace(at, from.size(), to);
        const auto bad = dir / "bad.isolab.json";
        {
            std::ofstream out(bad, std::ios::binary);
            out << json;
        }
        auto r = readSessionFile(QString::fromStdString(bad.string()));
        REQUIRE_FALSE(r);
        return r.errorText();
    };
    CHECK_THAT(refusedWith(text, "\"session_version\":2", "\"session_version\":3"), Catch::Contains("session version 3"));
    CHECK_THAT(refusedWith(text, "\"version\": 2", "\"version\": 7"), Catch::Contains("version 7"));
    CHECK_THAT(refusedWith(sessionV1ToJson(s), "\"version\": 1", "\"version\": 5"), Catch::Contains("session version 5"));
    CHECK_THAT(refusedWith(text, "\"workspace\"", "\"elsewhere\""), Catch::Contains("without a workspace"));
}

TEST_CASE("resliceFast: the same image as volume::reslice, axis-aligned, sheared and gapped", "[app][reslice]") {
    auto v = test::allocatedVolume({40, 36, 20}, volume::ScalarType::Int16, {0.7, 0.8, 2.5}, {-14, -14, -24});
    const int variant = GENERATE(0, 1, 2);
    CAPTURE(variant);
    if (variant == 1) {  // gantry tilt: the slice step leans in y
        const double t = 15 * M_PI / 180;
        v.geometry.direction.setColumn(2, geom::normalized({0, std::sin(t), std::cos(t)}));
    } else if (variant == 2) {  // gaps: uneven slice positions
        for (int k = 0; k < 20; ++k) v.geometry.slicePositionsMm.push_back({-14, -14, -24 + 2.5 * k + (k > 10 ? 5.0 : 0.0)});
    }
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) { return 10 * p.x - 7 * p.y + 3 * p.z + 0.2 * p.x * p.z; });
    for (const auto axis : {volume::SliceAxis::Axial, volume::SliceAxis::Coronal, volume::SliceAxis::Sagittal}) {
        CAPTURE(volume::sliceAxisName(axis));
        const auto ext = volume::patientExtentAlong(v, volume::sliceAxisNormal(axis));
        const double position = ext[0] + 0.37 * (ext[1] - ext[0]);
        const auto reference = volume::reslice(v, axis, position);
        const auto fast = volume::resliceFast(v, axis, position, 0, 2);
        REQUIRE(reference);
        REQUIRE(fast);
        REQUIRE(fast->width == reference->width);
        REQUIRE(fast->height == reference->height);
        int mismatches = 0;
        for (std::size_t i = 0; i < fast->values.size(); ++i) {
            const float a = fast->values[i], b = reference->values[i];
            if (std::isnan(a) != std::isnan(b) || (!std::isnan(a) && std::abs(a - b) > 1e-2f * std::max(1.0f, std::abs(b)))) ++mismatches;
        }
        CHECK(mismatches == 0);
    }
}

TEST_CASE("resliceOblique: samples the plane through the centre with square pixels", "[app][reslice]") {
    auto v = test::allocatedVolume({50, 50, 30}, volume::ScalarType::Float32, {1, 1, 2}, {-24.5, -24.5, -29});
    test::fillFromPatient<float>(v, [](const geom::Vec3d& p) { return p.x + 2 * p.y + 3 * p.z; });
    const geom::Vec3d right = geom::normalized({1, 1, 0}), down = geom::normalized({0, 0.3, -1});
    const auto s = volume::resliceOblique(v, {1, 2, 3}, right, down, 0.5, 41, 31, 2);
    REQUIRE(s);
    CHECK(geom::dot(s->rightMm, s->downMm) == Approx(0).margin(1e-12));
    const auto centre = s->patientAt(20, 15);
    CHECK(geom::norm(centre - geom::Vec3d{1, 2, 3}) < 1e-9);
    // A linear field is reproduced exactly by trilinear interpolation.
    for (const auto& [x, y] : {std::pair{0, 0}, std::pair{20, 15}, std::pair{40, 30}, std::pair{7, 22}}) {
        const auto p = s->patientAt(x, y);
        CHECK(s->at(x, y) == Approx(p.x + 2 * p.y + 3 * p.z).margin(1e-3));
    }
    CHECK_FALSE(volume::resliceOblique(v, {0, 0, 0}, right, right * 2.0, 0.5, 10, 10));
    CHECK_FALSE(volume::resliceOblique(v, {0, 0, 0}, right, down, 0.5, 0, 10));
}
