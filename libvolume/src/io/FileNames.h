#pragma once
/// @file FileNames.h
/// @brief Internal: the file-name tests the readers share (extensions are matched lower-case).

#include <cctype>
#include <filesystem>
#include <string>

namespace isolab::volume::detail {

/// The file name (no folder), lower-case.
inline std::string lowerName(const std::filesystem::path& p) {
    std::string s = p.filename().string();
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

inline bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace isolab::volume::detail
