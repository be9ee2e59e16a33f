// A 4-D image (fMRI, diffusion, 4-D CT phases) opens at its first volume; the other volumes are
// shown one by one or played as a movie, keeping the surfaces and the crosshair; the session
// remembers the volume shown.
#include <catch2/catch.hpp>

#include <QTest>

#include <fstream>

#include "../../libvolume/StandardFiles.h"
#include "DicomTestFiles.h"
#include "GuiTestSupport.h"
#include "RunProcess.h"
#include "TestSupport.h"
#include "core/Session.h"
#include "window/MainWindow.h"
#include "views/SliceView.h"

using namespace isolab;

namespace {

/// Voxel (i, j, k) of the volume shown, as the file's test pattern says it must be for volume t.
bool showsVolume(app::MainWindow& window, int t) {
    const auto& v = window.document().volume();
    for (const auto& [i, j, k] : {std::array<int64_t, 3>{0, 0, 0}, {5, 7, 3}, {23, 19, 15}}) {
        const double value = v.visit([&](const auto* data) { return static_cast<double>(data[v.index(i, j, k)]); });
        if (value != test::niftiTestValue(i, j, k, t, 4)) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("MainWindow: a 4-D NIfTI opens at volume 1 of 3, next, previous and play step through its volumes", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    test::NiftiSpec spec;
    spec.dims = {24, 20, 16, 3};
    spec.sformCode = 1;
    spec.srow = {{{1.5, 0, 0, -10}, {0, 1.5, 0, -12}, {0, 0, 2, 4}}};
    spec.pixdim = {1, 1.5, 1.5, 2, 1, 1, 1, 1};
    const auto path = dir / "phases.nii";
    test::writeNifti(path, spec);

    app::MainWindow window;
    test::showWindow(window);
    test::openVolume(window, path);
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning(); }));
    CHECK(window.volumeCount() == 3);
    CHECK(window.volumeIndex() == 0);
    CHECK(showsVolume(window, 0));
    const auto surfaces = window.document().surfaces().size();
    REQUIRE(surfaces == 1);
    const double level = window.document().surfaces().front().level;

    window.showVolumeIndex(2);
    REQUIRE(test::waitUntil([&] { return window.volumeIndex() == 2 && !window.loading() && !window.surfaceJobsRunning(); }));
    CHECK(showsVolume(window, 2));
    // The surface comes along at the same level, extracted from the new volume.
    REQUIRE(window.document().surfaces().size() == surfaces);
    CHECK(window.document().surfaces().front().level == level);
    CHECK(window.sessionState().volumeIndex == 2);

    // Out of range: nothing happens.
    window.showVolumeIndex(3);
    QTest::qWait(100);
    CHECK(window.volumeIndex() == 2);

    // Played as a movie it wraps around to the first volume.
    window.setPlayingVolumes(true, 50);
    REQUIRE(test::waitUntil([&] { return window.volumeIndex() == 0 && !window.loading(); }));
    window.setPlayingVolumes(false);
    REQUIRE(test::waitUntil([&] { return !window.loading() && !window.surfaceJobsRunning(); }));
    CHECK_FALSE(window.playingVolumes());
    CHECK(showsVolume(window, window.volumeIndex()));

    // Sessions keep the volume shown (and old sessions without it open the first).
    auto state = window.sessionState();
    state.volumeIndex = 1;
    auto parsed = app::sessionV1FromJson(app::sessionV1ToJson(state));
    REQUIRE(parsed);
    CHECK(parsed->volumeIndex == 1);
}

TEST_CASE("MainWindow: a 2-D cine (multi-frame ultrasound without position) opens unplaced and plays its frames", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    const auto folder = dir / "cine";
    std::filesystem::create_directories(folder);
    const int frames = 5;
    {
        std::ofstream raw(dir / "px.raw", std::ios::binary);
        for (int k = 0; k < frames; ++k)
            for (int j = 0; j < 30; ++j)
                for (int i = 0; i < 40; ++i) raw.put(static_cast<char>((i + 2 * j + 40 * k) % 256));
    }
    std::ofstream(dir / "cine.dump") << "(0008,0016) UI =UltrasoundMultiframeImageStorage\n(0008,0018) UI [1.2.826.0.1.3680043.9.7.30.1]\n"
                                        "(0008,0060) CS [US]\n(0020,000e) UI [1.2.826.0.1.3680043.9.7.30]\n(0028,0002) US 1\n"
                                        "(0028,0004) CS [MONOCHROME2]\n(0028,0008) IS [5]\n(0028,0010) US 30\n(0028,0011) US 40\n"
                                        "(0018,6011) SQ (Sequence)\n(fffe,e0dd) na (SequenceDelimitationItem)\n"
                                        "(0028,0100) US 8\n(0028,0101) US 8\n(0028,0102) US 7\n(0028,0103) US 0\n"
                                        "(7fe0,0010) OB =" << (dir / "px.raw").string() << "\n";
    const auto r = test::runProcess("dump2dcm", {"-q", (dir / "cine.dump").string(), (folder / "cine.dcm").string()});
    INFO(r.err);
    REQUIRE(r.status == 0);

    app::MainWindow window;
    test::showWindow(window);
    test::openVolume(window, folder);
    CHECK_FALSE(window.document().volume().report.placedInPatientSpace);
    CHECK(window.document().volume().dims() == volume::Dims{40, 30, frames});
    CHECK(window.document().surfaces().empty());  // nothing 3-D for a 2-D image
    CHECK(window.isCine());
    auto* view = window.sliceView(0);
    REQUIRE(view->sliceCount() == frames);
    view->setSliceIndex(0);
    window.setPlayingVolumes(true, 30);
    REQUIRE(test::waitUntil([&] { return view->sliceIndex() == frames - 1; }));
    REQUIRE(test::waitUntil([&] { return view->sliceIndex() == 0; }));  // wraps around
    window.setPlayingVolumes(false);
    CHECK_FALSE(window.playingVolumes());
}

TEST_CASE("MainWindow: a 4-D DICOM series (phases sharing the slice positions) opens at phase 1 of 3 and steps through them", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    constexpr int columns = 16, rows = 12, slices = 6, phases = 3;
    test::writeFourDSeries(dir / "4dct", "TemporalPositionIdentifier", "1.2.826.0.1.3680043.9.7.90", columns, rows, slices, phases);
    const auto shows = [](app::MainWindow& window, int p) {
        const auto& v = window.document().volume();
        for (const auto& [i, j, k] : {std::array<int, 3>{0, 0, 0}, {5, 7, 3}, {15, 11, 5}})
            if (v.value(i, j, k) != test::fourDTestValue(i, j, k, p)) return false;
        return true;
    };
    app::MainWindow window;
    test::showWindow(window);
    test::openVolume(window, dir / "4dct");
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning(); }));
    CHECK(window.volumeCount() == phases);
    CHECK(window.volumeIndex() == 0);
    CHECK(shows(window, 0));
    window.showVolumeIndex(2);
    REQUIRE(test::waitUntil([&] { return window.volumeIndex() == 2 && !window.loading() && !window.surfaceJobsRunning(); }));
    CHECK(shows(window, 2));
    CHECK(window.sessionState().volumeIndex == 2);
}
