#include "isolab/geom/AtomicFolder.h"

#include <cerrno>
#include <cstring>
#include <random>
#include <string>
#include <system_error>

#include <unistd.h>

namespace isolab {

AtomicFolder::AtomicFolder(std::filesystem::path target) : m_target(std::move(target)) {}

AtomicFolder::~AtomicFolder() {
    if (m_committed) return;
    std::error_code ec;
    if (!m_madeFrom.empty()) std::filesystem::remove_all(m_madeFrom, ec);
    else if (!m_temp.empty()) std::filesystem::remove_all(m_temp, ec);
}

Status AtomicFolder::open() {
    const std::string where = m_target.string();
    std::error_code ec;
    if (std::filesystem::exists(m_target, ec)) {
        if (!std::filesystem::is_directory(m_target, ec)) return Status::failure("is a file, not a folder", where);
        // Checked now: commit() moving the files into a read-only folder would fail after the work.
        if (::access(m_target.c_str(), W_OK) != 0) return Status::failure("cannot write into this folder: " + std::string(std::strerror(errno)), where);
    }
    std::filesystem::path parent = m_target.parent_path();
    if (parent.empty()) parent = ".";
    // The outermost missing ancestor: what a discard must take away again.
    for (std::filesystem::path p = parent; !p.empty() && !std::filesystem::exists(p, ec); p = p.parent_path()) {
        m_madeFrom = p;
        if (p == p.parent_path()) break;
    }
    std::random_device random;
    std::string name = ".";
    name += m_target.filename().string();
    name += ".partial-";
    name += std::to_string(random() % 1000000);
    m_temp = parent / name;
    std::filesystem::create_directories(m_temp, ec);
    if (ec) {
        const std::string reason = ec.message();
        if (!m_madeFrom.empty()) std::filesystem::remove_all(m_madeFrom, ec);
        m_madeFrom.clear();
        m_temp.clear();
        return Status::failure("cannot make a folder for the files in " + parent.string() + ": " + reason, where);
    }
    return Ok{};
}

Status AtomicFolder::commit() {
    const std::string where = m_target.string();
    if (m_temp.empty()) return Status::failure("the folder was not opened", where);
    std::error_code ec;
    std::filesystem::create_directories(m_target, ec);
    if (ec) return Status::failure("cannot make the folder: " + ec.message(), where);
    for (const auto& entry : std::filesystem::directory_iterator(m_temp, ec)) {
        std::filesystem::rename(entry.path(), m_target / entry.path().filename(), ec);
        if (ec) return Status::failure("cannot move " + entry.path().filename().string() + " in: " + ec.message(), where);
    }
    if (ec) return Status::failure("cannot list the written files: " + ec.message(), where);
    std::filesystem::remove(m_temp, ec);
    m_committed = true;
    return Ok{};
}

}  // namespace isolab
