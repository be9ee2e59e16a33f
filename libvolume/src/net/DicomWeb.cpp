// DICOMweb (PS3.18): QIDO-RS searches (application/dicom+json, F.2) and WADO-RS retrieve of a
// series (multipart/related; type="application/dicom", 8.6.1) over HTTP with libcurl.
#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <random>

#include <nlohmann/json.hpp>

#include "isolab/volume/DicomNetwork.h"
#include "net/DicomWebParse.h"
#include "net/NetSupport.h"

namespace isolab::volume {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct HttpResponse {
    long status = 0;
    std::string contentType;
    std::string body;
};

struct Transfer {
    const NetworkOptions* options = nullptr;
    std::string* body = nullptr;
};

size_t writeBody(char* data, size_t size, size_t count, void* user) {
    static_cast<std::string*>(user)->append(data, size * count);
    return size * count;
}

int onProgress(void* user, curl_off_t total, curl_off_t now, curl_off_t, curl_off_t) {
    const auto& transfer = *static_cast<Transfer*>(user);
    const double fraction = total > 0 ? static_cast<double>(now) / static_cast<double>(total) : 0.0;
    return net::reportProgress(*transfer.options, fraction, "downloading") ? 0 : 1;  // non-zero aborts
}

/// "host:port" of @p url (the scheme's default port when it names none), for messages.
std::string hostPortOf(const std::string& url) {
    std::unique_ptr<CURLU, decltype(&curl_url_cleanup)> parsed(curl_url(), &curl_url_cleanup);
    char* host = nullptr;
    char* port = nullptr;
    std::string text = url;
    if (parsed && curl_url_set(parsed.get(), CURLUPART_URL, url.c_str(), 0) == CURLUE_OK &&
        curl_url_get(parsed.get(), CURLUPART_HOST, &host, 0) == CURLUE_OK &&
        curl_url_get(parsed.get(), CURLUPART_PORT, &port, CURLU_DEFAULT_PORT) == CURLUE_OK)
        text = std::string(host) + ":" + port;
    curl_free(host);
    curl_free(port);
    return text;
}

/// One GET of @p url with @p accept; the failure names the URL and curl's reason.
Result<HttpResponse> httpGet(const DicomWebServer& server, const std::string& url, const std::string& accept, const char* what,
                             const NetworkOptions& options) {
    using R = Result<HttpResponse>;
    static std::once_flag once;
    std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
    if (net::cancelRequested(options)) return R::failure(std::string(what) + " cancelled");
    std::unique_ptr<CURL, decltype(&curl_easy_cleanup)> curl(curl_easy_init(), &curl_easy_cleanup);
    if (!curl) return R::failure("cannot initialise libcurl");
    HttpResponse response;
    Transfer transfer{&options, &response.body};
    char error[CURL_ERROR_SIZE] = {0};
    const long timeout = net::timeoutSecondsOf(options);
    curl_slist* headers = curl_slist_append(nullptr, ("Accept: " + accept).c_str());
    std::unique_ptr<curl_slist, decltype(&curl_slist_free_all)> headerList(headers, &curl_slist_free_all);
    CURL* c = curl.get();
    curl_easy_setopt(c, CURLOPT_URL, url.c_str());
    curl_easy_setopt(c, CURLOPT_HTTPHEADER, headers);
    curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, &writeBody);
    curl_easy_setopt(c, CURLOPT_WRITEDATA, &response.body);
    curl_easy_setopt(c, CURLOPT_ERRORBUFFER, error);
    curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT, timeout);
    // A transfer slower than 1 byte/s for the timeout fails; a long but live download does not.
    curl_easy_setopt(c, CURLOPT_LOW_SPEED_LIMIT, 1L);
    curl_easy_setopt(c, CURLOPT_LOW_SPEED_TIME, timeout);
    curl_easy_setopt(c, CURLOPT_NOPROGRESS, 0L);
    curl_easy_setopt(c, CURLOPT_XFERINFOFUNCTION, &onProgress);
    curl_easy_setopt(c, CURLOPT_XFERINFODATA, &transfer);
    curl_easy_setopt(c, CURLOPT_FOLLOWLOCATION, 1L);
    curl_easy_setopt(c, CURLOPT_PROTOCOLS_STR, "http,https");
    if (!server.user.empty()) {
        curl_easy_setopt(c, CURLOPT_HTTPAUTH, CURLAUTH_BASIC);
        curl_easy_setopt(c, CURLOPT_USERNAME, server.user.c_str());
        curl_easy_setopt(c, CURLOPT_PASSWORD, server.password.c_str());
    }
    const CURLcode code = curl_easy_perform(c);
    if (code == CURLE_ABORTED_BY_CALLBACK) return R::failure(std::string(what) + " cancelled");
    if (code != CURLE_OK) {
        const std::string reason = error[0] ? error : curl_easy_strerror(code);
        if (code == CURLE_COULDNT_CONNECT || code == CURLE_COULDNT_RESOLVE_HOST)
            return R::failure(std::string(what) + ": cannot connect to " + hostPortOf(url) + " (" + curl_easy_strerror(code) + ")");
        if (code == CURLE_PARTIAL_FILE || code == CURLE_RECV_ERROR || code == CURLE_GOT_NOTHING)
            return R::failure(std::string(what) + ": the server stopped in the middle of the transfer: " + reason);
        return R::failure(std::string(what) + " " + url + " failed: " + reason);
    }
    curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &response.status);
    char* type = nullptr;
    curl_easy_getinfo(c, CURLINFO_CONTENT_TYPE, &type);
    if (type) response.contentType = type;
    if (response.status != 200 && response.status != 204) {
        std::string first = response.body.substr(0, std::min<std::size_t>(response.body.find('\n'), 200));
        return R::failure(std::string(what) + " " + url + ": HTTP " + std::to_string(response.status) + (first.empty() ? "" : ": " + first));
    }
    return response;
}

std::string escaped(const std::string& text) {
    char* out = curl_easy_escape(nullptr, text.c_str(), static_cast<int>(text.size()));
    std::string result = out ? out : "";
    curl_free(out);
    return result;
}

std::string serviceRoot(const DicomWebServer& server) {
    std::string url = server.url;
    while (!url.empty() && url.back() == '/') url.pop_back();
    return url;
}

/// GET of @p path with the query's keys, "key=value" pairs in @p params; the answer's body (empty
/// for 204 No Content). @p url is set to the URL asked, for messages.
Result<std::string> qido(const DicomWebServer& server, const std::string& path, const std::vector<std::pair<std::string, std::string>>& params,
                         const NetworkOptions& options, std::string& url) {
    if (server.url.empty()) return Result<std::string>::failure("no DICOMweb URL given");
    url = serviceRoot(server) + path;
    char separator = '?';
    for (const auto& [key, value] : params) {
        if (value.empty()) continue;
        url += separator + key + "=" + escaped(value);
        separator = '&';
    }
    auto response = httpGet(server, url, "application/dicom+json", "QIDO-RS", options);
    if (!response) return Result<std::string>::failureFrom(response);
    if (response->status == 204) return std::string();
    return std::move(response->body);
}

/// A QIDO-RS body as its JSON array (an empty body: an empty array).
Result<json> qidoArray(const std::string& body) {
    if (body.empty()) return json::array();
    json parsed = json::parse(body, nullptr, false);
    if (parsed.is_discarded() || !parsed.is_array()) return Result<json>::failure("the answer is not a JSON array");
    return parsed;
}

/// Every value of @p tag in a DICOM JSON object (PS3.18 F.2), backslash-separated, as a C-FIND
/// match gives them: strings, numbers, and person names by their alphabetic group.
std::string textOf(const json& object, std::uint32_t tag) {
    char key[9];
    std::snprintf(key, sizeof key, "%08X", tag);
    const auto it = object.find(key);
    if (it == object.end() || !it->is_object()) return {};
    const auto values = it->find("Value");
    if (values == it->end() || !values->is_array()) return {};
    std::string text;
    for (const json& v : *values) {
        if (!text.empty()) text += '\\';
        if (v.is_string()) text += v.get<std::string>();
        else if (v.is_number_integer()) text += std::to_string(v.get<long long>());
        else if (v.is_number()) text += std::to_string(v.get<double>());
        else if (v.is_object() && v.contains("Alphabetic") && v["Alphabetic"].is_string()) text += v["Alphabetic"].get<std::string>();
    }
    return text;
}

net::AttributeText attributesOf(const json& object) {
    return [&object](std::uint32_t tag) { return textOf(object, tag); };
}

}  // namespace

namespace net {

Result<std::vector<RemoteStudy>> studiesFromQidoJson(const std::string& body) {
    auto found = qidoArray(body);
    if (!found) return Result<std::vector<RemoteStudy>>::failureFrom(found);
    std::vector<RemoteStudy> studies;
    for (const auto& o : *found)
        if (o.is_object()) studies.push_back(studyFrom(attributesOf(o)));
    sortStudies(studies);
    return studies;
}

Result<std::vector<RemoteSeries>> seriesFromQidoJson(const std::string& body, const std::string& studyUid) {
    auto found = qidoArray(body);
    if (!found) return Result<std::vector<RemoteSeries>>::failureFrom(found);
    std::vector<RemoteSeries> series;
    for (const auto& o : *found)
        if (o.is_object()) series.push_back(seriesFrom(attributesOf(o), studyUid));
    sortSeries(series);
    return series;
}

}  // namespace net

Result<std::vector<RemoteStudy>> qidoStudies(const DicomWebServer& server, const DicomQuery& query, const NetworkOptions& options) {
    std::string url;
    auto body = qido(server, "/studies",
                     {{"PatientID", query.patientId}, {"PatientName", query.patientName}, {"StudyInstanceUID", query.studyUid},
                      {"StudyDate", query.studyDate}, {"AccessionNumber", query.accessionNumber}, {"ModalitiesInStudy", query.modality},
                      {"includefield", "00081030"}, {"includefield", "00201206"}, {"includefield", "00201208"},
                      {"includefield", "00080061"}},
                     options, url);
    if (!body) return Result<std::vector<RemoteStudy>>::failureFrom(body);
    auto studies = net::studiesFromQidoJson(*body);
    if (!studies) return Result<std::vector<RemoteStudy>>::failure("QIDO-RS " + url + ": " + studies.errorText());
    return studies;
}

Result<std::vector<RemoteSeries>> qidoSeries(const DicomWebServer& server, const DicomQuery& query, const NetworkOptions& options) {
    const std::string path = query.studyUid.empty() ? "/series" : "/studies/" + escaped(query.studyUid) + "/series";
    std::string url;
    auto body = qido(server, path,
                     {{"PatientID", query.patientId}, {"Modality", query.modality}, {"includefield", "0008103E"},
                      {"includefield", "00200011"}, {"includefield", "00201209"}, {"includefield", "0020000D"}},
                     options, url);
    if (!body) return Result<std::vector<RemoteSeries>>::failureFrom(body);
    auto series = net::seriesFromQidoJson(*body, query.studyUid);
    if (!series) return Result<std::vector<RemoteSeries>>::failure("QIDO-RS " + url + ": " + series.errorText());
    return series;
}

// --- multipart/related (RFC 2046 5.1, RFC 2387) --------------------------------------------------

namespace {

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

/// The value of parameter @p name in a header value ("multipart/related; boundary=x; type=...").
std::string headerParameter(const std::string& header, const std::string& name) {
    const std::string low = lower(header);
    std::size_t at = 0;
    while ((at = low.find(name, at)) != std::string::npos) {
        const bool startsWord = at > 0 && (low[at - 1] == ';' || low[at - 1] == ' ' || low[at - 1] == '\t');
        std::size_t eq = at + name.size();
        while (eq < low.size() && low[eq] == ' ') ++eq;
        if (!startsWord || eq >= low.size() || low[eq] != '=') {
            at += name.size();
            continue;
        }
        std::size_t begin = eq + 1;
        while (begin < header.size() && header[begin] == ' ') ++begin;
        if (begin < header.size() && header[begin] == '"') {
            const std::size_t end = header.find('"', begin + 1);
            return end == std::string::npos ? std::string() : header.substr(begin + 1, end - begin - 1);
        }
        std::size_t end = begin;
        while (end < header.size() && header[end] != ';' && header[end] != ' ') ++end;
        return header.substr(begin, end - begin);
    }
    return {};
}

}  // namespace

Result<std::vector<MultipartPart>> parseMultipart(const std::string& contentType, const std::string& body) {
    using R = Result<std::vector<MultipartPart>>;
    if (lower(contentType).rfind("multipart/", 0) != 0) return R::failure("not a multipart answer (Content-Type '" + contentType + "')");
    const std::string boundary = headerParameter(contentType, "boundary");
    if (boundary.empty()) return R::failure("multipart answer without a boundary (Content-Type '" + contentType + "')");
    const std::string delimiter = "--" + boundary;
    // The first delimiter starts the body or a line (a preamble may come before it).
    std::size_t at = body.rfind(delimiter, 0) == 0 ? 0 : body.find("\r\n" + delimiter);
    if (at == std::string::npos) return R::failure("multipart answer without its first boundary");
    if (at != 0) at += 2;
    std::vector<MultipartPart> parts;
    for (;;) {
        std::size_t after = at + delimiter.size();
        if (body.compare(after, 2, "--") == 0) return parts;  // the close delimiter
        const std::size_t lineEnd = body.find("\r\n", after);
        if (lineEnd == std::string::npos) break;
        const std::size_t headersEnd = body.find("\r\n\r\n", lineEnd);
        if (headersEnd == std::string::npos) break;
        MultipartPart part;
        // Header lines between the delimiter line and the empty line.
        std::size_t line = lineEnd + 2;
        while (line < headersEnd + 2) {
            const std::size_t end = body.find("\r\n", line);
            const std::string header = body.substr(line, end - line);
            const std::size_t colon = header.find(':');
            if (colon != std::string::npos && lower(header.substr(0, colon)) == "content-type") {
                std::size_t v = colon + 1;
                while (v < header.size() && header[v] == ' ') ++v;
                part.contentType = header.substr(v);
            }
            line = end + 2;
        }
        const std::size_t contentBegin = headersEnd + 4;
        const std::size_t next = body.find("\r\n" + delimiter, contentBegin);
        if (next == std::string::npos) break;
        part.body = body.substr(contentBegin, next - contentBegin);
        parts.push_back(std::move(part));
        at = next + 2;
    }
    return R::failure("multipart answer truncated after " + std::to_string(parts.size()) + " parts (no closing boundary)");
}

Result<RetrievedSeries> wadoSeries(const DicomWebServer& server, const std::string& studyUid, const std::string& seriesUid,
                                   const fs::path& destination, const NetworkOptions& options) {
    using R = Result<RetrievedSeries>;
    if (server.url.empty()) return R::failure("no DICOMweb URL given");
    if (studyUid.empty() || seriesUid.empty()) return R::failure("WADO-RS needs the study and the series UID");
    const std::string url = serviceRoot(server) + "/studies/" + escaped(studyUid) + "/series/" + escaped(seriesUid);
    auto response = httpGet(server, url, "multipart/related; type=\"application/dicom\"", "WADO-RS", options);
    if (!response) return R::failureFrom(response);
    auto parts = parseMultipart(response->contentType, response->body);
    if (!parts) return R::failure("WADO-RS " + url + ": " + parts.errorText());
    if (parts->empty()) return R::failure("WADO-RS " + url + ": no instances in the answer");
    auto staging = net::StagingFolder::create(destination);
    if (!staging) return R::failureFrom(staging);
    std::size_t index = 0;
    for (const auto& part : *parts) {
        if (!part.contentType.empty() && lower(part.contentType).find("application/dicom") == std::string::npos)
            return R::failure("WADO-RS " + url + ": part " + std::to_string(index + 1) + " is " + part.contentType + ", not application/dicom");
        // A Part 10 file: 128-byte preamble, "DICM", then the meta header.
        if (part.body.size() < 132 || part.body.compare(128, 4, "DICM") != 0)
            return R::failure("WADO-RS " + url + ": part " + std::to_string(index + 1) + " is not a DICOM file");
        char name[32];
        std::snprintf(name, sizeof name, "instance-%05zu.dcm", ++index);
        const fs::path file = staging->path() / name;
        std::ofstream out(file, std::ios::binary);
        out.write(part.body.data(), static_cast<std::streamsize>(part.body.size()));
        out.close();
        if (!out) return R::failure("cannot write " + file.string());
        if (!net::reportProgress(options, static_cast<double>(index) / parts->size(), "writing")) return R::failure("WADO-RS cancelled");
    }
    return staging->commit(seriesUid);
}

}  // namespace isolab::volume
