#pragma once
/// @file BuiltinAlgorithms.h
/// @brief The volume algorithms the programs build in (no plugin file): volume.info, volume.iso,
/// volume.slice and volume.implicit, the verbs `info`, `iso`, `slice` and `implicit` of isolab-cli.
/// Each is a parameter table and a run function like any plugin's algorithm, so the command line,
/// `isolab-cli run ID`, `isolab-cli plugins` and a GUI form are all made from the same table.
///
/// Their reports have nested objects (info's geometry, iso's seconds), so each run sets the
/// context's JSON report (plugin::Context::setReportJson); the flat RunOutput::report stays empty.
/// A value the table cannot check (a memory size such as "2G") fails with plugin::parameterError,
/// a usage error to hosts. Qt- and VTK-free: libvolume, the plugin API and plugins/shared.

#include <string>
#include <vector>

#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/Registry.h"

namespace isolab::builtin {

/// The registration name of the built-ins: they join the host's own contribution ("core"), which
/// `isolab-cli plugins` lists under "builtin".
inline constexpr const char* kBuiltinOwner = "core";

/// Adds volume.info, volume.iso, volume.slice and volume.implicit to @p registrar.
void registerBuiltinAlgorithms(plugin::Registrar& registrar);

/// The verbs of those algorithms, in registration order: info, iso, slice, implicit.
std::vector<std::string> builtinVerbs();

/// isolab-cli's fixed verbs besides the built-ins' own: help, plugins, run.
std::vector<std::string> fixedCliVerbs();

/// What every program does before it loads plugins: adds the built-ins to @p host's registry as
/// kBuiltinOwner and reserves their verbs and fixedCliVerbs() (so a plugin claiming one is told it
/// is a built-in one). isolab-cli and the application both call it, so they load the same
/// plugins and offer the same algorithms.
void addBuiltinAlgorithms(plugin::PluginHost& host);

}  // namespace isolab::builtin
