#pragma once
/// @file DicomText.h
/// @brief Internal: DICOM's text values (DS, IS, CS...) read and written without the C locale (a GUI
/// may have set LC_NUMERIC to a comma locale).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace isolab::volume::dicom {

/// Without leading and trailing spaces, NULs, tabs and line ends (DICOM's padding).
std::string trimmed(std::string_view s);

/// One DS value: a finite decimal number with optional sign and exponent; nullopt otherwise.
std::optional<double> parseNumber(std::string_view s);

/// A backslash-separated DS/IS value; empty when any part does not parse.
std::vector<double> parseNumbers(std::string_view s);

/// One IS value: an integer with optional sign, nothing else (PS3.5 6.2: "1A" is not an IS).
std::optional<int64_t> parseInteger(std::string_view s);

/// A DS value: at most 16 characters, the shortest text that reads back as the same double when
/// that fits, else as many significant digits as fit.
std::string formatDecimal(double value);
std::string formatDecimals(const std::vector<double>& values);

std::string formatDims(int64_t columns, int64_t rows);

}  // namespace isolab::volume::dicom
