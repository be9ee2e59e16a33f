#pragma once
// Private to isolab::splines_exchange. PROVISIONAL: runs the reader in process.
#include <functional>
#include <string>
#include <vector>

#include "isolab/splines/Exchange.h"

namespace isolab::splines::detail {

inline Result<std::vector<SplineShape>> runIsolated(const std::string&, const std::function<Result<std::vector<SplineShape>>()>& read) {
    return read();
}

}  // namespace isolab::splines::detail
