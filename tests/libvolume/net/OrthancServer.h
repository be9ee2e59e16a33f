#pragma once
// A real PACS for the network tests: Debian's Orthanc with its DICOMweb plugin, started on free
// localhost ports with its own storage in a temporary folder, filled over its REST API (not
// through the code under test), killed at the end. Nothing here mocks a peer.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "TempDir.h"
#include "isolab/volume/DicomNetwork.h"

namespace isolab::test {

/// A localhost TCP port nobody listens on at the time of the call.
int freePort();

/// One GET or POST over HTTP (libcurl), for the fixture's own use: status and body.
struct HttpReply {
    long status = 0;
    std::string body;
};
HttpReply httpRequest(const std::string& url, const std::string* postBody = nullptr);

struct OrthancOptions {
    std::string aeTitle = "ORTHANC";
    bool alwaysAllowFind = true;
    /// Our AE title and receiver port as Orthanc's known modality (C-MOVE destination, C-GET peer).
    std::string modalityAeTitle = "ISOLAB";
    int modalityPort = 0;  ///< 0: a free port is chosen (modalityPort() tells it)
};

class OrthancServer {
public:
    explicit OrthancServer(OrthancOptions options = {});
    ~OrthancServer();
    OrthancServer(const OrthancServer&) = delete;
    OrthancServer& operator=(const OrthancServer&) = delete;

    /// Whether it started and answers HTTP; why not otherwise (its log's tail).
    bool running() const { return m_pid > 0; }
    const std::string& startError() const { return m_error; }

    int dicomPort() const { return m_dicomPort; }
    int httpPort() const { return m_httpPort; }
    int modalityPort() const { return m_options.modalityPort; }
    const std::string& aeTitle() const { return m_options.aeTitle; }
    /// The node to call, as @p callingAeTitle.
    volume::DicomNode node(const std::string& callingAeTitle = "ISOLAB") const;
    std::string dicomWebUrl() const;

    /// Uploads every file under @p folder (POST /instances); false with a message on failure.
    bool upload(const std::filesystem::path& folder, std::string& error) const;
    /// The number of instances stored (GET /statistics).
    int instanceCount() const;
    /// SIGKILL, now (the peer that stops in the middle of a transfer).
    void kill();

private:
    OrthancOptions m_options;
    TempDir m_dir;
    int m_dicomPort = 0, m_httpPort = 0;
    int m_pid = -1;
    std::string m_error;
};

}  // namespace isolab::test
