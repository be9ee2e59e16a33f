#pragma once
/// @file PatientInfo.h
/// @brief What the viewer shows about the patient, study and series of a DICOM load (the keys of
/// Volume::metadata that libvolume's DICOM reader fills), and the "hide patient details" rule: with
/// it on, no text the application shows or writes (window title, view overlays, the DICOM info
/// panel, session files, screenshots) carries the patient's name, ID or birth date.
/// Qt-free apart from the QSettings switch in Settings.h.

#include <string>
#include <vector>

#include "Document.h"

namespace isolab::app {

/// One field of the DICOM info panel.
struct InfoRow {
    std::string group;  ///< "Patient", "Study", "Series"
    std::string field;  ///< "Name", "Description", ...
    std::string value;
};

/// Patient, study and series rows for the data's metadata (empty for data without DICOM tags).
/// With hidePatient, the name, ID and birth date rows say "hidden" and every other value is
/// redacted (redactPatient).
std::vector<InfoRow> dicomInfoRows(const LoadedData& data, bool hidePatient);

/// The short patient line for the window title and the view overlay ("DOE^JOHN  ID 12345"),
/// empty when the data names no patient or when hidePatient.
std::string patientLine(const LoadedData& data, bool hidePatient);

/// The study/series line of the view overlay ("CT  Chest 1 mm  2024-01-31"), redacted when hidePatient.
std::string seriesLine(const LoadedData& data, bool hidePatient);

/// text with every occurrence of the patient's name (whole, and each ^-separated part of 3 or
/// more characters), ID and birth date replaced by "***", case-insensitively.
std::string redactPatient(const std::string& text, const LoadedData& data);

}  // namespace isolab::app
