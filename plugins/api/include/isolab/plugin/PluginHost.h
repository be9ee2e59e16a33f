#pragma once
/// @file PluginHost.h
/// @brief Finds and loads plugins (MeshLab's plugin manager): every *.so in the plugin folders is
/// dlopen'ed with RTLD_LOCAL, its isolab_plugin_entry() called, its API version checked and its
/// registration committed. A plugin that fails (dlopen error, missing entry point, API version
/// mismatch, exception or invalid registration, duplicate name) is recorded with the reason and
/// skipped; the others load. Files named *.ui.so are the Qt companions of plugins (loaded only by the
/// application, see plugins/panels/ui) and are not loaded here.
///
/// Search path, in order (the first plugin of a name wins; later ones are reported as duplicates):
///   1. $ISOLAB_PLUGIN_PATH (colon-separated folders)
///   2. the user folder: $XDG_DATA_HOME/isolab/plugins, default ~/.local/share/isolab/plugins
///   3. the install folder: <folder of the executable>/../lib/isolab/plugins, which is
///      <prefix>/lib/isolab/plugins once installed and <build>/lib/isolab/plugins in a build tree

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "isolab/plugin/Registry.h"

namespace isolab::plugin {

struct LoadedPlugin {
    std::string name, version, description;
    std::uint32_t apiVersionMajor = 0, apiVersionMinor = 0;
    std::filesystem::path path;
    Contribution contribution;
};

struct FailedPlugin {
    std::filesystem::path path;
    std::string name;    ///< when the entry point could be read
    std::string reason;  ///< one line: why it was skipped
};

/// The folders above, those that are set (they need not exist).
std::vector<std::filesystem::path> defaultPluginSearchPath();

class PluginHost {
public:
    /// A host with the core contributions registered and no plugins loaded.
    PluginHost();
    ~PluginHost();
    PluginHost(const PluginHost&) = delete;
    PluginHost& operator=(const PluginHost&) = delete;

    /// Loads every plugin file in each folder (sorted by name; missing folders are skipped).
    void loadFolders(const std::vector<std::filesystem::path>& folders);
    /// loadFolders(defaultPluginSearchPath()), once: later calls do nothing.
    void loadDefaultPlugins();
    /// Loads one plugin file. False (and a FailedPlugin entry) when it was skipped.
    bool loadPlugin(const std::filesystem::path& file);

    Registry& registry() { return m_registry; }
    const Registry& registry() const { return m_registry; }
    const std::vector<LoadedPlugin>& loaded() const { return m_loaded; }
    const std::vector<FailedPlugin>& failed() const { return m_failed; }
    const std::vector<std::filesystem::path>& searchedFolders() const { return m_searched; }
    const LoadedPlugin* findPlugin(const std::string& name) const;

private:
    Registry m_registry;
    std::vector<LoadedPlugin> m_loaded;
    std::vector<FailedPlugin> m_failed;
    std::vector<std::filesystem::path> m_searched;
    std::vector<void*> m_handles;
    bool m_defaultsLoaded = false;
};

/// The process's host (created on first use, core registered; call loadDefaultPlugins() on it).
PluginHost& sharedPluginHost();

/// A human-readable report of the loaded and failed plugins, for Help > Plugins and logs.
std::string pluginReport(const PluginHost& host);

}  // namespace isolab::plugin
