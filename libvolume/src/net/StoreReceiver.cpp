// The C-STORE SCP (PS3.4 annex B) in its own thread: one association at a time, C-ECHO and
// C-STORE of the storage SOP classes DCMTK knows, each instance streamed to a temporary file and
// renamed when complete. Polls in one-second steps so stop() is prompt.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/assoc.h>
#include <dcmtk/dcmnet/dimse.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "isolab/volume/DicomNetwork.h"
#include "net/Association.h"
#include "net/NetSupport.h"

namespace isolab::volume {

namespace fs = std::filesystem;

namespace {
int secondsOf(double timeoutSeconds) {
    NetworkOptions options;
    options.timeoutSeconds = timeoutSeconds;
    return net::timeoutSecondsOf(options);
}
}  // namespace

struct StoreReceiver::Impl {
    ReceiverOptions options;
    T_ASC_Network* net = nullptr;
    std::thread thread;
    std::atomic<bool> stopping{false};
    mutable std::mutex mutex;
    mutable std::condition_variable arrived;
    std::vector<fs::path> files;
    std::string lastError;

    void run();
    void serve(T_ASC_Association* assoc);
    bool accept(T_ASC_Association* assoc);
    void fail(std::string message) {
        std::lock_guard lock(mutex);
        lastError = std::move(message);
    }
};

Result<std::unique_ptr<StoreReceiver>> StoreReceiver::start(const ReceiverOptions& options) {
    using R = Result<std::unique_ptr<StoreReceiver>>;
    if (options.port <= 0 || options.port > 65535) return R::failure("receiver port " + std::to_string(options.port) + " out of range (1-65535)");
    if (options.aeTitle.empty() || options.aeTitle.size() > 16) return R::failure("AE title '" + options.aeTitle + "' must have 1 to 16 characters");
    std::error_code ec;
    fs::create_directories(options.folder, ec);
    if (ec || !fs::is_directory(options.folder)) return R::failure("cannot create the folder: " + ec.message(), options.folder.string());
    net::quietDcmtkLogging();
    auto impl = std::make_unique<Impl>();
    impl->options = options;
    const OFCondition cond = ASC_initializeNetwork(NET_ACCEPTOR, options.port, secondsOf(options.timeoutSeconds), &impl->net);
    if (cond.bad())
        return R::failure("cannot listen on port " + std::to_string(options.port) + ": " + cond.text() + " (is it in use?)");
    Impl* raw = impl.get();
    impl->thread = std::thread([raw] { raw->run(); });
    return std::unique_ptr<StoreReceiver>(new StoreReceiver(std::move(impl)));
}

StoreReceiver::StoreReceiver(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}

StoreReceiver::~StoreReceiver() { stop(); }

void StoreReceiver::stop() {
    if (!m_impl) return;
    m_impl->stopping = true;
    if (m_impl->thread.joinable()) m_impl->thread.join();
    if (m_impl->net) ASC_dropNetwork(&m_impl->net);
}

int StoreReceiver::port() const { return m_impl->options.port; }

std::size_t StoreReceiver::received() const {
    std::lock_guard lock(m_impl->mutex);
    return m_impl->files.size();
}

std::vector<fs::path> StoreReceiver::files() const {
    std::lock_guard lock(m_impl->mutex);
    return m_impl->files;
}

std::string StoreReceiver::lastError() const {
    std::lock_guard lock(m_impl->mutex);
    return m_impl->lastError;
}

bool StoreReceiver::waitFor(std::size_t count, double timeoutSeconds, const std::atomic<bool>* cancel) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutSeconds);
    std::unique_lock lock(m_impl->mutex);
    while (m_impl->files.size() < count) {
        if (cancel && cancel->load()) return false;
        if (std::chrono::steady_clock::now() >= deadline) return false;
        m_impl->arrived.wait_for(lock, std::chrono::milliseconds(100));
    }
    return true;
}

void StoreReceiver::Impl::run() {
    while (!stopping) {
        T_ASC_Association* assoc = nullptr;
        const OFCondition cond = ASC_receiveAssociation(net, &assoc, ASC_DEFAULTMAXPDU, nullptr, nullptr, OFFalse, DUL_NOBLOCK, 1);
        if (cond.good()) {
            if (accept(assoc)) serve(assoc);
        } else if (cond.code() != DULC_NOASSOCIATIONREQUEST) {
            fail(std::string("receiving an association failed: ") + cond.text());
        }
        if (assoc) {
            ASC_dropSCPAssociation(assoc);
            ASC_destroyAssociation(&assoc);
        }
    }
}

bool StoreReceiver::Impl::accept(T_ASC_Association* assoc) {
    char called[65] = {0}, calling[65] = {0};
    ASC_getAPTitles(assoc->params, calling, sizeof calling, called, sizeof called, nullptr, 0);
    if (options.aeTitle != called) {
        T_ASC_RejectParameters reject{ASC_RESULT_REJECTEDPERMANENT, ASC_SOURCE_SERVICEUSER, ASC_REASON_SU_CALLEDAETITLENOTRECOGNIZED};
        ASC_rejectAssociation(assoc, &reject);
        fail(std::string("rejected an association from '") + calling + "' calling '" + called + "', not " + options.aeTitle);
        return false;
    }
    // Uncompressed first (preferred when the sender offers it); the compressed syntaxes libvolume's
    // reader (GDCM) decodes are taken too, and files are kept as they arrive.
    const auto& ts = net::uncompressedTransferSyntaxes();
    std::vector<const char*> syntaxes(ts.begin(), ts.end());
    for (const char* compressed : {UID_JPEGProcess14SV1TransferSyntax, UID_JPEGProcess14TransferSyntax, UID_JPEGLSLosslessTransferSyntax,
                                   UID_RLELosslessTransferSyntax, UID_JPEG2000LosslessOnlyTransferSyntax, UID_JPEGProcess1TransferSyntax,
                                   UID_JPEGProcess2_4TransferSyntax, UID_JPEGLSLossyTransferSyntax, UID_JPEG2000TransferSyntax,
                                   UID_DeflatedExplicitVRLittleEndianTransferSyntax})
        syntaxes.push_back(compressed);
    const char* verification[] = {UID_VerificationSOPClass};
    ASC_acceptContextsWithPreferredTransferSyntaxes(assoc->params, verification, 1, syntaxes.data(), static_cast<int>(syntaxes.size()));
    ASC_acceptContextsWithPreferredTransferSyntaxes(assoc->params, dcmAllStorageSOPClassUIDs, numberOfDcmAllStorageSOPClassUIDs,
                                                    syntaxes.data(), static_cast<int>(syntaxes.size()));
    if (ASC_acknowledgeAssociation(assoc).bad()) {
        fail("acknowledging an association failed");
        return false;
    }
    return true;
}

void StoreReceiver::Impl::serve(T_ASC_Association* assoc) {
    const int timeout = secondsOf(options.timeoutSeconds);
    int idleSeconds = 0;
    while (!stopping) {
        T_DIMSE_Message message{};
        T_ASC_PresentationContextID presId = 0;
        DcmDataset* detail = nullptr;
        const OFCondition cond = DIMSE_receiveCommand(assoc, DIMSE_NONBLOCKING, 1, &presId, &message, &detail);
        delete detail;
        if (cond == DIMSE_NODATAAVAILABLE) {
            if (++idleSeconds >= timeout) {
                fail("the sender was silent for " + std::to_string(timeout) + " s: association aborted");
                ASC_abortAssociation(assoc);
                return;
            }
            continue;
        }
        idleSeconds = 0;
        if (cond == DUL_PEERREQUESTEDRELEASE) {
            ASC_acknowledgeRelease(assoc);
            return;
        }
        if (cond.bad()) {
            if (cond != DUL_PEERABORTEDASSOCIATION) ASC_abortAssociation(assoc);
            fail(std::string("the sender stopped in the middle of the transfer: ") + cond.text());
            return;
        }
        if (message.CommandField == DIMSE_C_ECHO_RQ) {
            DIMSE_sendEchoResponse(assoc, presId, &message.msg.CEchoRQ, STATUS_Success, nullptr);
            continue;
        }
        if (message.CommandField != DIMSE_C_STORE_RQ) {
            fail("unexpected DIMSE command " + std::to_string(message.CommandField) + ": association aborted");
            ASC_abortAssociation(assoc);
            return;
        }
        const T_DIMSE_C_StoreRQ& store = message.msg.CStoreRQ;
        auto file = net::receiveInstance(assoc, presId, store, options.folder, timeout);
        T_DIMSE_C_StoreRSP response{};
        response.MessageIDBeingRespondedTo = store.MessageID;
        response.DimseStatus = file ? STATUS_Success : STATUS_STORE_Refused_OutOfResources;
        response.DataSetType = DIMSE_DATASET_NULL;
        OFStandard::strlcpy(response.AffectedSOPClassUID, store.AffectedSOPClassUID, sizeof response.AffectedSOPClassUID);
        OFStandard::strlcpy(response.AffectedSOPInstanceUID, store.AffectedSOPInstanceUID, sizeof response.AffectedSOPInstanceUID);
        response.opts = O_STORE_AFFECTEDSOPCLASSUID | O_STORE_AFFECTEDSOPINSTANCEUID;
        if (file) {
            std::lock_guard lock(mutex);
            files.push_back(*file);
        } else {
            fail(file.errorText());
        }
        // Answered after the file is in place, so a sender that has our response finds the file.
        arrived.notify_all();
        if (DIMSE_sendStoreResponse(assoc, presId, &store, &response, nullptr).bad()) {
            fail("sending a C-STORE response failed: association aborted");
            ASC_abortAssociation(assoc);
            return;
        }
    }
    ASC_abortAssociation(assoc);  // stopped in the middle of an association
}

}  // namespace isolab::volume
