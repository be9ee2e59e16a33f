#pragma once
/// @file MemoryBudget.h
/// @brief The memory budget that every allocation of voxel data is checked against first.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "isolab/geom/Result.h"

namespace isolab::volume {

/// Available physical memory (MemAvailable), bytes; 0 when unknown.
uint64_t availablePhysicalMemory();

/// Parses "2G", "512M", "1.5GiB", "4096" (bytes) ... (K, M, G, T; binary multiples).
Result<uint64_t> parseMemorySize(std::string_view text);

/// "1.5 GiB" style, for messages.
std::string formatBytes(uint64_t bytes);

struct MemoryBudget {
    uint64_t bytes = 0;  ///< 0 means: the available physical memory at the time of the check

    uint64_t limit() const;
    /// Checks an allocation of count·elementBytes (with overflow check) before it is made.
    /// The message names what it is for: "dims 4096x4096x4096 int16 need 128 GiB, over the 8 GiB budget".
    Status check(uint64_t count, uint64_t elementBytes, const std::string& what) const;
};

}  // namespace isolab::volume
