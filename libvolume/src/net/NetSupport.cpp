#include "net/NetSupport.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <random>

namespace isolab::volume::net {

namespace fs = std::filesystem;

std::string endpointOf(const DicomNode& node) { return node.host + ":" + std::to_string(node.port); }

bool cancelRequested(const NetworkOptions& options) { return options.cancel && options.cancel->load(); }

bool reportProgress(const NetworkOptions& options, double fraction, const char* stage) {
    if (cancelRequested(options)) return false;
    if (options.progress && !options.progress(std::clamp(fraction, 0.0, 1.0), stage)) return false;
    return !cancelRequested(options);
}

int timeoutSecondsOf(const NetworkOptions& options) {
    return std::max(1, static_cast<int>(std::ceil(options.timeoutSeconds)));
}

std::string safeFileName(const std::string& text) {
    std::string out;
    for (char c : text)
        if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') out += c;
    if (out.empty() || out == "." || out == "..") out = "unnamed";
    return out;
}

namespace {

std::vector<std::string> splitValues(const std::string& text) {
    std::vector<std::string> out;
    std::string current;
    for (char c : text + '\\') {
        if (c != '\\') {
            current += c;
            continue;
        }
        if (!current.empty()) out.push_back(current);
        current.clear();
    }
    return out;
}

/// An IS value as a number, -1 when absent or not a number.
int countOf(const std::string& text) {
    if (text.empty()) return -1;
    try {
        return std::stoi(text);
    } catch (...) {
        return -1;
    }
}

}  // namespace

RemoteStudy studyFrom(const AttributeText& text) {
    RemoteStudy s;
    s.patientName = text(0x00100010);
    s.patientId = text(0x00100020);
    s.studyUid = text(0x0020000D);
    s.studyDate = text(0x00080020);
    s.studyDescription = text(0x00081030);
    s.accessionNumber = text(0x00080050);
    s.modalities = splitValues(text(0x00080061));
    s.seriesCount = countOf(text(0x00201206));
    s.instanceCount = countOf(text(0x00201208));
    return s;
}

RemoteSeries seriesFrom(const AttributeText& text, const std::string& studyUid) {
    RemoteSeries s;
    s.studyUid = text(0x0020000D);
    if (s.studyUid.empty()) s.studyUid = studyUid;
    s.seriesUid = text(0x0020000E);
    s.modality = text(0x00080060);
    s.seriesDescription = text(0x0008103E);
    s.seriesNumber = countOf(text(0x00200011));
    s.instanceCount = countOf(text(0x00201209));
    return s;
}

void sortStudies(std::vector<RemoteStudy>& studies) {
    std::sort(studies.begin(), studies.end(), [](const auto& a, const auto& b) { return a.studyUid < b.studyUid; });
}

void sortSeries(std::vector<RemoteSeries>& series) {
    std::sort(series.begin(), series.end(), [](const auto& a, const auto& b) {
        if (a.studyUid != b.studyUid) return a.studyUid < b.studyUid;
        return a.seriesNumber != b.seriesNumber ? a.seriesNumber < b.seriesNumber : a.seriesUid < b.seriesUid;
    });
}

namespace {

/// Staging folders .isolab-partial-PID-N whose process no longer runs (a retrieve killed by a
/// signal, e.g. Ctrl+C on isolab-cli) are removed; a running retrieve's folder is left alone.
void removeStaleStagingFolders(const fs::path& destination) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(destination, ec)) {
        const std::string name = entry.path().filename().string();
        const std::string prefix = ".isolab-partial-";
        if (name.rfind(prefix, 0) != 0 || !entry.is_directory()) continue;
        const std::size_t dash = name.find('-', prefix.size());
        if (dash == std::string::npos) continue;
        const pid_t pid = static_cast<pid_t>(std::strtol(name.substr(prefix.size(), dash - prefix.size()).c_str(), nullptr, 10));
        if (pid <= 0 || (::kill(pid, 0) != 0 && errno == ESRCH)) {
            std::error_code ignored;
            fs::remove_all(entry.path(), ignored);
        }
    }
}

}  // namespace

Result<StagingFolder> StagingFolder::create(const fs::path& destination) {
    std::error_code ec;
    const bool existed = fs::exists(destination, ec);
    fs::create_directories(destination, ec);
    if (ec || !fs::is_directory(destination))
        return Result<StagingFolder>::failure("cannot create the folder: " + (ec ? ec.message() : std::string("not a folder")),
                                              destination.string());
    removeStaleStagingFolders(destination);
    std::random_device device;
    const std::string prefix = ".isolab-partial-" + std::to_string(::getpid()) + "-";
    for (int attempt = 0; attempt < 16; ++attempt) {
        const fs::path path = destination / (prefix + std::to_string(device() % 1000000000u));
        if (fs::create_directory(path, ec)) return StagingFolder(destination, path, !existed);
    }
    return Result<StagingFolder>::failure("cannot create a temporary folder: " + ec.message(), destination.string());
}

StagingFolder::StagingFolder(StagingFolder&& other) noexcept
    : m_destination(std::move(other.m_destination)),
      m_path(std::move(other.m_path)),
      m_createdDestination(other.m_createdDestination),
      m_committed(other.m_committed) {
    other.m_committed = true;  // the moved-from object removes nothing
}

StagingFolder::~StagingFolder() {
    if (m_committed || m_path.empty()) return;
    std::error_code ec;
    fs::remove_all(m_path, ec);
    if (m_createdDestination && fs::is_empty(m_destination, ec)) fs::remove(m_destination, ec);
}

std::vector<fs::path> filesIn(const fs::path& folder) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(folder, ec))
        if (entry.is_regular_file()) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

Result<RetrievedSeries> StagingFolder::commit(const std::string& name) {
    const fs::path target = m_destination / safeFileName(name);
    std::error_code ec;
    // An existing series folder is moved aside first and removed only once the new one is in place.
    fs::path aside;
    if (fs::exists(target)) {
        aside = m_path.string() + ".old";
        fs::rename(target, aside, ec);
        if (ec) return Result<RetrievedSeries>::failure("cannot replace the existing folder: " + ec.message(), target.string());
    }
    fs::rename(m_path, target, ec);
    if (ec) {
        std::error_code ignored;
        if (!aside.empty()) fs::rename(aside, target, ignored);
        return Result<RetrievedSeries>::failure("cannot rename the retrieved series into place: " + ec.message(), target.string());
    }
    m_committed = true;
    if (!aside.empty()) fs::remove_all(aside, ec);
    return RetrievedSeries{target, filesIn(target)};
}

}  // namespace isolab::volume::net
