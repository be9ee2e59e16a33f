#include "OrthancServer.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <curl/curl.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <thread>

extern char** environ;

namespace isolab::test {

namespace fs = std::filesystem;
using nlohmann::json;

int freePort() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
    socklen_t length = sizeof address;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
    ::close(fd);
    return ntohs(address.sin_port);
}

namespace {

size_t append(char* data, size_t size, size_t count, void* user) {
    static_cast<std::string*>(user)->append(data, size * count);
    return size * count;
}

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

HttpReply httpRequest(const std::string& url, const std::string* postBody) {
    HttpReply reply;
    CURL* curl = curl_easy_init();
    curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
    curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, &append);
    curl_easy_setopt(curl, CURLOPT_WRITEDATA, &reply.body);
    curl_easy_setopt(curl, CURLOPT_TIMEOUT, 60L);
    curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
    if (postBody) {
        curl_easy_setopt(curl, CURLOPT_POSTFIELDS, postBody->data());
        curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(postBody->size()));
    }
    if (curl_easy_perform(curl) == CURLE_OK) curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &reply.status);
    curl_easy_cleanup(curl);
    return reply;
}

OrthancServer::OrthancServer(OrthancOptions options) : m_options(std::move(options)) {
    m_dicomPort = freePort();
    m_httpPort = freePort();
    while (m_httpPort == m_dicomPort) m_httpPort = freePort();
    if (m_options.modalityPort == 0) m_options.modalityPort = freePort();
    fs::create_directories(m_dir / "storage");
    fs::create_directories(m_dir / "index");
    const json config{
        {"Name", "isolab-test"},
        {"StorageDirectory", (m_dir / "storage").string()},
        {"IndexDirectory", (m_dir / "index").string()},
        {"HttpPort", m_httpPort},
        {"DicomPort", m_dicomPort},
        {"DicomAet", m_options.aeTitle},
        {"DicomCheckCalledAet", true},
        {"RemoteAccessAllowed", false},
        {"AuthenticationEnabled", false},
        {"DicomAlwaysAllowEcho", true},
        {"DicomAlwaysAllowStore", true},
        {"DicomAlwaysAllowFind", m_options.alwaysAllowFind},
        {"DicomAlwaysAllowGet", true},
        {"DicomAlwaysAllowMove", true},
        {"DicomScpTimeout", 60},
        {"DicomModalities", {{"isolab", {m_options.modalityAeTitle, "127.0.0.1", m_options.modalityPort}}}},
        {"Plugins", {ISOLAB_ORTHANC_DICOMWEB}},
        {"DicomWeb", {{"Enable", true}, {"Root", "/dicom-web/"}}},
        {"SaveJobs", false},
        {"StorageCompression", false},
    };
    const fs::path configPath = m_dir / "orthanc.json";
    std::ofstream(configPath) << config.dump(2);
    const std::string log = (m_dir / "orthanc.log").string();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::string program = ISOLAB_ORTHANC, config_arg = configPath.string();
    char* argv[] = {program.data(), config_arg.data(), nullptr};
    pid_t pid = -1;
    const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) {
        m_error = "cannot start " + program + " (install it with scripts/setup)";
        return;
    }
    m_pid = pid;
    // Orthanc answers within a second or two; 60 s before giving up (never a hang).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
        int status = 0;
        if (::waitpid(m_pid, &status, WNOHANG) == m_pid) {
            m_pid = -1;
            m_error = "Orthanc exited at start: " + readFile(log);
            return;
        }
        if (httpRequest("http://127.0.0.1:" + std::to_string(m_httpPort) + "/system").status == 200) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    kill();
    m_error = "Orthanc did not answer within 60 s: " + readFile(log);
}

OrthancServer::~OrthancServer() {
    if (m_pid <= 0) return;
    ::kill(m_pid, SIGTERM);
    for (int i = 0; i < 100; ++i) {
        if (::waitpid(m_pid, nullptr, WNOHANG) == m_pid) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    kill();
}

void OrthancServer::kill() {
    if (m_pid <= 0) return;
    ::kill(m_pid, SIGKILL);
    ::waitpid(m_pid, nullptr, 0);
    m_pid = -1;
}

volume::DicomNode OrthancServer::node(const std::string& callingAeTitle) const {
    return {"127.0.0.1", m_dicomPort, m_options.aeTitle, callingAeTitle};
}

std::string OrthancServer::dicomWebUrl() const { return "http://127.0.0.1:" + std::to_string(m_httpPort) + "/dicom-web"; }

bool OrthancServer::upload(const fs::path& folder, std::string& error) const {
    for (const auto& entry : fs::recursive_directory_iterator(folder)) {
        if (!entry.is_regular_file()) continue;
        const std::string body = readFile(entry.path());
        const auto reply = httpRequest("http://127.0.0.1:" + std::to_string(m_httpPort) + "/instances", &body);
        if (reply.status != 200) {
            error = entry.path().string() + ": HTTP " + std::to_string(reply.status) + " " + reply.body;
            return false;
        }
    }
    return true;
}

int OrthancServer::instanceCount() const {
    const auto reply = httpRequest("http://127.0.0.1:" + std::to_string(m_httpPort) + "/statistics");
    const json j = json::parse(reply.body, nullptr, false);
    return j.is_object() && j.contains("CountInstances") ? j["CountInstances"].get<int>() : -1;
}

}  // namespace isolab::test
