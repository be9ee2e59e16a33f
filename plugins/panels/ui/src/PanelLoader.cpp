// Loading plugins' ui modules (<name>.ui.so), and the synchronous panel host.
#include <dlfcn.h>

#include <exception>
#include <system_error>

#include "isolab/plugin/ui/PanelFactory.h"

namespace isolab::plugin {

namespace fs = std::filesystem;

Result<std::map<std::string, Value>> SynchronousPanelHost::run(const std::string& algorithmId, const ParameterValues& values) {
    using R = Result<std::map<std::string, Value>>;
    const Algorithm* algorithm = m_registry.algorithm(algorithmId);
    if (!algorithm) return R::failure("no algorithm '" + algorithmId + "' is loaded");
    Context context({}, scene(), &m_registry);
    auto result = runAlgorithm(*algorithm, values, context);
    if (!result) return R::failureFrom(result);
    if (result->command && m_undo)
        if (auto ok = m_undo->push(std::move(result->command)); !ok) return R::failureFrom(ok);
    return R(std::move(result->report), result.diagnostics());
}

PanelRegistry::~PanelRegistry() {
    m_factories.clear();
    for (auto it = m_handles.rbegin(); it != m_handles.rend(); ++it) dlclose(*it);
}

void PanelRegistry::load(const PluginHost& host) {
    for (const auto& plugin : host.loaded()) {
        fs::path ui = plugin.path;
        ui.replace_extension(".ui.so");
        std::error_code ec;
        if (fs::exists(ui, ec)) loadModule(ui);
    }
}

bool PanelRegistry::loadModule(const fs::path& file) {
    auto fail = [&](std::string reason, std::string name = {}) {
        m_failed.push_back({file, std::move(name), std::move(reason)});
        return false;
    };
    dlerror();
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* e = dlerror();
        return fail(std::string("cannot load: ") + (e ? e : "unknown error"));
    }
    using EntryFn = const IsolabPluginUiInfo* (*)();
    auto entry = reinterpret_cast<EntryFn>(dlsym(handle, ISOLAB_PLUGIN_UI_ENTRY_SYMBOL));
    const IsolabPluginUiInfo* info = entry ? entry() : nullptr;
    if (!info) {
        dlclose(handle);
        return fail("not an Isolab ui module: no " ISOLAB_PLUGIN_UI_ENTRY_SYMBOL "()");
    }
    if (info->apiVersionMajor != kApiVersionMajor || info->apiVersionMinor > kApiVersionMinor) {
        dlclose(handle);
        return fail("built for plugin API " + apiVersionText(info->apiVersionMajor, info->apiVersionMinor) +
                    ", but this Isolab provides API " + apiVersionText(kApiVersionMajor, kApiVersionMinor));
    }
    const std::string name = info->pluginName ? info->pluginName : "";
    m_handles.push_back(handle);
    UiRegistrar registrar;
    try {
        if (info->registerUi) info->registerUi(registrar);
    } catch (const std::exception& e) {
        return fail(std::string("registration failed: ") + e.what(), name);
    } catch (...) {
        return fail("registration failed with an unknown exception", name);
    }
    for (auto& f : registrar.factories())
        if (f) m_factories.push_back(std::move(f));
    return true;
}

const PanelFactory* PanelRegistry::factoryFor(const std::string& algorithmId) const {
    for (const auto& f : m_factories)
        if (f->algorithmId() == algorithmId) return f.get();
    return nullptr;
}

}  // namespace isolab::plugin
