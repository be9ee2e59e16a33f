// DICOMweb against Orthanc's DICOMweb plugin: QIDO-RS finds what C-FIND finds, WADO-RS retrieves a
// series that reads back the same; a refused connection names the address; the multipart parser
// on its own (boundaries quoted or not, a preamble, a truncated body).
#include <catch2/catch.hpp>

#include <algorithm>

#include "NetTestData.h"
#include "isolab/volume/DicomNetwork.h"

using namespace isolab;
using namespace isolab::volume;
using isolab::test::generous;
using isolab::test::sharedPacs;
namespace fs = std::filesystem;

namespace {

DicomWebServer web(const std::string& url) {
    DicomWebServer server;
    server.url = url;
    return server;
}

}  // namespace

TEST_CASE("qidoStudies: both studies with the same fields as C-FIND", "[net][dicomweb]") {
    auto& pacs = sharedPacs();
    const auto studies = qidoStudies(web(pacs.server.dicomWebUrl()), {}, generous());
    INFO(studies.errorText());
    REQUIRE(studies);
    const auto dimse = findStudies(pacs.server.node(), {}, generous());
    REQUIRE(dimse);
    REQUIRE(studies->size() == 2);
    for (std::size_t i = 0; i < 2; ++i) {
        CHECK((*studies)[i].studyUid == (*dimse)[i].studyUid);
        CHECK((*studies)[i].patientId == (*dimse)[i].patientId);
        CHECK((*studies)[i].patientName == (*dimse)[i].patientName);
        CHECK((*studies)[i].studyDate == (*dimse)[i].studyDate);
        CHECK((*studies)[i].studyDescription == (*dimse)[i].studyDescription);
    }
    CHECK(studies->front().seriesCount == 2);
    DicomQuery byPatient;
    byPatient.patientId = "ISOLAB0002";
    const auto one = qidoStudies(web(pacs.server.dicomWebUrl()), byPatient, generous());
    REQUIRE(one);
    REQUIRE(one->size() == 1);
    CHECK(one->front().studyUid == pacs.other.studyUid);
}

TEST_CASE("qidoSeries: the series of a study with modality, description, number and instances", "[net][dicomweb]") {
    auto& pacs = sharedPacs();
    DicomQuery query;
    query.studyUid = pacs.ct.studyUid;
    const auto series = qidoSeries(web(pacs.server.dicomWebUrl() + "/"), query, generous());
    INFO(series.errorText());
    REQUIRE(series);
    test::requireSharedStudySeries(*series, pacs);
}

TEST_CASE("wadoSeries: WADO-RS writes the series, which reads back to the same voxels and geometry", "[net][dicomweb]") {
    auto& pacs = sharedPacs();
    test::TempDir out;
    const auto got = wadoSeries(web(pacs.server.dicomWebUrl()), pacs.other.studyUid, pacs.other.seriesUid, out.path(), generous());
    INFO(got.errorText());
    REQUIRE(got);
    CHECK(got->files.size() == static_cast<std::size_t>(pacs.other.slices));
    test::requireSameVolume(got->folder, pacs.other);
    CHECK(std::distance(fs::directory_iterator(out.path()), fs::directory_iterator()) == 1);
}

TEST_CASE("wadoSeries: an unknown series fails with the HTTP status, nothing written", "[net][dicomweb]") {
    auto& pacs = sharedPacs();
    test::TempDir out;
    const auto got = wadoSeries(web(pacs.server.dicomWebUrl()), pacs.other.studyUid, "2.25.999", out / "dest", generous());
    REQUIRE_FALSE(got);
    CHECK_THAT(got.errorText(), Catch::Contains("HTTP 404"));
    CHECK(test::emptyFolder(out / "dest"));
}

TEST_CASE("qidoStudies and wadoSeries: a refused connection names host and port", "[net][dicomweb]") {
    const int port = test::freePort();
    const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/dicom-web";
    const auto studies = qidoStudies(web(url), {}, generous());
    REQUIRE_FALSE(studies);
    CHECK_THAT(studies.errorText(), Catch::Contains("cannot connect") && Catch::Contains("127.0.0.1:" + std::to_string(port)));
    test::TempDir out;
    const auto got = wadoSeries(web(url), "2.25.1", "2.25.1.1", out / "dest", generous());
    REQUIRE_FALSE(got);
    CHECK_THAT(got.errorText(), Catch::Contains("127.0.0.1:" + std::to_string(port)));
    CHECK(test::emptyFolder(out / "dest"));
}

TEST_CASE("wadoSeries: cancel leaves nothing", "[net][dicomweb]") {
    auto& pacs = sharedPacs();
    test::TempDir out;
    std::atomic<bool> cancel{true};
    NetworkOptions options = generous();
    options.cancel = &cancel;
    const auto got = wadoSeries(web(pacs.server.dicomWebUrl()), pacs.ct.studyUid, pacs.ct.seriesUid, out / "dest", options);
    REQUIRE_FALSE(got);
    CHECK_THAT(got.errorText(), Catch::Contains("cancelled"));
    CHECK(test::emptyFolder(out / "dest"));
}

TEST_CASE("parseMultipart: parts split at the boundary, quoted or not, after a preamble", "[net][dicomweb]") {
    const std::string body = "preamble\r\n--b1\r\nContent-Type: application/dicom\r\n\r\nfirst\r\n--b1 \r\n"
                             "Content-Type: application/dicom\r\n\r\nsec\r\nond\r\n--b1--\r\nepilogue";
    for (const std::string type : {"multipart/related; type=\"application/dicom\"; boundary=b1", "Multipart/Related; boundary=\"b1\""}) {
        CAPTURE(type);
        const auto parts = parseMultipart(type, body);
        INFO(parts.errorText());
        REQUIRE(parts);
        REQUIRE(parts->size() == 2);
        CHECK((*parts)[0].body == "first");
        CHECK((*parts)[0].contentType == "application/dicom");
        CHECK((*parts)[1].body == "sec\r\nond");
    }
}

TEST_CASE("parseMultipart: a body cut before its closing boundary is an error, not fewer parts", "[net][dicomweb]") {
    const std::string type = "multipart/related; boundary=xyz";
    const auto cut = parseMultipart(type, "--xyz\r\nContent-Type: application/dicom\r\n\r\nfirst\r\n--xyz\r\n\r\nsecond, cut");
    REQUIRE_FALSE(cut);
    CHECK_THAT(cut.errorText(), Catch::Contains("truncated"));
    CHECK_FALSE(parseMultipart("multipart/related; type=application/dicom", "--x--"));
    CHECK_FALSE(parseMultipart("application/dicom", "whatever"));
}
