#include "isolab/volume/MemoryBudget.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace isolab::volume {

uint64_t availablePhysicalMemory() {
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    uint64_t valueKb = 0;
    std::string unit;
    while (meminfo >> key >> valueKb) {
        std::getline(meminfo, unit);
        if (key == "MemAvailable:") return valueKb * 1024;
    }
    return 0;
}

Result<uint64_t> parseMemorySize(std::string_view text) {
    const std::string original(text);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
    std::size_t digits = 0;
    while (digits < text.size() && (std::isdigit(static_cast<unsigned char>(text[digits])) || text[digits] == '.')) ++digits;
    if (digits == 0) return Result<uint64_t>::failure("'" + original + "' is not a memory size (examples: 2G, 512M, 1.5GiB)");
    double number = 0;
    try {
        std::size_t used = 0;
        number = std::stod(std::string(text.substr(0, digits)), &used);
        if (used != digits) throw std::invalid_argument("number");
    } catch (...) {
        return Result<uint64_t>::failure("'" + original + "' is not a memory size (examples: 2G, 512M, 1.5GiB)");
    }
    std::string unitText(text.substr(digits));
    for (auto& c : unitText) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    while (!unitText.empty() && std::isspace(static_cast<unsigned char>(unitText.front()))) unitText.erase(0, 1);
    double multiplier = 1;
    if (unitText.empty() || unitText == "B") multiplier = 1;
    else if (unitText == "K" || unitText == "KB" || unitText == "KIB") multiplier = 1024.0;
    else if (unitText == "M" || unitText == "MB" || unitText == "MIB") multiplier = 1024.0 * 1024;
    else if (unitText == "G" || unitText == "GB" || unitText == "GIB") multiplier = 1024.0 * 1024 * 1024;
    else if (unitText == "T" || unitText == "TB" || unitText == "TIB") multiplier = 1024.0 * 1024 * 1024 * 1024;
    else return Result<uint64_t>::failure("'" + original + "': unknown unit '" + unitText + "' (use K, M, G or T)");
    const double bytes = number * multiplier;
    if (!std::isfinite(bytes) || bytes < 1 || bytes > 9.0e18)
        return Result<uint64_t>::failure("'" + original + "' is not a usable memory size");
    return static_cast<uint64_t>(bytes);
}

std::string formatBytes(uint64_t bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double v = static_cast<double>(bytes);
    int u = 0;
    while (v >= 1024 && u < 6) { v /= 1024; ++u; }
    char buffer[32];
    if (u == 0) std::snprintf(buffer, sizeof buffer, "%llu B", static_cast<unsigned long long>(bytes));
    else std::snprintf(buffer, sizeof buffer, v < 10 ? "%.2f %s" : "%.1f %s", v, units[u]);
    return buffer;
}

uint64_t MemoryBudget::limit() const {
    if (bytes != 0) return bytes;
    const uint64_t available = availablePhysicalMemory();
    return available != 0 ? available : std::numeric_limits<uint64_t>::max();
}

Status MemoryBudget::check(uint64_t count, uint64_t elementBytes, const std::string& what) const {
    const uint64_t budget = limit();
    if (elementBytes != 0 && count > std::numeric_limits<uint64_t>::max() / elementBytes)
        return Status::failure(what + " would need more than 16 EiB, over the " + formatBytes(budget) + " budget");
    const uint64_t need = count * elementBytes;
    if (need > budget) {
        const char* which = bytes != 0 ? " memory budget (--max-memory)" : " of available memory";
        return Status::failure(what + " needs " + formatBytes(need) + ", over the " + formatBytes(budget) + which);
    }
    return Ok{};
}

}  // namespace isolab::volume
