#include "NetTestData.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "isolab/synth/Phantom.h"

namespace isolab::test {

namespace fs = std::filesystem;

void writeSeries(SeriesTruth& truth, int slices, double radiusMm) {
    auto phantom = synth::sphere({.radiusMm = radiusMm, .dims = {40, 36, slices}, .spacingMm = {0.8, 0.9, 2.5}});
    REQUIRE(phantom);
    volume::DicomWriteOptions options;
    options.patientId = truth.patientId;
    options.patientName = truth.patientName;
    options.studyUid = truth.studyUid;
    options.studyDescription = truth.studyDescription;
    options.seriesUid = truth.seriesUid;
    options.seriesDescription = truth.seriesDescription;
    options.modality = truth.modality;
    options.seriesNumber = truth.seriesNumber;
    const Status written = volume::writeDicomSeries(phantom->volume, truth.folder, options);
    INFO(written.errorText());
    REQUIRE(written);
    truth.slices = slices;
    // writeDicomSeries leaves the study date out; DCMTK's dcmodify adds one for the queries to return.
    if (!truth.studyDate.empty()) {
        const std::string command = "dcmodify -q -nb -i \"(0008,0020)=" + truth.studyDate + "\" '" + truth.folder.string() + "'/*";
        REQUIRE(std::system(command.c_str()) == 0);
    }
}

SharedPacs& sharedPacs() {
    static SharedPacs pacs;
    static const bool filled = [&] {
        if (!pacs.server.running()) {
            pacs.error = pacs.server.startError();
            return false;
        }
        pacs.ct = {"ISOLAB0001", "Isolab^Phantom", "2.25.7001", "Net test study", "2.25.7001.1", "sphere CT", "CT", 1, 0, pacs.data / "ct", ""};
        pacs.mr = {"ISOLAB0001", "Isolab^Phantom", "2.25.7001", "Net test study", "2.25.7001.2", "sphere MR", "MR", 2, 0, pacs.data / "mr", ""};
        pacs.other = {"ISOLAB0002", "Other^Patient", "2.25.7002", "Other study", "2.25.7002.1", "other CT", "CT", 1, 0, pacs.data / "other", ""};
        pacs.ct.studyDate = pacs.mr.studyDate = "20240131";
        pacs.other.studyDate = "20230615";
        writeSeries(pacs.ct, 12, 12);
        writeSeries(pacs.mr, 8, 10);
        writeSeries(pacs.other, 6, 8);
        for (const auto* s : {&pacs.ct, &pacs.mr, &pacs.other})
            if (!pacs.server.upload(s->folder, pacs.error)) return false;
        return true;
    }();
    INFO(pacs.error);
    REQUIRE(filled);
    return pacs;
}

void requireSameVolume(const fs::path& folder, const SeriesTruth& truth) {
    const auto original = volume::readVolume(truth.folder);
    REQUIRE(original);
    const auto retrieved = volume::readVolume(folder);
    INFO(retrieved.errorText());
    REQUIRE(retrieved);
    const volume::Volume& a = original->volume;
    const volume::Volume& b = retrieved->volume;
    REQUIRE(a.dims() == b.dims());
    REQUIRE(a.scalarType() == b.scalarType());
    CHECK(a.dims()[2] == truth.slices);
    CHECK(a.geometry.spacingMm == b.geometry.spacingMm);
    CHECK(a.geometry.originMm == b.geometry.originMm);
    CHECK(a.geometry.direction.a == b.geometry.direction.a);
    CHECK(a.geometry.slicePositionsMm == b.geometry.slicePositionsMm);
    REQUIRE(a.sizeBytes() == b.sizeBytes());
    CHECK(std::memcmp(a.data(), b.data(), a.sizeBytes()) == 0);
}

volume::NetworkOptions generous() {
    volume::NetworkOptions options;
    options.timeoutSeconds = 60;
    return options;
}

void requireRunning(const OrthancServer& server) {
    INFO(server.startError());
    REQUIRE(server.running());
}

void requireSharedStudySeries(const std::vector<volume::RemoteSeries>& series, const SharedPacs& pacs) {
    REQUIRE(series.size() == 2);
    for (const auto* truth : {&pacs.ct, &pacs.mr}) {
        CAPTURE(truth->seriesUid);
        const auto it = std::find_if(series.begin(), series.end(), [&](const volume::RemoteSeries& s) { return s.seriesUid == truth->seriesUid; });
        REQUIRE(it != series.end());
        CHECK(it->studyUid == truth->studyUid);
        CHECK(it->modality == truth->modality);
        CHECK(it->seriesDescription == truth->seriesDescription);
        CHECK(it->seriesNumber == truth->seriesNumber);
        CHECK(it->instanceCount == truth->slices);
    }
}

bool emptyFolder(const fs::path& folder) {
    std::error_code ec;
    return !fs::exists(folder, ec) || fs::is_empty(folder, ec);
}

}  // namespace isolab::test
