#pragma once
/// @file DicomNetwork.h
/// @brief Talking to a PACS: DIMSE (C-ECHO, C-FIND, C-GET, C-MOVE, C-STORE as SCU, and a C-STORE
/// receiver) through DCMTK's network classes, and DICOMweb (QIDO-RS search, WADO-RS retrieve)
/// through libcurl. DCMTK and libcurl stay inside libvolume/src/net.
///
/// Every operation takes a NetworkOptions (timeout, cancel flag, progress) and returns a Result
/// whose failure is one clear message: a rejected association names the reason (a called AE
/// title the peer does not know), a refused connection names host:port, a peer that stops in the
/// middle of a transfer says so, and a query's failure comes from its DIMSE or HTTP status (a
/// failed query is never an empty result). A retrieve writes into a temporary folder inside the
/// destination and renames it when the series is complete, so a failed or cancelled retrieve
/// leaves nothing in the destination.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::volume {

/// A DICOM application entity to talk to (a PACS or a modality) and who we say we are.
struct DicomNode {
    std::string host = "localhost";
    int port = 104;
    std::string calledAeTitle = "ANY-SCP";  ///< the peer's AE title
    std::string callingAeTitle = "ISOLAB";  ///< ours
};

/// What every network operation takes.
struct NetworkOptions {
    /// Seconds to wait for a connection, an association and each message (or HTTP inactivity);
    /// a peer silent for longer fails the operation. Not a limit on the whole transfer.
    double timeoutSeconds = 30;
    /// Set from another thread to stop the operation (it fails with "cancelled", nothing written).
    const std::atomic<bool>* cancel = nullptr;
    /// Fraction done (instances) and a stage name; returning false cancels, as the flag does.
    ProgressFn progress;
};

/// Keys of a C-FIND or QIDO-RS search; empty keys match anything. Wildcards (*, ?) as in DICOM.
struct DicomQuery {
    std::string patientId;
    std::string patientName;
    std::string studyUid;
    std::string studyDate;        ///< YYYYMMDD or a range YYYYMMDD-YYYYMMDD
    std::string accessionNumber;
    std::string modality;         ///< series level; at study level it matches ModalitiesInStudy
};

/// One study found (Study Root, STUDY level).
struct RemoteStudy {
    std::string patientName, patientId;
    std::string studyUid, studyDate, studyDescription, accessionNumber;
    std::vector<std::string> modalities;  ///< ModalitiesInStudy, when the peer returns it
    int seriesCount = -1;                 ///< NumberOfStudyRelatedSeries, -1: not returned
    int instanceCount = -1;               ///< NumberOfStudyRelatedInstances, -1: not returned
};

/// One series found (Study Root, SERIES level).
struct RemoteSeries {
    std::string studyUid, seriesUid, modality, seriesDescription;
    int seriesNumber = -1;   ///< -1: not returned
    int instanceCount = -1;  ///< NumberOfSeriesRelatedInstances, -1: not returned
};

/// A retrieved series: its folder (destination/SeriesInstanceUID) and files, sorted (SOPInstanceUID.dcm
/// from C-GET and C-MOVE, instance-NNNNN.dcm in the order of a WADO-RS answer).
struct RetrievedSeries {
    std::filesystem::path folder;
    std::vector<std::filesystem::path> files;
};

// --- DIMSE (DCMTK) ---------------------------------------------------------------------------------

/// C-ECHO: whether @p node answers (an association is accepted and the echo succeeds).
Status dicomEcho(const DicomNode& node, const NetworkOptions& options = {});

/// C-FIND, Study Root, STUDY level. The failure names the DIMSE status when the peer refuses.
Result<std::vector<RemoteStudy>> findStudies(const DicomNode& node, const DicomQuery& query, const NetworkOptions& options = {});
/// C-FIND, Study Root, SERIES level (query.studyUid narrows it to one study).
Result<std::vector<RemoteSeries>> findSeries(const DicomNode& node, const DicomQuery& query, const NetworkOptions& options = {});

/// C-GET of one series (the instances come back on the same association, in an uncompressed
/// transfer syntax) into destination/SeriesInstanceUID (created; an existing one is replaced only
/// on success). A staging folder left by a retrieve whose process was killed is removed.
/// An empty @p studyUid is looked up with a SERIES-level C-FIND first.
Result<RetrievedSeries> getSeries(const DicomNode& node, const std::string& studyUid, const std::string& seriesUid,
                                  const std::filesystem::path& destination, const NetworkOptions& options = {});

/// Our C-STORE receiver for a C-MOVE: the peer must know @p aeTitle at our host and @p port.
struct MoveDestination {
    std::string aeTitle = "ISOLAB";
    int port = 11112;
};

/// C-MOVE of one series to our own receiver (started on destination.port for the call) into
/// destination/SeriesInstanceUID, as getSeries.
Result<RetrievedSeries> moveSeries(const DicomNode& node, const std::string& studyUid, const std::string& seriesUid,
                                   const MoveDestination& receiver, const std::filesystem::path& destination,
                                   const NetworkOptions& options = {});

/// C-STORE of @p files (DICOM Part 10 files) on one association. Every file is read first: one that
/// is not DICOM fails the call before anything is sent. Compressed files are sent in their own
/// transfer syntax (the peer must accept it). Returns the number sent.
Result<std::size_t> storeFiles(const DicomNode& node, const std::vector<std::filesystem::path>& files,
                               const NetworkOptions& options = {});
/// The regular files under @p folder (recursively, sorted, DICOMDIR left out), for storeFiles.
Result<std::vector<std::filesystem::path>> dicomFilesUnder(const std::filesystem::path& folder);

struct ReceiverOptions {
    int port = 11112;
    std::string aeTitle = "ISOLAB";      ///< associations calling another AE title are rejected
    std::filesystem::path folder;        ///< where instances go (created), as SOPInstanceUID.dcm
    double timeoutSeconds = 30;          ///< a peer silent this long inside an association is aborted
};

/// A C-STORE SCP (and C-ECHO) running in its own thread until stop() or destruction, one
/// association at a time. It prefers uncompressed transfer syntaxes and also takes JPEG, JPEG-LS,
/// JPEG 2000, RLE and deflate, keeping each file as it arrives. Each instance is written to a
/// temporary name in the folder and renamed when complete; an association aborted in the middle
/// leaves no partial file.
class StoreReceiver {
public:
    /// Binds the port (the failure names it when it is taken) and starts listening.
    static Result<std::unique_ptr<StoreReceiver>> start(const ReceiverOptions& options);
    ~StoreReceiver();
    StoreReceiver(const StoreReceiver&) = delete;
    StoreReceiver& operator=(const StoreReceiver&) = delete;

    /// Stops listening (an association in progress is aborted) and joins the thread.
    void stop();
    int port() const;
    std::size_t received() const;
    std::vector<std::filesystem::path> files() const;
    /// Waits until @p count instances have arrived; false on timeout or cancel.
    bool waitFor(std::size_t count, double timeoutSeconds, const std::atomic<bool>* cancel = nullptr) const;
    /// The last association's failure (empty when none failed), for reports.
    std::string lastError() const;

    struct Impl;

private:
    explicit StoreReceiver(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

// --- DICOMweb (libcurl) ----------------------------------------------------------------------------

/// A DICOMweb service root, e.g. "http://localhost:8042/dicom-web" (no trailing slash needed).
struct DicomWebServer {
    std::string url;
    std::string user, password;  ///< HTTP basic authentication when user is not empty
};

/// QIDO-RS GET {url}/studies with the query as parameters (application/dicom+json).
Result<std::vector<RemoteStudy>> qidoStudies(const DicomWebServer& server, const DicomQuery& query, const NetworkOptions& options = {});
/// QIDO-RS GET {url}/studies/{study}/series, or {url}/series without a study UID.
Result<std::vector<RemoteSeries>> qidoSeries(const DicomWebServer& server, const DicomQuery& query, const NetworkOptions& options = {});
/// WADO-RS GET {url}/studies/{study}/series/{series} (multipart/related; type="application/dicom")
/// into destination/SeriesInstanceUID, as getSeries.
Result<RetrievedSeries> wadoSeries(const DicomWebServer& server, const std::string& studyUid, const std::string& seriesUid,
                                   const std::filesystem::path& destination, const NetworkOptions& options = {});

/// One part of a multipart/related body.
struct MultipartPart {
    std::string contentType;
    std::string body;
};
/// Splits a multipart body by the boundary of @p contentType (RFC 2046: "--boundary" lines, the
/// last one "--boundary--"). Fails on a missing boundary or a body that ends before the last one.
Result<std::vector<MultipartPart>> parseMultipart(const std::string& contentType, const std::string& body);

}  // namespace isolab::volume
