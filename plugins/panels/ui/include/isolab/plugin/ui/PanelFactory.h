#pragma once
/// @file PanelFactory.h
/// @brief The optional Qt panel of a plugin. Include only from ui/ code (it pulls in Qt).
///
/// A plugin's panels live in a second module, <name>.ui.so beside <name>.so (isolab_add_plugin's
/// UI_SOURCES), which exports
///   extern "C" const IsolabPluginUiInfo* isolab_plugin_ui_entry();
/// written with ISOLAB_PLUGIN_UI(...). Only the application loads it (loadPanelFactories), so the
/// CLI never needs Qt. A panel gathers parameter values and asks its PanelHost to run the algorithm:
/// the host does the run (progress, cancel) and applies the result's command to the undo stack.

#include <QString>
#include <QWidget>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Plugin.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/Registry.h"

namespace isolab::plugin {

/// What a panel may ask of the application.
class PanelHost {
public:
    virtual ~PanelHost() = default;
    virtual const Registry& registry() const = 0;
    /// The document, or nullptr.
    virtual const Scene* scene() const = 0;
    /// Runs an algorithm (validation included) and, on success, pushes its command to the undo
    /// stack. Returns the run's report, or its diagnostics.
    virtual Result<std::map<std::string, Value>> run(const std::string& algorithmId, const ParameterValues& values) = 0;
    /// As run(), but a failure is only returned, not shown in a dialog: live previews, which fail
    /// often while the user is still typing.
    virtual Result<std::map<std::string, Value>> runQuietly(const std::string& algorithmId, const ParameterValues& values) {
        return run(algorithmId, values);
    }
    /// A run is in progress (a panel then waits before it starts another).
    virtual bool busy() const { return false; }
};

class PanelFactory {
public:
    virtual ~PanelFactory() = default;
    /// The algorithm the panel drives ("example.scale-mesh").
    virtual std::string algorithmId() const = 0;
    /// Dock title.
    virtual QString title() const = 0;
    /// A new panel (owned by @p parent).
    virtual QWidget* createPanel(PanelHost& host, QWidget* parent) const = 0;
};

/// Handed to a ui module's registration function.
class UiRegistrar {
public:
    void addPanel(std::unique_ptr<PanelFactory> factory) { m_factories.push_back(std::move(factory)); }
    std::vector<std::unique_ptr<PanelFactory>>& factories() { return m_factories; }

private:
    std::vector<std::unique_ptr<PanelFactory>> m_factories;
};

/// A PanelHost that runs on the calling thread and applies commands to an undo stack (or drops
/// them when there is none). Enough for tests and a first integration; the application's own host
/// may run algorithms in a worker with a progress dialog instead.
class SynchronousPanelHost : public PanelHost {
public:
    explicit SynchronousPanelHost(const Registry& registry, UndoStack* undo = nullptr) : m_registry(registry), m_undo(undo) {}
    const Registry& registry() const override { return m_registry; }
    const Scene* scene() const override { return m_undo ? &m_undo->scene() : nullptr; }
    Result<std::map<std::string, Value>> run(const std::string& algorithmId, const ParameterValues& values) override;

private:
    const Registry& m_registry;
    UndoStack* m_undo;
};

/// Panel factories of the loaded plugins' ui modules, and the modules that failed.
class PanelRegistry {
public:
    PanelRegistry() = default;
    ~PanelRegistry();
    PanelRegistry(const PanelRegistry&) = delete;
    PanelRegistry& operator=(const PanelRegistry&) = delete;

    /// For each plugin loaded by @p host, loads <name>.ui.so from beside its .so when present.
    void load(const PluginHost& host);
    /// Loads one ui module (false and a failed() entry when it is skipped).
    bool loadModule(const std::filesystem::path& file);

    const std::vector<std::unique_ptr<PanelFactory>>& factories() const { return m_factories; }
    const PanelFactory* factoryFor(const std::string& algorithmId) const;
    const std::vector<FailedPlugin>& failed() const { return m_failed; }

private:
    std::vector<std::unique_ptr<PanelFactory>> m_factories;
    std::vector<FailedPlugin> m_failed;
    std::vector<void*> m_handles;
};

}  // namespace isolab::plugin

struct IsolabPluginUiInfo {
    std::uint32_t apiVersionMajor;  ///< as in IsolabPluginInfo: these two fields never move
    std::uint32_t apiVersionMinor;
    const char* pluginName;  ///< the compute module's plugin name
    void (*registerUi)(isolab::plugin::UiRegistrar& registrar);
};

#define ISOLAB_PLUGIN_UI_ENTRY_SYMBOL "isolab_plugin_ui_entry"

/// Defines the entry point of a plugin's ui module.
#define ISOLAB_PLUGIN_UI(PLUGIN_NAME, REGISTER_FUNCTION)                                                      \
    ISOLAB_PLUGIN_EXPORT const IsolabPluginUiInfo* isolab_plugin_ui_entry();                                 \
    ISOLAB_PLUGIN_EXPORT const IsolabPluginUiInfo* isolab_plugin_ui_entry() {                                \
        static const IsolabPluginUiInfo info{::isolab::plugin::kApiVersionMajor, ::isolab::plugin::kApiVersionMinor, \
                                             PLUGIN_NAME, REGISTER_FUNCTION};                                \
        return &info;                                                                                        \
    }
