// The one document (issue 11): the open volume and its isosurfaces are nodes of the document's scene
// beside the plugins' nodes, so Save Scene As writes that scene as it is (one core "volume" node
// whose children are the layers' meshes with level, post-processing, colour, opacity, visibility);
// Open Scene in a fresh window opens the volume and restores the layers with the very meshes saved;
// isolab-cli render and isolab-view draw them; a missing volume is refused, naming it, and nothing
// changes ([.gui], run by "SliceView: widget tests pass under Xvfb").
#include <catch2/catch.hpp>

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QImage>
#include <QPushButton>
#include <QUndoStack>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "window/MainWindow.h"
#include "docks/PluginPanels.h"
#include "core/Document.h"
#include "core/SceneDocument.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/ui/ParameterForm.h"
#include "isolab/volume/VolumeIO.h"
#include "views/SurfaceView.h"

using namespace isolab;
using plugin::NodeId;

namespace {

/// A sphere of radius 12 mm at the origin (1000 inside, 0 outside) in 1 × 1 × 2 mm voxels.
std::filesystem::path writeSphere(const test::TempDir& dir) {
    auto v = test::allocatedVolume({40, 40, 20}, volume::ScalarType::Int16, {1, 1, 2}, {-19.5, -19.5, -19});
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) { return test::smoothSphere(p, {0, 0, 0}, 12, 1.5); });
    const auto path = dir / "sphere.nii.gz";
    REQUIRE(volume::writeVolume(v, path));
    return path;
}

std::string text(const plugin::Node& node, const std::string& key) { return test::propertyOf<std::string>(node, key); }

double real(const plugin::Node& node, const std::string& key) { return test::propertyOf<double>(node, key); }

/// A colour property (a Vec3 when read with node types, a list of 3 reals without).
plugin::Vec3 colour(const plugin::Node& node, const std::string& key) {
    const plugin::Value* v = node.property(key);
    REQUIRE(v);
    if (const auto* vec = std::get_if<plugin::Vec3>(v)) return *vec;
    const auto* list = std::get_if<std::vector<double>>(v);
    REQUIRE(list);
    REQUIRE(list->size() == 3);
    return {(*list)[0], (*list)[1], (*list)[2]};
}

bool visible(const plugin::Node& node) {
    const plugin::Value* v = node.property("visible");
    return !v || !std::holds_alternative<bool>(*v) || std::get<bool>(*v);
}

struct Window : test::PanelsWindow {
    Window() : PanelsWindow(1200, 850) {
        window.setErrorReporter([this](const QString& title, const QString& message) { errors << title + ": " + message; });
    }
    bool idle() { return !window.loading() && !window.surfaceJobsRunning() && !panels->running(); }
};

}  // namespace

TEST_CASE("Scene files: the volume and its isosurfaces are saved, reopened as layers and rendered", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    const auto volumePath = writeSphere(dir);
    const auto scenePath = dir / "session-scene.json";

    // The saved window's layers (meshes copied: they must come back identical).
    struct Saved {
        std::string name;
        double level;
        std::array<double, 3> colour;
        double opacity;
        geom::TriangleMesh mesh;
    };
    std::vector<Saved> saved;
    std::size_t pluginNodes = 0;
    {
        Window w;
        w.window.openPath(QString::fromStdString(volumePath.string()));
        REQUIRE(test::waitUntil([&] { return w.window.document().hasVolume() && w.idle() && w.window.document().surfaces().size() == 1; }));
        app::Document& document = w.window.document();
        // The default layer in red (for the render below), a second, inner one in translucent blue.
        app::SurfaceLayer first = document.surfaces().front();
        first.colour = {0.9, 0.1, 0.1};
        REQUIRE(document.replaceSurface(first));
        w.window.addSurface("Inner", 800, {0.2, 0.4, 0.9}, 0.4);
        REQUIRE(test::waitUntil([&] { return w.idle() && document.surfaces().size() == 2; }));

        // A primitive through the primitives panel (a small sphere inside the isosurfaces).
        QDockWidget* dock = w.panels->dockFor("primitives.primitive");
        REQUIRE(dock);
        dock->show();
        auto* form = w.panels->formFor("primitives.primitive");
        auto [kind, radius] = test::primitiveEditors(form);
        kind->setCurrentText("sphere");
        radius->setValue(3);
        auto* preview = dock->findChild<QPushButton*>("preview");
        REQUIRE(preview);
        preview->click();
        REQUIRE(test::waitUntil([&] { return !w.panels->running(); }));
        REQUIRE(w.errors.isEmpty());
        REQUIRE(w.panels->scene()->findByType("primitive").size() == 1);

        // One scene: the panels' scene is the document's, with the volume node and its two layers.
        CHECK(w.panels->scene() == &document.scene());
        CHECK(document.scene().findByType("volume").size() == 1);
        CHECK(document.scene().node(document.volumeNode()).children.size() == 2);
        const plugin::Scene before = document.scene().detachedCopy();
        pluginNodes = w.panels->scene()->size();
        w.panels->saveSceneDialog(QString::fromStdString(scenePath.string()));
        REQUIRE(w.errors.isEmpty());
        CHECK(*w.panels->scene() == before);  // saving changes nothing
        for (const auto& layer : document.surfaces()) saved.push_back({layer.name, layer.level, layer.colour, layer.opacity, *layer.mesh});
    }
    REQUIRE(saved.size() == 2);
    CHECK(saved[1].level == 800);
    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) {  // for isolab-view --snapshot
        std::error_code ec;
        std::filesystem::copy_file(scenePath, std::filesystem::path(shots) / "volume-scene.json",
                                   std::filesystem::copy_options::overwrite_existing, ec);
    }

    // The file: the plugins' primitive, and one volume node with a mesh child per layer.
    {
        auto file = plugin::loadScene(scenePath);
        REQUIRE(file);
        CHECK(file->findByType("primitive").size() == 1);
        const auto volumes = file->findByType("volume");
        REQUIRE(volumes.size() == 1);
        const plugin::Node& volume = file->node(volumes[0]);
        CHECK(volume.parent == file->rootId());
        CHECK(text(volume, "path") == std::filesystem::absolute(volumePath).lexically_normal().string());
        CHECK(text(volume, "series").empty());
        REQUIRE(volume.children.size() == 2);
        for (std::size_t i = 0; i < 2; ++i) {
            const plugin::Node& mesh = file->node(volume.children[i]);
            CAPTURE(i);
            CHECK(mesh.type == "mesh");
            CHECK(mesh.name == saved[i].name);
            CHECK(text(mesh, "source") == "isosurface");
            CHECK(text(mesh, "algorithm") == "isolab.isosurface");
            const auto parameters = nlohmann::json::parse(text(mesh, "parameters"));
            CHECK(parameters.at("level").get<double>() == saved[i].level);
            CHECK(parameters.at("smooth").get<int>() == 0);
            CHECK(parameters.at("decimate").get<double>() == 1);
            CHECK(visible(mesh));
            REQUIRE(mesh.mesh);
            CHECK(mesh.mesh->positions == saved[i].mesh.positions);
            CHECK(mesh.mesh->triangles == saved[i].mesh.triangles);
            const plugin::Value* ref = mesh.property("material");
            REQUIRE(ref);
            REQUIRE(std::holds_alternative<plugin::NodeRef>(*ref));
            const plugin::Node* material = file->find(std::get<plugin::NodeRef>(*ref).id);
            REQUIRE(material);
            CHECK(material->type == "material");
            const auto diffuse = colour(*material, "diffuse");
            for (std::size_t c = 0; c < 3; ++c) CHECK(diffuse[c] == Approx(app::linearFromDisplay(saved[i].colour[c])).margin(1e-12));
            CHECK(real(*material, "transparency") == Approx(1 - saved[i].opacity).margin(1e-12));
        }
        // Linear RGB: display red 0.9 is about 0.787 linear.
        const plugin::Node& red = file->node(std::get<plugin::NodeRef>(*file->node(volume.children[0]).property("material")).id);
        CHECK(colour(red, "diffuse")[0] == Approx(0.7874).margin(1e-3));
    }

    // Open Scene in a fresh window: the volume opens, the layers come back with the saved meshes.
    {
        Window w;
        REQUIRE(w.panels->openScene(scenePath.string()));
        REQUIRE(test::waitUntil([&] { return w.window.document().hasVolume() && w.idle() && w.window.document().surfaces().size() == 2; }));
        QTest::qWait(50);
        CHECK(w.errors.isEmpty());
        app::Document& document = w.window.document();
        CHECK(document.data().path == std::filesystem::absolute(volumePath).lexically_normal());
        REQUIRE(document.surfaces().size() == 2);
        for (std::size_t i = 0; i < 2; ++i) {
            const app::SurfaceLayer& layer = document.surfaces()[i];
            CAPTURE(i);
            CHECK(layer.name == saved[i].name);
            CHECK(layer.level == saved[i].level);
            for (std::size_t c = 0; c < 3; ++c) CHECK(layer.colour[c] == Approx(saved[i].colour[c]).margin(1e-9));
            CHECK(layer.opacity == Approx(saved[i].opacity).margin(1e-12));
            CHECK(layer.visible);
            CHECK(layer.post == app::SurfacePostProcessing{});
            REQUIRE(layer.mesh);
            CHECK(layer.mesh->positions == saved[i].mesh.positions);
            CHECK(layer.mesh->triangles == saved[i].mesh.triangles);
        }
        // The scene is the file's: the primitive, the volume node and its layers (drawn as the
        // window's surfaces, not as models); the 3-D view has one model, the primitive.
        const plugin::Scene& scene = *w.panels->scene();
        CHECK(scene.findByType("primitive").size() == 1);
        CHECK(scene.findByType("volume").size() == 1);
        CHECK(scene.findByType("mesh").size() == 2);
        CHECK(scene.size() == pluginNodes);
        CHECK(w.window.surfaceView()->modelIds().size() == 1);

        // Opening it again keeps the open volume (no load) and replaces the scene, one undo step.
        const auto* volumeBefore = &document.volume();
        app::SurfaceLayer changed = document.surfaces()[0];
        changed.colour = {0.1, 0.9, 0.1};
        REQUIRE(document.replaceSurface(changed));
        QUndoStack& undo = *w.window.undoStack();
        const int steps = undo.count();
        REQUIRE(w.panels->openScene(scenePath.string()));
        CHECK_FALSE(w.window.loading());
        CHECK(&document.volume() == volumeBefore);
        REQUIRE(document.surfaces().size() == 2);
        CHECK(document.surfaces()[1].mesh->positions == saved[1].mesh.positions);
        CHECK(document.surfaces()[0].colour[1] == Approx(saved[0].colour[1]).margin(1e-9));
        CHECK(undo.count() == steps + 1);
        undo.undo();
        QTest::qWait(20);
        REQUIRE(document.surfaces().size() == 2);
        CHECK(document.surfaces()[0].colour[1] == Approx(0.9).margin(1e-9));
        CHECK(w.errors.isEmpty());
    }

    // isolab-cli renders the file: the red isosurface at the centre (the primitive is inside it).
    {
        const auto png = dir / "scene.png";
        const auto cli = test::runProcess(ISOLAB_CLI, {"render", scenePath.string(), "-o", png.string(), "--width", "64", "--height", "48"},
                                          {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
        CAPTURE(cli.out, cli.err);
        REQUIRE(cli.status == 0);
        const QImage image(QString::fromStdString(png.string()));
        REQUIRE(image.size() == QSize(64, 48));
        const QRgb centre = image.pixel(32, 24);
        CAPTURE(qRed(centre), qGreen(centre), qBlue(centre));
        // Red under a white highlight (the layers' material has the 3-D view's specular term).
        CHECK(qRed(centre) > 100);
        CHECK(qRed(centre) > qGreen(centre) + 50);
        CHECK(qRed(centre) > qBlue(centre) + 50);
        CHECK(cli.err.find("is not drawn") == std::string::npos);  // the volume is drawn through its children
    }

    // isolab-view draws them too (next to isolab-cli; the test's Xvfb display gives it OpenGL).
    const auto viewer = std::filesystem::path(ISOLAB_CLI).parent_path() / "isolab-view";
    if (std::filesystem::exists(viewer)) {
        const auto png = dir / "view.png";
        const auto view = test::runProcess(viewer.string(), {scenePath.string(), "--snapshot", png.string(), "--width", "64", "--height", "48"},
                                           {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
        CAPTURE(view.out, view.err);
        REQUIRE(view.status == 0);
        const auto stats = nlohmann::json::parse(view.out);
        CHECK(stats.at("objects").get<int>() == 3);  // two isosurfaces and the primitive
        CHECK(view.err.find("volumes are not drawn") == std::string::npos);
        const QImage image(QString::fromStdString(png.string()));
        REQUIRE(image.size() == QSize(64, 48));
        const QRgb centre = image.pixel(32, 24);
        CAPTURE(qRed(centre), qGreen(centre), qBlue(centre));
        CHECK(qRed(centre) > qGreen(centre) + 50);
        CHECK(qRed(centre) > qBlue(centre) + 50);
    } else {
        WARN("isolab-view is not built: its check is skipped");
    }

    // A missing volume: refused with an error naming the path; nothing changes.
    {
        std::string json = test::readText(scenePath);
        const std::string absolute = std::filesystem::absolute(volumePath).lexically_normal().string();
        const std::string missing = (dir / "moved" / "sphere.nii.gz").string();
        const auto at = json.find(absolute);
        REQUIRE(at != std::string::npos);
        json.replace(at, absolute.size(), missing);
        const auto brokenPath = dir / "broken-scene.json";
        {
            std::ofstream out(brokenPath);
            out << json;
        }
        Window w;
        const auto refused = w.panels->openScene(brokenPath.string());
        REQUIRE_FALSE(refused);
        CHECK_THAT(refused.errorText(), Catch::Contains(missing) && Catch::Contains("does not exist"));
        QTest::qWait(50);
        CHECK_FALSE(w.window.loading());
        CHECK_FALSE(w.window.document().hasVolume());
        CHECK(w.panels->scene()->size() == 1);  // the empty scene: just its root
        CHECK(w.window.surfaceView()->modelIds().empty());
    }
}

TEST_CASE("Document: the volume and its layers are nodes of the one scene, every edit of either shows in the other", "[app]") {
    app::Document document;
    plugin::Scene& scene = document.scene();
    // A plugin node before any volume: it stays when volumes come and go.
    plugin::NodeTree ball = plugin::singleNode("primitive", "ball", {{"shape", std::string("sphere")}});
    scene.assignIds(ball);
    const NodeId ballId = ball.nodes[0].id;
    REQUIRE(scene.insertTree(std::move(ball), scene.rootId()));
    CHECK(document.volumeNode() == plugin::kNoNode);
    CHECK(document.addSurface(app::SurfaceLayer{}) == 0);  // no volume: no layer

    auto allocated = volume::Volume::allocate({4, 4, 4}, volume::ScalarType::Int16);
    REQUIRE(allocated);
    app::LoadedData data;
    data.loaded.volume = std::move(*allocated);
    data.path = "/data/ct.nrrd";
    int surfacesSignals = 0;
    QObject::connect(&document, &app::Document::surfacesChanged, [&] { ++surfacesSignals; });
    document.setVolume(data);
    const NodeId volumeId = document.volumeNode();
    REQUIRE(volumeId != plugin::kNoNode);
    CHECK(scene.node(volumeId).parent == scene.rootId());
    CHECK(text(scene.node(volumeId), "path") == "/data/ct.nrrd");
    CHECK(document.volumeNodeMatches(scene.node(volumeId)));
    CHECK(scene.contains(ballId));

    auto mesh = std::make_shared<geom::TriangleMesh>();
    mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh->triangles = {{0, 1, 2}};
    app::SurfaceLayer bone;
    bone.name = "Bone";
    bone.level = 300;
    bone.colour = {0.9, 0.85, 0.7};
    bone.opacity = 0.25;
    bone.visible = false;
    bone.post = {3, 0.5, true};
    bone.mesh = mesh;
    surfacesSignals = 0;
    const int boneId = document.addSurface(bone);
    CHECK(surfacesSignals == 1);  // one signal for the layer and its material
    REQUIRE(boneId > 0);
    // The layer is a mesh child of the volume node with its own material child.
    const plugin::Node& node = scene.node(static_cast<NodeId>(boneId));
    CHECK(node.parent == volumeId);
    CHECK(app::isLayerNode(scene, node.id));
    CHECK_FALSE(app::isLayerNode(scene, ballId));
    CHECK(text(node, "source") == "isosurface");
    CHECK(text(node, "algorithm") == app::kIsosurfaceAlgorithm);
    CHECK(node.mesh == mesh);
    const NodeId materialId = std::get<plugin::NodeRef>(*node.property("material")).id;
    CHECK(scene.node(materialId).parent == node.id);
    CHECK(colour(scene.node(materialId), "diffuse")[0] == Approx(app::linearFromDisplay(0.9)).margin(1e-15));
    REQUIRE(plugin::checkScene(scene));

    // Read back from the node: the same layer.
    REQUIRE(document.surfaces().size() == 1);
    const app::SurfaceLayer& layer = document.surfaces()[0];
    CHECK(layer.id == boneId);
    CHECK(layer.name == "Bone");
    CHECK(layer.level == 300);
    CHECK(layer.post == app::SurfacePostProcessing{3, 0.5, true});
    CHECK_FALSE(layer.visible);
    CHECK(layer.opacity == Approx(0.25).margin(1e-12));
    for (std::size_t c = 0; c < 3; ++c) CHECK(layer.colour[c] == Approx(bone.colour[c]).margin(1e-12));
    CHECK(layer.mesh == mesh);

    // A layer edit changes the nodes; a scene edit (the Scene dock's rename) changes the layer.
    app::SurfaceLayer edited = layer;
    edited.colour = {0.1, 0.2, 0.3};
    edited.level = 250;
    REQUIRE(document.replaceSurface(edited));
    CHECK(colour(scene.node(materialId), "diffuse")[2] == Approx(app::linearFromDisplay(0.3)).margin(1e-15));
    CHECK(nlohmann::json::parse(text(scene.node(node.id), "parameters")).at("level").get<double>() == 250);
    plugin::UndoStack undo(scene);
    REQUIRE(undo.push(std::make_unique<plugin::RenameNodeCommand>(node.id, "Cortex")));
    CHECK(document.surfaces()[0].name == "Cortex");
    // Removing the node through the scene removes the layer; undo brings it back with its id.
    REQUIRE(undo.push(std::make_unique<plugin::RemoveNodeCommand>(node.id)));
    CHECK(document.surfaces().empty());
    REQUIRE(undo.undo());
    REQUIRE(document.surfaces().size() == 1);
    CHECK(document.surfaces()[0].id == boneId);
    // Removing through the document: its index among the volume's children, for undo.
    const auto removed = document.removeSurface(boneId);
    REQUIRE(removed);
    CHECK(removed->second == 0);
    CHECK_FALSE(scene.contains(static_cast<NodeId>(boneId)));
    CHECK_FALSE(scene.contains(materialId));
    CHECK(document.addSurface(removed->first, removed->second) == boneId);

    // A bad parameters text is refused naming the node.
    REQUIRE(scene.setProperty(node.id, "parameters", plugin::Value(std::string("{\"level\": \"high\"}"))));
    auto bad = app::layerFromNode(scene, node.id);
    REQUIRE_FALSE(bad);
    CHECK_THAT(bad.errorText(), Catch::Contains("(node " + std::to_string(node.id) + ")") && Catch::Contains("level"));

    // Another volume replaces the volume node and its layers; the plugin node stays.
    data.path = "/data/mr.nrrd";
    document.setVolume(data);
    CHECK(document.surfaces().empty());
    CHECK_FALSE(scene.contains(static_cast<NodeId>(boneId)));
    CHECK(scene.contains(ballId));
    REQUIRE(app::documentVolumeNodes(scene).size() == 1);
    CHECK(text(scene.node(document.volumeNode()), "path") == "/data/mr.nrrd");
}
