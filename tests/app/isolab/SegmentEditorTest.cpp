// The Segmentation dock on a real window: a label map node of the open volume, threshold, brush
// strokes in a slice view, region growing from a click, surfaces into the scene, each one undo
// step; the segments drawn over the slices; the label map saved with the session and read back.
#include <catch2/catch.hpp>

#include <QTest>
#include <QUndoStack>

#include <cmath>
#include <map>

#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TestSupport.h"
#include "core/LabelMapDocument.h"
#include "docks/SegmentEditor.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/VolumeIO.h"
#include "views/SliceView.h"
#include "window/MainWindow.h"

using namespace isolab;

namespace {

constexpr double kPi = 3.14159265358979323846;
const geom::Vec3d kCentre{5, -4, 6};  // writeSphereVolume's sphere: radius 15 mm
constexpr double kRadius = 15;

int64_t countOf(const volume::Volume& labels, volume::Label l) {
    const auto* v = labels.dataAs<volume::Label>();
    return std::count(v, v + labels.voxelCount(), l);
}

void waitIdle(app::SegmentEditor& editor) {
    REQUIRE(test::waitUntil([&] { return !editor.busy(); }));
    test::settle();
}

double segmentVolumeMl(const app::MainWindow& window, volume::Label l) {
    const auto stats = volume::segmentStatistics(*const_cast<app::MainWindow&>(window).document().volumePayload(),
                                                 *const_cast<app::MainWindow&>(window).document().labelMap(), l);
    return stats.empty() ? 0.0 : stats[0].volumeMl();
}

}  // namespace

TEST_CASE("Segmentation dock: threshold, brush, grow and surfaces, each one undo step", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::TempDir dir;
    app::MainWindow window;
    test::showWindow(window, 1500, 950);
    test::openVolume(window, test::gui::writeSphere(dir));
    auto* editor = window.segmentEditor();
    REQUIRE(editor);
    editor->show();
    auto& doc = window.document();
    auto* undo = window.undoStack();

    // A new segmentation: the volume's geometry, one segment, one undo step.
    CHECK_FALSE(doc.labelMap());
    CHECK_FALSE(editor->applyThreshold());
    CHECK(editor->statusText().contains("segmentation first"));
    const int before = undo->count();
    REQUIRE(editor->newSegmentation());
    REQUIRE(doc.labelMap());
    CHECK(undo->count() == before + 1);
    CHECK(doc.labelMap()->dims() == doc.volume().dims());
    CHECK(volume::checkLabelMap(doc.volume(), *doc.labelMap()));
    REQUIRE(doc.segments().size() == 1);
    CHECK(editor->currentLabel() == 1);

    // Threshold: the sphere, measured from the true (anisotropic) geometry.
    editor->setRange(500, 5000);
    REQUIRE(editor->applyThreshold());
    waitIdle(*editor);
    const double truthMl = 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius / 1000;
    CHECK(segmentVolumeMl(window, 1) == Approx(truthMl).epsilon(0.03));
    REQUIRE(editor->statisticsRows().size() == 1);
    CHECK(editor->statisticsRows()[0].startsWith("1  Segment 1  14."));
    // Drawn over the slices: the axial view through the centre shows the segment's disc.
    window.document().setCrosshairMm(kCentre);
    test::settle();
    auto* axial = window.sliceView(0);
    const int64_t discPixels = axial->labelledPixels();
    const double pixelMm = axial->slice()->pixelSizeMm;
    CHECK(double(discPixels) * pixelMm * pixelMm == Approx(kPi * kRadius * kRadius).epsilon(0.08));
    const auto thresholded = doc.labelMap();
    undo->undo();
    CHECK(countOf(*doc.labelMap(), 1) == 0);
    CHECK(axial->labelledPixels() == 0);
    undo->redo();
    CHECK(doc.labelMap() == thresholded);

    // A second segment painted with the 2-D brush in the axial view: one slice, one undo step.
    REQUIRE(editor->addSegment());
    CHECK(editor->currentLabel() == 2);
    editor->setBrushRadiusMm(4);
    editor->setOnlyBackground(true);
    editor->useBrush(0);
    CHECK(axial->tool() == app::SliceTool::Paint);
    const geom::Vec3d corner{kCentre.x - 16, kCentre.y - 16, kCentre.z};  // outside the sphere
    const QPointF from = axial->widgetAtPatient(corner), to = axial->widgetAtPatient({corner.x - 6, corner.y, corner.z});
    const int beforeStroke = undo->count();
    test::gui::drag(axial->renderWidget(), from, to, Qt::LeftButton);
    test::settle();
    CHECK(undo->count() == beforeStroke + 1);
    const auto painted = doc.labelMap();
    const auto stats = volume::segmentStatistics(*doc.volumePayload(), *painted, 2);
    REQUIRE(stats.size() == 1);
    CHECK(stats[0].firstVoxel[2] == stats[0].lastVoxel[2]);  // a disc in one slice
    // A 6 mm stroke of a 4 mm brush: a stadium of 8 x 14 mm in the slice's plane.
    const double area = double(stats[0].voxels) * 0.8 * 0.9;
    CHECK(area == Approx(kPi * 16 + 6 * 8).epsilon(0.2));
    CHECK(countOf(*painted, 1) == countOf(*thresholded, 1));  // only background was painted
    // Erase it again with the eraser, then undo both.
    editor->useBrush(1);
    test::gui::drag(axial->renderWidget(), from, to, Qt::LeftButton);
    test::settle();
    CHECK(countOf(*doc.labelMap(), 2) == 0);
    undo->undo();
    CHECK(doc.labelMap() == painted);

    // Region growing from a click in the sphere (segment 3, over everything).
    REQUIRE(editor->addSegment());
    editor->setOnlyBackground(false);
    editor->useBrush(2);
    test::gui::click(axial->renderWidget(), axial->widgetAtPatient(kCentre));
    waitIdle(*editor);
    CHECK(countOf(*doc.labelMap(), 3) == countOf(*thresholded, 1));
    CHECK(countOf(*doc.labelMap(), 1) == 0);
    editor->useBrush(-1);
    CHECK(axial->tool() == app::SliceTool::Navigate);

    // Surfaces: a closed mesh per segment shown, added to the scene as one undo step.
    const int beforeSurfaces = undo->count();
    REQUIRE(editor->makeSurfaces(0));
    waitIdle(*editor);
    CHECK(undo->count() == beforeSurfaces + 1);
    std::map<std::string, double> meshVolumes;
    for (plugin::NodeId id : doc.scene().nodeIds()) {
        const auto& n = doc.scene().node(id);
        if (n.type != "mesh" || !n.mesh || n.name.find("surface") == std::string::npos) continue;
        CHECK(geom::analyseTopology(*n.mesh).watertight());
        meshVolumes[n.name] = geom::enclosedVolumeMm3(*n.mesh);
    }
    // Segment 1 is empty now (grown over), segment 2 holds the stroke (its erasing was undone).
    REQUIRE(meshVolumes.size() == 2);
    CHECK(meshVolumes["Segment 2 surface"] == Approx(segmentVolumeMl(window, 2) * 1000).epsilon(1e-4));
    CHECK(meshVolumes["Segment 3 surface"] == Approx(segmentVolumeMl(window, 3) * 1000).epsilon(1e-4));
    CHECK(window.surfaceView()->modelIds().size() >= 1);

    // Exports: the label map as NIfTI (read back equal) and the surfaces as STL.
    const auto niftiPath = dir / "labels.nii.gz";
    REQUIRE(editor->exportLabelMap(QString::fromStdString(niftiPath.string())));
    auto read = volume::readVolume(niftiPath);
    REQUIRE(read);
    auto back = volume::asLabelMap(read->volume, doc.volume());
    REQUIRE(back);
    CHECK(countOf(*back, 3) == countOf(*doc.labelMap(), 3));
    // As DICOM SEG: with patient details hidden, anonymised.
    window.setPatientDetailsHidden(true);
    const auto segPath = dir / "labels.dcm";
    REQUIRE(editor->exportLabelMap(QString::fromStdString(segPath.string())));
    window.setPatientDetailsHidden(false);
    const auto dump = test::runProcess("dcmdump", {"-q", "+P", "PatientName", "+P", "Modality", "+P", "NumberOfFrames", segPath.string()});
    REQUIRE(dump.status == 0);
    CHECK_THAT(dump.out, Catch::Contains("[Anonymous^]"));
    CHECK_THAT(dump.out, Catch::Contains("[SEG]"));
    REQUIRE(editor->exportSurfaces(QString::fromStdString((dir / "seg.stl").string()), 2));
    CHECK(std::filesystem::exists(dir / "seg-2.stl"));
    CHECK(std::filesystem::exists(dir / "seg-3.stl"));
    if (const char* shots = std::getenv("ISOLAB_TEST_SCREENSHOT_DIR"))
        window.grab().save(QString::fromStdString((std::filesystem::path(shots) / "segmentation-dock.png").string()));
}

TEST_CASE("Segmentation dock: the label map and its segments are saved with the session and read back", "[.gui]") {
    ::setenv("ISOLAB_PLUGIN_PATH", ISOLAB_PLUGIN_DIR, 1);
    test::guiApplication();
    test::TempDir dir;
    const auto session = QString::fromStdString((dir / "work.isolab.json").string());
    std::shared_ptr<const volume::Volume> saved;
    {
        app::MainWindow window;
        test::showWindow(window);
        test::openVolume(window, test::gui::writeSphere(dir));
        auto* editor = window.segmentEditor();
        REQUIRE(editor->newSegmentation());
        editor->setRange(500, 5000);
        REQUIRE(editor->applyThreshold());
        waitIdle(*editor);
        REQUIRE(editor->addSegment());
        auto segments = window.document().segments();
        REQUIRE(segments.size() == 2);
        saved = window.document().labelMap();
        REQUIRE(window.saveSession(session));
        // The sidecar beside the session; saving again after an edit replaces it.
        int sidecars = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir.path()))
            sidecars += e.path().filename().string().rfind("work.isolab.json.labels-", 0) == 0;
        CHECK(sidecars == 1);
        REQUIRE(editor->keepLargest());
        waitIdle(*editor);
        volume::Brush brush{{-15, -20, 6}, 3, std::nullopt};
        auto copy = volume::editable(*window.document().labelMap());
        REQUIRE(copy);
        volume::paint(*copy, brush, 2);
        REQUIRE(window.pluginPanels());
        saved = std::make_shared<const volume::Volume>(std::move(*copy));
        REQUIRE(window.pluginPanels()->push(std::make_unique<app::SetLabelsCommand>(window.document().labelMapNode(), saved, "paint")));
        REQUIRE(window.saveSession(session));
        sidecars = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir.path()))
            sidecars += e.path().filename().string().rfind("work.isolab.json.labels-", 0) == 0;
        CHECK(sidecars == 1);
    }
    app::MainWindow restored;
    test::showWindow(restored);
    REQUIRE(restored.openSession(session));
    REQUIRE(test::waitUntil([&] { return restored.document().hasVolume() && !restored.loading() && restored.document().labelMap(); }));
    const auto& labels = *restored.document().labelMap();
    REQUIRE(labels.dims() == saved->dims());
    CHECK(std::equal(labels.dataAs<volume::Label>(), labels.dataAs<volume::Label>() + labels.voxelCount(), saved->dataAs<volume::Label>()));
    REQUIRE(restored.document().segments().size() == 2);
    CHECK(restored.document().segments()[1].name == "Segment 2");
    CHECK(countOf(labels, 2) > 0);
}
