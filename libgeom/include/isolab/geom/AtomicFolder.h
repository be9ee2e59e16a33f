#pragma once
/// @file AtomicFolder.h
/// @brief A set of files (a numbered frame sequence) written into a temporary folder beside the
/// target and moved in on commit(), so a failed or cancelled export leaves no new file: what the
/// AtomicFile is for one file. Folders the open made for it are removed again unless committed.

#include <filesystem>

#include "isolab/geom/Result.h"

namespace isolab {

class AtomicFolder {
public:
    explicit AtomicFolder(std::filesystem::path target);
    ~AtomicFolder();  ///< removes the temporary folder and its files unless committed
    AtomicFolder(const AtomicFolder&) = delete;
    AtomicFolder& operator=(const AtomicFolder&) = delete;

    /// Makes the temporary folder (and the target's missing parents); fails naming the target
    /// when it cannot (an unwritable folder, a file in the way).
    Status open();
    /// Where to write the files (their final names), valid after open().
    const std::filesystem::path& temporaryPath() const { return m_temp; }
    const std::filesystem::path& target() const { return m_target; }
    /// Moves every file in (the target made when missing; files of the same name there are
    /// replaced, others kept) and removes the temporary folder.
    Status commit();

private:
    std::filesystem::path m_target, m_temp;
    std::filesystem::path m_madeFrom;  ///< the outermost folder open() made, removed unless committed
    bool m_committed = false;
};

}  // namespace isolab
