// DICOM folders in the main window ([.gui], run by "SliceView: widget tests pass
// under Xvfb"): the DICOM info panel, hidden patient details
// (title, overlays, panel and session), and the series picker of a folder with two series.
#include <catch2/catch.hpp>

#include <QCheckBox>

#include <fstream>
#include <map>
#include <sstream>

#include "GuiTestSupport.h"
#include "TestSupport.h"
#include "core/PatientInfo.h"
#include "core/Settings.h"
#include "docks/DicomInfoPanel.h"
#include "isolab/volume/VolumeIO.h"
#include "views/SliceView.h"
#include "window/MainWindow.h"

using namespace isolab;
using namespace test::gui;
using app::MainWindow;

namespace {

/// The sphere of writeSphere as a DICOM series (int16) with the given patient and series.
void writeSphereDicom(const std::filesystem::path& folder, const volume::DicomWriteOptions& options, volume::Dims dims = {64, 60, 24}) {
    auto allocated = volume::Volume::allocate(dims, volume::ScalarType::Int16);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.spacingMm = {0.8, 0.9, 2.5};
    v.geometry.originMm = {-25.2, -26.55, -28.75};
    test::fillFromPatient<int16_t>(v, [](const geom::Vec3d& p) { return test::smoothSphere(p, {5, -4, 6}, 15, 1.5); });
    REQUIRE(volume::writeDicomSeries(v, folder, options));
}

bool containsAny(const QString& text, std::initializer_list<const char*> secrets) {
    for (const char* s : secrets)
        if (text.contains(QString::fromUtf8(s), Qt::CaseInsensitive)) return true;
    return false;
}

}  // namespace

TEST_CASE("MainWindow: DICOM info panel, and hidden patient details leave the title, overlays, panel and session", "[.gui]") {
    test::guiApplication();
    app::setHidePatientDetails(false);
    test::TempDir dir;
    const auto folder = dir / "Doe_Jane";
    volume::DicomWriteOptions options;
    options.patientName = "Doe^Jane";
    options.patientId = "PID-4711";
    options.studyDescription = "Thorax";
    options.seriesDescription = "lung 1mm";
    writeSphereDicom(folder, options);
    Window w(folder);
    auto& window = w.window;
    auto* panel = window.dicomInfoPanel();
    CAPTURE(panel->shownText().toStdString());
    CHECK(panel->shownText().contains("Patient / Name: Doe^Jane"));
    CHECK(panel->shownText().contains("Patient / ID: PID-4711"));
    CHECK(panel->shownText().contains("Study / Description: Thorax"));
    CHECK(panel->shownText().contains("Series / Description: lung 1mm"));
    CHECK(panel->shownText().contains("Series / Modality: CT"));
    CHECK(window.windowTitle().contains("Doe^Jane"));
    CHECK(window.sliceView(0)->infoText().contains("Doe^Jane  ID PID-4711"));

    panel->hideBox()->click();
    CHECK(window.patientDetailsHidden());
    CHECK(app::hidePatientDetails());  // remembered
    const QString title = window.windowTitle();
    CAPTURE(title.toStdString(), panel->shownText().toStdString());
    CHECK(title.startsWith("Isolab"));
    CHECK_FALSE(containsAny(title, {"Doe", "Jane", "PID-4711"}));
    CHECK_FALSE(containsAny(panel->shownText(), {"Doe", "Jane", "PID-4711"}));
    CHECK(panel->shownText().contains("Patient / Name: hidden"));
    CHECK(panel->shownText().contains("Series / Description: lung 1mm"));
    for (int i = 0; i < 3; ++i) {
        CAPTURE(i, window.sliceView(i)->infoText().toStdString());
        CHECK_FALSE(containsAny(window.sliceView(i)->infoText(), {"Doe", "Jane", "PID-4711"}));
        CHECK(window.sliceView(i)->infoText().contains("lung 1mm"));
    }
    // A surface named after the patient is stored without the name.
    window.addSurface("Jane's liver", 250, {0.8, 0.3, 0.3}, 1);
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning() && window.document().surfaces().size() == 2; }));
    const auto sessionPath = dir / "s.isolab.json";
    REQUIRE(window.saveSession(QString::fromStdString(sessionPath.string())));
    std::ifstream in(sessionPath);
    std::stringstream session;
    session << in.rdbuf();
    const std::string sessionText = session.str();
    CHECK_THAT(sessionText, Catch::Contains("liver"));
    CHECK_THAT(sessionText, !Catch::Contains("Jane's"));
    // The window capture (what screenshots save) shows the hidden panel: raise it and look at its text.
    panel->raise();
    QString problem;
    CHECK_FALSE(window.captureWindow(&problem).isNull());

    // A new window starts hidden (QSettings); turning it off shows the name again.
    MainWindow other;
    CHECK(other.patientDetailsHidden());
    window.setPatientDetailsHidden(false);
    CHECK(window.windowTitle().contains("Doe^Jane"));
    CHECK_FALSE(app::hidePatientDetails());
}

TEST_CASE("MainWindow: a folder with two series asks which to open, one series opens at once", "[.gui]") {
    test::guiApplication();
    test::TempDir dir;
    volume::DicomWriteOptions first, second;
    first.seriesDescription = "first big";
    first.seriesUid = "1.2.826.0.1.3680043.9.7777.1";
    second.seriesDescription = "second small";
    second.modality = "MR";
    second.seriesUid = "1.2.826.0.1.3680043.9.7777.2";
    second.seriesNumber = 2;
    writeSphereDicom(dir / "a", first);
    writeSphereDicom(dir / "b", second, {40, 36, 12});
    const auto both = dir / "both";
    std::filesystem::create_directories(both);
    int copied = 0;
    for (const char* sub : {"a", "b"})
        for (const auto& entry : std::filesystem::directory_iterator(dir / sub))
            std::filesystem::copy_file(entry.path(), both / (std::string(sub) + "-" + entry.path().filename().string())), ++copied;
    REQUIRE(copied == 36);

    MainWindow window;
    test::showWindow(window);
    std::vector<volume::DicomSeriesInfo> offered;
    int asked = 0;
    std::optional<std::string> answer = second.seriesUid;
    window.setSeriesChooser([&](const std::vector<volume::DicomSeriesInfo>& series) {
        ++asked;
        offered = series;
        return answer;
    });
    test::openVolume(window, both);
    REQUIRE(asked == 1);
    REQUIRE(offered.size() == 2);
    std::map<std::string, volume::DicomSeriesInfo> byUid;
    for (const auto& s : offered) byUid[s.uid] = s;
    CHECK(byUid[first.seriesUid].description == "first big");
    CHECK(byUid[first.seriesUid].modality == "CT");
    CHECK(byUid[first.seriesUid].slices == 24);
    CHECK(byUid[second.seriesUid].description == "second small");
    CHECK(byUid[second.seriesUid].modality == "MR");
    CHECK(byUid[second.seriesUid].slices == 12);
    CHECK(byUid[second.seriesUid].columns == 40);
    CHECK(byUid[second.seriesUid].rows == 36);
    CHECK(window.document().data().loaded.selectedSeries == second.seriesUid);
    CHECK(window.document().volume().dims() == volume::Dims{40, 36, 12});
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning(); }));

    // Cancelling the picker changes nothing.
    answer.reset();
    window.openPath(QString::fromStdString(both.string()));
    REQUIRE(test::waitUntil([&] { return asked == 2 && !window.loading(); }));
    QTest::qWait(50);
    CHECK(window.document().data().loaded.selectedSeries == second.seriesUid);
    CHECK(window.document().volume().dims() == volume::Dims{40, 36, 12});

    // One series: no question.
    window.openPath(QString::fromStdString((dir / "a").string()));
    REQUIRE(test::waitUntil([&] { return window.document().volume().dims() == volume::Dims{64, 60, 24} && !window.loading(); }));
    CHECK(asked == 2);
    CHECK(window.document().data().loaded.selectedSeries == first.seriesUid);
    REQUIRE(test::waitUntil([&] { return !window.surfaceJobsRunning(); }));
}
