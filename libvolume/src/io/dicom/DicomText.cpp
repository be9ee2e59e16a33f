#include "io/dicom/DicomText.h"

#include <array>
#include <charconv>
#include <cmath>
#include <system_error>
#include <type_traits>

namespace isolab::volume::dicom {

std::string trimmed(std::string_view s) {
    const auto isPad = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
    while (!s.empty() && isPad(s.front())) s.remove_prefix(1);
    while (!s.empty() && isPad(s.back())) s.remove_suffix(1);
    return std::string(s);
}

namespace {

/// One decimal number (DS) or integer (IS): padding trimmed, a leading '+' allowed, nothing else
/// around it; floating-point values must be finite.
template <typename T>
std::optional<T> parseDecimal(std::string_view s) {
    const std::string t = trimmed(s);
    std::string_view v = t;
    if (!v.empty() && v.front() == '+') v.remove_prefix(1);
    if (v.empty()) return std::nullopt;
    T value = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), value);
    if (ec != std::errc() || end != v.data() + v.size()) return std::nullopt;
    if constexpr (std::is_floating_point_v<T>)
        if (!std::isfinite(value)) return std::nullopt;
    return value;
}

}  // namespace

std::optional<double> parseNumber(std::string_view s) { return parseDecimal<double>(s); }

std::vector<double> parseNumbers(std::string_view s) {
    std::vector<double> values;
    while (true) {
        const auto cut = s.find('\\');
        const auto value = parseNumber(s.substr(0, cut));
        if (!value) return {};
        values.push_back(*value);
        if (cut == std::string_view::npos) break;
        s.remove_prefix(cut + 1);
    }
    return values;
}

std::optional<int64_t> parseInteger(std::string_view s) { return parseDecimal<int64_t>(s); }

std::string formatDecimal(double value) {
    if (value == 0) return "0";  // also turns -0 into 0
    std::array<char, 64> buffer{};
    auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    if (ec == std::errc() && end - buffer.data() <= 16) return std::string(buffer.data(), end);
    for (int precision = 15; precision > 0; --precision) {
        auto [e, c] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::general, precision);
        if (c == std::errc() && e - buffer.data() <= 16) return std::string(buffer.data(), e);
    }
    return "0";
}

std::string formatDecimals(const std::vector<double>& values) {
    std::string text;
    for (std::size_t n = 0; n < values.size(); ++n) {
        if (n) text += '\\';
        text += formatDecimal(values[n]);
    }
    return text;
}

std::string formatDims(int64_t columns, int64_t rows) { return std::to_string(columns) + "x" + std::to_string(rows); }

}  // namespace isolab::volume::dicom
