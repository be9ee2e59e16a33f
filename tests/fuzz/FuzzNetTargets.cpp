// The DICOMweb fuzz target (fuzz_net): the parsers of a DICOMweb answer, bytes in, no network
// (libvolume/src/net: parseMultipart for WADO-RS, studiesFromQidoJson/seriesFromQidoJson for
// QIDO-RS). The first byte picks the parser:
//   selector % 4 == 0: multipart, the Content-Type the input's first line (up to '\n', a '\r' before
//                      it dropped), the body the rest;
//   selector % 4 == 1: multipart, the body the rest, under one of a few fixed Content-Types;
//   selector % 4 == 2: QIDO-RS JSON at the study level;
//   selector % 4 == 3: QIDO-RS JSON at the series level (bit 2: a study UID given by the query).
// A failure must come back as a Result with a message; a success must be self-consistent: parts in
// input order and within it, records with the UIDs the JSON gives (checked by a reading of our own).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "FuzzTargets.h"
#include "net/DicomWebParse.h"

namespace isolab::fuzz {

namespace {

using nlohmann::json;

[[noreturn]] void violation(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz contract violation: %s: %s\n", what, detail.c_str());
    std::abort();
}

template <typename T>
void checkFailure(const Result<T>& result, const char* what) {
    if (result.diagnostics().empty()) violation(what, "failure without diagnostics");
    bool error = false;
    for (const auto& d : result.diagnostics())
        if (d.severity == Severity::Error) {
            error = true;
            if (d.message.empty()) violation(what, "an error without a message");
        }
    if (!error) violation(what, "failure without an error");
}

constexpr const char* kContentTypes[] = {
    "multipart/related; type=\"application/dicom\"; boundary=XBOUNDARY",
    "multipart/related; boundary=\"XBOUNDARY\"; type=\"application/dicom\"",
    "Multipart/Related;boundary=XBOUNDARY",
    "multipart/related; type=application/dicom; boundary = \"X B;O\"",
    "multipart/related; type=\"application/dicom\"",
    "application/dicom+json",
    "multipart/related; boundary=\"unclosed",
    "multipart/mixed; xboundary=no; boundary=b",
};

void runMultipart(const std::string& contentType, const std::string& body) {
    const auto parts = volume::parseMultipart(contentType, body);
    if (!parts) return checkFailure(parts, "parseMultipart");
    // Each part's body comes from the input, in order, after the previous one and after its headers.
    std::size_t at = 0;
    std::size_t total = 0;
    for (const auto& part : *parts) {
        total += part.body.size() + part.contentType.size();
        if (total > body.size()) violation("parseMultipart", "parts larger than the body");
        if (!part.contentType.empty() && body.find(part.contentType) == std::string::npos)
            violation("parseMultipart", "a part's Content-Type not in the body");
        const std::size_t found = body.find(part.body, at);
        if (found == std::string::npos) violation("parseMultipart", "a part's body not in the body after the previous part");
        at = found + part.body.size();
    }
    // The same input gives the same parts.
    const auto again = volume::parseMultipart(contentType, body);
    if (!again || again->size() != parts->size()) violation("parseMultipart", "not deterministic");
}

/// Our own reading of a DICOM JSON attribute into @p out; false when a value is not a string.
bool stringValue(const json& object, const char* key, std::string& out) {
    out.clear();
    const auto it = object.find(key);
    if (it == object.end() || !it->is_object()) return true;
    const auto values = it->find("Value");
    if (values == it->end() || !values->is_array()) return true;
    for (const auto& v : *values) {
        if (!v.is_string()) return false;
        if (&v != &values->front()) out += '\\';
        out += v.get<std::string>();
    }
    return true;
}

/// The UIDs a QIDO answer gives (study UIDs, or study and series UIDs), or false when the answer
/// holds a UID that is not all strings (then only crashes and the contract are checked).
bool expectedUids(const json& answer, bool seriesLevel, const std::string& queryStudy, std::vector<std::string>& uids) {
    for (const auto& o : answer) {
        if (!o.is_object()) continue;
        std::string study, series;
        if (!stringValue(o, "0020000D", study)) return false;
        if (seriesLevel) {
            if (!stringValue(o, "0020000E", series)) return false;
            if (study.empty()) study = queryStudy;
            uids.push_back(study + '|' + series);
        } else {
            uids.push_back(study);
        }
    }
    std::sort(uids.begin(), uids.end());
    return true;
}

void runQido(const std::string& body, bool seriesLevel, const std::string& queryStudy) {
    const json answer = json::parse(body, nullptr, false);
    const bool array = body.empty() || (!answer.is_discarded() && answer.is_array());
    std::vector<std::string> uids;
    const bool comparable = array && !body.empty() && expectedUids(answer, seriesLevel, queryStudy, uids);
    std::vector<std::string> got;
    if (seriesLevel) {
        const auto series = volume::net::seriesFromQidoJson(body, queryStudy);
        if (static_cast<bool>(series) != array) violation("seriesFromQidoJson", "accepted a non-array or refused an array");
        if (!series) return checkFailure(series, "seriesFromQidoJson");
        for (std::size_t i = 0; i < series->size(); ++i) {
            const auto& s = (*series)[i];
            got.push_back(s.studyUid + '|' + s.seriesUid);
            if (i > 0 && s.studyUid < (*series)[i - 1].studyUid) violation("seriesFromQidoJson", "series not sorted by study");
        }
    } else {
        const auto studies = volume::net::studiesFromQidoJson(body);
        if (static_cast<bool>(studies) != array) violation("studiesFromQidoJson", "accepted a non-array or refused an array");
        if (!studies) return checkFailure(studies, "studiesFromQidoJson");
        for (std::size_t i = 0; i < studies->size(); ++i) {
            const auto& s = (*studies)[i];
            got.push_back(s.studyUid);
            if (i > 0 && s.studyUid < (*studies)[i - 1].studyUid) violation("studiesFromQidoJson", "studies not sorted by UID");
        }
    }
    if (!comparable) return;
    std::sort(got.begin(), got.end());
    if (got != uids) violation("QIDO-RS mapping", "records whose UIDs are not those of the JSON");
}

}  // namespace

int runNetOne(const uint8_t* data, std::size_t size, const std::filesystem::path&) {
    if (size == 0) return 0;
    const uint8_t selector = data[0];
    const std::string rest(reinterpret_cast<const char*>(data + 1), size - 1);
    switch (selector % 4) {
    case 0: {
        const std::size_t newline = rest.find('\n');
        std::string contentType = rest.substr(0, newline);
        if (!contentType.empty() && contentType.back() == '\r') contentType.pop_back();
        runMultipart(contentType, newline == std::string::npos ? std::string() : rest.substr(newline + 1));
        break;
    }
    case 1: {
        constexpr std::size_t n = sizeof kContentTypes / sizeof kContentTypes[0];
        runMultipart(kContentTypes[(selector / 4u) % n], rest);
        break;
    }
    case 2: runQido(rest, false, {}); break;
    default: runQido(rest, true, (selector & 4) ? "1.2.840.99.1" : ""); break;
    }
    return 0;
}

}  // namespace isolab::fuzz
