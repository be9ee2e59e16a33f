// isolab-cli's network verbs against the same Orthanc: JSON on stdout, exit 3 with one line on
// stderr for a peer that refuses or is not there, exit 2 for a bad value.
#include <catch2/catch.hpp>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "NetTestData.h"
#include "RunProcess.h"

using namespace isolab;
using nlohmann::json;
using isolab::test::sharedPacs;

namespace {

test::ProcessRun cli(const std::vector<std::string>& args) { return test::runProcess(ISOLAB_CLI, args, {}); }

std::vector<std::string> peer(const test::OrthancServer& server) {
    return {"--host", "127.0.0.1", "--port", std::to_string(server.dicomPort()), "--aet", server.aeTitle(), "--timeout", "60"};
}

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

int lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

}  // namespace

TEST_CASE("isolab-cli pacs-echo and pacs-find: JSON of the studies and series", "[net][cli]") {
    auto& pacs = sharedPacs();
    const auto echo = cli(std::vector<std::string>{"pacs-echo"} + peer(pacs.server));
    INFO(echo.err);
    REQUIRE(echo.status == 0);
    CHECK(json::parse(echo.out)["echo"] == true);

    const auto studies = cli(std::vector<std::string>{"pacs-find", "--patient-id", "ISOLAB0001"} + peer(pacs.server));
    INFO(studies.err);
    REQUIRE(studies.status == 0);
    const json s = json::parse(studies.out);
    REQUIRE(s["studies"].size() == 1);
    CHECK(s["studies"][0]["study_uid"] == pacs.ct.studyUid);
    CHECK(s["studies"][0]["patient_name"] == "Isolab^Phantom");
    CHECK(s["studies"][0]["study_date"] == "20240131");
    CHECK(s["studies"][0]["series_count"] == 2);

    // Series level without a study UID: the series of every matching study.
    const auto series = cli(std::vector<std::string>{"pacs-find", "--level", "series", "--modality", "CT"} + peer(pacs.server));
    INFO(series.err);
    REQUIRE(series.status == 0);
    const json list = json::parse(series.out)["series"];
    REQUIRE(list.size() == 2);
    for (const auto& item : list) CHECK(item["modality"] == "CT");

    const auto web = cli({"dicomweb-find", "--url", pacs.server.dicomWebUrl(), "--level", "series", "--study-uid", pacs.ct.studyUid});
    INFO(web.err);
    REQUIRE(web.status == 0);
    CHECK(json::parse(web.out)["series"].size() == 2);
}

TEST_CASE("isolab-cli pacs-get and dicomweb-get: the series folder reads back the same", "[net][cli]") {
    auto& pacs = sharedPacs();
    test::TempDir out;
    const auto got = cli(std::vector<std::string>{"pacs-get", "--series-uid", pacs.other.seriesUid, "-o", (out / "dimse").string()} + peer(pacs.server));
    INFO(got.err);
    REQUIRE(got.status == 0);
    const json g = json::parse(got.out);
    CHECK(g["instances"] == pacs.other.slices);
    test::requireSameVolume(g["folder"].get<std::string>(), pacs.other);

    const auto web = cli({"dicomweb-get", "--url", pacs.server.dicomWebUrl(), "--study-uid", pacs.other.studyUid, "--series-uid",
                          pacs.other.seriesUid, "-o", (out / "web").string()});
    INFO(web.err);
    REQUIRE(web.status == 0);
    test::requireSameVolume(json::parse(web.out)["folder"].get<std::string>(), pacs.other);
}

TEST_CASE("isolab-cli network verbs: a refusing or absent peer is exit 3 and one line, a bad value exit 2", "[net][cli]") {
    auto& pacs = sharedPacs();
    auto wrongAet = peer(pacs.server);
    wrongAet[5] = "NOT-ORTHANC";
    const auto rejected = cli(std::vector<std::string>{"pacs-find"} + wrongAet);
    CHECK(rejected.status == 3);
    CHECK(rejected.out.empty());
    CHECK(lines(rejected.err) == 1);
    CHECK_THAT(rejected.err, Catch::Contains("called AE title 'NOT-ORTHANC' not recognised"));

    const std::string port = std::to_string(test::freePort());
    const auto refused = cli({"pacs-echo", "--host", "127.0.0.1", "--port", port});
    CHECK(refused.status == 3);
    CHECK(lines(refused.err) == 1);
    CHECK_THAT(refused.err, Catch::Contains("127.0.0.1:" + port));
    const auto webRefused = cli({"dicomweb-find", "--url", "http://127.0.0.1:" + port + "/dicom-web"});
    CHECK(webRefused.status == 3);
    CHECK_THAT(webRefused.err, Catch::Contains("127.0.0.1:" + port));

    CHECK(cli({"pacs-echo", "--port", "70000"}).status == 2);
    CHECK(cli({"pacs-echo", "--aet", "AN-AE-TITLE-OF-17C"}).status == 2);
    CHECK(cli({"pacs-find", "--level", "image"}).status == 2);
    CHECK(cli({"dicomweb-find", "--url", "ftp://example"}).status == 2);
    CHECK(cli({"pacs-get", "-o", "x"}).status == 2);  // no --series-uid
}
