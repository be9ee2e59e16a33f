#pragma once
/// @file MainWindowDetail.h
/// @brief Internal to the MainWindow*.cpp files: the one stderr line of the screenshot and render modes.

#include <QString>

#include <cstdio>

namespace isolab::app::detail {

inline void printErr(const QString& text) { std::fprintf(stderr, "isolab: %s\n", text.toLocal8Bit().constData()); }

}  // namespace isolab::app::detail
