#pragma once
/// @file Plugin.h
/// @brief The one versioned entry point of a plugin: a shared library exports
///   extern "C" const IsolabPluginInfo* isolab_plugin_entry();
/// Write it with ISOLAB_PLUGIN(...), which records the API version the plugin was compiled against:
///
///   void registerExample(isolab::plugin::Registrar& r) { r.addAlgorithm(...); }
///   ISOLAB_PLUGIN("example", "1.0.0", "The documented minimal plugin", registerExample)
///
/// The first two fields of IsolabPluginInfo stay where they are in every API version, so any host
/// can read a plugin's version and refuse it before touching anything else.

#include <cstdint>

#include "isolab/plugin/Registry.h"
#include "isolab/plugin/Version.h"

struct IsolabPluginInfo {
    std::uint32_t apiVersionMajor;  ///< kApiVersionMajor when built
    std::uint32_t apiVersionMinor;  ///< kApiVersionMinor when built
    const char* name;               ///< unique plugin name, e.g. "example" (also the prefix of its ids)
    const char* version;            ///< the plugin's own version, e.g. "1.0.0"
    const char* description;        ///< one sentence
    /// Adds the plugin's algorithms, node types, importers and exporters. May throw: the host
    /// reports the exception and skips the plugin.
    void (*registerPlugin)(isolab::plugin::Registrar& registrar);
};

/// The symbol the host looks up with dlsym.
#define ISOLAB_PLUGIN_ENTRY_SYMBOL "isolab_plugin_entry"
#define ISOLAB_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// Defines the entry point of a plugin with the current API version.
#define ISOLAB_PLUGIN(NAME, VERSION, DESCRIPTION, REGISTER_FUNCTION)                                          \
    ISOLAB_PLUGIN_EXPORT const IsolabPluginInfo* isolab_plugin_entry();                                      \
    ISOLAB_PLUGIN_EXPORT const IsolabPluginInfo* isolab_plugin_entry() {                                     \
        static const IsolabPluginInfo info{::isolab::plugin::kApiVersionMajor, ::isolab::plugin::kApiVersionMinor, \
                                           NAME, VERSION, DESCRIPTION, REGISTER_FUNCTION};                  \
        return &info;                                                                                       \
    }
