#pragma once
/// @file Settings.h
/// @brief What the application remembers between runs (QSettings): window/level per dataset
/// (keyed by datasetKey(), Document.h), the recent files and the "hide patient details" switch.

#include <QString>
#include <QStringList>

#include <optional>
#include <string>

#include "ViewerState.h"

namespace isolab::app {

std::optional<WindowLevel> rememberedWindowLevel(const std::string& datasetKey);
void rememberWindowLevel(const std::string& datasetKey, const WindowLevel& wl);

/// The "hide patient details" switch (PatientInfo.h); off until the user turns it on.
bool hidePatientDetails();
void setHidePatientDetails(bool hide);

constexpr int kMaxRecentFiles = 8;
QStringList recentFiles();
/// Moves path to the front of the list (at most kMaxRecentFiles).
void addRecentFile(const QString& path);

}  // namespace isolab::app
