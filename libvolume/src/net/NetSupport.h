#pragma once
// What the DIMSE and DICOMweb code share, free of DCMTK and libcurl: the staging folder a retrieve
// writes into (renamed into place on success, removed otherwise), cancel and progress checks, and
// the names of received files.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "isolab/volume/DicomNetwork.h"

namespace isolab::volume::net {

/// "host:port", as every connection message names the peer.
std::string endpointOf(const DicomNode& node);

/// Whether the operation was cancelled (the flag is set).
bool cancelRequested(const NetworkOptions& options);
/// Reports progress; false when the flag is set or the callback asks to stop.
bool reportProgress(const NetworkOptions& options, double fraction, const char* stage);
/// The timeout as whole seconds for DCMTK (at least 1).
int timeoutSecondsOf(const NetworkOptions& options);

/// A UID (or any text from the peer) made safe as a file name: only [0-9A-Za-z._-] kept.
std::string safeFileName(const std::string& text);

/// An attribute of one match, by tag (0x0020000D), as text: every value, backslash-separated; empty
/// when absent. The one view of a C-FIND match and of a QIDO-RS JSON object the records are made from.
using AttributeText = std::function<std::string(std::uint32_t tag)>;
RemoteStudy studyFrom(const AttributeText& text);
RemoteSeries seriesFrom(const AttributeText& text, const std::string& studyUid = {});
/// Studies by UID; series by study, number, UID (a stable order whatever the peer sends).
void sortStudies(std::vector<RemoteStudy>& studies);
void sortSeries(std::vector<RemoteSeries>& series);

/// A hidden folder destination/.isolab-partial-XXXX that a retrieve writes into. commit() renames
/// it to destination/NAME (replacing an existing one); without a commit it is removed with what is
/// in it (and the destination too when it made it), so a failed or cancelled retrieve leaves the
/// destination as it was.
class StagingFolder {
public:
    static Result<StagingFolder> create(const std::filesystem::path& destination);
    StagingFolder(StagingFolder&& other) noexcept;
    StagingFolder& operator=(StagingFolder&&) = delete;
    StagingFolder(const StagingFolder&) = delete;
    ~StagingFolder();

    const std::filesystem::path& path() const { return m_path; }
    /// Renames the folder to destination/@p name and lists its files (sorted).
    Result<RetrievedSeries> commit(const std::string& name);

private:
    StagingFolder(std::filesystem::path destination, std::filesystem::path path, bool createdDestination)
        : m_destination(std::move(destination)), m_path(std::move(path)), m_createdDestination(createdDestination) {}
    std::filesystem::path m_destination, m_path;
    bool m_createdDestination = false;  ///< removed again (when empty) if nothing is committed
    bool m_committed = false;
};

/// The regular files directly in @p folder, sorted.
std::vector<std::filesystem::path> filesIn(const std::filesystem::path& folder);

}  // namespace isolab::volume::net
