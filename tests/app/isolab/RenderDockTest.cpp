// The render dock: the current scene ray traced from the 3-D view's camera beside the VTK view.
// The scene assembly runs headless; the [.gui] cases (run by "SliceView: widget tests pass under
// Xvfb") drive the main window with the ray tracer's scene renderer from the build's plugin folder.
#include <catch2/catch.hpp>

#include <QAction>
#include <QImage>
#include <QPushButton>
#include <QSignalSpy>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "TestSupport.h"
#include "core/SceneDocument.h"
#include "isolab/plugin/SceneQuery.h"
#include "window/MainWindow.h"
#include "docks/PluginPanels.h"
#include "docks/RenderDock.h"
#include "isolab/plugin/Parameter.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/Registry.h"
#include "isolab/volume/VolumeIO.h"
#include "views/SurfaceView.h"

using namespace isolab;
using app::RenderDock;

namespace {

/// Two spheres (1000 inside, 0 outside) in 0.8 × 0.9 × 2.5 mm voxels: a large one (r 13 mm at
/// (−4, −2, −6) LPS mm) and a small one (r 6 mm at (14, 0, 18), patient left and superior), so
/// that a mirrored or flipped render cannot match the 3-D view.
std::filesystem::path writeTwoSpheres(const test::TempDir& dir) {
    auto v = test::allocatedVolume({64, 60, 24}, volume::ScalarType::Int16, {0.8, 0.9, 2.5}, {-25.2, -26.55, -28.75});
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) {
        return std::max(test::smoothSphere(p, {-4, -2, -6}, 13, 1.5), test::smoothSphere(p, {14, 0, 18}, 6, 1.5));
    });
    const auto path = dir / "spheres.nii.gz";
    REQUIRE(volume::writeVolume(v, path));
    return path;
}

using Window = test::OpenWindow;

std::shared_ptr<const geom::TriangleMesh> triangle(double x) {
    auto mesh = std::make_shared<geom::TriangleMesh>();
    const float f = static_cast<float>(x);
    mesh->positions = {{f, 0, 0}, {f + 1, 0, 0}, {f, 1, 0}};
    mesh->triangles = {{0, 1, 2}};
    return mesh;
}

plugin::Vec3 vec3Of(const plugin::Node& node, const std::string& key) { return test::propertyOf<plugin::Vec3>(node, key); }

double realOf(const plugin::Node& node, const std::string& key) { return test::propertyOf<double>(node, key); }

double srgbToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

/// The 3-D view's coverage: pixels that differ from the background, a vertical gradient (VTK's
/// gradient background) between the colours of the top-right and bottom-right corners, which the
/// surfaces here never cover.
std::vector<bool> vtkMask(const QImage& view) {
    const QImage image = view.convertToFormat(QImage::Format_RGB32);
    const int w = image.width(), h = image.height();
    const QRgb top = image.pixel(w - 1, 0), bottom = image.pixel(w - 1, h - 1);
    std::vector<bool> mask(static_cast<std::size_t>(w * h));
    for (int y = 0; y < h; ++y) {
        const double t = h > 1 ? double(y) / (h - 1) : 0;
        const double bg[3] = {qRed(top) + t * (qRed(bottom) - qRed(top)), qGreen(top) + t * (qGreen(bottom) - qGreen(top)),
                              qBlue(top) + t * (qBlue(bottom) - qBlue(top))};
        for (int x = 0; x < w; ++x) {
            const QRgb p = image.pixel(x, y);
            const double d = std::abs(qRed(p) - bg[0]) + std::abs(qGreen(p) - bg[1]) + std::abs(qBlue(p) - bg[2]);
            mask[static_cast<std::size_t>(y * w + x)] = d > 30;
        }
    }
    return mask;
}

/// The render's coverage: alpha 255 where a ray hit something.
std::vector<bool> renderMask(const QImage& render) {
    const QImage image = render.convertToFormat(QImage::Format_RGBA8888);
    std::vector<bool> mask(static_cast<std::size_t>(image.width() * image.height()));
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) mask[static_cast<std::size_t>(y * image.width() + x)] = qAlpha(image.pixel(x, y)) > 127;
    return mask;
}

struct MaskComparison {
    long covered = 0;      ///< pixels the render covers
    long mismatched = 0;   ///< pixels away from the render's silhouette where the masks differ
};

/// Compares the masks except within @p band pixels of the render's silhouette and in the
/// orientation marker's corner of the 3-D view (the bottom-left 30 % × 30 %).
MaskComparison compareMasks(const std::vector<bool>& render, const std::vector<bool>& vtk, int width, int height, int band) {
    MaskComparison out;
    auto at = [&](const std::vector<bool>& m, int x, int y) { return m[static_cast<std::size_t>(y * width + x)]; };
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            out.covered += at(render, x, y);
            if (x < width * 3 / 10 + 2 && y > height * 7 / 10 - 2) continue;
            bool edge = false;
            for (int dy = -band; dy <= band && !edge; ++dy)
                for (int dx = -band; dx <= band && !edge; ++dx) {
                    const int xx = std::clamp(x + dx, 0, width - 1), yy = std::clamp(y + dy, 0, height - 1);
                    edge = at(render, xx, yy) != at(render, x, y);
                }
            if (!edge && at(render, x, y) != at(vtk, x, y)) ++out.mismatched;
        }
    return out;
}

}  // namespace

TEST_CASE("assembleRenderScene: the document's scene as it is, meshes without a material in the 3-D view's colours", "[app][render]") {
    // The document's scene: a volume node with three isosurface layers (SceneDocument.h), the
    // panels' models: a primitive sphere with its material, a light, an empty mesh.
    plugin::Scene models;
    plugin::NodeTree volume = app::volumeNodeTree("ct", "/data/ct.nrrd", "", 0);
    models.assignIds(volume);
    const plugin::NodeId volumeId = volume.nodes[0].id;
    REQUIRE(models.insertTree(volume, models.rootId()));
    const auto fresh = [&models] { return app::reserveNodeId(models); };
    std::vector<app::SurfaceLayer> layers(3);
    layers[0].name = "Bone";
    layers[0].colour = {0.9, 0.8, 0.5};
    layers[0].mesh = triangle(0);
    layers[1].name = "Skin";
    layers[1].colour = {0.2, 0.6, 1.0};
    layers[1].opacity = 0.25;
    layers[1].mesh = triangle(5);
    layers[2].name = "Hidden";
    layers[2].visible = false;
    layers[2].mesh = triangle(9);
    for (auto& layer : layers) {
        layer.id = static_cast<int>(fresh());
        REQUIRE(models.insertTree(app::layerTree(layer, fresh()), volumeId));
    }
    plugin::NodeTree material = plugin::singleNode("material", "Red", {{"diffuse", plugin::Vec3{1, 0, 0}}});
    models.assignIds(material);
    const plugin::NodeId redId = material.nodes[0].id;
    REQUIRE(models.insertTree(material, models.rootId()));
    plugin::NodeTree ball = plugin::singleNode("primitive", "Ball", {{"shape", std::string("sphere")}, {"radius", 3.0}, {"material", plugin::NodeRef{redId}}});
    models.assignIds(ball);
    REQUIRE(models.insertTree(ball, models.rootId()));
    plugin::NodeTree light = plugin::singleNode("light", "Lamp", {{"position", plugin::Vec3{0, -100, 0}}});
    models.assignIds(light);
    REQUIRE(models.insertTree(light, models.rootId()));
    plugin::NodeTree empty = plugin::singleNode("mesh", "Empty", {}, std::make_shared<geom::TriangleMesh>());
    models.assignIds(empty);
    const plugin::NodeId emptyId = empty.nodes[0].id;
    REQUIRE(models.insertTree(empty, models.rootId()));

    auto assembled = app::assembleRenderScene(models);
    REQUIRE(assembled);
    const plugin::Scene& scene = *assembled;

    // Every node is kept as it is (ids, properties), so the ray tracer draws the exact sphere and
    // the layers with their own materials; the empty mesh is hidden.
    for (plugin::NodeId id : models.nodeIds()) {
        REQUIRE(scene.contains(id));
        CHECK(scene.node(id).type == models.node(id).type);
        if (id != emptyId) CHECK(scene.node(id).properties == models.node(id).properties);
    }
    CHECK(scene.size() == models.size());
    CHECK(std::get<bool>(*scene.node(emptyId).property("visible")) == false);
    // What the ray tracer draws: the two visible layers in their colours and opacities, the ball.
    std::vector<std::string> drawn;
    REQUIRE(plugin::walkScene(scene, [&](const plugin::SceneItem& item) {
        if (!item.node.mesh && item.node.type != "primitive") return Status(Ok{});
        drawn.push_back(item.node.name);
        REQUIRE(item.material);
        if (item.node.type == "mesh") {
            const app::SurfaceLayer& layer = item.node.name == "Bone" ? layers[0] : layers[1];
            CHECK(item.node.mesh.get() == layer.mesh.get());
            const plugin::Vec3 diffuse = vec3Of(*item.material, "diffuse");
            for (int c = 0; c < 3; ++c) CHECK(diffuse[c] == Approx(srgbToLinear(layer.colour[c])));
            CHECK(realOf(*item.material, "transparency") == Approx(1 - layer.opacity));
        }
        return Status(Ok{});
    }));
    CHECK(drawn == std::vector<std::string>{"Bone", "Skin", "Ball"});
    // The source scene is untouched.
    CHECK_FALSE(models.node(emptyId).property("visible"));

    // A model without a material renders in the colour the 3-D view draws it in; its CSG operands
    // (children without a material of their own) follow it.
    plugin::NodeTree csg = plugin::singleNode("csg", "cut", {{"operation", std::string("difference")}}, layers.front().mesh);
    csg.nodes.push_back(plugin::singleNode("mesh", "operand", {}, layers.front().mesh).nodes[0]);
    csg.nodes[0].children = {7};
    csg.nodes[1].id = 7;
    csg.nodes[1].parent = 0;
    models.assignIds(csg);
    const plugin::NodeId csgId = csg.nodes[0].id, operandId = csg.nodes[1].id;
    REQUIRE(models.insertTree(csg, models.rootId()));
    auto coloured = app::assembleRenderScene(models);
    REQUIRE(coloured);
    const auto* ref = coloured->node(csgId).property("material");
    REQUIRE(ref);
    const plugin::Node& colour = coloured->node(std::get<plugin::NodeRef>(*ref).id);
    CHECK(colour.type == "material");
    const auto shown = app::modelColour(csgId);
    const auto diffuse = std::get<plugin::Vec3>(*colour.property("diffuse"));
    for (int k = 0; k < 3; ++k) {
        const double c = shown[static_cast<std::size_t>(k)];
        const double linear = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
        CHECK(diffuse[static_cast<std::size_t>(k)] == Approx(linear));
    }
    CHECK_FALSE(coloured->node(operandId).property("material"));  // inherits the CSG node's
    CHECK(coloured->node(csgId).properties.size() == models.node(csgId).properties.size() + 1);
}

TEST_CASE("renderViewFromCamera: the VTK camera's position, focal point, view-up and vertical angle", "[app][render]") {
    app::CameraState camera;
    camera.position = {1, -200, 3};
    camera.focalPoint = {1, 2, 3};
    camera.viewUp = {0, 0, 1};
    camera.viewAngleDegrees = 42;
    camera.valid = true;
    const plugin::RenderView view = app::renderViewFromCamera(camera);
    CHECK(view.position == plugin::Vec3{1, -200, 3});
    CHECK(view.target == plugin::Vec3{1, 2, 3});
    CHECK(view.up == plugin::Vec3{0, 0, 1});
    CHECK(view.verticalFovDegrees == 42);
}

TEST_CASE("RenderDock: Compare ray traces the 3-D view beside it, the render's coverage is the VTK view's", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);  // before the shared plugin host loads
    test::guiApplication();
    test::TempDir dir;
    Window w(writeTwoSpheres(dir));
    RenderDock* dock = w.window.renderDock();
    REQUIRE(dock);
    REQUIRE(dock->hasRenderer());
    CHECK(dock->rendererId() == "raytracer.whitted");
    CHECK_FALSE(dock->isVisible());

    std::vector<QRect> tiles;
    QObject::connect(dock, &RenderDock::tileShown, [&](const QRect& r) { tiles.push_back(r); });
    QSignalSpy finished(dock, &RenderDock::renderFinished);
    w.window.compareRender();
    REQUIRE(test::waitUntil([&] { return finished.count() > 0; }, 120000));
    REQUIRE(finished.front().front().toBool());
    INFO(dock->statusText().toStdString());

    // Side by side: the 1×1 3-D layout, the dock docked left of the view.
    app::SurfaceView* view = w.window.surfaceView();
    CHECK(w.window.layoutMode() == app::ViewLayout::Single);
    CHECK(w.window.focusView() == 3);
    REQUIRE(dock->isVisible());
    CHECK_FALSE(dock->isFloating());
    const QRect dockRect(dock->mapTo(&w.window, QPoint(0, 0)), dock->size());
    const QRect viewRect(view->mapTo(&w.window, QPoint(0, 0)), view->size());
    CHECK(dockRect.right() < viewRect.left());
    CHECK(std::abs(dockRect.width() - viewRect.width()) < viewRect.width() / 5);

    // The render has the view's pixel size and camera.
    const QImage render = dock->image();
    const QImage vtk = view->grabImage();
    REQUIRE_FALSE(render.isNull());
    REQUIRE(render.size() == vtk.size());
    CHECK(dock->preview() == render);
    CHECK(dock->lastRays() >= static_cast<std::uint64_t>(render.width()) * static_cast<std::uint64_t>(render.height()));
    CHECK(dock->statusText().contains(QStringLiteral("rays")));

    // The tiles covered the image exactly once.
    long tileArea = 0;
    QImage covered(render.size(), QImage::Format_Grayscale8);
    covered.fill(0);
    for (const QRect& r : tiles) {
        tileArea += static_cast<long>(r.width()) * r.height();
        for (int y = r.top(); y <= r.bottom(); ++y)
            for (int x = r.left(); x <= r.right(); ++x) covered.setPixel(x, y, 255);
    }
    CHECK(tiles.size() > 1);
    CHECK(tileArea == static_cast<long>(render.width()) * render.height());
    long uncovered = 0;
    for (int y = 0; y < covered.height(); ++y)
        for (int x = 0; x < covered.width(); ++x) uncovered += qGray(covered.pixel(x, y)) == 0;
    CHECK(uncovered == 0);

    // Scan conversion and ray tracing of the same mesh from the same camera cover the same pixels
    // but at the silhouettes; both spheres are there (a mirrored view would miss the small one).
    if (const char* dump = std::getenv("ISOLAB_RENDER_TEST_DUMP")) {  // for a look at the images
        render.save(QString::fromUtf8(dump) + QStringLiteral("-render.png"));
        vtk.save(QString::fromUtf8(dump) + QStringLiteral("-vtk.png"));
        w.window.captureWindow().save(QString::fromUtf8(dump) + QStringLiteral("-window.png"));
    }
    const auto rt = renderMask(render);
    const auto gl = vtkMask(vtk);
    const MaskComparison cmp = compareMasks(rt, gl, render.width(), render.height(), 2);
    CAPTURE(cmp.covered, cmp.mismatched, render.width(), render.height());
    CHECK(cmp.covered > static_cast<long>(render.width()) * render.height() / 20);
    CHECK(cmp.mismatched <= cmp.covered / 1000);  // measured: 11 of 93001 (Mesa llvmpipe under Xvfb)
    // A mirrored render would not match: the small sphere is off-centre.
    std::vector<bool> mirrored(rt.size());
    for (int y = 0; y < render.height(); ++y)
        for (int x = 0; x < render.width(); ++x)
            mirrored[static_cast<std::size_t>(y * render.width() + x)] = rt[static_cast<std::size_t>(y * render.width() + render.width() - 1 - x)];
    CHECK(compareMasks(mirrored, gl, render.width(), render.height(), 2).mismatched > cmp.covered / 50);

    // Save PNG writes the image (atomically: nothing else is left in the folder).
    const QString png = QString::fromStdString((dir / "render.png").string());
    REQUIRE(dock->saveImage(png));
    CHECK(QImage(png).convertToFormat(QImage::Format_RGBA8888) == render.convertToFormat(QImage::Format_RGBA8888));
    CHECK_FALSE(dock->saveImage(QString::fromStdString((dir / "missing" / "render.png").string())));

    // Export scene: isolab-cli render draws the same objects with the same shading (GUI/CLI
    // parity); only the background differs (the CLI's is black).
    const auto exported = dir / "scene.json";
    REQUIRE(dock->exportScene(QString::fromStdString(exported.string())));
    const auto cliPng = dir / "cli.png";
    const auto cli = test::runProcess(ISOLAB_CLI, {"render", exported.string(), "-o", cliPng.string(), "--width",
                                                   std::to_string(render.width()), "--height", std::to_string(render.height())},
                                      {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
    CAPTURE(cli.out, cli.err);
    REQUIRE(cli.status == 0);
    const QImage cliImage = QImage(QString::fromStdString(cliPng.string())).convertToFormat(QImage::Format_RGBA8888);
    REQUIRE(cliImage.size() == render.size());
    const QImage rgba = render.convertToFormat(QImage::Format_RGBA8888);
    long objectPixels = 0, differing = 0;
    for (int y = 0; y < rgba.height(); ++y)
        for (int x = 0; x < rgba.width(); ++x) {
            const QRgb a = rgba.pixel(x, y), b = cliImage.pixel(x, y);
            if (qAlpha(a) != 255) continue;
            ++objectPixels;
            differing += qRed(a) != qRed(b) || qGreen(a) != qGreen(b) || qBlue(a) != qBlue(b);
        }
    CHECK(objectPixels == cmp.covered);
    CHECK(differing == 0);
}

TEST_CASE("RenderDock: a panel's torus is traced exactly where the 3-D view draws its triangles", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    app::MainWindow window;
    test::showWindow(window);
    app::PluginPanels* panels = window.pluginPanels();
    panels->setErrorReporter([](const QString& title, const QString& text) { FAIL((title + ": " + text).toStdString()); });
    plugin::ParameterValues values;
    values.set("kind", std::string("torus"));
    values.set("major", 20.0);
    values.set("minor", 5.0);
    REQUIRE(panels->run("primitives.primitive", values));
    const plugin::Scene& models = *panels->scene();
    REQUIRE(models.findByType("primitive").size() == 1);

    // The render's scene keeps the primitive node: the ray tracer draws the exact torus.
    RenderDock* dock = window.renderDock();
    auto scene = dock->currentScene();
    REQUIRE(scene);
    REQUIRE(scene->findByType("primitive").size() == 1);
    const plugin::Node& torus = scene->node(scene->findByType("primitive").front());
    REQUIRE(torus.property("shape"));
    CHECK(std::get<std::string>(*torus.property("shape")) == "torus");

    window.setLayoutMode(app::ViewLayout::Single, 3);
    QTest::qWait(50);
    dock->show();
    QSignalSpy finished(dock, &RenderDock::renderFinished);
    REQUIRE(dock->startRender());
    REQUIRE(test::waitUntil([&] { return finished.count() > 0; }, 120000));
    REQUIRE(finished.front().front().toBool());
    const QImage render = dock->image();
    const QImage vtk = window.surfaceView()->grabImage();
    REQUIRE(render.size() == vtk.size());
    const MaskComparison cmp = compareMasks(renderMask(render), vtkMask(vtk), render.width(), render.height(), 2);
    CAPTURE(cmp.covered, cmp.mismatched);
    CHECK(cmp.covered > static_cast<long>(render.width()) * render.height() / 50);
    CHECK(cmp.mismatched <= cmp.covered / 1000);
}

TEST_CASE("RenderDock: Cancel leaves the previous image and the document unchanged", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::TempDir dir;
    Window w(writeTwoSpheres(dir));
    RenderDock* dock = w.window.renderDock();
    REQUIRE(dock->hasRenderer());
    dock->show();
    dock->setRenderSize(120, 90);
    dock->setSamplesPerAxis(1);
    QSignalSpy finished(dock, &RenderDock::renderFinished);
    REQUIRE(dock->startRender());
    REQUIRE(test::waitUntil([&] { return finished.count() == 1; }, 60000));
    REQUIRE(finished.takeFirst().front().toBool());
    const QImage previous = dock->image();
    REQUIRE(previous.size() == QSize(120, 90));
    const std::vector<app::SurfaceLayer> layersBefore = w.window.document().surfaces();

    // Cancelled in its first tile: the tiles shown meanwhile go, the previous image comes back.
    dock->setRenderSize(400, 300);
    dock->setSamplesPerAxis(4);
    int tilesAfterCancel = 0;
    bool cancelled = false;
    QObject::connect(dock, &RenderDock::tileShown, [&](const QRect&) {
        if (cancelled) {
            ++tilesAfterCancel;
            return;
        }
        cancelled = true;
        CHECK(dock->preview().size() == QSize(400, 300));
        dock->cancelRender();
    });
    REQUIRE(dock->startRender());
    CHECK(dock->rendering());
    REQUIRE(test::waitUntil([&] { return finished.count() == 1; }, 60000));
    CHECK(cancelled);
    CHECK_FALSE(finished.takeFirst().front().toBool());
    CHECK_FALSE(dock->rendering());
    QTest::qWait(300);  // whatever the stopped render still posts is dropped
    CHECK(tilesAfterCancel == 0);
    CHECK(finished.isEmpty());
    CHECK(dock->image() == previous);
    CHECK(dock->preview() == previous);
    CHECK(dock->statusText().contains(QStringLiteral("cancelled")));

    // Cancelled before any event is handled: the same.
    REQUIRE(dock->startRender());
    dock->cancelRender();
    CHECK(finished.count() == 1);
    QTest::qWait(300);
    CHECK(finished.count() == 1);
    CHECK(dock->image() == previous);
    CHECK(dock->preview() == previous);

    const auto& layersAfter = w.window.document().surfaces();
    REQUIRE(layersAfter.size() == layersBefore.size());
    for (std::size_t i = 0; i < layersAfter.size(); ++i) {
        CHECK(layersAfter[i].id == layersBefore[i].id);
        CHECK(layersAfter[i].mesh == layersBefore[i].mesh);
        CHECK(layersAfter[i].colour == layersBefore[i].colour);
        CHECK(layersAfter[i].opacity == layersBefore[i].opacity);
        CHECK(layersAfter[i].level == layersBefore[i].level);
    }

    // The render button works again afterwards.
    auto* button = dock->findChild<QPushButton*>(QStringLiteral("render"));
    REQUIRE(button);
    CHECK(button->isEnabled());

    // Closing the window while a render runs stops it (the worker is joined, nothing is left behind).
    REQUIRE(dock->startRender());
    QTest::qWait(20);
}

TEST_CASE("RenderDock: no renderer and a failing render show in the dock", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    app::Document document;
    app::SurfaceView view;
    view.resize(200, 150);

    // Nothing loaded: the controls say why and Render does nothing.
    plugin::Registry empty;
    {
        RenderDock dock(document, &view, empty);
        CHECK_FALSE(dock.hasRenderer());
        CHECK_FALSE(dock.renderAction()->isEnabled());
        auto* button = dock.findChild<QPushButton*>(QStringLiteral("render"));
        REQUIRE(button);
        CHECK_FALSE(button->isEnabled());
        CHECK(dock.statusText().contains(QStringLiteral("No loaded plugin offers a scene renderer")));
        CHECK_FALSE(dock.startRender());
        CHECK(dock.image().isNull());
    }

    // The ray tracer refuses a mesh whose material is not in the scene: the message is shown,
    // nothing crashes, no image.
    plugin::PluginHost& host = plugin::sharedPluginHost();
    host.loadDefaultPlugins();
    REQUIRE(host.registry().sceneRenderer("raytracer.whitted"));
    plugin::Scene& models = document.scene();  // the one scene the dock renders
    plugin::NodeTree bad = plugin::singleNode("mesh", "Orphan", {{"material", plugin::NodeRef{999}}}, triangle(0));
    models.assignIds(bad);
    REQUIRE(models.insertTree(bad, models.rootId()));
    RenderDock dock(document, &view, host.registry());
    REQUIRE(dock.setRenderer("raytracer.whitted"));
    dock.setRenderSize(64, 48);
    QSignalSpy finished(&dock, &RenderDock::renderFinished);
    REQUIRE(dock.startRender());
    REQUIRE(test::waitUntil([&] { return finished.count() == 1; }, 60000));
    CHECK_FALSE(finished.front().front().toBool());
    CAPTURE(dock.statusText().toStdString());
    CHECK(dock.statusText().contains(QStringLiteral("The render failed")));
    CHECK(dock.statusText().contains(QStringLiteral("999")));
    CHECK(dock.image().isNull());
}

// Not a test: makes the user guide's picture (docs/screenshots/render-dock.png) when
// ISOLAB_DOCS_DATA names a volume and ISOLAB_DOCS_OUT the PNG:
//   xvfb-run -a -s '-screen 0 1280x1024x24' test_app '[.docs]'
TEST_CASE("RenderDock: the user guide's side-by-side picture", "[.docs]") {
    const char* data = std::getenv("ISOLAB_DOCS_DATA");
    const char* out = std::getenv("ISOLAB_DOCS_OUT");
    if (!data || !out) {
        WARN("ISOLAB_DOCS_DATA and ISOLAB_DOCS_OUT are not set: nothing to do");
        return;
    }
    test::guiApplication();
    Window w(data);
    RenderDock* dock = w.window.renderDock();
    REQUIRE(dock->hasRenderer());
    dock->setSamplesPerAxis(2);
    QSignalSpy finished(dock, &RenderDock::renderFinished);
    w.window.compareRender();
    REQUIRE(test::waitUntil([&] { return finished.count() > 0; }, 300000));
    REQUIRE(finished.front().front().toBool());
    QTest::qWait(100);
    REQUIRE(w.window.captureWindow().save(QString::fromUtf8(out)));
}
