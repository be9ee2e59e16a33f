// Vertex colours in the 3-D view ([.gui], run by "SliceView: widget tests pass under Xvfb"): a mesh
// node with colours is drawn in them, their sRGB bytes interpolated across each triangle; with
// baked_lighting (a radiosity solution's radiance) unlit, so each pixel is the colour as it is; an
// isosurface layer's mesh node (drawn as a layer, not a model) the same.
#include <catch2/catch.hpp>

#include <QImage>
#include <QUndoStack>

#include <array>
#include <cstdlib>
#include <memory>

#include "ColourSwatches.h"
#include "GuiTestSupport.h"
#include "TempDir.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneQuery.h"
#include "views/SurfaceView.h"

using namespace isolab;
using test::swatchX;

namespace {

/// The pixel of @p image (a grab of @p view) where the point at x = @p x, y = z = 0 is drawn.
std::array<int, 3> rgbAt(const QImage& image, const app::SurfaceView& view, float x) {
    const double ratio = static_cast<double>(image.width()) / view.renderWidget()->width();
    const QPointF at = view.widgetPosition(geom::Point3{x, 0, 0}) * ratio;
    const QRgb c = image.pixel(static_cast<int>(at.x()), static_cast<int>(at.y()));
    return {qRed(c), qGreen(c), qBlue(c)};
}

/// Straight at the swatches from the front (-y), nothing else in the view.
void lookAtSwatches(app::SurfaceView& view) {
    app::CameraState camera = view.camera();
    camera.position = {0, -200, 0};
    camera.focalPoint = {0, 0, 0};
    camera.viewUp = {0, 0, 1};
    camera.viewAngleDegrees = 30;
    view.setCamera(camera);
}

bool near(const std::array<int, 3>& a, const std::array<int, 3>& b, int tolerance = 1) {
    for (std::size_t i = 0; i < 3; ++i)
        if (std::abs(a[i] - b[i]) > tolerance) return false;
    return true;
}

}  // namespace

TEST_CASE("Vertex colours in the 3-D view: baked_lighting draws them unlit, as their sRGB bytes, interpolated", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::PanelsWindow w;
    const auto mesh = std::make_shared<const geom::TriangleMesh>(test::swatchMesh());
    REQUIRE(w.panels->push(std::make_unique<plugin::AddNodeCommand>(
        plugin::singleNode("mesh", "radiosity", {{"baked_lighting", plugin::Value(true)}}, mesh))));
    const auto ids = w.panels->scene()->findByType("mesh");
    REQUIRE(ids.size() == 1);
    const plugin::NodeId id = ids.front();
    app::SurfaceView& view = *w.window.surfaceView();
    REQUIRE(test::hasModel(view, id));

    lookAtSwatches(view);

    QImage image = view.grabImage();
    const auto plain = [&](test::Swatch s) { return rgbAt(image, view, swatchX(s)); };
    CAPTURE(plain(test::kRedSwatch), plain(test::kGreenSwatch), plain(test::kGreySwatch));
    for (const auto s : {test::kRedSwatch, test::kGreenSwatch, test::kGreySwatch})
        CHECK(near(plain(s), test::kSwatchBytes[s]));  // grey: code 128, not its linear value (55)
    // Interpolated across the triangles: black to white in the bytes, step by step.
    int previous = -1;
    for (const float t : {0.1f, 0.3f, 0.5f, 0.7f, 0.9f}) {
        const auto c = rgbAt(image, view, swatchX(test::kRampSwatch, t));
        CAPTURE(t, c);
        CHECK(std::abs(c[0] - 255 * t) <= 12);
        CHECK(c[0] > previous);
        CHECK((c[0] == c[1] && c[1] == c[2]));
        previous = c[0];
    }
    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR")) image.save(QString(shots) + "/vertex-colours-baked.png");

    // baked_lighting off: the same colours, lit (shaded and with a highlight): no longer the bytes.
    QUndoStack& undo = *w.window.undoStack();
    REQUIRE(w.panels->push(std::make_unique<plugin::SetPropertyCommand>(id, "baked_lighting", plugin::Value(false))));
    test::settle();
    image = view.grabImage();
    const auto litRed = plain(test::kRedSwatch), litGrey = plain(test::kGreySwatch);
    CAPTURE(litRed, litGrey);
    CHECK(litRed[0] > 150);
    CHECK(litRed[0] > litRed[1] + 100);  // still red
    CHECK_FALSE(near(litRed, test::kSwatchBytes[test::kRedSwatch], 8));
    CHECK_FALSE(near(litGrey, test::kSwatchBytes[test::kGreySwatch], 8));
    // The vertex colours are the whole material: no tint of the node's own colour (the highlight is white).
    CHECK(std::abs(litRed[1] - litRed[2]) <= 1);
    CHECK(near(litGrey, {litGrey[0], litGrey[0], litGrey[0]}));

    undo.undo();
    test::settle();
    image = view.grabImage();
    CHECK(near(plain(test::kRedSwatch), test::kSwatchBytes[test::kRedSwatch]));
    CHECK(near(plain(test::kGreySwatch), test::kSwatchBytes[test::kGreySwatch]));

    // Without colours nothing changes: the node's own colour, lit, whatever baked_lighting says.
    geom::TriangleMesh uncoloured = *mesh;
    uncoloured.colours.clear();
    REQUIRE(w.panels->push(std::make_unique<plugin::SetMeshCommand>(id, std::make_shared<const geom::TriangleMesh>(uncoloured))));
    test::settle();
    image = view.grabImage();
    const auto a = plain(test::kRedSwatch), b = plain(test::kGreenSwatch);
    CAPTURE(a, b);
    CHECK(a[0] < a[1] + 100);  // the red swatch is no longer red, the green one no longer green:
    CHECK(b[1] < b[0] + 100);  // one palette colour, lit, for the whole mesh
    CHECK(w.errors.isEmpty());
}

TEST_CASE("Vertex colours in the 3-D view: an isosurface layer's mesh node baked by radiosity is drawn unlit too", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::TempDir dir;
    const auto path = test::writeSphereVolume(dir.path());
    test::PanelsWindow w;
    w.window.openPath(QString::fromStdString(path.string()));
    REQUIRE(test::waitUntil([&] { return w.window.document().hasVolume() && !w.window.loading() && !w.window.surfaceJobsRunning(); }));
    REQUIRE(test::waitUntil([&] { return !w.window.document().surfaces().empty(); }));
    const auto layers = w.window.document().surfaces();
    const auto layer = static_cast<plugin::NodeId>(layers.front().id);
    // The layer's mesh replaced by the swatches with baked colours, as the radiosity plugin bakes a
    // node; opaque; the other layers (the sphere, in front of them) hidden.
    REQUIRE(w.panels->push(std::make_unique<plugin::SetMeshCommand>(layer, std::make_shared<const geom::TriangleMesh>(test::swatchMesh()))));
    REQUIRE(w.panels->push(std::make_unique<plugin::SetPropertyCommand>(layer, "baked_lighting", plugin::Value(true))));
    const auto material = plugin::ownMaterial(*w.panels->scene(), w.panels->scene()->node(layer));
    REQUIRE(material);
    if (*material) REQUIRE(w.panels->push(std::make_unique<plugin::SetPropertyCommand>((*material)->id, "transparency", plugin::Value(0.0))));
    for (std::size_t i = 1; i < layers.size(); ++i)
        REQUIRE(w.panels->push(std::make_unique<plugin::SetPropertyCommand>(static_cast<plugin::NodeId>(layers[i].id), "visible", plugin::Value(false))));
    test::settle();
    REQUIRE(w.window.document().surfaces().front().bakedLighting);
    REQUIRE(w.window.document().surfaces().front().opacity == 1);
    app::SurfaceView& view = *w.window.surfaceView();
    lookAtSwatches(view);
    const QImage image = view.grabImage();
    for (const auto s : {test::kRedSwatch, test::kGreenSwatch, test::kGreySwatch}) {
        CAPTURE(s, rgbAt(image, view, swatchX(s)));
        CHECK(near(rgbAt(image, view, swatchX(s)), test::kSwatchBytes[s]));
    }
    CHECK(w.errors.isEmpty());
}
