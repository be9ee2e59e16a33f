// Direct volume rendering in the 3-D view. Headless: a gapped series resampled onto its finest
// step keeps every acquired slice exactly; the settings and presets survive the session's JSON.
// [.gui] (run by "SliceView: widget tests pass under Xvfb", or alone with
//   xvfb-run -a -s "-screen 0 1600x1000x24" build/release/bin/test_app "VolumeRendering*"):
// data-synth spheres rendered by vtkSmartVolumeMapper on their true geometry (round in an
// anisotropic volume; in a gantry-tilted one the volume-rendered silhouette is the isosurface's),
// MIP shows the maximum's colour, opaque surfaces and the volume hide each other by depth, crop and
// clip cut it, the camera moving coarsens it; in the window, presets and on/off are undo steps and
// the settings come back from a session. ISOLAB_TEST_SCREENSHOT_DIR (else /tmp) gets the images.
#include <catch2/catch.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QImage>
#include <QSignalSpy>
#include <QUndoStack>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "GuiTestSupport.h"
#include "TempDir.h"
#include "core/Document.h"
#include "core/Session.h"
#include "core/VolumeRenderingSettings.h"
#include "docks/GeometryReportPanel.h"
#include "docks/TransferFunctionEditor.h"
#include "docks/VolumeRenderingDock.h"
#include "isolab/synth/Phantom.h"
#include "isolab/volume/RegularGrid.h"
#include "views/SurfaceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using app::VolumeRenderingSettings;

namespace {

std::shared_ptr<const volume::Volume> phantomSphere(const synth::PhantomOptions& options) {
    auto phantom = synth::sphere(options);
    REQUIRE(phantom);
    return std::make_shared<const volume::Volume>(std::move(phantom->volume));
}

/// Opaque white wherever the value is over ~500 (the phantom's level), unshaded: a silhouette.
VolumeRenderingSettings opaqueSettings() {
    VolumeRenderingSettings s;
    s.enabled = true;
    s.preset.clear();
    s.shading = false;
    s.interactiveQuality = false;
    s.points = {{0, 0, {1, 1, 1}}, {450, 0, {1, 1, 1}}, {550, 1, {1, 1, 1}}, {1000, 1, {1, 1, 1}}};
    return s;
}

void saveShot(const QImage& image, const char* name) {
    const char* dir = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR");
    image.save(QString(dir ? dir : "/tmp") + "/" + name);
}

/// The pixels of @p image that differ from @p background (an empty view's grab).
struct Mask {
    int width = 0, height = 0, count = 0;
    int xmin = 1 << 30, xmax = -1, ymin = 1 << 30, ymax = -1;
    std::vector<char> on;
    bool at(int x, int y) const { return on[static_cast<std::size_t>(y * width + x)] != 0; }
    int boxWidth() const { return xmax - xmin + 1; }
    int boxHeight() const { return ymax - ymin + 1; }
};

Mask maskOf(const QImage& image, const QImage& background, int threshold = 60) {
    REQUIRE(image.size() == background.size());
    Mask m;
    m.width = image.width();
    m.height = image.height();
    m.on.assign(static_cast<std::size_t>(m.width * m.height), 0);
    for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
            const QRgb a = image.pixel(x, y), b = background.pixel(x, y);
            const int d = std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) + std::abs(qBlue(a) - qBlue(b));
            if (d <= threshold) continue;
            m.on[static_cast<std::size_t>(y * m.width + x)] = 1;
            ++m.count;
            m.xmin = std::min(m.xmin, x), m.xmax = std::max(m.xmax, x);
            m.ymin = std::min(m.ymin, y), m.ymax = std::max(m.ymax, y);
        }
    return m;
}

double intersectionOverUnion(const Mask& a, const Mask& b) {
    int both = 0, either = 0;
    for (std::size_t i = 0; i < a.on.size(); ++i) {
        both += a.on[i] && b.on[i];
        either += a.on[i] || b.on[i];
    }
    return either ? static_cast<double>(both) / either : 0;
}

/// The QApplication before any widget.
struct GuiFirst {
    GuiFirst() {
        ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
        test::guiApplication();
    }
};

/// A 3-D view alone, 420 × 420.
struct ViewFixture : GuiFirst {
    app::SurfaceView view;
    ViewFixture() { test::showWindow(view, 420, 420); }
    QImage grab() {
        QImage image = view.grabImage().convertToFormat(QImage::Format_RGB32);
        REQUIRE(!image.isNull());
        return image;
    }
    /// Where @p p is drawn in a grab.
    QPoint pixelOf(const geom::Vec3d& p) {
        const double ratio = static_cast<double>(grab().width()) / view.renderWidget()->width();
        const QPointF at = view.widgetPosition(geom::Point3{p.x, p.y, p.z}) * ratio;
        return {static_cast<int>(std::lround(at.x())), static_cast<int>(std::lround(at.y()))};
    }
    /// Looks at @p centre from @p direction (unit, from the centre towards the camera), S up.
    void lookFrom(const geom::Vec3d& centre, const geom::Vec3d& direction, double distance = 260) {
        app::CameraState c = view.camera();
        c.focalPoint = centre;
        c.position = centre + direction * distance;
        c.viewUp = {0, 0, 1};
        c.viewAngleDegrees = 30;
        view.setCamera(c);
    }
};

/// A 20 mm sphere about the origin (72 × 72 × 40 voxels of 0.8 × 0.8 × 1.5 mm) rendered opaque
/// (opaqueSettings), seen from the front.
void showOpaqueSphere(ViewFixture& f) {
    REQUIRE(f.view.setRenderedVolume(phantomSphere({.radiusMm = 20, .dims = {72, 72, 40}, .spacingMm = {0.8, 0.8, 1.5}})));
    f.view.setVolumeRendering(opaqueSettings());
    f.lookFrom({0, 0, 0}, {0, -1, 0});
}

app::SurfaceLayer layerOf(const volume::Volume& v, double level, bool visible) {
    auto surface = app::extractSurface(v, level);
    REQUIRE(surface);
    app::SurfaceLayer layer;
    layer.id = 1;
    layer.name = "iso";
    layer.level = level;
    layer.colour = {1, 1, 1};
    layer.visible = visible;
    layer.mesh = std::make_shared<const geom::TriangleMesh>(std::move(surface->mesh));
    return layer;
}

/// A rectangle in the plane y = @p y, x in [x0, x1], z in [z0, z1] (LPS mm).
geom::TriangleMesh quad(double y, double x0, double x1, double z0, double z1) {
    geom::TriangleMesh m;
    const auto f = [](double v) { return static_cast<float>(v); };
    m.positions = {{f(x0), f(y), f(z0)}, {f(x1), f(y), f(z0)}, {f(x1), f(y), f(z1)}, {f(x0), f(y), f(z1)}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

bool greenish(QRgb c) { return qGreen(c) > qRed(c) + 60 && qGreen(c) > qBlue(c) + 60; }

}  // namespace

TEST_CASE("VolumeRendering: a gapped series is resampled onto its finest slice step, acquired slices kept", "[app][volume-rendering]") {
    auto gapped = synth::sphere({.radiusMm = 12, .dims = {40, 36, 30}, .spacingMm = {0.7, 0.8, 1.25}, .missingSlices = {9, 10, 11, 20}});
    REQUIRE(gapped);
    const volume::Volume& v = gapped->volume;
    REQUIRE_FALSE(v.geometry.isAffine());
    const auto plan = volume::regularGridPlan(v);
    CHECK(plan.resample);
    CHECK(plan.stepMm == Approx(1.25));
    CHECK(plan.slices == 30);  // the full grid again: 29 steps of 1.25 mm
    CHECK_THAT(plan.description, Catch::Contains("resampled onto a regular 1.25 mm grid (gaps"));
    auto regular = volume::resampleOntoRegularGrid(v);
    REQUIRE(regular);
    CHECK(regular->geometry.isAffine());
    CHECK(regular->dims()[2] == 30);
    // Every acquired slice is a slice of the regular grid, voxel for voxel.
    for (int64_t k = 0; k < v.dims()[2]; ++k) {
        const geom::Vec3d p = v.geometry.patientFromVoxel(0, 0, static_cast<double>(k));
        const geom::Vec3d r = regular->geometry.voxelFromPatient(p);
        CAPTURE(k, r.z);
        REQUIRE(std::abs(r.z - std::round(r.z)) < 1e-6);
        const auto m = static_cast<int64_t>(std::lround(r.z));
        for (int64_t j = 0; j < v.dims()[1]; j += 5)
            for (int64_t i = 0; i < v.dims()[0]; i += 5) REQUIRE(regular->value(i, j, m) == v.value(i, j, k));
    }
    // A missing slice (k = 10 of the full grid) lies between acquired ones 8 and 12: interpolated.
    const geom::Vec3d centre = regular->geometry.patientFromVoxel(20, 18, 10);
    CHECK(centre.z == Approx(v.geometry.patientFromVoxel(20, 18, 8).z + 2 * 1.25));
    // An affine volume (a tilted one too) is exact as it is: no resampling.
    auto tilted = synth::sphere({.radiusMm = 10, .dims = {32, 32, 24}, .tiltDegrees = 20});
    REQUIRE(tilted);
    CHECK_FALSE(volume::regularGridPlan(tilted->volume).resample);
    CHECK_THAT(volume::regularGridPlan(tilted->volume).description, Catch::Contains("sheared"));
}

TEST_CASE("VolumeRendering: presets and settings survive the session file", "[app][volume-rendering]") {
    for (const auto& name : app::volumeRenderingPresetNames()) {
        CAPTURE(name);
        const auto preset = app::volumeRenderingPreset(name, 10, 500);
        REQUIRE(preset);
        CHECK(preset->preset == name);
        CHECK(preset->points.size() >= 2);
        CHECK(std::is_sorted(preset->points.begin(), preset->points.end(), [](const auto& a, const auto& b) { return a.value < b.value; }));
        const bool mip = name.find("MIP") != std::string::npos;
        CHECK((preset->mode == app::VolumeRenderMode::MaximumIntensity) == mip);
        auto back = app::volumeRenderingFromJson(app::volumeRenderingToJson(*preset));
        REQUIRE(back);
        CHECK(*back == *preset);
    }
    CHECK_FALSE(app::volumeRenderingPreset("CT brain stem", 0, 1));
    // The default crop box is the volume's extent in LPS mm (here a tilted grid's, sheared in y).
    auto tilted = synth::sphere({.radiusMm = 10, .dims = {32, 30, 20}, .spacingMm = {0.5, 0.6, 2}, .tiltDegrees = 30});
    REQUIRE(tilted);
    const auto& g = tilted->volume.geometry;
    const auto bounds = app::volumeBoundsMm(tilted->volume);
    CHECK(bounds[0] == Approx(g.originMm.x));
    CHECK(bounds[1] == Approx(g.originMm.x + 31 * 0.5));
    const double yA = g.patientFromVoxel(0, 0, 0).y, yB = g.patientFromVoxel(0, 29, 19).y, yC = g.patientFromVoxel(0, 29, 0).y;
    CHECK(bounds[2] == Approx(std::min({yA, yB, yC})));
    CHECK(bounds[3] == Approx(std::max({yA, yB, yC})));
    CHECK(app::defaultVolumeRendering(true, 0, 1, bounds).cropMm == bounds);
    // MR presets follow the data's range; CT ones are in HU.
    CHECK(app::volumeRenderingPreset("MR default", 10, 500)->points.back().value == 500);
    CHECK(app::volumeRenderingPreset("CT bone", 10, 500)->points.back().value == 3071);
    const auto mip = app::evaluateTransfer(app::volumeRenderingPreset("CT MIP", 0, 1)->points, 700);
    CHECK(mip.opacity == Approx(1));
    CHECK(mip.colour[1] == Approx(0.6));

    VolumeRenderingSettings edited = *app::volumeRenderingPreset("CT soft tissue", 0, 1);
    edited.enabled = true;
    edited.mode = app::VolumeRenderMode::MinimumIntensity;
    edited.cropping = true;
    edited.cropMm = {-10, 20, -30, 40, -50, 60};
    edited.clipPlanes = {{{1, 2, 3}, {0, 0, -1}}};
    edited.interactiveFactor = 3;
    edited.points[1].colour = {0.1, 0.2, 0.3};
    test::TempDir dir;
    app::SessionState session;
    session.dataPath = (dir / "ct.nii.gz").string();
    session.volumeRendering["1.2.3.4"] = edited;
    session.volumeRendering[(dir / "mr.nii.gz").string()] = *app::volumeRenderingPreset("MR MIP", 5, 50);
    const QString file = QString::fromStdString((dir / "s.isolab-session").string());
    REQUIRE(app::writeSessionFile(session, file));
    auto read = app::readSessionFile(file);
    REQUIRE(read);
    CHECK(read->volumeRendering == session.volumeRendering);
    // An older session, without "volumeRendering", still opens (the datasets take their defaults).
    session.volumeRendering.clear();
    REQUIRE(app::writeSessionFile(session, file));
    auto old = app::readSessionFile(file);
    REQUIRE(old);
    CHECK(old->volumeRendering.empty());
    // A bad value is refused, naming it.
    QJsonObject bad = app::volumeRenderingToJson(edited);
    bad["mode"] = "x-ray";
    auto refused = app::volumeRenderingFromJson(bad);
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("mode"));
}

TEST_CASE("VolumeRendering: a sphere in an anisotropic volume renders round, where it is", "[.gui]") {
    ViewFixture f;
    const geom::Vec3d centre{4, -3, 5};
    const auto volume = phantomSphere({.radiusMm = 20, .dims = {96, 96, 28}, .spacingMm = {0.6, 0.7, 2.5}, .centreMm = centre});
    REQUIRE(f.view.setRenderedVolume(volume));
    f.view.setVolumeRendering(opaqueSettings());
    f.view.resetCamera();
    f.view.setVolumeRendering(VolumeRenderingSettings{});  // off: the background
    const QImage background = f.grab();
    f.view.setVolumeRendering(opaqueSettings());
    const QImage image = f.grab();
    saveShot(image, "volume-rendering-anisotropic.png");
    const auto status = f.view.volumeRenderingStatus();
    WARN("vtkSmartVolumeMapper used: " << status.mapper << ", sample distance " << status.sampleDistanceMm << " mm");
    CHECK(status.shown);
    CHECK(status.mapper != "none yet");
    CHECK(status.sampleDistanceMm == Approx(0.3));
    CHECK_FALSE(status.resampled);
    // Placed on the patient geometry: the bounds are the grid's in LPS mm.
    CHECK(status.boundsMm[0] == Approx(volume->geometry.originMm.x).margin(1e-6));
    CHECK(status.boundsMm[1] == Approx(volume->geometry.originMm.x + 95 * 0.6).margin(1e-6));

    const Mask m = maskOf(image, background);
    REQUIRE(m.count > 0);
    const QPoint c = f.pixelOf(centre);
    CHECK(m.at(c.x(), c.y()));
    CHECK_FALSE(m.at(5, 5));
    CHECK_FALSE(m.at(m.width - 5, m.height - 5));
    // The sphere's projected radius (a perspective view of a 20 mm sphere from the camera's distance).
    const QPoint edge = f.pixelOf(centre + geom::Vec3d{20, 0, 0});
    const double radiusPixels = std::hypot(edge.x() - c.x(), edge.y() - c.y());
    CAPTURE(m.boxWidth(), m.boxHeight(), radiusPixels, m.xmin, m.xmax, m.ymin, m.ymax, c.x(), c.y());
    CHECK(std::abs(m.boxWidth() - m.boxHeight()) <= 2);
    CHECK(std::abs(0.5 * (m.xmin + m.xmax) - c.x()) <= 2);
    CHECK(std::abs(0.5 * (m.ymin + m.ymax) - c.y()) <= 2);
    CHECK(m.boxWidth() == Approx(2 * radiusPixels).margin(4));
    // Round, not a square of voxels: the corners of the bounding box are empty.
    CHECK_FALSE(m.at(m.xmin + 2, m.ymin + 2));
    CHECK_FALSE(m.at(m.xmax - 2, m.ymax - 2));
}

TEST_CASE("VolumeRendering: in a gantry-tilted volume the rendered silhouette is the isosurface's", "[.gui]") {
    ViewFixture f;
    const geom::Vec3d centre{-3, 6, 2};
    const auto volume = phantomSphere({.radiusMm = 18, .dims = {80, 80, 44}, .spacingMm = {0.8, 0.8, 1.5}, .tiltDegrees = 25, .centreMm = centre});
    REQUIRE(volume->geometry.tiltDegrees() == Approx(25).margin(0.01));
    REQUIRE(f.view.setRenderedVolume(volume));
    for (const auto& [name, from] : {std::pair{"anterior", geom::Vec3d{0, -1, 0}}, std::pair{"left", geom::Vec3d{1, 0, 0}}}) {
        CAPTURE(name);
        f.view.setVolumeRendering(VolumeRenderingSettings{});
        f.view.setSurfaces({layerOf(*volume, 500, false)});
        f.lookFrom(centre, from);
        const QImage background = f.grab();
        f.view.setSurfaces({layerOf(*volume, 500, true)});
        const QImage iso = f.grab();
        f.view.setSurfaces({layerOf(*volume, 500, false)});
        f.view.setVolumeRendering(opaqueSettings());
        const QImage rendered = f.grab();
        saveShot(iso, (std::string("volume-rendering-tilted-iso-") + name + ".png").c_str());
        saveShot(rendered, (std::string("volume-rendering-tilted-dvr-") + name + ".png").c_str());
        const Mask a = maskOf(iso, background, 30), b = maskOf(rendered, background, 30);
        REQUIRE(a.count > 0);
        REQUIRE(b.count > 0);
        CAPTURE(a.xmin, a.xmax, a.ymin, a.ymax, b.xmin, b.xmax, b.ymin, b.ymax);
        CHECK(std::abs(a.xmin - b.xmin) <= 2);
        CHECK(std::abs(a.xmax - b.xmax) <= 2);
        CHECK(std::abs(a.ymin - b.ymin) <= 2);
        CHECK(std::abs(a.ymax - b.ymax) <= 2);
        CHECK(intersectionOverUnion(a, b) > 0.95);
        CHECK(std::abs(b.boxWidth() - b.boxHeight()) <= 2);  // round from either side
    }
}

TEST_CASE("VolumeRendering: MIP shows the colour of the phantom's maximum at the centre", "[.gui]") {
    ViewFixture f;
    const auto volume = phantomSphere({.radiusMm = 15, .insideValue = 800, .dims = {64, 64, 40}, .spacingMm = {0.8, 0.8, 1.2}});
    REQUIRE(f.view.setRenderedVolume(volume));
    VolumeRenderingSettings s;
    s.enabled = true;
    s.mode = app::VolumeRenderMode::MaximumIntensity;
    // 800 (the maximum) orange, 1000 (the type's usual maximum, not in the data) blue.
    s.points = {{0, 0, {0, 0, 0}}, {800, 1, {1, 0.5, 0.25}}, {1000, 1, {0, 0, 1}}};
    f.view.setVolumeRendering(s);
    f.view.resetCamera();
    const QImage image = f.grab();
    saveShot(image, "volume-rendering-mip.png");
    const QPoint c = f.pixelOf({0, 0, 0});
    const QRgb centre = image.pixel(c.x(), c.y());
    CAPTURE(qRed(centre), qGreen(centre), qBlue(centre));
    CHECK(std::abs(qRed(centre) - 255) <= 6);
    CHECK(std::abs(qGreen(centre) - 128) <= 6);
    CHECK(std::abs(qBlue(centre) - 64) <= 6);
    // MinIP of the same: the outside (0, transparent black) everywhere along the central ray.
    s.mode = app::VolumeRenderMode::MinimumIntensity;
    s.points = {{0, 1, {0.2, 0.9, 0.3}}, {800, 1, {1, 0.5, 0.25}}};
    f.view.setVolumeRendering(s);
    const QRgb minimum = f.grab().pixel(c.x(), c.y());
    CAPTURE(qRed(minimum), qGreen(minimum), qBlue(minimum));
    CHECK(std::abs(qGreen(minimum) - 230) <= 6);
    CHECK(std::abs(qRed(minimum) - 51) <= 6);
}

TEST_CASE("VolumeRendering: opaque surfaces and the volume hide each other by depth", "[.gui]") {
    ViewFixture f;
    showOpaqueSphere(f);
    // In front (anterior, nearer the camera): the patient's right half, drawn on the image's left.
    f.view.setModelMesh(7, quad(-40, -60, 0, -60, 60), {0, 1, 0});
    // Behind (posterior): a wall the whole volume stands in front of.
    f.view.setModelMesh(8, quad(40, -80, 80, -80, 80), {0, 1, 0});
    f.lookFrom({0, 0, 0}, {0, -1, 0});
    const QImage image = f.grab();
    saveShot(image, "volume-rendering-depth.png");
    const QPoint left = f.pixelOf({-8, 0, 0});   // sphere behind the front quad
    const QPoint right = f.pixelOf({8, 0, 0});   // sphere in front of the back wall
    const QPoint corner = f.pixelOf({30, 0, 30});  // outside the sphere: the back wall
    CAPTURE(qRed(image.pixel(right)), qGreen(image.pixel(right)), qBlue(image.pixel(right)));
    CHECK(greenish(image.pixel(left)));
    CHECK_FALSE(greenish(image.pixel(right)));
    CHECK(qRed(image.pixel(right)) > 200);  // the volume's white
    CHECK(greenish(image.pixel(corner)));
}

TEST_CASE("VolumeRendering: a translucent surface in front of the volume tints it, one behind does not", "[.gui]") {
    ViewFixture f;
    showOpaqueSphere(f);
    // Half-transparent green layers: one in front of the patient's right half, one behind the left.
    app::SurfaceLayer front, back;
    front.id = 1, back.id = 2;
    front.colour = back.colour = {0, 1, 0};
    front.opacity = back.opacity = 0.5;
    front.mesh = std::make_shared<const geom::TriangleMesh>(quad(-40, -60, 0, -60, 60));
    back.mesh = std::make_shared<const geom::TriangleMesh>(quad(40, 0, 60, -60, 60));
    f.view.setSurfaces({front, back});
    f.lookFrom({0, 0, 0}, {0, -1, 0});
    const QImage image = f.grab();
    saveShot(image, "volume-rendering-translucent.png");
    const QRgb tinted = image.pixel(f.pixelOf({-8, 0, 0})), plain = image.pixel(f.pixelOf({8, 0, 0}));
    CAPTURE(qRed(tinted), qGreen(tinted), qBlue(tinted), qRed(plain), qGreen(plain), qBlue(plain));
    CHECK(qGreen(tinted) > qRed(tinted) + 40);  // the layer over the white volume
    CHECK(qRed(tinted) > 60);                    // and the volume through it
    CHECK(std::abs(qGreen(plain) - qRed(plain)) < 12);  // the volume hides the layer behind it
    CHECK(qRed(plain) > 200);
}

TEST_CASE("VolumeRendering: the crop box and a clip plane cut the volume in patient mm", "[.gui]") {
    ViewFixture f;
    showOpaqueSphere(f);
    f.view.setVolumeRendering(VolumeRenderingSettings{});
    const QImage background = f.grab();
    const QPoint c = f.pixelOf({0, 0, 0});
    VolumeRenderingSettings s = opaqueSettings();
    s.clipPlanes = {{{0, 0, 0}, {1, 0, 0}}};  // keep x >= 0: the patient's left, the image's right
    f.view.setVolumeRendering(s);
    const QImage clipped = f.grab();
    saveShot(clipped, "volume-rendering-clip.png");
    const Mask m = maskOf(clipped, background);
    REQUIRE(m.count > 0);
    CAPTURE(m.xmin, m.xmax, c.x());
    CHECK(m.xmin >= c.x() - 2);
    CHECK(m.xmax > c.x() + 20);
    s.clipPlanes.clear();
    s.cropping = true;
    s.cropMm = {-100, 100, -100, 100, -100, 0};  // inferior half: below the centre on the image
    f.view.setVolumeRendering(s);
    const Mask cropped = maskOf(f.grab(), background);
    REQUIRE(cropped.count > 0);
    CAPTURE(cropped.ymin, cropped.ymax, c.y());
    CHECK(cropped.ymin >= c.y() - 2);
    CHECK(cropped.ymax > c.y() + 20);
}

TEST_CASE("VolumeRendering: the camera moving coarsens the sampling, stopping restores it", "[.gui]") {
    using namespace test::gui;
    ViewFixture f;
    const auto volume = phantomSphere({.radiusMm = 15, .dims = {48, 48, 32}, .spacingMm = {1, 1, 2}});
    REQUIRE(f.view.setRenderedVolume(volume));
    VolumeRenderingSettings s = opaqueSettings();
    s.interactiveQuality = true;
    s.interactiveFactor = 4;
    f.view.setVolumeRendering(s);
    f.view.resetCamera();
    const double full = f.view.volumeRenderingStatus().sampleDistanceMm;
    CHECK(full == Approx(0.5));
    QWidget* w = f.view.renderWidget();
    const QPointF from(w->width() / 2.0, w->height() / 2.0);
    mouse(w, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 5; ++i) mouse(w, QEvent::MouseMove, from + QPointF(8 * i, 3 * i), Qt::NoButton, Qt::LeftButton);
    CHECK(f.view.volumeRenderingStatus().interacting);
    CHECK(f.view.volumeRenderingStatus().sampleDistanceMm == Approx(4 * full));
    mouse(w, QEvent::MouseButtonRelease, from + QPointF(40, 15), Qt::LeftButton, Qt::NoButton);
    CHECK_FALSE(f.view.volumeRenderingStatus().interacting);
    CHECK(f.view.volumeRenderingStatus().sampleDistanceMm == Approx(full));
    // Off: the camera moving changes nothing.
    s.interactiveQuality = false;
    f.view.setVolumeRendering(s);
    f.view.setVolumeInteracting(true);
    CHECK(f.view.volumeRenderingStatus().sampleDistanceMm == Approx(full));
}

TEST_CASE("VolumeRendering: a gapped series is rendered resampled, and says so", "[.gui]") {
    ViewFixture f;
    auto phantom = synth::sphere({.radiusMm = 15, .dims = {64, 64, 30}, .spacingMm = {0.7, 0.7, 1.5}, .missingSlices = {12, 13, 14}});
    REQUIRE(phantom);
    const auto volume = std::make_shared<const volume::Volume>(std::move(phantom->volume));
    REQUIRE(f.view.setRenderedVolume(volume));
    CHECK_FALSE(f.view.volumeRenderingStatus().resampled);  // not until it is shown
    f.view.setVolumeRendering(VolumeRenderingSettings{});
    f.lookFrom({0, 0, 0}, {0, -1, 0});
    const QImage background = f.grab();
    f.view.setVolumeRendering(opaqueSettings());
    const QImage image = f.grab();
    saveShot(image, "volume-rendering-gapped.png");
    const auto status = f.view.volumeRenderingStatus();
    CHECK(status.resampled);
    CHECK_THAT(status.gridDescription, Catch::Contains("resampled onto a regular 1.5 mm grid (gaps"));
    const Mask m = maskOf(image, background);
    REQUIRE(m.count > 0);
    CAPTURE(m.boxWidth(), m.boxHeight());
    CHECK(std::abs(m.boxWidth() - m.boxHeight()) <= 2);
    // The geometry report of such a load says it too.
    app::LoadedData data;
    data.loaded.volume = *volume;
    bool found = false;
    for (const auto& row : app::geometryReportRows(data))
        if (row.field == "volume rendering") found = row.value.contains("resampled onto a regular 1.5 mm grid");
    CHECK(found);
}

TEST_CASE("VolumeRendering: the transfer function editor adds, drags and removes points", "[.gui]") {
    using namespace test::gui;
    GuiFirst gui;
    app::TransferFunctionEditor editor(true);
    editor.setRange(0, 1000);
    editor.setPoints({{0, 0, {0, 0, 0}}, {1000, 1, {1, 1, 1}}});
    test::showWindow(editor, 300, 160);
    struct Count {
        int n = 0;
        int count() const { return n; }
    } edited;
    QObject::connect(&editor, &app::TransferFunctionEditor::pointsEdited, [&edited] { ++edited.n; });
    // A double-click on empty space adds a point there, its colour interpolated.
    const QPointF empty = editor.pointPosition(0) * 0.5 + editor.pointPosition(1) * 0.5 + QPointF(0, -20);
    QTest::mouseDClick(&editor, Qt::LeftButton, Qt::NoModifier, empty.toPoint());
    REQUIRE(editor.points().size() == 3);
    CHECK(editor.points()[1].value == Approx(500).margin(10));
    CHECK(editor.points()[1].colour[0] == Approx(0.5).margin(0.02));
    CHECK(edited.count() == 1);
    // Dragged: value and opacity follow the mouse, between its neighbours.
    const QPointF at = editor.pointPosition(1);
    drag(&editor, at, at + QPointF(-40, 30), Qt::LeftButton);
    CHECK(editor.points()[1].value < 450);
    CHECK(editor.points()[1].opacity < 0.5);
    CHECK(edited.count() == 2);
    // Right-click removes it; the last two stay.
    QTest::mouseClick(&editor, Qt::RightButton, Qt::NoModifier, editor.pointPosition(1).toPoint());
    CHECK(editor.points().size() == 2);
    QTest::mouseClick(&editor, Qt::RightButton, Qt::NoModifier, editor.pointPosition(1).toPoint());
    CHECK(editor.points().size() == 2);
    CHECK(edited.count() == 3);
}

namespace {
/// The main window on a sphere volume with the Volume rendering dock shown.
struct DockWindow {
    test::TempDir dir;
    test::OpenWindow w{test::writeSphereVolume(dir.path())};
    app::VolumeRenderingDock& dock = *w.window.volumeRenderingDock();
    DockWindow() { dock.show(); }
};
}  // namespace

TEST_CASE("VolumeRendering: in the window presets and on/off are undo steps and come back from a session", "[.gui]") {
    DockWindow d;
    test::OpenWindow& w = d.w;
    app::VolumeRenderingDock* dock = &d.dock;
    QUndoStack& undo = *w.window.undoStack();
    app::SurfaceView& view = *w.window.surfaceView();
    const std::filesystem::path& dir = d.dir.path();
    CHECK_FALSE(dock->settings().enabled);
    CHECK_FALSE(dock->settings().preset.empty());  // the dataset's default preset
    const auto before = dock->settings();
    const int steps = undo.count();

    // On, through the dock's check box: one undo step, and the 3-D view renders the volume.
    auto* enable = dock->findChild<QCheckBox*>();
    REQUIRE(enable);
    enable->click();
    CHECK(dock->settings().enabled);
    CHECK(undo.count() == steps + 1);
    CHECK(view.volumeRenderingStatus().shown);
    REQUIRE(dock->applyPreset("CT MIP"));
    CHECK(undo.count() == steps + 2);
    CHECK(dock->settings().mode == app::VolumeRenderMode::MaximumIntensity);
    CHECK(undo.undoText().toStdString() == "Volume rendering preset CT MIP");
    saveShot(w.window.captureWindow(), "volume-rendering-window.png");
    undo.undo();
    CHECK(dock->settings().mode == app::VolumeRenderMode::Composite);
    CHECK(dock->settings().preset == before.preset);
    CHECK(dock->settings().enabled);
    undo.undo();
    CHECK(dock->settings() == before);
    CHECK_FALSE(view.volumeRenderingStatus().shown);
    undo.redo();
    undo.redo();
    CHECK(dock->settings().preset == "CT MIP");
    REQUIRE(dock->applyPreset("CT lung"));
    const auto lung = dock->settings();

    // The session keeps it, per dataset.
    const QString session = QString::fromStdString((dir / "vr.isolab-session").string());
    REQUIRE(w.window.saveSession(session));
    app::MainWindow again;
    test::showWindow(again);
    QSignalSpy shown(&again, &app::MainWindow::volumeShown);
    REQUIRE(again.openSession(session));
    REQUIRE(test::waitUntil([&] { return shown.count() > 0 && !again.loading(); }));
    test::settle();
    CHECK(again.volumeRenderingDock()->settings() == lung);
    CHECK(again.surfaceView()->volumeRenderingStatus().shown);
    CHECK(again.volumeRenderingDock()->datasetKey() == dock->datasetKey());
}

TEST_CASE("VolumeRendering: the crop box is dragged by its handles in the 3-D view, clip planes by rows, each an undo step", "[.gui]") {
    DockWindow d;
    test::OpenWindow& w = d.w;
    app::VolumeRenderingDock* dock = &d.dock;
    QUndoStack& undo = *w.window.undoStack();
    app::SurfaceView& view = *w.window.surfaceView();
    dock->setRenderingEnabled(true);
    REQUIRE(view.volumeRenderingStatus().shown);
    // Cropping on, the box a little inside the volume's bounds.
    const auto bounds = view.volumeRenderingStatus().boundsMm;
    VolumeRenderingSettings s = dock->settings();
    s.cropping = true;
    for (int a = 0; a < 3; ++a) {
        s.cropMm[static_cast<std::size_t>(2 * a)] = bounds[static_cast<std::size_t>(2 * a)] + 2;
        s.cropMm[static_cast<std::size_t>(2 * a + 1)] = bounds[static_cast<std::size_t>(2 * a + 1)] - 2;
    }
    dock->changeSettings(s, "crop");
    CHECK_FALSE(view.cropHandlesShown());

    // The handles: shown at the settings' box.
    dock->cropHandlesBox()->click();
    test::settle();
    REQUIRE(view.cropHandlesShown());
    for (std::size_t i = 0; i < 6; ++i) CHECK(view.cropHandlesBounds()[i] == Approx(s.cropMm[i]).margin(1e-9));

    // Drag the +x (patient left) face's handle 12 mm towards the centre, as the camera shows x.
    const auto& b = s.cropMm;
    const geom::Point3 face{b[1], (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
    const geom::Point3 inward{b[1] - 12, face.y, face.z};
    const int steps = undo.count();
    test::gui::drag(view.renderWidget(), view.widgetPosition(face), view.widgetPosition(inward), Qt::LeftButton);
    test::settle();
    const auto dragged = dock->settings().cropMm;
    CAPTURE(dragged[0], dragged[1], b[1]);
    CHECK(undo.count() == steps + 1);
    CHECK(undo.undoText().toStdString() == "Volume crop box");
    CHECK(dragged[1] == Approx(b[1] - 12).margin(1.0));
    for (std::size_t i : {0, 2, 3, 4, 5}) CHECK(dragged[i] == Approx(b[i]).margin(1e-6));
    saveShot(w.window.captureWindow(), "volume-rendering-crop-handles.png");
    undo.undo();
    test::settle();
    CHECK(dock->settings().cropMm == b);
    CHECK(view.cropHandlesBounds()[1] == Approx(b[1]).margin(1e-9));  // the handles follow the undo

    // Clip planes in two rows: keep x ≥ 0 and z ≤ 5, one undo step each (and one for the position).
    auto* axis0 = dock->findChild<QComboBox*>("clipAxis0");
    auto* axis1 = dock->findChild<QComboBox*>("clipAxis1");
    auto* position1 = dock->findChild<QDoubleSpinBox*>("clipPosition1");
    REQUIRE(axis0);
    REQUIRE(axis1);
    REQUIRE(position1);
    const int before = undo.index();  // (the crop drag undone: the next step replaces it)
    axis0->setCurrentIndex(1);   // keep x ≥
    axis1->setCurrentIndex(6);   // keep z ≤
    position1->setValue(5);
    CHECK(undo.index() == before + 3);
    const auto& planes = dock->settings().clipPlanes;
    REQUIRE(planes.size() == 2);
    CHECK(planes[0].normal == std::array<double, 3>{1, 0, 0});
    CHECK(planes[1].normal == std::array<double, 3>{0, 0, -1});
    CHECK(planes[1].originMm[2] == 5);
    CHECK(view.volumeRenderingStatus().error.empty());
    undo.undo();
    undo.undo();
    REQUIRE(dock->settings().clipPlanes.size() == 1);
    CHECK(axis1->currentIndex() == 0);  // the rows follow the undo

    // Off: the handles go.
    dock->cropHandlesBox()->click();
    CHECK_FALSE(view.cropHandlesShown());
}
