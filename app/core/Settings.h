#pragma once
/// @file Settings.h
/// @brief What the application remembers between runs (QSettings): window/level per dataset
/// (keyed by datasetKey(), Document.h) and the recent files.

#include <QString>
#include <QStringList>

#include <optional>
#include <string>

#include "ViewerState.h"

namespace isolab::app {

std::optional<WindowLevel> rememberedWindowLevel(const std::string& datasetKey);
void rememberWindowLevel(const std::string& datasetKey, const WindowLevel& wl);

constexpr int kMaxRecentFiles = 8;
QStringList recentFiles();
/// Moves path to the front of the list (at most kMaxRecentFiles).
void addRecentFile(const QString& path);

}  // namespace isolab::app
