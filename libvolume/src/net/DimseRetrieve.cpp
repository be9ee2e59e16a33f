// C-GET and C-MOVE of one series (PS3.4 C.4.2, C.4.3), Study Root, SERIES level. The instances
// go into a staging folder inside the destination that is renamed only once the final response
// says every sub-operation succeeded; anything else removes it.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/assoc.h>
#include <dcmtk/dcmnet/dimse.h>
#include <dcmtk/dcmnet/diutil.h>

#include <algorithm>

#include "isolab/volume/DicomNetwork.h"
#include "net/Association.h"
#include "net/DimseQuery.h"
#include "net/NetSupport.h"

namespace isolab::volume {

using net::Association;
namespace fs = std::filesystem;

namespace {

bool isPending(unsigned short status) { return status == 0xFF00 || status == 0xFF01; }

DcmDataset seriesKeys(const std::string& studyUid, const std::string& seriesUid) {
    DcmDataset keys;
    keys.putAndInsertString(DCM_QueryRetrieveLevel, "SERIES");
    keys.putAndInsertString(DCM_StudyInstanceUID, studyUid.c_str());
    keys.putAndInsertString(DCM_SeriesInstanceUID, seriesUid.c_str());
    return keys;
}

/// The study of @p seriesUid (a SERIES-level C-FIND), for a retrieve called without it.
Result<std::string> studyOfSeries(const DicomNode& node, const std::string& studyUid, const std::string& seriesUid,
                                  const NetworkOptions& options) {
    if (seriesUid.empty()) return Result<std::string>::failure("no series UID given");
    if (!studyUid.empty()) return studyUid;
    DcmDataset keys = seriesKeys("", seriesUid);
    auto matches = net::runFind(node, keys, options);
    if (!matches) return Result<std::string>::failureFrom(matches);
    for (auto& m : *matches) {
        const std::string study = net::stringOf(*m, DCM_StudyInstanceUID);
        if (!study.empty()) return study;
    }
    return Result<std::string>::failure("series " + seriesUid + " not found on " + net::endpointOf(node));
}

/// The failure of a final C-GET/C-MOVE response that is not plain success.
std::string retrieveFailure(const char* what, const DicomNode& node, unsigned short status, int failed, const char* statusText) {
    if (status == STATUS_GET_Cancel) return std::string(what) + " cancelled";
    if (status == STATUS_GET_Warning_SubOperationsCompleteOneOrMoreFailures)
        return std::string(what) + " from " + net::endpointOf(node) + ": " + std::to_string(failed) + " instances could not be transferred";
    return std::string(what) + " from " + net::endpointOf(node) + " failed: status " + net::statusHex(status) + " (" + statusText + ")";
}

Status noInstances(const char* what, const DicomNode& node, const std::string& seriesUid) {
    return Status::failure(std::string(what) + " from " + net::endpointOf(node) + ": no instances of series " + seriesUid + " came back");
}

}  // namespace

// --- C-GET -----------------------------------------------------------------------------------------

Result<RetrievedSeries> getSeries(const DicomNode& node, const std::string& studyUidGiven, const std::string& seriesUid,
                                  const fs::path& destination, const NetworkOptions& options) {
    using R = Result<RetrievedSeries>;
    auto studyUid = studyOfSeries(node, studyUidGiven, seriesUid, options);
    if (!studyUid) return R::failureFrom(studyUid);
    auto staging = net::StagingFolder::create(destination);
    if (!staging) return R::failureFrom(staging);

    const char* model = UID_GETStudyRootQueryRetrieveInformationModel;
    // Storage classes we take as SCP on the C-GET association (at most 128 contexts in all).
    std::vector<std::string> storage;
    for (int i = 0; i < numberOfDcmShortSCUStorageSOPClassUIDs && storage.size() < 120; ++i)
        storage.emplace_back(dcmShortSCUStorageSOPClassUIDs[i]);
    auto assoc = Association::open(node, {model}, storage, options);
    if (!assoc) return R::failureFrom(assoc);
    auto presId = assoc->contextFor(model, "Study Root retrieve (C-GET)");
    if (!presId) return R::failureFrom(presId);

    DcmDataset keys = seriesKeys(*studyUid, seriesUid);
    T_DIMSE_Message request{};
    request.CommandField = DIMSE_C_GET_RQ;
    T_DIMSE_C_GetRQ& get = request.msg.CGetRQ;
    get.MessageID = assoc->nextMessageId();
    OFStandard::strlcpy(get.AffectedSOPClassUID, model, sizeof get.AffectedSOPClassUID);
    get.Priority = DIMSE_PRIORITY_MEDIUM;
    get.DataSetType = DIMSE_DATASET_PRESENT;
    OFCondition cond = DIMSE_sendMessageUsingMemoryData(assoc->get(), *presId, &request, nullptr, &keys, nullptr, nullptr);
    if (cond.bad()) {
        assoc->markBroken();
        return R::failure(net::exchangeFailure(node, "C-GET", cond, options));
    }
    const int timeout = net::timeoutSecondsOf(options);
    std::size_t received = 0;
    for (;;) {
        T_DIMSE_Message message{};
        T_ASC_PresentationContextID messagePresId = 0;
        DcmDataset* detail = nullptr;
        cond = DIMSE_receiveCommand(assoc->get(), DIMSE_NONBLOCKING, timeout, &messagePresId, &message, &detail);
        const std::string comment = detail ? net::stringOf(*detail, DCM_ErrorComment) : std::string();
        delete detail;
        if (cond.bad()) {
            assoc->markBroken();
            return R::failure(net::exchangeFailure(node, "C-GET", cond, options));
        }
        if (message.CommandField == DIMSE_C_STORE_RQ) {
            const T_DIMSE_C_StoreRQ& store = message.msg.CStoreRQ;
            auto file = net::receiveInstance(assoc->get(), messagePresId, store, staging->path(), timeout);
            if (!file) {
                assoc->markBroken();
                return R::failure("C-GET from " + net::endpointOf(node) + ": " + file.errorText());
            }
            ++received;
            T_DIMSE_C_StoreRSP response{};
            response.MessageIDBeingRespondedTo = store.MessageID;
            response.DimseStatus = STATUS_Success;
            response.DataSetType = DIMSE_DATASET_NULL;
            OFStandard::strlcpy(response.AffectedSOPClassUID, store.AffectedSOPClassUID, sizeof response.AffectedSOPClassUID);
            OFStandard::strlcpy(response.AffectedSOPInstanceUID, store.AffectedSOPInstanceUID, sizeof response.AffectedSOPInstanceUID);
            response.opts = O_STORE_AFFECTEDSOPCLASSUID | O_STORE_AFFECTEDSOPINSTANCEUID;
            cond = DIMSE_sendStoreResponse(assoc->get(), messagePresId, &store, &response, nullptr);
            if (cond.bad()) {
                assoc->markBroken();
                return R::failure(net::exchangeFailure(node, "C-GET", cond, options));
            }
            if (!net::reportProgress(options, 0.0, "retrieving") || net::cancelRequested(options)) {
                assoc->markBroken();  // abort: the peer stops sending, the staging folder goes
                return R::failure("C-GET cancelled after " + std::to_string(received) + " instances");
            }
            continue;
        }
        if (message.CommandField != DIMSE_C_GET_RSP) {
            assoc->markBroken();
            return R::failure("C-GET from " + net::endpointOf(node) + ": unexpected DIMSE command " + std::to_string(message.CommandField));
        }
        const T_DIMSE_C_GetRSP& response = message.msg.CGetRSP;
        if (isPending(response.DimseStatus)) {
            const double total = received + response.NumberOfRemainingSubOperations;
            if (!net::reportProgress(options, total > 0 ? received / total : 0.0, "retrieving")) {
                assoc->markBroken();
                return R::failure("C-GET cancelled after " + std::to_string(received) + " instances");
            }
            continue;
        }
        if (response.DimseStatus != STATUS_Success)
            return R::failure(retrieveFailure("C-GET", node, response.DimseStatus, response.NumberOfFailedSubOperations,
                                              DU_cgetStatusString(response.DimseStatus)) +
                              (comment.empty() ? "" : ": " + comment));
        break;
    }
    if (received == 0) return R::failureFrom(noInstances("C-GET", node, seriesUid));
    net::reportProgress(options, 1.0, "retrieved");
    return staging->commit(seriesUid);
}

// --- C-MOVE ----------------------------------------------------------------------------------------

namespace {

struct MoveContext {
    T_ASC_Association* assoc = nullptr;
    T_ASC_PresentationContextID presId = 0;
    const NetworkOptions* options = nullptr;
    bool cancelSent = false;
};

void moveCallback(void* data, T_DIMSE_C_MoveRQ* request, int, T_DIMSE_C_MoveRSP* response) {
    auto& context = *static_cast<MoveContext*>(data);
    const double done = response->NumberOfCompletedSubOperations + response->NumberOfFailedSubOperations;
    const double total = done + response->NumberOfRemainingSubOperations;
    if (!context.cancelSent && !net::reportProgress(*context.options, total > 0 ? done / total : 0.0, "retrieving")) {
        DIMSE_sendCancelRequest(context.assoc, context.presId, request->MessageID);
        context.cancelSent = true;
    }
}

}  // namespace

Result<RetrievedSeries> moveSeries(const DicomNode& node, const std::string& studyUidGiven, const std::string& seriesUid,
                                   const MoveDestination& destinationAe, const fs::path& destination, const NetworkOptions& options) {
    using R = Result<RetrievedSeries>;
    auto studyUid = studyOfSeries(node, studyUidGiven, seriesUid, options);
    if (!studyUid) return R::failureFrom(studyUid);
    auto staging = net::StagingFolder::create(destination);
    if (!staging) return R::failureFrom(staging);
    // Declared after the staging folder: stopped (its files closed) before the folder is removed.
    auto receiver = StoreReceiver::start({destinationAe.port, destinationAe.aeTitle, staging->path(), options.timeoutSeconds});
    if (!receiver) return R::failureFrom(receiver);

    const char* model = UID_MOVEStudyRootQueryRetrieveInformationModel;
    auto assoc = Association::open(node, {model}, {}, options);
    if (!assoc) return R::failureFrom(assoc);
    auto presId = assoc->contextFor(model, "Study Root retrieve (C-MOVE)");
    if (!presId) return R::failureFrom(presId);
    DcmDataset keys = seriesKeys(*studyUid, seriesUid);
    T_DIMSE_C_MoveRQ request{};
    request.MessageID = assoc->nextMessageId();
    OFStandard::strlcpy(request.AffectedSOPClassUID, model, sizeof request.AffectedSOPClassUID);
    OFStandard::strlcpy(request.MoveDestination, destinationAe.aeTitle.c_str(), sizeof request.MoveDestination);
    request.Priority = DIMSE_PRIORITY_MEDIUM;
    request.DataSetType = DIMSE_DATASET_PRESENT;
    MoveContext context{assoc->get(), *presId, &options, false};
    T_DIMSE_C_MoveRSP response{};
    DcmDataset* detail = nullptr;
    DcmDataset* identifiers = nullptr;
    const OFCondition cond = DIMSE_moveUser(assoc->get(), *presId, &request, &keys, &moveCallback, &context, DIMSE_NONBLOCKING,
                                            net::timeoutSecondsOf(options), nullptr, nullptr, nullptr, &response, &detail, &identifiers);
    const std::string comment = detail ? net::stringOf(*detail, DCM_ErrorComment) : std::string();
    delete detail;
    delete identifiers;
    if (cond.bad()) {
        assoc->markBroken();
        return R::failure(net::exchangeFailure(node, "C-MOVE", cond, options));
    }
    if (context.cancelSent || net::cancelRequested(options)) return R::failure("C-MOVE cancelled");
    if (response.DimseStatus != STATUS_Success)
        return R::failure(retrieveFailure("C-MOVE", node, response.DimseStatus, response.NumberOfFailedSubOperations,
                                          DU_cmoveStatusString(response.DimseStatus)) +
                          (comment.empty() ? "" : ": " + comment));
    // The peer answers the C-MOVE once its C-STORE sub-operations are done; the receiver has
    // renamed each file before it answered the C-STORE, so the count is final here.
    const std::size_t expected = response.NumberOfCompletedSubOperations;
    if (expected > 0 && !(*receiver)->waitFor(expected, options.timeoutSeconds, options.cancel))
        return R::failure("C-MOVE from " + net::endpointOf(node) + ": " + std::to_string((*receiver)->received()) + " of " +
                          std::to_string(expected) + " instances arrived at " + destinationAe.aeTitle +
                          ((*receiver)->lastError().empty() ? "" : " (" + (*receiver)->lastError() + ")"));
    (*receiver)->stop();
    if ((*receiver)->received() == 0) return R::failureFrom(noInstances("C-MOVE", node, seriesUid));
    net::reportProgress(options, 1.0, "retrieved");
    return staging->commit(seriesUid);
}

}  // namespace isolab::volume
