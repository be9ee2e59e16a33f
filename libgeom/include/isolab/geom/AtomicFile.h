#pragma once
/// @file AtomicFile.h
/// @brief Writes a file under a temporary name in the same folder and renames it into place on
/// commit(), so readers never see a partial file and a failure leaves the old file as it was.

#include <cstdio>
#include <filesystem>
#include <string>

#include "isolab/geom/Result.h"

namespace isolab {

class AtomicFile {
public:
    explicit AtomicFile(std::filesystem::path target);
    ~AtomicFile();  ///< removes the temporary file unless committed
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    /// Opens the temporary file; fails with a message naming the target.
    Status open();
    std::FILE* stream() { return m_file; }
    const std::filesystem::path& temporaryPath() const { return m_temp; }
    const std::filesystem::path& target() const { return m_target; }
    /// Appends bytes; false once any write has failed (commit() then reports the error).
    bool write(const void* data, std::size_t bytes);
    /// Flushes, closes and renames onto the target.
    Status commit();

private:
    std::filesystem::path m_target;
    std::filesystem::path m_temp;
    std::FILE* m_file = nullptr;
    bool m_failed = false;
    int m_error = 0;  ///< errno of the first failed write, 0 if none
    bool m_committed = false;
};

}  // namespace isolab
