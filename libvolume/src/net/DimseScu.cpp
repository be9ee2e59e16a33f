// C-ECHO, C-FIND (Study Root, STUDY and SERIES level) and C-STORE as SCU (PS3.4 annexes A, B, C)
// through DCMTK's DIMSE_ functions. A query's outcome is its final DIMSE status, never assumed.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcmetinf.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcxfer.h>
#include <dcmtk/dcmnet/assoc.h>
#include <dcmtk/dcmnet/diutil.h>
#include <dcmtk/dcmnet/dimse.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "isolab/volume/DicomNetwork.h"
#include "net/Association.h"
#include "net/DimseQuery.h"
#include "net/NetSupport.h"

namespace isolab::volume {

using net::Association;
namespace fs = std::filesystem;

Status dicomEcho(const DicomNode& node, const NetworkOptions& options) {
    auto assoc = Association::open(node, {UID_VerificationSOPClass}, {}, options);
    if (!assoc) return Status::failureFrom(assoc);
    auto presId = assoc->contextFor(UID_VerificationSOPClass, "verification (C-ECHO)");
    if (!presId) return Status::failureFrom(presId);
    DIC_US status = 0;
    DcmDataset* detail = nullptr;
    const OFCondition cond = DIMSE_echoUser(assoc->get(), assoc->nextMessageId(), DIMSE_NONBLOCKING, net::timeoutSecondsOf(options), &status, &detail);
    delete detail;
    if (cond.bad()) {
        assoc->markBroken();
        return Status::failure(net::exchangeFailure(node, "C-ECHO", cond, options));
    }
    if (status != STATUS_Success) return Status::failure("C-ECHO with " + net::endpointOf(node) + " failed: status " + net::statusHex(status));
    return Ok{};
}

namespace net {

std::string statusHex(unsigned short status) {
    char text[8];
    std::snprintf(text, sizeof text, "0x%04X", status);
    return text;
}

std::string stringOf(DcmItem& item, const DcmTagKey& tag) {
    OFString value;
    if (item.findAndGetOFStringArray(tag, value).bad()) return {};
    return value.c_str();
}

namespace {

struct FindContext {
    T_ASC_Association* assoc = nullptr;
    T_ASC_PresentationContextID presId = 0;
    const NetworkOptions* options = nullptr;
    std::vector<std::unique_ptr<DcmDataset>> matches;
    bool cancelSent = false;
};

void findCallback(void* data, T_DIMSE_C_FindRQ* request, int responseCount, T_DIMSE_C_FindRSP*, DcmDataset* identifiers) {
    auto& context = *static_cast<FindContext*>(data);
    if (identifiers) context.matches.emplace_back(new DcmDataset(*identifiers));
    if (!context.cancelSent && !reportProgress(*context.options, 0.0, "querying")) {
        DIMSE_sendCancelRequest(context.assoc, context.presId, request->MessageID);
        context.cancelSent = true;
    }
    (void)responseCount;
}

}  // namespace

Result<std::vector<std::unique_ptr<DcmDataset>>> runFind(const DicomNode& node, DcmDataset& keys, const NetworkOptions& options) {
    using R = Result<std::vector<std::unique_ptr<DcmDataset>>>;
    const char* model = UID_FINDStudyRootQueryRetrieveInformationModel;
    auto assoc = Association::open(node, {model}, {}, options);
    if (!assoc) return R::failureFrom(assoc);
    auto presId = assoc->contextFor(model, "Study Root query (C-FIND)");
    if (!presId) return R::failureFrom(presId);

    T_DIMSE_C_FindRQ request{};
    request.MessageID = assoc->nextMessageId();
    OFStandard::strlcpy(request.AffectedSOPClassUID, model, sizeof request.AffectedSOPClassUID);
    request.Priority = DIMSE_PRIORITY_MEDIUM;
    request.DataSetType = DIMSE_DATASET_PRESENT;
    FindContext context{assoc->get(), *presId, &options, {}, false};
    int responses = 0;
    T_DIMSE_C_FindRSP response{};
    DcmDataset* detail = nullptr;
    const OFCondition cond = DIMSE_findUser(assoc->get(), *presId, &request, &keys, responses, &findCallback, &context, DIMSE_NONBLOCKING,
                                            timeoutSecondsOf(options), &response, &detail);
    std::string comment;
    if (detail) {
        comment = stringOf(*detail, DCM_ErrorComment);
        delete detail;
    }
    if (cond.bad()) {
        assoc->markBroken();
        return R::failure(exchangeFailure(node, "C-FIND", cond, options));
    }
    if (context.cancelSent || cancelRequested(options)) return R::failure("C-FIND cancelled");
    if (response.DimseStatus != STATUS_Success)
        return R::failure("C-FIND with " + endpointOf(node) + " failed: status " + statusHex(response.DimseStatus) + " (" +
                          DU_cfindStatusString(response.DimseStatus) + ")" + (comment.empty() ? "" : ": " + comment));
    return std::move(context.matches);
}

}  // namespace net

namespace {

void putKey(DcmDataset& keys, const DcmTagKey& tag, const std::string& value) { keys.putAndInsertString(tag, value.c_str()); }

net::AttributeText attributesOf(DcmDataset& match) {
    return [&match](std::uint32_t tag) { return net::stringOf(match, DcmTagKey(static_cast<Uint16>(tag >> 16), static_cast<Uint16>(tag & 0xFFFF))); };
}

}  // namespace

Result<std::vector<RemoteStudy>> findStudies(const DicomNode& node, const DicomQuery& query, const NetworkOptions& options) {
    DcmDataset keys;
    putKey(keys, DCM_QueryRetrieveLevel, "STUDY");
    putKey(keys, DCM_PatientName, query.patientName);
    putKey(keys, DCM_PatientID, query.patientId);
    putKey(keys, DCM_StudyInstanceUID, query.studyUid);
    putKey(keys, DCM_StudyDate, query.studyDate);
    putKey(keys, DCM_AccessionNumber, query.accessionNumber);
    putKey(keys, DCM_StudyDescription, "");
    putKey(keys, DCM_ModalitiesInStudy, query.modality);
    putKey(keys, DCM_NumberOfStudyRelatedSeries, "");
    putKey(keys, DCM_NumberOfStudyRelatedInstances, "");
    auto matches = net::runFind(node, keys, options);
    if (!matches) return Result<std::vector<RemoteStudy>>::failureFrom(matches);
    std::vector<RemoteStudy> studies;
    for (auto& m : *matches) studies.push_back(net::studyFrom(attributesOf(*m)));
    net::sortStudies(studies);
    return studies;
}

Result<std::vector<RemoteSeries>> findSeries(const DicomNode& node, const DicomQuery& query, const NetworkOptions& options) {
    DcmDataset keys;
    putKey(keys, DCM_QueryRetrieveLevel, "SERIES");
    putKey(keys, DCM_StudyInstanceUID, query.studyUid);
    // Above the series level only unique keys belong in a hierarchical query; a patient ID is
    // sent when asked for (peers with relational queries, as Orthanc, honour it).
    if (!query.patientId.empty()) putKey(keys, DCM_PatientID, query.patientId);
    putKey(keys, DCM_SeriesInstanceUID, "");
    putKey(keys, DCM_Modality, query.modality);
    putKey(keys, DCM_SeriesDescription, "");
    putKey(keys, DCM_SeriesNumber, "");
    putKey(keys, DCM_NumberOfSeriesRelatedInstances, "");
    auto matches = net::runFind(node, keys, options);
    if (!matches) return Result<std::vector<RemoteSeries>>::failureFrom(matches);
    std::vector<RemoteSeries> series;
    for (auto& m : *matches) series.push_back(net::seriesFrom(attributesOf(*m), query.studyUid));
    net::sortSeries(series);
    return series;
}

// --- C-STORE SCU -----------------------------------------------------------------------------------

Result<std::vector<fs::path>> dicomFilesUnder(const fs::path& folder) {
    using R = Result<std::vector<fs::path>>;
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) return R::failure("not a folder", folder.string());
    std::vector<fs::path> files;
    for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (!it->is_regular_file()) continue;
        if (it->path().filename() == "DICOMDIR" || it->path().filename().string().front() == '.') continue;
        files.push_back(it->path());
    }
    if (ec) return R::failure("cannot list the folder: " + ec.message(), folder.string());
    if (files.empty()) return R::failure("no files to send", folder.string());
    std::sort(files.begin(), files.end());
    return files;
}

namespace {

struct StoreItem {
    fs::path file;
    std::string sopClass, sopInstance, transferSyntax;
};

Result<StoreItem> storeItemOf(const fs::path& file) {
    net::quietDcmtkLogging();
    DcmFileFormat format;
    const OFCondition cond = format.loadFile(OFFilename(file.c_str()));
    if (cond.bad()) return Result<StoreItem>::failure(std::string("not a DICOM file: ") + cond.text(), file.string());
    StoreItem item{file, net::stringOf(*format.getDataset(), DCM_SOPClassUID), net::stringOf(*format.getDataset(), DCM_SOPInstanceUID),
                   net::stringOf(*format.getMetaInfo(), DCM_TransferSyntaxUID)};
    if (item.sopClass.empty() || item.sopInstance.empty())
        return Result<StoreItem>::failure("no SOP Class or SOP Instance UID (not a storable instance)", file.string());
    if (item.transferSyntax.empty()) item.transferSyntax = DcmXfer(format.getDataset()->getOriginalXfer()).getXferID();
    return item;
}

}  // namespace

Result<std::size_t> storeFiles(const DicomNode& node, const std::vector<fs::path>& files, const NetworkOptions& options) {
    using R = Result<std::size_t>;
    if (files.empty()) return R::failure("no files to send");
    std::vector<StoreItem> items;
    // One context per SOP class for the uncompressed files, one per (class, syntax) for compressed
    // ones: those are sent as they are, never decompressed here.
    std::vector<net::ProposedContext> contexts;
    for (const auto& file : files) {
        auto item = storeItemOf(file);
        if (!item) return R::failureFrom(item);
        const std::string ts = net::isUncompressed(item->transferSyntax) ? std::string() : item->transferSyntax;
        if (std::none_of(contexts.begin(), contexts.end(), [&](const auto& c) { return c.abstractSyntax == item->sopClass && c.transferSyntax == ts; }))
            contexts.emplace_back(item->sopClass, ts);
        items.push_back(std::move(*item));
        if (net::cancelRequested(options)) return R::failure("C-STORE cancelled");
    }
    auto assoc = Association::open(node, contexts, {}, options);
    if (!assoc) return R::failureFrom(assoc);
    std::size_t sent = 0;
    for (const auto& item : items) {
        if (!net::reportProgress(options, static_cast<double>(sent) / items.size(), "sending")) return R::failure("C-STORE cancelled after " + std::to_string(sent) + " instances");
        const bool compressed = !net::isUncompressed(item.transferSyntax);
        auto presId = assoc->contextFor(item.sopClass, "storage of SOP class " + item.sopClass + (compressed ? " in " + item.transferSyntax : ""),
                                        compressed ? item.transferSyntax : std::string());
        if (!presId) return R::failure(item.file.string() + ": " + presId.errorText());
        T_DIMSE_C_StoreRQ request{};
        request.MessageID = assoc->nextMessageId();
        OFStandard::strlcpy(request.AffectedSOPClassUID, item.sopClass.c_str(), sizeof request.AffectedSOPClassUID);
        OFStandard::strlcpy(request.AffectedSOPInstanceUID, item.sopInstance.c_str(), sizeof request.AffectedSOPInstanceUID);
        request.DataSetType = DIMSE_DATASET_PRESENT;
        request.Priority = DIMSE_PRIORITY_MEDIUM;
        T_DIMSE_C_StoreRSP response{};
        DcmDataset* detail = nullptr;
        const OFCondition cond = DIMSE_storeUser(assoc->get(), *presId, &request, item.file.c_str(), nullptr, nullptr, nullptr, DIMSE_NONBLOCKING,
                                                 net::timeoutSecondsOf(options), &response, &detail);
        std::string comment;
        if (detail) {
            comment = net::stringOf(*detail, DCM_ErrorComment);
            delete detail;
        }
        if (cond.bad()) {
            assoc->markBroken();
            return R::failure(net::exchangeFailure(node, "C-STORE", cond, options) + " (" + std::to_string(sent) + " of " +
                              std::to_string(items.size()) + " sent)");
        }
        // Success, and the warnings 0xB000, 0xB006, 0xB007 (stored with coercion or elements discarded).
        const unsigned short status = response.DimseStatus;
        if (status != STATUS_Success && (status & 0xF000) != 0xB000)
            return R::failure(item.file.string() + ": C-STORE refused by " + net::endpointOf(node) + ": status " + net::statusHex(status) + " (" +
                              DU_cstoreStatusString(status) + ")" + (comment.empty() ? "" : ": " + comment));
        ++sent;
    }
    net::reportProgress(options, 1.0, "sent");
    return sent;
}

}  // namespace isolab::volume
