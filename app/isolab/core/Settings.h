#pragma once
/// @file Settings.h
/// @brief What the application remembers between runs (QSettings): window/level per dataset
/// (keyed by datasetKey(), Document.h), the recent files, the "hide patient details" switch and
/// the memory budget.

#include <QString>
#include <QStringList>

#include <cstdint>
#include <optional>
#include <string>

#include "ViewerState.h"

namespace isolab::app {

std::optional<WindowLevel> rememberedWindowLevel(const std::string& datasetKey);
void rememberWindowLevel(const std::string& datasetKey, const WindowLevel& wl);

/// The "hide patient details" switch (PatientInfo.h); off until the user turns it on.
bool hidePatientDetails();
void setHidePatientDetails(bool hide);

/// The memory budget for volumes (Edit > Memory Budget), bytes; 0: the available physical memory
/// (volume::MemoryBudget's default). --max-memory overrides it for one run.
uint64_t rememberedMemoryBudget();
void rememberMemoryBudget(uint64_t bytes);

constexpr int kMaxRecentFiles = 8;
QStringList recentFiles();
/// Moves path to the front of the list (at most kMaxRecentFiles).
void addRecentFile(const QString& path);

}  // namespace isolab::app
