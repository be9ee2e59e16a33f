// The DICOM network algorithms and their isolab-cli verbs: pacs-echo, pacs-find, pacs-get,
// pacs-move, pacs-store, pacs-receive (DIMSE through libvolume's DCMTK code) and dicomweb-find,
// dicomweb-get (QIDO-RS, WADO-RS). Each reports JSON; a peer that refuses, is unreachable or stops
// is one diagnostic (isolab-cli: exit 3), a bad value a parameter error (exit 2). Retrieves write
// the series folder only when it is complete.
#include <algorithm>
#include <chrono>
#include <cstdint>

#include "VolumeParameters.h"
#include "isolab/builtin/BuiltinAlgorithms.h"
#include "isolab/volume/DicomNetwork.h"

namespace isolab::builtin {

using nlohmann::json;
using namespace isolab::plugin;
namespace fs = std::filesystem;

namespace {

const char* kCategory = "DICOM network";

// --- parameters shared by the verbs ----------------------------------------------------------------

std::vector<ParameterSpec> peerParameters() {
    return {param::text("host", "localhost").withHelp("the peer's host name or address"),
            param::integer("port", 104).withRange(1, 65535).withHelp("the peer's DICOM port"),
            param::text("aet", "ANY-SCP").withLabel("Called AE title").withHelp("the peer's AE title (called AE)"),
            param::text("calling-aet", "ISOLAB").withLabel("Calling AE title").withHelp("our AE title (calling AE)")};
}

ParameterSpec timeoutParameter() {
    return param::real("timeout", 30.0).withMinimum(0, true).withUnits("s").withHelp(
        "seconds to wait for a connection and for each message (not a limit on the whole transfer)");
}

std::vector<ParameterSpec> queryParameters() {
    return {param::choice("level", {"study", "series"}, "study").withHelp("what to list: studies, or the series of the studies"),
            param::text("patient-id").withHelp("match PatientID (wildcards * and ?)").makeOptional(),
            param::text("patient-name").withHelp("match PatientName (wildcards * and ?)").makeOptional(),
            param::text("study-uid").withHelp("match StudyInstanceUID (series level: the series of that study)").makeOptional(),
            param::text("study-date").withHelp("match StudyDate: YYYYMMDD or a range YYYYMMDD-YYYYMMDD").makeOptional(),
            param::text("accession").withHelp("match AccessionNumber").makeOptional(),
            param::text("modality").withHelp("match Modality (study level: ModalitiesInStudy)").makeOptional()};
}

ParameterSpec seriesFolderOutput() {
    return param::path("output", PathRole::Folder)
        .withShortName('o')
        .withHelp("the folder that receives the series as a sub-folder named by its SeriesInstanceUID");
}

volume::DicomNode nodeOf(const ParameterValues& values) {
    volume::DicomNode node;
    node.host = values.getString("host");
    node.port = static_cast<int>(values.getInt("port"));
    node.calledAeTitle = values.getString("aet");
    node.callingAeTitle = values.getString("calling-aet");
    return node;
}

/// AE titles have 1 to 16 characters (PS3.5 6.2): a usage error before any connection.
Status checkAeTitle(const ParameterValues& values, const std::string& name, const std::string& owner) {
    const std::string& title = values.getString(name);
    if (title.empty() || title.size() > 16)
        return Status::failure({parameterError(name, "'" + title + "' must have 1 to 16 characters (an AE title)", owner)});
    return Ok{};
}

Status checkPeer(const ParameterValues& values, const std::string& owner) {
    if (values.getString("host").empty()) return Status::failure({parameterError("host", "must not be empty", owner)});
    for (const char* name : {"aet", "calling-aet"})
        if (auto ok = checkAeTitle(values, name, owner); !ok) return ok;
    return Ok{};
}

volume::NetworkOptions networkOptionsOf(const ParameterValues& values, Context& context) {
    volume::NetworkOptions options;
    options.timeoutSeconds = values.getDouble("timeout");
    options.progress = [&context](double fraction, const char* stage) { return context.progress(fraction, stage ? stage : ""); };
    return options;
}

/// An optional text parameter's value, empty when absent.
std::string textOr(const ParameterValues& values, const std::string& name) { return values.has(name) ? values.getString(name) : std::string(); }

volume::DicomQuery queryOf(const ParameterValues& values) {
    volume::DicomQuery query;
    query.patientId = textOr(values, "patient-id");
    query.patientName = textOr(values, "patient-name");
    query.studyUid = textOr(values, "study-uid");
    query.studyDate = textOr(values, "study-date");
    query.accessionNumber = textOr(values, "accession");
    query.modality = textOr(values, "modality");
    return query;
}

json countOrNull(int count) { return count < 0 ? json(nullptr) : json(count); }

json studiesJson(const std::vector<volume::RemoteStudy>& studies) {
    json list = json::array();
    for (const auto& s : studies)
        list.push_back({{"patient_name", s.patientName},
                        {"patient_id", s.patientId},
                        {"study_uid", s.studyUid},
                        {"study_date", s.studyDate},
                        {"study_description", s.studyDescription},
                        {"accession_number", s.accessionNumber},
                        {"modalities", s.modalities},
                        {"series_count", countOrNull(s.seriesCount)},
                        {"instance_count", countOrNull(s.instanceCount)}});
    return list;
}

json seriesJson(const std::vector<volume::RemoteSeries>& series) {
    json list = json::array();
    for (const auto& s : series)
        list.push_back({{"study_uid", s.studyUid},
                        {"series_uid", s.seriesUid},
                        {"modality", s.modality},
                        {"series_description", s.seriesDescription},
                        {"series_number", countOrNull(s.seriesNumber)},
                        {"instance_count", countOrNull(s.instanceCount)}});
    return list;
}

json retrievedJson(const volume::RetrievedSeries& series, const std::string& seriesUid) {
    return {{"series_uid", seriesUid}, {"folder", series.folder.string()}, {"instances", series.files.size()}};
}

/// The series of the studies @p studies found at study level (the "series" level of pacs-find and
/// dicomweb-find when no study UID narrows it): one series query per study.
template <class FindSeries>
Result<std::vector<volume::RemoteSeries>> seriesOfStudies(const std::vector<volume::RemoteStudy>& studies, volume::DicomQuery query,
                                                          FindSeries findSeries) {
    std::vector<volume::RemoteSeries> all;
    for (const auto& study : studies) {
        query.studyUid = study.studyUid;
        auto found = findSeries(query);
        if (!found) return found;
        all.insert(all.end(), found->begin(), found->end());
    }
    return all;
}

/// pacs-find and dicomweb-find: studies, or at series level the series of the matching studies.
template <class FindStudies, class FindSeries>
Result<RunOutput> runQuery(const ParameterValues& values, Context& context, FindStudies findStudies, FindSeries findSeries) {
    const volume::DicomQuery query = queryOf(values);
    const std::string level = values.getString("level");
    json j{{"level", level}};
    if (level == "series" && !query.studyUid.empty()) {
        auto series = findSeries(query);
        if (!series) return failed(series);
        j["series"] = seriesJson(*series);
        return reportOutput(context, j);
    }
    volume::DicomQuery studyQuery = query;
    if (level == "series") studyQuery.modality.clear();  // a series' modality, matched below
    auto studies = findStudies(studyQuery);
    if (!studies) return failed(studies);
    if (level == "study") {
        j["studies"] = studiesJson(*studies);
        return reportOutput(context, j);
    }
    auto series = seriesOfStudies(*studies, query, findSeries);
    if (!series) return failed(series);
    j["series"] = seriesJson(*series);
    return reportOutput(context, j);
}

// --- pacs-echo -------------------------------------------------------------------------------------

const char* kEchoId = "dicom.echo";

Result<RunOutput> runEcho(const ParameterValues& values, Context& context) {
    if (auto ok = checkPeer(values, kEchoId); !ok) return Result<RunOutput>::failureFrom(ok);
    const auto node = nodeOf(values);
    const auto start = Clock::now();
    if (auto ok = volume::dicomEcho(node, networkOptionsOf(values, context)); !ok) return failed(ok);
    return reportOutput(context, {{"host", node.host}, {"port", node.port}, {"aet", node.calledAeTitle}, {"echo", true},
                                  {"seconds", secondsSince(start)}});
}

std::unique_ptr<Algorithm> echoAlgorithm() {
    AlgorithmInfo info{kEchoId, "DICOM Echo", "Checks that a DICOM peer (PACS) answers: C-ECHO.", kCategory, "pacs-echo", {},
                       "JSON keys: host, port, aet, echo (true), seconds. A rejected association (a wrong --aet), a refused\n"
                       "connection (host:port) or a timeout is one line on stderr and exit status 3."};
    return makeAlgorithm(std::move(info), concat({peerParameters(), {timeoutParameter()}}), &runEcho);
}

// --- pacs-find -------------------------------------------------------------------------------------

const char* kFindId = "dicom.find";

Result<RunOutput> runFind(const ParameterValues& values, Context& context) {
    if (auto ok = checkPeer(values, kFindId); !ok) return Result<RunOutput>::failureFrom(ok);
    const auto node = nodeOf(values);
    const auto options = networkOptionsOf(values, context);
    return runQuery(
        values, context, [&](const volume::DicomQuery& q) { return volume::findStudies(node, q, options); },
        [&](const volume::DicomQuery& q) { return volume::findSeries(node, q, options); });
}

std::unique_ptr<Algorithm> findAlgorithm() {
    AlgorithmInfo info{kFindId, "DICOM Find", "Queries a PACS (C-FIND, Study Root) for studies or series and prints them as JSON.",
                       kCategory, "pacs-find", {},
                       "JSON keys: level, and studies [{patient_name, patient_id, study_uid, study_date, study_description,\n"
                       "accession_number, modalities, series_count, instance_count}] or series [{study_uid, series_uid, modality,\n"
                       "series_description, series_number, instance_count}] (null: not returned by the peer). --level series\n"
                       "without --study-uid lists the series of every matching study. A query the peer refuses fails with its\n"
                       "DIMSE status (exit 3), never as an empty list."};
    return makeAlgorithm(std::move(info), concat({peerParameters(), queryParameters(), {timeoutParameter()}}), &runFind);
}

// --- pacs-get and pacs-move ------------------------------------------------------------------------

const char* kGetId = "dicom.get";
const char* kMoveId = "dicom.move";

std::vector<ParameterSpec> retrieveParameters() {
    return {param::text("series-uid").withHelp("the SeriesInstanceUID to retrieve"),
            param::text("study-uid").withHelp("its StudyInstanceUID (default: looked up with a C-FIND)").makeOptional(), seriesFolderOutput()};
}

Result<RunOutput> runGet(const ParameterValues& values, Context& context) {
    if (auto ok = checkPeer(values, kGetId); !ok) return Result<RunOutput>::failureFrom(ok);
    const std::string seriesUid = values.getString("series-uid");
    auto got = volume::getSeries(nodeOf(values), textOr(values, "study-uid"), seriesUid, values.getString("output"),
                                 networkOptionsOf(values, context));
    if (!got) return failed(got);
    return reportOutput(context, retrievedJson(*got, seriesUid));
}

std::unique_ptr<Algorithm> getAlgorithm() {
    AlgorithmInfo info{kGetId, "DICOM Get Series", "Retrieves one series from a PACS with C-GET into a folder.", kCategory, "pacs-get", {},
                       "The instances arrive on the same association (no receiver needed) and are written to a temporary\n"
                       "folder inside -o, renamed to -o/SERIES_UID once complete: a failed or cancelled retrieve leaves nothing.\n"
                       "JSON keys: series_uid, folder, instances."};
    return makeAlgorithm(std::move(info), concat({peerParameters(), retrieveParameters(), {timeoutParameter()}}), &runGet);
}

Result<RunOutput> runMove(const ParameterValues& values, Context& context) {
    if (auto ok = checkPeer(values, kMoveId); !ok) return Result<RunOutput>::failureFrom(ok);
    if (auto ok = checkAeTitle(values, "receive-aet", kMoveId); !ok) return Result<RunOutput>::failureFrom(ok);
    const std::string seriesUid = values.getString("series-uid");
    const volume::MoveDestination receiver{values.getString("receive-aet"), static_cast<int>(values.getInt("receive-port"))};
    auto moved = volume::moveSeries(nodeOf(values), textOr(values, "study-uid"), seriesUid, receiver, values.getString("output"),
                                    networkOptionsOf(values, context));
    if (!moved) return failed(moved);
    return reportOutput(context, retrievedJson(*moved, seriesUid));
}

std::unique_ptr<Algorithm> moveAlgorithm() {
    AlgorithmInfo info{kMoveId, "DICOM Move Series",
                       "Retrieves one series from a PACS with C-MOVE to our own C-STORE receiver, into a folder.", kCategory, "pacs-move",
                       {},
                       "Our receiver listens on --receive-port as --receive-aet for the call; the PACS must know that AE title\n"
                       "with this host and port. Written as pacs-get writes. JSON keys: series_uid, folder, instances."};
    std::vector<ParameterSpec> receiver{
        param::text("receive-aet", "ISOLAB").withLabel("Receiver AE title").withHelp("the move destination: our receiver's AE title"),
        param::integer("receive-port", 11112).withRange(1, 65535).withHelp("the port our receiver listens on")};
    return makeAlgorithm(std::move(info), concat({peerParameters(), retrieveParameters(), receiver, {timeoutParameter()}}), &runMove);
}

// --- pacs-store ------------------------------------------------------------------------------------

const char* kStoreId = "dicom.store";

Result<RunOutput> runStore(const ParameterValues& values, Context& context) {
    if (auto ok = checkPeer(values, kStoreId); !ok) return Result<RunOutput>::failureFrom(ok);
    auto files = volume::dicomFilesUnder(values.getString("input"));
    if (!files) return failed(files);
    auto sent = volume::storeFiles(nodeOf(values), *files, networkOptionsOf(values, context));
    if (!sent) return failed(sent);
    return reportOutput(context, {{"sent", *sent}, {"folder", values.getString("input")}});
}

std::unique_ptr<Algorithm> storeAlgorithm() {
    AlgorithmInfo info{kStoreId, "DICOM Store", "Sends every DICOM file under a folder to a PACS (C-STORE).", kCategory, "pacs-store",
                       {"input"},
                       "Every file is read first: one that is not DICOM fails the call before anything is sent.\n"
                       "JSON keys: sent, folder."};
    std::vector<ParameterSpec> own{param::path("input", PathRole::Folder).withHelp("the folder of DICOM files to send (recursively)")};
    return makeAlgorithm(std::move(info), concat({own, peerParameters(), {timeoutParameter()}}), &runStore);
}

// --- pacs-receive ----------------------------------------------------------------------------------

const char* kReceiveId = "dicom.receive";

Result<RunOutput> runReceive(const ParameterValues& values, Context& context) {
    if (auto ok = checkAeTitle(values, "aet", kReceiveId); !ok) return Result<RunOutput>::failureFrom(ok);
    const auto count = static_cast<std::size_t>(values.getInt("count"));
    const double seconds = values.getDouble("timeout");
    volume::ReceiverOptions options;
    options.port = static_cast<int>(values.getInt("port"));
    options.aeTitle = values.getString("aet");
    options.folder = values.getString("output");
    options.timeoutSeconds = std::min(seconds, 60.0);
    auto receiver = volume::StoreReceiver::start(options);
    if (!receiver) return failed(receiver);
    // Wait in short steps so a cancel from the application stops the receiver promptly.
    const auto started = Clock::now();
    const auto deadline = started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    bool cancelled = false;
    while (Clock::now() < deadline && (count == 0 || (*receiver)->received() < count)) {
        const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
        (*receiver)->waitFor(count == 0 ? SIZE_MAX : count, std::min(left, 0.2));
        const double fraction = count == 0 ? secondsSince(started) / seconds : static_cast<double>((*receiver)->received()) / static_cast<double>(count);
        if (!context.progress(std::min(fraction, 1.0), "receiving")) {
            cancelled = true;
            break;
        }
    }
    (*receiver)->stop();
    const std::size_t received = (*receiver)->received();
    if (cancelled) return Result<RunOutput>::failure({cancelledDiagnostic(kReceiveId)});
    if (count > 0 && received < count) {
        const std::string why = (*receiver)->lastError();
        return Result<RunOutput>::failure("received " + std::to_string(received) + " of " + std::to_string(count) + " instances within " +
                                          std::to_string(static_cast<int>(seconds)) + " s on port " + std::to_string(options.port) +
                                          (why.empty() ? "" : " (" + why + ")"));
    }
    json files = json::array();
    for (const auto& f : (*receiver)->files()) files.push_back(f.string());
    return reportOutput(context, {{"received", received}, {"folder", options.folder.string()}, {"port", options.port},
                                  {"aet", options.aeTitle}, {"files", files}});
}

std::unique_ptr<Algorithm> receiveAlgorithm() {
    AlgorithmInfo info{kReceiveId, "DICOM Receive", "Runs a C-STORE receiver (SCP) that writes what it is sent into a folder.", kCategory,
                       "pacs-receive", {},
                       "Stops after --count instances (exit 3 if they do not all arrive within --timeout seconds) or, with\n"
                       "--count 0, after --timeout seconds. Each instance is written to a temporary name and renamed to\n"
                       "SOP_INSTANCE_UID.dcm once complete. JSON keys: received, folder, port, aet, files."};
    std::vector<ParameterSpec> own{
        param::integer("port", 11112).withRange(1, 65535).withHelp("the port to listen on"),
        param::text("aet", "ISOLAB").withLabel("AE title").withHelp("our AE title: associations calling another are rejected"),
        param::path("output", PathRole::Folder).withShortName('o').withHelp("the folder the instances are written to (created)"),
        param::integer("count", 0).withMinimum(0).withHelp("stop after this many instances (0: run until --timeout)"),
        param::real("timeout", 60.0).withMinimum(0, true).withUnits("s").withHelp("how long to run at most")};
    return makeAlgorithm(std::move(info), std::move(own), &runReceive);
}

// --- dicomweb-find and dicomweb-get ----------------------------------------------------------------

const char* kWebFindId = "dicomweb.find";
const char* kWebGetId = "dicomweb.get";

ParameterSpec urlParameter() {
    return param::text("url").withLabel("DICOMweb URL").withHelp("the service root, e.g. http://localhost:8042/dicom-web");
}

volume::DicomWebServer serverOf(const ParameterValues& values) {
    volume::DicomWebServer server;
    server.url = values.getString("url");
    return server;
}

Status checkUrl(const ParameterValues& values, const std::string& owner) {
    const std::string& url = values.getString("url");
    if (url.rfind("http://", 0) != 0 && url.rfind("https://", 0) != 0)
        return Status::failure({parameterError("url", "'" + url + "' is not an http:// or https:// URL", owner)});
    return Ok{};
}

Result<RunOutput> runWebFind(const ParameterValues& values, Context& context) {
    if (auto ok = checkUrl(values, kWebFindId); !ok) return Result<RunOutput>::failureFrom(ok);
    const auto server = serverOf(values);
    const auto options = networkOptionsOf(values, context);
    return runQuery(
        values, context, [&](const volume::DicomQuery& q) { return volume::qidoStudies(server, q, options); },
        [&](const volume::DicomQuery& q) { return volume::qidoSeries(server, q, options); });
}

std::unique_ptr<Algorithm> webFindAlgorithm() {
    AlgorithmInfo info{kWebFindId, "DICOMweb Find", "Searches a DICOMweb server (QIDO-RS) for studies or series and prints them as JSON.",
                       kCategory, "dicomweb-find", {}, "JSON keys as pacs-find's. An HTTP error status fails with it (exit 3)."};
    return makeAlgorithm(std::move(info), concat({{urlParameter()}, queryParameters(), {timeoutParameter()}}), &runWebFind);
}

Result<RunOutput> runWebGet(const ParameterValues& values, Context& context) {
    if (auto ok = checkUrl(values, kWebGetId); !ok) return Result<RunOutput>::failureFrom(ok);
    const std::string seriesUid = values.getString("series-uid");
    auto got = volume::wadoSeries(serverOf(values), values.getString("study-uid"), seriesUid, values.getString("output"),
                                  networkOptionsOf(values, context));
    if (!got) return failed(got);
    return reportOutput(context, retrievedJson(*got, seriesUid));
}

std::unique_ptr<Algorithm> webGetAlgorithm() {
    AlgorithmInfo info{kWebGetId, "DICOMweb Get Series", "Retrieves one series from a DICOMweb server (WADO-RS) into a folder.", kCategory,
                       "dicomweb-get", {}, "Written as pacs-get writes. JSON keys: series_uid, folder, instances."};
    std::vector<ParameterSpec> own{urlParameter(), param::text("study-uid").withHelp("the StudyInstanceUID"),
                                   param::text("series-uid").withHelp("the SeriesInstanceUID to retrieve"), seriesFolderOutput(),
                                   timeoutParameter()};
    return makeAlgorithm(std::move(info), std::move(own), &runWebGet);
}

}  // namespace

void registerDicomNetworkAlgorithms(Registrar& registrar) {
    registrar.addAlgorithm(echoAlgorithm());
    registrar.addAlgorithm(findAlgorithm());
    registrar.addAlgorithm(getAlgorithm());
    registrar.addAlgorithm(moveAlgorithm());
    registrar.addAlgorithm(storeAlgorithm());
    registrar.addAlgorithm(receiveAlgorithm());
    registrar.addAlgorithm(webFindAlgorithm());
    registrar.addAlgorithm(webGetAlgorithm());
}

std::vector<std::string> dicomNetworkVerbs() {
    return {"pacs-echo", "pacs-find", "pacs-get", "pacs-move", "pacs-store", "pacs-receive", "dicomweb-find", "dicomweb-get"};
}

}  // namespace isolab::builtin
