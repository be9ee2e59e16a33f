#include "PatientInfo.h"

#include <algorithm>
#include <cctype>

namespace isolab::app {

namespace {

std::string tag(const LoadedData& data, const char* key) {
    const auto& metadata = data.loaded.volume.metadata;
    const auto it = metadata.find(key);
    return it == metadata.end() ? std::string() : it->second;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

/// Replaces every case-insensitive occurrence of needle in text.
void replaceAll(std::string& text, const std::string& needle, const std::string& with) {
    if (needle.empty()) return;
    const std::string n = lower(needle);
    std::string l = lower(text);
    for (std::size_t at = l.find(n); at != std::string::npos; at = l.find(n, at + with.size())) {
        text.replace(at, needle.size(), with);
        l.replace(at, needle.size(), with);
    }
}

/// DICOM DA "20240131" as "2024-01-31"; other text as it is.
std::string date(const std::string& da) {
    if (da.size() == 8 && std::all_of(da.begin(), da.end(), [](unsigned char c) { return std::isdigit(c); }))
        return da.substr(0, 4) + "-" + da.substr(4, 2) + "-" + da.substr(6, 2);
    return da;
}

}  // namespace

std::string redactPatient(const std::string& text, const LoadedData& data) {
    std::vector<std::string> secrets;
    const std::string name = tag(data, "PatientName");
    secrets.push_back(name);
    for (std::size_t start = 0; start <= name.size();) {
        const std::size_t end = std::min(name.find_first_of("^ ", start), name.size());
        if (end - start >= 3) secrets.push_back(name.substr(start, end - start));
        start = end + 1;
    }
    secrets.push_back(tag(data, "PatientID"));
    const std::string birth = tag(data, "PatientBirthDate");
    secrets.push_back(birth);
    secrets.push_back(date(birth));
    // Longest first, so that a whole name goes before its parts.
    std::sort(secrets.begin(), secrets.end(), [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
    std::string out = text;
    for (const auto& s : secrets) replaceAll(out, s, "***");
    return out;
}

std::vector<InfoRow> dicomInfoRows(const LoadedData& data, bool hidePatient) {
    struct Field {
        const char* group;
        const char* label;
        const char* key;
        bool identifying;
        bool isDate;
    };
    static constexpr Field kFields[] = {
        {"Patient", "Name", "PatientName", true, false},
        {"Patient", "ID", "PatientID", true, false},
        {"Patient", "Birth date", "PatientBirthDate", true, true},
        {"Patient", "Sex", "PatientSex", false, false},
        {"Study", "Description", "StudyDescription", false, false},
        {"Study", "Date", "StudyDate", false, true},
        {"Study", "Instance UID", "StudyInstanceUID", false, false},
        {"Series", "Description", "SeriesDescription", false, false},
        {"Series", "Modality", "Modality", false, false},
        {"Series", "Instance UID", "SeriesInstanceUID", false, false},
        {"Series", "Manufacturer", "Manufacturer", false, false},
        {"Series", "Slice thickness (mm)", "SliceThickness", false, false},
        {"Series", "Gantry tilt (°)", "GantryDetectorTilt", false, false},
    };
    std::vector<InfoRow> rows;
    for (const auto& f : kFields) {
        std::string value = tag(data, f.key);
        if (value.empty()) continue;
        if (f.isDate) value = date(value);
        if (hidePatient) value = f.identifying ? "hidden" : redactPatient(value, data);
        rows.push_back({f.group, f.label, value});
    }
    return rows;
}

std::string patientLine(const LoadedData& data, bool hidePatient) {
    if (hidePatient) return {};
    std::string line = tag(data, "PatientName");
    if (const auto id = tag(data, "PatientID"); !id.empty()) line += (line.empty() ? "ID " : "  ID ") + id;
    if (const auto birth = tag(data, "PatientBirthDate"); !birth.empty()) line += (line.empty() ? "born " : "  born ") + date(birth);
    return line;
}

std::string seriesLine(const LoadedData& data, bool hidePatient) {
    std::string line;
    for (const std::string& part : {tag(data, "Modality"), tag(data, "SeriesDescription"), date(tag(data, "StudyDate"))}) {
        if (part.empty()) continue;
        if (!line.empty()) line += "  ";
        line += part;
    }
    return hidePatient ? redactPatient(line, data) : line;
}

}  // namespace isolab::app
