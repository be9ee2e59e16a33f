#include "net/NetSupport.h"

#include <algorithm>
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

Result<StagingFolder> StagingFolder::create(const fs::path& destination) {
    std::error_code ec;
    fs::create_directories(destination, ec);
    if (ec || !fs::is_directory(destination))
        return Result<StagingFolder>::failure("cannot create the folder: " + (ec ? ec.message() : std::string("not a folder")),
                                              destination.string());
    std::random_device device;
    for (int attempt = 0; attempt < 16; ++attempt) {
        const fs::path path = destination / (".isolab-partial-" + std::to_string(device() % 1000000000u));
        if (fs::create_directory(path, ec)) return StagingFolder(destination, path);
    }
    return Result<StagingFolder>::failure("cannot create a temporary folder: " + ec.message(), destination.string());
}

StagingFolder::StagingFolder(StagingFolder&& other) noexcept
    : m_destination(std::move(other.m_destination)), m_path(std::move(other.m_path)), m_committed(other.m_committed) {
    other.m_committed = true;  // the moved-from object removes nothing
}

StagingFolder::~StagingFolder() {
    if (m_committed || m_path.empty()) return;
    std::error_code ec;
    fs::remove_all(m_path, ec);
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
