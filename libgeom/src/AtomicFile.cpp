#include "isolab/geom/AtomicFile.h"

#include <cerrno>
#include <cstring>
#include <random>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace isolab {

namespace {

std::string errnoText(int error) { return std::strerror(error); }

/// A short random suffix, so two writers in one process (or a stale file) never share a name.
std::string randomSuffix() {
    std::random_device device;
    std::uniform_int_distribution<unsigned> digit(0, 35);
    static constexpr char kAlphabet[] = "0123456789abcdefghijklmnopqrstuvwxyz";
    std::string s(8, '0');
    for (char& c : s) c = kAlphabet[digit(device)];
    return s;
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : m_target(std::move(target)) {}

AtomicFile::~AtomicFile() {
    if (m_file) {
        std::fclose(m_file);
        m_file = nullptr;
    }
    if (!m_committed && !m_temp.empty()) {
        std::error_code ec;
        std::filesystem::remove(m_temp, ec);
    }
}

Status AtomicFile::open() {
    ISOLAB_CHECK(m_file == nullptr && !m_committed);
    const std::string where = m_target.string();
    if (m_target.filename().empty()) return Status::failure("not a file name", where);

    const std::filesystem::path folder = m_target.parent_path();
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict, bug 105329) on "literal" + string&&.
    std::string stem(".");
    stem += m_target.filename().string();
    stem += ".tmp-";
    stem += std::to_string(::getpid());
    stem += '-';
    // O_EXCL: never reuse (or follow a link to) an existing file; retry on the rare name clash.
    for (int attempt = 0; attempt < 16; ++attempt) {
        const std::filesystem::path candidate = folder / (stem + randomSuffix());
        const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0) {
            if (errno == EEXIST) continue;
            return Status::failure("cannot create temporary file: " + errnoText(errno), where);
        }
        m_file = ::fdopen(fd, "wb");
        if (!m_file) {
            const int error = errno;
            ::close(fd);
            ::unlink(candidate.c_str());
            return Status::failure("cannot open temporary file: " + errnoText(error), where);
        }
        m_temp = candidate;
        m_failed = false;
        return Ok{};
    }
    return Status::failure("cannot create a unique temporary file", where);
}

bool AtomicFile::write(const void* data, std::size_t bytes) {
    if (!m_file || m_failed) return false;
    if (bytes == 0) return true;
    if (std::fwrite(data, 1, bytes, m_file) != bytes) {
        m_failed = true;
        m_error = errno ? errno : EIO;
    }
    return !m_failed;
}

Status AtomicFile::commit() {
    const std::string where = m_target.string();
    if (!m_file) return Status::failure(m_committed ? "already committed" : "file was not opened", where);

    int error = 0;
    if (m_failed || std::ferror(m_file)) error = m_error ? m_error : EIO;
    if (!error && std::fflush(m_file) != 0) error = errno;
    if (!error && ::fsync(::fileno(m_file)) != 0) error = errno;
    const int closeResult = std::fclose(m_file);
    m_file = nullptr;
    if (!error && closeResult != 0) error = errno;
    if (error) {
        m_failed = true;
        return Status::failure("write failed: " + errnoText(error), where);
    }

    std::error_code ec;
    std::filesystem::rename(m_temp, m_target, ec);
    if (ec) {
        m_failed = true;
        return Status::failure("cannot rename temporary file into place: " + ec.message(), where);
    }
    m_committed = true;
    return Ok{};
}

}  // namespace isolab
