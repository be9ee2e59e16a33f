#pragma once
// An SCU association with a peer (DCMTK's ASC_ layer behind forward declarations, so this header
// stays free of DCMTK): opening it with clear failures (rejected, with the reason; refused, naming
// host:port), the accepted presentation context of a service, and release or abort at the end.
// Also the one function that receives a C-STORE's data set into a file (C-GET and the receiver).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "isolab/volume/DicomNetwork.h"

struct T_ASC_Association;
struct T_ASC_Network;
struct T_DIMSE_C_StoreRQ;
class OFCondition;

namespace isolab::volume::net {

/// The transfer syntaxes we propose and accept: explicit little endian, implicit little endian,
/// explicit big endian (uncompressed; what the readers of libvolume decode without a codec).
const std::vector<const char*>& uncompressedTransferSyntaxes();

/// Turns DCMTK's own logging to stderr down to fatal messages (once; every entry point calls it).
void quietDcmtkLogging();

/// A presentation context to propose: an abstract syntax with one transfer syntax (a compressed
/// file sent as it is), or with the uncompressed ones when none is named.
struct ProposedContext {
    ProposedContext(std::string abstract, std::string transfer = {})  // NOLINT: implicit from a UID
        : abstractSyntax(std::move(abstract)), transferSyntax(std::move(transfer)) {}
    ProposedContext(const char* abstract) : abstractSyntax(abstract) {}  // NOLINT
    std::string abstractSyntax;
    std::string transferSyntax;
};

/// Whether @p transferSyntax is one of uncompressedTransferSyntaxes().
bool isUncompressed(const std::string& transferSyntax);

class Association {
public:
    /// Connects to @p node and proposes @p services (as SCU) and @p storageAsScp (storage SOP
    /// classes we accept instances of on this association, C-GET).
    static Result<Association> open(const DicomNode& node, const std::vector<ProposedContext>& services,
                                    const std::vector<std::string>& storageAsScp, const NetworkOptions& options);
    Association(Association&& other) noexcept;
    Association& operator=(Association&&) = delete;
    ~Association();  ///< releases a healthy association, aborts a broken one

    T_ASC_Association* get() const { return m_assoc; }
    /// The accepted presentation context for @p abstractSyntax (and @p transferSyntax when named);
    /// the failure names the peer and @p what.
    Result<unsigned char> contextFor(const std::string& abstractSyntax, const std::string& what, const std::string& transferSyntax = {}) const;
    /// After a failure in the middle of an exchange: abort instead of release.
    void markBroken() { m_broken = true; }
    unsigned short nextMessageId();
    const DicomNode& node() const { return m_node; }

private:
    Association(DicomNode node, T_ASC_Network* net, T_ASC_Association* assoc) : m_node(std::move(node)), m_net(net), m_assoc(assoc) {}
    DicomNode m_node;
    T_ASC_Network* m_net = nullptr;
    T_ASC_Association* m_assoc = nullptr;
    bool m_broken = false;
};

/// A DIMSE failure in the middle of an exchange, as one message: a peer that aborted or closed the
/// connection says so, a timeout says how long we waited.
std::string exchangeFailure(const DicomNode& node, const char* what, const OFCondition& condition, const NetworkOptions& options);

/// Receives the data set of @p request (already received command) into @p folder: a temporary
/// name, renamed to SOPInstanceUID.dcm once complete. The failure removes the temporary file.
Result<std::filesystem::path> receiveInstance(T_ASC_Association* assoc, unsigned char presId, const T_DIMSE_C_StoreRQ& request,
                                              const std::filesystem::path& folder, int timeoutSeconds);

}  // namespace isolab::volume::net
