// DIMSE against a real Orthanc: C-ECHO, C-FIND at study and series level, C-GET and C-MOVE of a
// series read back to the voxels and geometry that were uploaded, C-STORE, our own C-STORE
// receiver, and the failures (wrong AE title, refused connection, refused query, a server killed
// in the middle, cancel) with nothing half-written.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "NetTestData.h"
#include "isolab/volume/DicomNetwork.h"

using namespace isolab;
using namespace isolab::volume;
using isolab::test::generous;
using isolab::test::sharedPacs;
namespace fs = std::filesystem;

TEST_CASE("dicomEcho: Orthanc answers a C-ECHO", "[net][dimse]") {
    auto& pacs = sharedPacs();
    const Status echo = dicomEcho(pacs.server.node(), generous());
    INFO(echo.errorText());
    CHECK(echo);
}

TEST_CASE("dicomEcho: a wrong called AE title is rejected and the message says so", "[net][dimse]") {
    auto& pacs = sharedPacs();
    DicomNode node = pacs.server.node();
    node.calledAeTitle = "NOT-ORTHANC";
    const Status echo = dicomEcho(node, generous());
    REQUIRE_FALSE(echo);
    CHECK_THAT(echo.errorText(), Catch::Contains("rejected the association") && Catch::Contains("called AE title 'NOT-ORTHANC'"));
}

TEST_CASE("dicomEcho: a refused connection names host:port", "[net][dimse]") {
    const int port = test::freePort();
    const Status echo = dicomEcho({"127.0.0.1", port, "ANY", "ISOLAB"}, generous());
    REQUIRE_FALSE(echo);
    CHECK_THAT(echo.errorText(), Catch::Contains("cannot connect to 127.0.0.1:" + std::to_string(port)));
}

TEST_CASE("findStudies: both studies with their patient, date and description", "[net][dimse]") {
    auto& pacs = sharedPacs();
    const auto studies = findStudies(pacs.server.node(), {}, generous());
    INFO(studies.errorText());
    REQUIRE(studies);
    REQUIRE(studies->size() == 2);
    const RemoteStudy& s = studies->front();  // sorted by UID: 2.25.7001 first
    CHECK(s.studyUid == pacs.ct.studyUid);
    CHECK(s.patientId == "ISOLAB0001");
    CHECK(s.patientName == "Isolab^Phantom");
    CHECK(s.studyDescription == "Net test study");
    CHECK(s.studyDate == "20240131");
    CHECK(s.seriesCount == 2);
    CHECK(s.instanceCount == pacs.ct.slices + pacs.mr.slices);
    CHECK(studies->back().patientId == "ISOLAB0002");

    DicomQuery byPatient;
    byPatient.patientId = "ISOLAB0002";
    const auto one = findStudies(pacs.server.node(), byPatient, generous());
    REQUIRE(one);
    REQUIRE(one->size() == 1);
    CHECK(one->front().studyUid == pacs.other.studyUid);
    CHECK(one->front().patientName == "Other^Patient");
    CHECK(one->front().studyDate == "20230615");

    DicomQuery byDate;
    byDate.studyDate = "20240101-20241231";
    const auto dated = findStudies(pacs.server.node(), byDate, generous());
    REQUIRE(dated);
    REQUIRE(dated->size() == 1);
    CHECK(dated->front().studyUid == pacs.ct.studyUid);
}

TEST_CASE("findSeries: the series of a study with modality, description, number and instances", "[net][dimse]") {
    auto& pacs = sharedPacs();
    DicomQuery query;
    query.studyUid = pacs.ct.studyUid;
    const auto series = findSeries(pacs.server.node(), query, generous());
    INFO(series.errorText());
    REQUIRE(series);
    test::requireSharedStudySeries(*series, pacs);
    query.modality = "MR";
    const auto mr = findSeries(pacs.server.node(), query, generous());
    REQUIRE(mr);
    REQUIRE(mr->size() == 1);
    CHECK(mr->front().seriesUid == pacs.mr.seriesUid);
}

TEST_CASE("findStudies: a query the peer refuses fails on its DIMSE status, not as an empty list", "[net][dimse]") {
    // This Orthanc answers C-FIND only for the modalities it knows (ISOLAB), not STRANGER.
    test::OrthancServer strict({.alwaysAllowFind = false});
    test::requireRunning(strict);
    const auto refused = findStudies(strict.node("STRANGER"), {}, generous());
    REQUIRE_FALSE(refused);
    CHECK_THAT(refused.errorText(), Catch::Contains("127.0.0.1:" + std::to_string(strict.dicomPort())));
    const auto allowed = findStudies(strict.node("ISOLAB"), {}, generous());
    INFO(allowed.errorText());
    CHECK(allowed);
}

TEST_CASE("getSeries: C-GET writes the series, which reads back to the same voxels and geometry", "[net][dimse]") {
    auto& pacs = sharedPacs();
    test::TempDir out;
    int progressCalls = 0;
    NetworkOptions options = generous();
    options.progress = [&](double, const char*) { return ++progressCalls > 0; };
    // The staging folder of a retrieve whose process is gone (killed by a signal) is cleared away.
    fs::create_directories(out / "cache" / ".isolab-partial-999999999-1" / "x");
    // Without the study UID: looked up with a C-FIND first.
    const auto got = getSeries(pacs.server.node(), "", pacs.mr.seriesUid, out / "cache", options);
    INFO(got.errorText());
    REQUIRE(got);
    CHECK(got->folder == out / "cache" / pacs.mr.seriesUid);
    CHECK(got->files.size() == static_cast<std::size_t>(pacs.mr.slices));
    CHECK(progressCalls >= pacs.mr.slices);
    test::requireSameVolume(got->folder, pacs.mr);
    // Only the series folder is left: no staging folder.
    CHECK(std::distance(fs::directory_iterator(out / "cache"), fs::directory_iterator()) == 1);
}

TEST_CASE("moveSeries: C-MOVE to our receiver writes the series, which reads back the same", "[net][dimse]") {
    auto& pacs = sharedPacs();
    test::TempDir out;
    const auto moved = moveSeries(pacs.server.node(), pacs.ct.studyUid, pacs.ct.seriesUid, {"ISOLAB", pacs.server.modalityPort()}, out.path(),
                                  generous());
    INFO(moved.errorText());
    REQUIRE(moved);
    CHECK(moved->files.size() == static_cast<std::size_t>(pacs.ct.slices));
    test::requireSameVolume(moved->folder, pacs.ct);
    CHECK(std::distance(fs::directory_iterator(out.path()), fs::directory_iterator()) == 1);
}

TEST_CASE("moveSeries: a destination AE the peer does not know fails with its status, nothing written", "[net][dimse]") {
    auto& pacs = sharedPacs();
    test::TempDir out;
    const auto moved = moveSeries(pacs.server.node(), pacs.ct.studyUid, pacs.ct.seriesUid, {"UNKNOWNAE", test::freePort()}, out / "dest",
                                  generous());
    REQUIRE_FALSE(moved);
    CHECK_THAT(moved.errorText(), Catch::Contains("C-MOVE"));
    CHECK(test::emptyFolder(out / "dest"));
}

TEST_CASE("getSeries and moveSeries: cancel after the first instance leaves nothing", "[net][dimse]") {
    auto& pacs = sharedPacs();
    test::TempDir out;
    std::atomic<bool> cancel{false};
    NetworkOptions options = generous();
    options.cancel = &cancel;
    int calls = 0;
    options.progress = [&](double, const char*) {
        if (++calls >= 2) cancel = true;
        return true;
    };
    const auto got = getSeries(pacs.server.node(), pacs.ct.studyUid, pacs.ct.seriesUid, out / "get", options);
    REQUIRE_FALSE(got);
    CHECK_THAT(got.errorText(), Catch::Contains("cancelled"));
    CHECK(test::emptyFolder(out / "get"));

    cancel = false;
    calls = 0;
    const auto moved = moveSeries(pacs.server.node(), pacs.ct.studyUid, pacs.ct.seriesUid, {"ISOLAB", pacs.server.modalityPort()}, out / "move",
                                  options);
    REQUIRE_FALSE(moved);
    CHECK_THAT(moved.errorText(), Catch::Contains("cancelled"));
    CHECK(test::emptyFolder(out / "move"));
}

TEST_CASE("getSeries: a server killed in the middle of the transfer fails and leaves nothing", "[net][dimse]") {
    test::OrthancServer doomed;
    test::requireRunning(doomed);
    test::TempDir data;
    test::SeriesTruth big{"ISOLAB0003", "Doomed^Patient", "2.25.7003", "Doomed", "2.25.7003.1", "big", "CT", 1, 0, data / "big", ""};
    test::writeSeries(big, 40, 14);
    std::string error;
    REQUIRE(doomed.upload(big.folder, error));
    NetworkOptions options = generous();
    int calls = 0;
    options.progress = [&](double, const char*) {
        if (++calls == 2) doomed.kill();  // after the first instance: the rest never comes
        return true;
    };
    const auto got = getSeries(doomed.node(), big.studyUid, big.seriesUid, data / "dest", options);
    REQUIRE_FALSE(got);
    CHECK_THAT(got.errorText(), Catch::Contains("127.0.0.1:" + std::to_string(doomed.dicomPort())));
    CHECK_FALSE(fs::exists(data / "dest"));  // made for the retrieve, removed with it
}

TEST_CASE("moveSeries: a server killed in the middle of the transfer fails and leaves nothing", "[net][dimse]") {
    test::OrthancServer doomed;
    test::requireRunning(doomed);
    test::TempDir data;
    test::SeriesTruth big{"ISOLAB0006", "Doomed^Patient", "2.25.7006", "Doomed", "2.25.7006.1", "big", "CT", 1, 0, data / "big", ""};
    test::writeSeries(big, 40, 14);
    std::string error;
    REQUIRE(doomed.upload(big.folder, error));
    fs::create_directories(data / "dest");
    NetworkOptions options = generous();
    options.progress = [&](double fraction, const char*) {
        if (fraction > 0) doomed.kill();  // once an instance has gone to our receiver
        return true;
    };
    const auto moved = moveSeries(doomed.node(), big.studyUid, big.seriesUid, {"ISOLAB", doomed.modalityPort()}, data / "dest", options);
    REQUIRE_FALSE(moved);
    CHECK_THAT(moved.errorText(), Catch::Contains("127.0.0.1:" + std::to_string(doomed.dicomPort())));
    CHECK(test::emptyFolder(data / "dest"));  // it was there before: kept, empty
}

TEST_CASE("storeFiles: C-STORE to Orthanc, then C-FIND finds the series", "[net][dimse]") {
    test::OrthancServer fresh;
    test::requireRunning(fresh);
    test::TempDir data;
    test::SeriesTruth sent{"ISOLAB0004", "Stored^Patient", "2.25.7004", "Stored", "2.25.7004.1", "stored", "CT", 3, 0, data / "s", ""};
    test::writeSeries(sent, 5, 8);
    auto files = dicomFilesUnder(sent.folder);
    REQUIRE(files);
    const auto stored = storeFiles(fresh.node(), *files, generous());
    INFO(stored.errorText());
    REQUIRE(stored);
    CHECK(*stored == 5);
    CHECK(fresh.instanceCount() == 5);
    DicomQuery query;
    query.studyUid = sent.studyUid;
    const auto series = findSeries(fresh.node(), query, generous());
    REQUIRE(series);
    REQUIRE(series->size() == 1);
    CHECK(series->front().seriesUid == sent.seriesUid);
    CHECK(series->front().instanceCount == 5);
}

TEST_CASE("storeFiles: a file that is not DICOM fails before anything is sent", "[net][dimse]") {
    test::OrthancServer fresh;
    REQUIRE(fresh.running());
    test::TempDir data;
    std::ofstream(data / "notes.txt") << "not a DICOM file";
    const auto stored = storeFiles(fresh.node(), {data / "notes.txt"}, generous());
    REQUIRE_FALSE(stored);
    CHECK_THAT(stored.errorText(), Catch::Contains("notes.txt") && Catch::Contains("not a DICOM file"));
    CHECK(fresh.instanceCount() == 0);
}

TEST_CASE("StoreReceiver: stores what is sent, each file complete, and rejects a wrong AE title", "[net][dimse]") {
    test::TempDir data;
    test::SeriesTruth sent{"ISOLAB0005", "Received^Patient", "2.25.7005", "Received", "2.25.7005.1", "received", "MR", 1, 0, data / "s", ""};
    test::writeSeries(sent, 7, 9);
    const int port = test::freePort();
    auto receiver = StoreReceiver::start({port, "RECEIVER", data / "in", 60});
    INFO(receiver.errorText());
    REQUIRE(receiver);
    const DicomNode node{"127.0.0.1", port, "RECEIVER", "SENDER"};
    CHECK(dicomEcho(node, generous()));
    DicomNode wrong = node;
    wrong.calledAeTitle = "SOMEONE";
    const Status rejected = dicomEcho(wrong, generous());
    REQUIRE_FALSE(rejected);
    CHECK_THAT(rejected.errorText(), Catch::Contains("called AE title 'SOMEONE'"));
    auto files = dicomFilesUnder(sent.folder);
    REQUIRE(files);
    const auto stored = storeFiles(node, *files, generous());
    INFO(stored.errorText());
    REQUIRE(stored);
    REQUIRE((*receiver)->waitFor(7, 60));
    (*receiver)->stop();
    CHECK((*receiver)->files().size() == 7);
    // Only the renamed files: no temporary one left.
    for (const auto& entry : fs::directory_iterator(data / "in")) CHECK(entry.path().extension() == ".dcm");
    test::requireSameVolume(data / "in", sent);
}

TEST_CASE("storeFiles and StoreReceiver: a JPEG-lossless file is sent and received as it is", "[net][dimse]") {
    test::TempDir data;
    test::SeriesTruth plain{"ISOLAB0007", "Jpeg^Patient", "2.25.7007", "Jpeg", "2.25.7007.1", "jpeg", "CT", 1, 0, data / "plain", ""};
    test::writeSeries(plain, 4, 8);
    fs::create_directories(data / "jpeg");
    for (const auto& f : fs::directory_iterator(plain.folder)) {
        const std::string command = "dcmcjpeg '" + f.path().string() + "' '" + (data / "jpeg" / f.path().filename()).string() + "'";
        REQUIRE(std::system(command.c_str()) == 0);
    }
    const int port = test::freePort();
    auto receiver = StoreReceiver::start({port, "RECEIVER", data / "in", 60});
    REQUIRE(receiver);
    auto files = dicomFilesUnder(data / "jpeg");
    REQUIRE(files);
    const auto stored = storeFiles({"127.0.0.1", port, "RECEIVER", "SENDER"}, *files, generous());
    INFO(stored.errorText());
    REQUIRE(stored);
    REQUIRE((*receiver)->waitFor(4, 60));
    (*receiver)->stop();
    // Kept compressed (JPEG lossless, process 14 SV1) and decoded to the same voxels.
    for (const auto& f : (*receiver)->files()) {
        std::ifstream in(f, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        CHECK(bytes.find("1.2.840.10008.1.2.4.70") != std::string::npos);
    }
    test::requireSameVolume(data / "in", plain);
}

TEST_CASE("StoreReceiver: a port already taken is a clear failure", "[net][dimse]") {
    test::TempDir data;
    const int port = test::freePort();
    auto first = StoreReceiver::start({port, "ONE", data / "a", 60});
    REQUIRE(first);
    auto second = StoreReceiver::start({port, "TWO", data / "b", 60});
    REQUIRE_FALSE(second);
    CHECK_THAT(second.errorText(), Catch::Contains("port " + std::to_string(port)));
}
