// Associations with DCMTK's ASC_ layer (PS3.8): the proposal, the rejection reasons spelled out,
// release or abort at the end.
#include "net/Association.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcostrmf.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/assoc.h>
#include <dcmtk/dcmnet/dimse.h>
#include <dcmtk/dcmnet/dul.h>
#include <dcmtk/oflog/oflog.h>

#include <random>

#include "net/NetSupport.h"

namespace isolab::volume::net {

namespace fs = std::filesystem;

const std::vector<const char*>& uncompressedTransferSyntaxes() {
    static const std::vector<const char*> syntaxes{UID_LittleEndianExplicitTransferSyntax, UID_LittleEndianImplicitTransferSyntax,
                                                   UID_BigEndianExplicitTransferSyntax};
    return syntaxes;
}

void quietDcmtkLogging() {
    // DCMTK logs warnings and errors to stderr; ours are the Result messages (one line on stderr
    // from isolab-cli). Its fatal messages still go through.
    static const bool quiet = [] {
        OFLog::configure(OFLogger::FATAL_LOG_LEVEL);
        return true;
    }();
    (void)quiet;
}

namespace {

std::string rejectionText(const DicomNode& node, const T_ASC_RejectParameters& reject) {
    const std::string peer = endpointOf(node);
    switch (reject.reason) {
        case ASC_REASON_SU_CALLEDAETITLENOTRECOGNIZED:
            return peer + " rejected the association: called AE title '" + node.calledAeTitle +
                   "' not recognised (the peer's AE title is wrong)";
        case ASC_REASON_SU_CALLINGAETITLENOTRECOGNIZED:
            return peer + " rejected the association: calling AE title '" + node.callingAeTitle +
                   "' not recognised (the peer does not know us under that title)";
        default: {
            OFString text;
            ASC_printRejectParameters(text, &reject);
            std::string flat(text.c_str());
            for (char& c : flat)
                if (c == '\n') c = ' ';
            return peer + " rejected the association: " + flat;
        }
    }
}

}  // namespace

bool isUncompressed(const std::string& transferSyntax) {
    for (const char* uid : uncompressedTransferSyntaxes())
        if (transferSyntax == uid) return true;
    return false;
}

Result<Association> Association::open(const DicomNode& node, const std::vector<ProposedContext>& services,
                                      const std::vector<std::string>& storageAsScp, const NetworkOptions& options) {
    using R = Result<Association>;
    const std::string peer = endpointOf(node);
    if (node.host.empty()) return R::failure("no host given");
    if (node.port <= 0 || node.port > 65535) return R::failure(peer + ": port out of range (1-65535)");
    for (const auto* title : {&node.calledAeTitle, &node.callingAeTitle})
        if (title->empty() || title->size() > 16) return R::failure("AE title '" + *title + "' must have 1 to 16 characters");
    if (services.size() + storageAsScp.size() > 128) return R::failure("too many presentation contexts proposed (at most 128)");
    if (cancelRequested(options)) return R::failure("cancelled");
    quietDcmtkLogging();

    const int timeout = timeoutSecondsOf(options);
    dcmConnectionTimeout.set(timeout);
    T_ASC_Network* net = nullptr;
    OFCondition cond = ASC_initializeNetwork(NET_REQUESTOR, 0, timeout, &net);
    if (cond.bad()) return R::failure(std::string("cannot initialise the network: ") + cond.text());
    T_ASC_Parameters* params = nullptr;
    cond = ASC_createAssociationParameters(&params, ASC_DEFAULTMAXPDU);
    if (cond.bad()) {
        ASC_dropNetwork(&net);
        return R::failure(std::string("cannot create association parameters: ") + cond.text());
    }
    ASC_setAPTitles(params, node.callingAeTitle.c_str(), node.calledAeTitle.c_str(), nullptr);
    ASC_setPresentationAddresses(params, "localhost", peer.c_str());
    const auto& syntaxes = uncompressedTransferSyntaxes();
    std::vector<const char*> ts(syntaxes.begin(), syntaxes.end());
    T_ASC_PresentationContextID id = 1;
    for (const auto& service : services) {
        if (service.transferSyntax.empty()) {
            ASC_addPresentationContext(params, id, service.abstractSyntax.c_str(), ts.data(), static_cast<int>(ts.size()));
        } else {
            const char* one[] = {service.transferSyntax.c_str()};
            ASC_addPresentationContext(params, id, service.abstractSyntax.c_str(), one, 1);
        }
        id += 2;
    }
    for (const auto& storage : storageAsScp) {
        ASC_addPresentationContext(params, id, storage.c_str(), ts.data(), static_cast<int>(ts.size()), ASC_SC_ROLE_SCP);
        id += 2;
    }

    T_ASC_Association* assoc = nullptr;
    cond = ASC_requestAssociation(net, params, &assoc, nullptr, nullptr, DUL_NOBLOCK, timeout);
    if (cond.bad()) {
        std::string message;
        if (cond == DUL_ASSOCIATIONREJECTED) {
            T_ASC_RejectParameters reject;
            ASC_getRejectParameters(params, &reject);
            message = rejectionText(node, reject);
        } else if (cond.code() == DULC_TCPINITERROR) {
            message = "cannot connect to " + peer + ": " + cond.text();
        } else if (cond == DUL_READTIMEOUT) {
            message = peer + " did not answer the association request within " + std::to_string(timeout) + " s";
        } else {
            message = "association with " + peer + " failed: " + cond.text();
        }
        if (assoc) ASC_destroyAssociation(&assoc);
        else ASC_destroyAssociationParameters(&params);
        ASC_dropNetwork(&net);
        return R::failure(message);
    }
    if (ASC_countAcceptedPresentationContexts(params) == 0) {
        ASC_abortAssociation(assoc);
        ASC_destroyAssociation(&assoc);
        ASC_dropNetwork(&net);
        return R::failure(peer + " (" + node.calledAeTitle + ") accepted the association but none of the services proposed");
    }
    return Association(node, net, assoc);
}

Association::Association(Association&& other) noexcept
    : m_node(std::move(other.m_node)), m_net(other.m_net), m_assoc(other.m_assoc), m_broken(other.m_broken) {
    other.m_net = nullptr;
    other.m_assoc = nullptr;
}

Association::~Association() {
    if (m_assoc) {
        if (m_broken) ASC_abortAssociation(m_assoc);
        else if (ASC_releaseAssociation(m_assoc).bad()) ASC_abortAssociation(m_assoc);
        ASC_dropSCPAssociation(m_assoc);
        ASC_destroyAssociation(&m_assoc);
    }
    if (m_net) ASC_dropNetwork(&m_net);
}

Result<unsigned char> Association::contextFor(const std::string& abstractSyntax, const std::string& what,
                                              const std::string& transferSyntax) const {
    const T_ASC_PresentationContextID id =
        transferSyntax.empty() ? ASC_findAcceptedPresentationContextID(m_assoc, abstractSyntax.c_str())
                               : ASC_findAcceptedPresentationContextID(m_assoc, abstractSyntax.c_str(), transferSyntax.c_str());
    if (id == 0)
        return Result<unsigned char>::failure(endpointOf(m_node) + " (" + m_node.calledAeTitle + ") does not offer " + what);
    return id;
}

unsigned short Association::nextMessageId() { return m_assoc->nextMsgID++; }

std::string exchangeFailure(const DicomNode& node, const char* what, const OFCondition& condition, const NetworkOptions& options) {
    const std::string peer = endpointOf(node);
    if (condition == DUL_PEERABORTEDASSOCIATION || condition == DUL_NETWORKCLOSED || condition == DUL_PEERREQUESTEDRELEASE)
        return std::string(what) + ": " + peer + " stopped in the middle of the transfer (" + condition.text() + ")";
    if (condition == DIMSE_NODATAAVAILABLE || condition == DUL_READTIMEOUT)
        return std::string(what) + ": " + peer + " sent nothing for " + std::to_string(timeoutSecondsOf(options)) + " s (timeout)";
    return std::string(what) + " with " + peer + " failed: " + condition.text();
}

Result<fs::path> receiveInstance(T_ASC_Association* assoc, unsigned char presId, const T_DIMSE_C_StoreRQ& request,
                                 const fs::path& folder, int timeoutSeconds) {
    using R = Result<fs::path>;
    std::random_device device;
    const fs::path partial = folder / (".receiving-" + std::to_string(device()) + ".part");
    const fs::path final = folder / (safeFileName(request.AffectedSOPInstanceUID) + ".dcm");
    DcmOutputFileStream* stream = nullptr;
    OFCondition cond = DIMSE_createFilestream(OFFilename(partial.c_str()), &request, assoc, presId, OFTrue, &stream);
    if (cond.bad()) {
        delete stream;
        // The data set still arrives: read and drop it so the association stays in step.
        DIMSE_ignoreDataSet(assoc, DIMSE_NONBLOCKING, timeoutSeconds, nullptr, nullptr);
        return R::failure(std::string("cannot write ") + partial.string() + ": " + cond.text());
    }
    T_ASC_PresentationContextID dataPresId = presId;
    cond = DIMSE_receiveDataSetInFile(assoc, DIMSE_NONBLOCKING, timeoutSeconds, &dataPresId, stream, nullptr, nullptr);
    delete stream;
    std::error_code ec;
    if (cond.bad()) {
        fs::remove(partial, ec);
        const bool stopped = cond == DUL_PEERABORTEDASSOCIATION || cond == DUL_NETWORKCLOSED;
        return R::failure(std::string(stopped ? "the peer stopped in the middle of an instance (" : "receiving an instance failed (") +
                          cond.text() + ")");
    }
    fs::rename(partial, final, ec);
    if (ec) {
        fs::remove(partial, ec);
        return R::failure("cannot rename the received instance to " + final.string() + ": " + ec.message());
    }
    return final;
}

}  // namespace isolab::volume::net
