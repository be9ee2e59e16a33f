// The Open from PACS dialog against a real Orthanc: search, the series of a study, retrieve into
// the cache folder (the volume reads back the same), a wrong AE title shown in the status line,
// and the saved nodes in QSettings.
#include <catch2/catch.hpp>

#include <QApplication>
#include <QCoreApplication>
#include <QLabel>
#include <QSettings>
#include <QSignalSpy>
#include <QTreeWidget>

#include "NetTestData.h"
#include "docks/PacsDialog.h"

using namespace isolab;
using isolab::app::PacsDialog;
using isolab::app::PacsNode;

namespace {

QApplication& application() {
    static int argc = 1;
    static char name[] = "test_pacs_dialog";
    static char* argv[] = {name, nullptr};
    qputenv("QT_QPA_PLATFORM", "offscreen");
    static QApplication app(argc, argv);
    QCoreApplication::setOrganizationName(QStringLiteral("isolab-test-pacs-dialog"));
    return app;
}

PacsNode orthancNode(const test::SharedPacs& pacs, const QString& protocol) {
    PacsNode node;
    node.name = QStringLiteral("test orthanc");
    node.protocol = protocol;
    node.host = QStringLiteral("127.0.0.1");
    node.port = pacs.server.dicomPort();
    node.calledAeTitle = QString::fromStdString(pacs.server.aeTitle());
    node.callingAeTitle = QStringLiteral("ISOLAB");
    node.receivePort = pacs.server.modalityPort();
    node.url = QString::fromStdString(pacs.server.dicomWebUrl());
    return node;
}

/// Waits for the dialog's job to end; its success.
bool waitFinished(QSignalSpy& spy) {
    const int before = spy.count();
    for (int i = 0; i < 1200 && spy.count() == before; ++i) spy.wait(100);  // 120 s at most, never a hang
    REQUIRE(spy.count() > before);
    return spy.last().at(0).toBool();
}

/// The status line (where failures are shown).
std::string status(PacsDialog& dialog) { return dialog.findChild<QLabel*>(QStringLiteral("status"))->text().toStdString(); }

QTreeWidget* tree(PacsDialog& dialog, const char* name) { return dialog.findChild<QTreeWidget*>(QString::fromLatin1(name)); }

}  // namespace

TEST_CASE("PacsDialog: search, list a study's series, retrieve one into the cache and report its folder", "[pacs-dialog][net]") {
    application();
    auto& pacs = test::sharedPacs();
    for (const QString& protocol : {QStringLiteral("C-GET"), QStringLiteral("C-MOVE"), QStringLiteral("DICOMweb")}) {
        CAPTURE(protocol.toStdString());
        test::TempDir cache;
        PacsDialog dialog;
        dialog.setCacheFolder(QString::fromStdString(cache.path().string()));
        dialog.setCurrentNode(orthancNode(pacs, protocol));
        QSignalSpy finished(&dialog, &PacsDialog::finished);
        QSignalSpy retrieved(&dialog, &PacsDialog::seriesRetrieved);
        dialog.search();
        REQUIRE(waitFinished(finished));
        QTreeWidget* studies = tree(dialog, "studies");
        QTreeWidget* series = tree(dialog, "series");
        INFO(status(dialog));
        REQUIRE(studies->topLevelItemCount() == 2);
        CHECK(studies->topLevelItem(0)->text(6).toStdString() == pacs.ct.studyUid);
        CHECK(studies->topLevelItem(0)->text(0) == QStringLiteral("Isolab^Phantom"));
        studies->topLevelItem(0)->setSelected(true);  // lists the study's series
        REQUIRE(waitFinished(finished));
        REQUIRE(series->topLevelItemCount() == 2);
        QTreeWidgetItem* mr = nullptr;
        for (int i = 0; i < series->topLevelItemCount(); ++i)
            if (series->topLevelItem(i)->text(4).toStdString() == pacs.mr.seriesUid) mr = series->topLevelItem(i);
        REQUIRE(mr);
        CHECK(mr->text(1) == QStringLiteral("MR"));
        CHECK(mr->text(3) == QString::number(pacs.mr.slices));
        mr->setSelected(true);
        dialog.retrieveSelected();
        const bool ok = waitFinished(finished);
        INFO(status(dialog));
        REQUIRE(ok);
        REQUIRE(retrieved.count() == 1);
        const std::filesystem::path folder = retrieved.first().at(0).toString().toStdString();
        CHECK(folder.parent_path() == cache.path());
        test::requireSameVolume(folder, pacs.mr);
    }
}

TEST_CASE("PacsDialog: a wrong AE title fails in the status line and lists nothing", "[pacs-dialog][net]") {
    application();
    auto& pacs = test::sharedPacs();
    PacsDialog dialog;
    PacsNode node = orthancNode(pacs, QStringLiteral("C-GET"));
    node.calledAeTitle = QStringLiteral("NOT-ORTHANC");
    dialog.setCurrentNode(node);
    QSignalSpy finished(&dialog, &PacsDialog::finished);
    dialog.search();
    CHECK_FALSE(waitFinished(finished));
    CHECK(tree(dialog, "studies")->topLevelItemCount() == 0);
    CHECK_THAT(status(dialog), Catch::Contains("called AE title 'NOT-ORTHANC'"));
}

TEST_CASE("PacsDialog: nodes are saved in QSettings and read back", "[pacs-dialog]") {
    application();
    QSettings().remove(QStringLiteral("pacs/nodes"));
    PacsNode a;
    a.name = QStringLiteral("archive");
    a.host = QStringLiteral("pacs.example");
    a.port = 11112;
    a.calledAeTitle = QStringLiteral("ARCHIVE");
    PacsNode b;
    b.name = QStringLiteral("web");
    b.protocol = QStringLiteral("DICOMweb");
    b.url = QStringLiteral("http://pacs.example/dicom-web");
    app::savePacsNodes({a, b});
    const auto loaded = app::loadPacsNodes();
    REQUIRE(loaded.size() == 2);
    CHECK(loaded[0].host == a.host);
    CHECK(loaded[0].port == 11112);
    CHECK(loaded[0].calledAeTitle == QStringLiteral("ARCHIVE"));
    CHECK(loaded[1].protocol == QStringLiteral("DICOMweb"));
    CHECK(loaded[1].url == b.url);
    QSettings().remove(QStringLiteral("pacs/nodes"));
}
