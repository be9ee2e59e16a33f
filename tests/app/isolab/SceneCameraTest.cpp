// Cameras as scene nodes (issue 11, part 1; [.gui], run by "SliceView: widget tests pass under
// Xvfb"): Render > Add Camera from View records the 3-D view's camera as a camera node (one undo
// step); Look Through Scene Camera gives the view that camera back; a saved scene renders from it
// with isolab-cli render, the sphere in the middle of the image.
#include <catch2/catch.hpp>

#include <QImage>
#include <QUndoStack>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TempDir.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/Primitives.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneQuery.h"
#include "views/SurfaceView.h"

using namespace isolab;

TEST_CASE("Scene cameras: the 3-D view's camera as a node, undoable, looked through, rendered from by isolab-cli", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::TempDir dir;
    const auto path = test::writeSphereVolume(dir.path());  // radius 15 at (5, -4, 6)
    test::PanelsWindow w;
    w.window.openPath(QString::fromStdString(path.string()));
    REQUIRE(test::waitUntil([&] { return w.window.document().hasVolume() && !w.window.loading() && !w.window.surfaceJobsRunning(); }));
    const plugin::Scene& scene = w.window.document().scene();
    CHECK_FALSE(w.window.lookThroughSceneCamera());  // none yet: a message, nothing changes

    // A view from the front-left, looking at the sphere's centre.
    app::SurfaceView* view = w.window.surfaceView();
    app::CameraState camera = view->camera();
    camera.position = {-150, -250, 60};
    camera.focalPoint = {5, -4, 6};
    camera.viewUp = {0, 0, 1};
    camera.viewAngleDegrees = 25;
    view->setCamera(camera);
    const app::CameraState set = view->camera();
    QUndoStack& undo = *w.window.undoStack();
    const int steps = undo.count();
    REQUIRE(w.window.addCameraFromView());
    CHECK(undo.count() == steps + 1);
    const auto cameras = scene.findByType("camera");
    REQUIRE(cameras.size() == 1);
    const plugin::Node& node = scene.node(cameras[0]);
    CHECK(*plugin::vec3Property(node, "position", {}) == plugin::Vec3{set.position.x, set.position.y, set.position.z});
    CHECK(*plugin::vec3Property(node, "target", {}) == plugin::Vec3{set.focalPoint.x, set.focalPoint.y, set.focalPoint.z});
    CHECK(*plugin::realProperty(node, "fov", 0) == Approx(25));
    undo.undo();
    CHECK(scene.findByType("camera").empty());
    undo.redo();
    REQUIRE(scene.findByType("camera").size() == 1);

    // Turn the view away, then look through the node again.
    app::CameraState away = view->camera();
    away.position = {300, 300, 300};
    away.viewAngleDegrees = 40;
    view->setCamera(away);
    REQUIRE(w.window.lookThroughSceneCamera());
    const app::CameraState back = view->camera();
    CHECK(geom::norm(back.position - set.position) < 1e-6);
    CHECK(geom::norm(back.focalPoint - set.focalPoint) < 1e-6);
    CHECK(back.viewAngleDegrees == Approx(25));

    // Saved, the scene renders from its camera node: the sphere's isosurface fills the centre.
    const auto scenePath = dir / "camera-scene.json";
    REQUIRE(w.panels->saveScene(scenePath.string()));
    const auto png = dir / "render.png";
    const std::vector<std::string> args{"render", scenePath.string(), "-o", png.string(), "--width", "64", "--height", "48"};
    const auto cli = test::runProcess(ISOLAB_CLI, args, {{"ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR}});
    CAPTURE(cli.out, cli.err);
    REQUIRE(cli.status == 0);
    const QImage image(QString::fromStdString(png.string()));
    REQUIRE(image.size() == QSize(64, 48));
    // The surface (a light material) in the middle; the corner misses it (a 15 mm sphere seen at 25
    // degrees from 300 mm covers about a third of the height) and shows the dark background.
    const QRgb centre = image.pixel(32, 24), corner = image.pixel(1, 1);
    CAPTURE(qGray(centre), qGray(corner));
    CHECK(qGray(centre) > qGray(corner) + 60);
    // From this camera the sphere subtends asin(15 / 295.7) = 2.91 degrees of the 25 degree view: a
    // disc of tan(2.91°) / tan(12.5°) x 24 = 5.5 pixels radius, about 95 pixels (framing the
    // scene instead would fill the image).
    int covered = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if (qGray(image.pixel(x, y)) > qGray(corner) + 60) ++covered;
    CHECK(covered > 60);
    CHECK(covered < 140);
    CHECK(w.errors.isEmpty());
}

TEST_CASE("Scene time in the 3-D view: an animated node is drawn where its track puts it at time 0, as the renderers draw it", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w;
    // A unit-radius sphere mesh stored at the origin, keyed to x = 10 at t = 0 and x = 20 at t = 1.
    plugin::NodeTree ball = plugin::singleNode("mesh", "ball", {}, std::make_shared<const geom::TriangleMesh>(geom::uvSphere({.radius = 1, .rings = 8, .segments = 12})));
    const auto translate = [](double x) { return std::vector<double>{1, 0, 0, x, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; };
    std::vector<double> keys = translate(10);
    const std::vector<double> later = translate(20);
    keys.insert(keys.end(), later.begin(), later.end());
    plugin::Node track;
    track.id = 1;
    track.type = "animation";
    track.name = "slide";
    track.properties = {{"property", std::string("transform")}, {"times", std::vector<double>{0, 1}}, {"values", keys}};
    ball.nodes.push_back(std::move(track));
    ball.nodes[0].children = {1};  // the track is the ball's child (tree-local index)
    REQUIRE(w.panels->push(std::make_unique<plugin::AddNodeCommand>(std::move(ball))));
    const auto balls = w.panels->scene()->findByType("mesh");
    REQUIRE(balls.size() == 1);
    const auto bounds = w.window.surfaceView()->modelBounds(static_cast<int>(balls.front()));
    REQUIRE(bounds);
    CHECK(((*bounds)[0] + (*bounds)[1]) / 2 == Approx(10).margin(1e-6));
    CHECK(((*bounds)[2] + (*bounds)[3]) / 2 == Approx(0).margin(1e-6));
    // The stored node keeps its identity transform: the view evaluated the track, the scene is unchanged.
    const plugin::Value* stored = w.panels->scene()->node(balls.front()).property("transform");
    CHECK((stored == nullptr || std::get<std::vector<double>>(*stored) == translate(0)));
}

TEST_CASE("Spline nodes in the 3-D view: a NURBS surface and a curve are drawn (SceneDisplay.h) and follow their edits", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w;
    auto sphere = geom::nurbsSphere({5, 0, 0}, 10);
    REQUIRE(sphere);
    REQUIRE(w.panels->push(std::make_unique<plugin::AddNodeCommand>(plugin::singleNode("surface", "ball", plugin::surfaceProperties(*sphere)))));
    auto circle = geom::nurbsCircle({0, 0, 40}, 20);
    REQUIRE(circle);
    REQUIRE(w.panels->push(std::make_unique<plugin::AddNodeCommand>(plugin::singleNode("curve", "ring", plugin::curveProperties(*circle)))));
    const plugin::NodeId ball = w.panels->scene()->findByType("surface").front();
    const plugin::NodeId ring = w.panels->scene()->findByType("curve").front();
    app::SurfaceView& view = *w.window.surfaceView();
    REQUIRE(test::waitUntil([&] { return view.modelBounds(static_cast<int>(ball)) && view.modelBounds(static_cast<int>(ring)); }));
    const auto b = *view.modelBounds(static_cast<int>(ball));
    CHECK(b[0] == Approx(-5).margin(1e-4));
    CHECK(b[1] == Approx(15).margin(1e-4));
    CHECK(b[4] == Approx(-10).margin(1e-4));
    const auto r = *view.modelBounds(static_cast<int>(ring));
    CHECK((r[4] + r[5]) / 2 == Approx(40).margin(1e-3));
    CHECK(r[1] == Approx(20).margin(0.5));  // the tube's radius beyond the circle
    // An edit of the control points is redrawn; undo draws the old surface again.
    auto moved = plugin::surfaceProperties(*geom::nurbsSphere({5, 0, 0}, 20));
    REQUIRE(w.panels->push(std::make_unique<plugin::SetPropertyCommand>(ball, "points", moved.at("points"))));
    REQUIRE(test::waitUntil([&] { return (*view.modelBounds(static_cast<int>(ball)))[1] > 24; }));
    w.window.undoStack()->undo();
    REQUIRE(test::waitUntil([&] { return (*view.modelBounds(static_cast<int>(ball)))[1] < 16; }));
}
