// The RT dose of a CT's folder is washed over the slice views in colour, resampled through both
// volumes' exact geometry: the overlay's value at a slice pixel is the dose at that pixel's patient
// position (a dose linear in L makes the trilinear resampling exact). The dose is a scene node (an
// "overlay" child of the CT's volume node): shown, hidden, opened and removed as one undo step each,
// saved with the session and read again when it is reopened.
#include <catch2/catch.hpp>

#include <QTest>

#include <cmath>
#include <fstream>
#include <string>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TestSupport.h"
#include "window/MainWindow.h"
#include <QUndoStack>

#include "core/SceneDocument.h"
#include "docks/PluginPanels.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/volume/VolumeIO.h"
#include "views/SliceView.h"

using namespace isolab;

namespace {

constexpr const char* kCtUid = "1.2.826.0.1.3680043.9.7.20";
constexpr const char* kDoseUid = "1.2.826.0.1.3680043.9.7.21";
constexpr double kDoseOriginL = -20, kDoseStepMm = 4, kDoseGyPerStep = 0.5, kDoseBaseGy = 1;

/// Dose in Gy at an LPS point inside the dose grid: linear in L.
double doseAt(const geom::Vec3d& p) { return kDoseBaseGy + kDoseGyPerStep * (p.x - kDoseOriginL) / kDoseStepMm; }

/// An RT dose on a 10 x 10 x 4 grid, 4 mm apart, written by DCMTK's dump2dcm.
void writeDose(const std::filesystem::path& folder, const std::string& frameOfReference = {}) {
    const auto raw = folder / "dose.raw";
    {
        std::ofstream out(raw, std::ios::binary);
        for (int k = 0; k < 4; ++k)
            for (int j = 0; j < 10; ++j)
                for (int i = 0; i < 10; ++i) {
                    // Stored value s, Dose Grid Scaling 0.01: dose = base + step * i.
                    const auto s = static_cast<uint16_t>(std::lround((kDoseBaseGy + kDoseGyPerStep * i) / 0.01));
                    const char bytes[2] = {static_cast<char>(s & 0xff), static_cast<char>(s >> 8)};
                    out.write(bytes, 2);
                }
    }
    const auto dump = folder / "dose.dump";
    std::ofstream(dump) << "(0008,0016) UI =RTDoseStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.21.1]\n(0008,0060) CS [RTDOSE]\n"
                           "(0020,000e) UI [" << kDoseUid << "]\n"
                        << (frameOfReference.empty() ? std::string() : "(0020,0052) UI [" + frameOfReference + "]\n") << "(0020,0032) DS [-20\\-18\\-6]\n(0020,0037) DS [1\\0\\0\\0\\1\\0]\n"
                           "(0028,0002) US 1\n(0028,0004) CS [MONOCHROME2]\n(0028,0008) IS [4]\n(0028,0009) AT (3004,000c)\n"
                           "(0028,0010) US 10\n(0028,0011) US 10\n(0028,0030) DS [4\\4]\n(0028,0100) US 16\n(0028,0101) US 16\n"
                           "(0028,0102) US 15\n(0028,0103) US 0\n(3004,0002) CS [GY]\n(3004,000c) DS [0\\4\\8\\12]\n"
                           "(3004,000e) DS [0.01]\n(7fe0,0010) OW =" << raw.string() << "\n";
    const auto r = test::runProcess("dump2dcm", {"-q", dump.string(), (folder / "rtdose.dcm").string()});
    INFO(r.err);
    REQUIRE(r.status == 0);
    std::filesystem::remove(raw);
    std::filesystem::remove(dump);
}

/// A CT of a sphere on a 40 x 36 x 12 grid (1.5 x 1.5 x 2.5 mm) around the dose grid.
void writeCt(const std::filesystem::path& folder) {
    auto ct = test::allocatedVolume({40, 36, 12}, volume::ScalarType::Int16, {1.5, 1.5, 2.5}, {-30, -27, -14});
    test::fillFromPatient<int16_t>(ct, [](const geom::Vec3d& p) { return test::smoothSphere(p, {0, 0, 0}, 12, 1.5); });
    volume::DicomWriteOptions options;
    options.seriesUid = kCtUid;
    REQUIRE(volume::writeDicomSeries(ct, folder, options));
}

/// A CT in DIR/ct and its RT dose in DIR/plan (another folder); @p window shows the CT, its first
/// surface extracted.
void openCtBesideItsPlan(app::MainWindow& window, const std::filesystem::path& dir) {
    writeCt(dir / "ct");
    std::filesystem::create_directories(dir / "plan");
    writeDose(dir / "plan");
    test::showWindow(window);
    test::openVolume(window, dir / "ct");
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning(); }));
}

}  // namespace

TEST_CASE("MainWindow: the folder's RT dose is washed over the CT slices at the dose of each pixel's position", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    const auto folder = dir / "plan";
    writeCt(folder);
    writeDose(folder);

    app::MainWindow window;
    test::showWindow(window);
    std::vector<volume::DicomSeriesInfo> offered;
    window.setSeriesChooser([&](const std::vector<volume::DicomSeriesInfo>& series) {
        offered = series;
        return std::optional<std::string>(kCtUid);
    });
    test::openVolume(window, folder);
    REQUIRE(offered.size() == 2);
    auto* axial = window.sliceView(0);
    REQUIRE(test::waitUntil([&] { return axial->overlayShown(); }));
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning(); }));

    // The axial slice through z = 0 lies inside the dose grid (z from -6 to 6 mm).
    axial->setCrosshair({0, 0, 0});
    QTest::qWait(20);
    const auto* slice = axial->slice();
    REQUIRE(slice);
    int inside = 0;
    double worst = 0;
    for (int y = 0; y < slice->height; y += 3)
        for (int x = 0; x < slice->width; x += 3) {
            const auto p = slice->patientAt(x, y);
            const bool inDose = p.x > -19.9 && p.x < 15.9 && p.y > -17.9 && p.y < 17.9;
            const double v = axial->overlayValueAt(x, y);
            if (!inDose) continue;
            ++inside;
            REQUIRE_FALSE(std::isnan(v));
            worst = std::max(worst, std::abs(v - doseAt(p)));
        }
    CHECK(inside > 20);
    CHECK(worst < 1e-3);

    // It is drawn in colour (the CT is grey), and View > Dose overlay hides it.
    const auto colouredPixels = [&] {
        const QImage image = axial->grabImage();
        int coloured = 0;
        for (int y = 0; y < image.height(); y += 4)
            for (int x = 0; x < image.width(); x += 4) {
                const QColor c = image.pixelColor(x, y);
                if (std::abs(c.red() - c.green()) > 40 || std::abs(c.green() - c.blue()) > 40) ++coloured;
            }
        return coloured;
    };
    // (The crosshair and the contours are coloured too: count the difference.)
    const int withWash = colouredPixels();
    axial->setOverlayVisible(false);
    CHECK_FALSE(axial->overlayShown());
    const int withoutWash = colouredPixels();
    CAPTURE(withWash, withoutWash);
    CHECK(withWash > withoutWash + 500);

    // A dose on another frame of reference is not laid over this CT.
    writeDose(folder, "1.2.826.0.1.3680043.9.7.22");
    window.openPath(QString::fromStdString(folder.string()), QString::fromStdString(kCtUid));
    REQUIRE(test::waitUntil([&] { return window.document().hasVolume() && !window.loading(); }));
    REQUIRE(test::waitUntil([&] { return !window.doseOverlayLoading() && !window.surfaceJobsRunning(); }));
    CHECK_FALSE(window.sliceView(0)->overlayShown());
}

TEST_CASE("MainWindow: File > Open RT Dose washes a dose from another folder over the open CT", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    app::MainWindow window;
    openCtBesideItsPlan(window, dir.path());
    auto* axial = window.sliceView(0);
    CHECK_FALSE(axial->overlayShown());
    // A folder without a dose says so and changes nothing.
    window.openDoseOverlay(dir / "ct");
    REQUIRE(test::waitUntil([&] { return !window.doseOverlayLoading(); }));
    QTest::qWait(20);
    CHECK_FALSE(axial->overlayShown());
    // A file of the dose's folder stands for its folder.
    window.openDoseOverlay(dir / "plan" / "rtdose.dcm");
    REQUIRE(test::waitUntil([&] { return !window.doseOverlayLoading(); }));
    axial->setCrosshair({0, 0, 0});
    QTest::qWait(20);
    REQUIRE(test::waitUntil([&] { return axial->overlayShown(); }));
    const auto* slice = axial->slice();
    REQUIRE(slice);
    const int x = slice->width / 2, y = slice->height / 2;
    CHECK(axial->overlayValueAt(x, y) == Approx(doseAt(slice->patientAt(x, y))).margin(1e-3));
}

TEST_CASE("MainWindow: the RT dose is an overlay node of the CT's volume node: undoable, hidden through its node, kept by sessions", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    app::MainWindow window;
    openCtBesideItsPlan(window, dir.path());
    auto* axial = window.sliceView(0);
    app::Document& document = window.document();
    REQUIRE(document.overlayNode() == plugin::kNoNode);
    QUndoStack& undo = *window.undoStack();
    const int steps = undo.count();

    // File > Open RT Dose: one undo step that adds the overlay node under the volume node.
    window.openDoseOverlay(dir / "plan");
    REQUIRE(test::waitUntil([&] { return !window.doseOverlayLoading(); }));
    axial->setCrosshair({0, 0, 0});
    REQUIRE(test::waitUntil([&] { return axial->overlayShown(); }));
    const plugin::NodeId node = document.overlayNode();
    REQUIRE(node != plugin::kNoNode);
    const plugin::Node& overlay = document.scene().node(node);
    CHECK(overlay.type == "overlay");
    CHECK(overlay.parent == document.volumeNode());
    CHECK(std::get<std::string>(*overlay.property("series")) == kDoseUid);
    REQUIRE(overlay.volume);
    const auto doseDims = overlay.volume->dims();  // (the node reference does not outlive the undo below)
    CHECK(doseDims[0] > 1);
    CHECK(undo.count() == steps + 1);
    CHECK(plugin::checkScene(document.scene()));

    // Hidden and shown again through its node's "visible" (what View > Dose overlay pushes).
    REQUIRE(window.pluginPanels()->push(std::make_unique<plugin::SetPropertyCommand>(node, "visible", plugin::Value(false))));
    CHECK_FALSE(document.overlayShown());
    CHECK_FALSE(axial->overlayShown());
    undo.undo();
    CHECK(document.overlayShown());
    CHECK(axial->overlayShown());
    // Undoing the open removes the node and the wash; redo brings both back.
    undo.undo();
    CHECK(document.overlayNode() == plugin::kNoNode);
    CHECK_FALSE(axial->overlayShown());
    undo.redo();
    REQUIRE(document.overlayNode() == node);
    CHECK(axial->overlayShown());

    // Deleting the node (the Scene dock's Delete) removes the wash too.
    REQUIRE(window.pluginPanels()->push(std::make_unique<plugin::RemoveNodeCommand>(node)));
    CHECK_FALSE(axial->overlayShown());
    undo.undo();
    CHECK(axial->overlayShown());

    // A session keeps the node, hidden; reopened, its voxels are read again from the dose's folder.
    REQUIRE(window.pluginPanels()->push(std::make_unique<plugin::SetPropertyCommand>(node, "visible", plugin::Value(false))));
    const QString session = QString::fromStdString((dir / "dose.isolab.json").string());
    REQUIRE(window.saveSession(session));
    app::MainWindow restored;
    test::showWindow(restored);
    REQUIRE(restored.openSession(session));
    REQUIRE(test::waitUntil([&] { return restored.document().hasVolume() && !restored.loading() && !restored.surfaceJobsRunning(); }));
    REQUIRE(test::waitUntil([&] { return !restored.doseOverlayLoading(); }));
    const plugin::NodeId again = restored.document().overlayNode();
    REQUIRE(again != plugin::kNoNode);
    REQUIRE(test::waitUntil([&] { return restored.document().overlayVolume() != nullptr; }));
    CHECK_FALSE(restored.document().overlayShown());
    CHECK(restored.document().overlayVolume()->dims() == doseDims);
    REQUIRE(restored.pluginPanels()->push(std::make_unique<plugin::SetPropertyCommand>(again, "visible", plugin::Value(true))));
    auto* restoredAxial = restored.sliceView(0);
    restoredAxial->setCrosshair({0, 0, 0});
    REQUIRE(test::waitUntil([&] { return restoredAxial->overlayShown(); }));
    const auto* slice = restoredAxial->slice();
    REQUIRE(slice);
    const int x = slice->width / 2, y = slice->height / 2;
    CHECK(restoredAxial->overlayValueAt(x, y) == Approx(doseAt(slice->patientAt(x, y))).margin(1e-3));
}
