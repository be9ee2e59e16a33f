// Plugin discovery and loading (dlopen, RTLD_LOCAL), with every failure recorded and skipped.
#include "isolab/plugin/PluginHost.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <system_error>

#include "isolab/plugin/Plugin.h"

namespace isolab::plugin {

namespace fs = std::filesystem;

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool isPluginFile(const fs::path& path) {
    const std::string name = path.filename().string();
    return endsWith(name, ".so") && !endsWith(name, ".ui.so") && name.front() != '.';
}

/// The folder of the running executable (/proc/self/exe), or empty.
fs::path executableFolder() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe.parent_path();
}

std::string dlerrorText() {
    const char* e = dlerror();
    return e ? e : "unknown dynamic loader error";
}

}  // namespace

std::vector<fs::path> defaultPluginSearchPath() {
    std::vector<fs::path> folders;
    if (const char* env = std::getenv("ISOLAB_PLUGIN_PATH")) {
        std::string item;
        std::istringstream in(env);
        while (std::getline(in, item, ':'))
            if (!item.empty()) folders.emplace_back(item);
    }
    if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) folders.push_back(fs::path(xdg) / "isolab" / "plugins");
    else if (const char* home = std::getenv("HOME"); home && *home)
        folders.push_back(fs::path(home) / ".local" / "share" / "isolab" / "plugins");
    if (const fs::path exe = executableFolder(); !exe.empty())
        folders.push_back((exe / ".." / "lib" / "isolab" / "plugins").lexically_normal());
    return folders;
}

PluginHost::PluginHost() {
    Registrar core("core");
    registerCore(core);
    ISOLAB_CHECK(m_registry.add(std::move(core)).ok());
}

PluginHost::~PluginHost() {
    // The registry holds objects whose code lives in the plugins: destroy them first.
    m_registry.clear();
    for (auto it = m_handles.rbegin(); it != m_handles.rend(); ++it) dlclose(*it);
}

void PluginHost::loadFolders(const std::vector<fs::path>& folders) {
    for (const auto& folder : folders) {
        m_searched.push_back(folder);
        std::error_code ec;
        if (!fs::is_directory(folder, ec)) continue;
        std::vector<fs::path> files;
        for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
            if (isPluginFile(it->path()) && !it->is_directory(ec)) files.push_back(it->path());
        if (ec) {
            m_failed.push_back({folder, "", "cannot list the plugin folder: " + ec.message()});
            continue;
        }
        std::sort(files.begin(), files.end());
        for (const auto& file : files) loadPlugin(file);
    }
}

void PluginHost::loadDefaultPlugins() {
    if (m_defaultsLoaded) return;
    m_defaultsLoaded = true;
    loadFolders(defaultPluginSearchPath());
}

const LoadedPlugin* PluginHost::findPlugin(const std::string& name) const {
    for (const auto& p : m_loaded)
        if (p.name == name) return &p;
    return nullptr;
}

bool PluginHost::loadPlugin(const fs::path& file) {
    std::error_code ec;
    const fs::path path = fs::absolute(file, ec).lexically_normal();
    auto fail = [&](std::string reason, std::string name = {}) {
        m_failed.push_back({path, std::move(name), std::move(reason)});
        return false;
    };
    for (const auto& p : m_loaded)
        if (fs::equivalent(p.path, path, ec)) return true;  // the same file twice on the path

    dlerror();
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) return fail("cannot load: " + dlerrorText());
    auto close = [&] { dlclose(handle); };

    using EntryFn = const IsolabPluginInfo* (*)();
    dlerror();
    void* symbol = dlsym(handle, ISOLAB_PLUGIN_ENTRY_SYMBOL);
    if (!symbol) {
        close();
        return fail("not an Isolab plugin: no entry point " ISOLAB_PLUGIN_ENTRY_SYMBOL "()");
    }
    const IsolabPluginInfo* info = nullptr;
    try {
        info = reinterpret_cast<EntryFn>(symbol)();
    } catch (...) {
        close();
        return fail(ISOLAB_PLUGIN_ENTRY_SYMBOL "() threw an exception");
    }
    if (!info) {
        close();
        return fail(ISOLAB_PLUGIN_ENTRY_SYMBOL "() returned no plugin information");
    }
    // Only the two version fields are read before the version is known to match.
    const std::string theirs = apiVersionText(info->apiVersionMajor, info->apiVersionMinor);
    const std::string ours = apiVersionText(kApiVersionMajor, kApiVersionMinor);
    if (info->apiVersionMajor != kApiVersionMajor) {
        close();
        return fail("built for plugin API " + theirs + ", but this Isolab provides API " + ours + " (the major versions must match)");
    }
    if (info->apiVersionMinor > kApiVersionMinor) {
        close();
        return fail("built for plugin API " + theirs + ", newer than this Isolab's API " + ours);
    }
    const std::string name = info->name ? info->name : "";
    if (name.empty() || !info->registerPlugin) {
        close();
        return fail("the plugin information has no name or no registration function");
    }
    if (const LoadedPlugin* other = findPlugin(name)) {
        close();
        return fail("a plugin named '" + name + "' is already loaded from " + other->path.string(), name);
    }
    Registrar registrar(name);
    try {
        info->registerPlugin(registrar);
    } catch (const std::exception& e) {
        // Its objects are destroyed with the registrar (while its code is still loaded); the library
        // stays open, since a plugin that threw may have left state behind that refers to its code.
        m_handles.push_back(handle);
        return fail(std::string("registration failed: ") + e.what(), name);
    } catch (...) {
        m_handles.push_back(handle);
        return fail("registration failed with an unknown exception", name);
    }
    if (auto ok = m_registry.add(std::move(registrar)); !ok) {
        m_handles.push_back(handle);
        std::string reason = "invalid registration:";
        for (const auto& d : ok.diagnostics()) reason += " " + d.message + ";";
        reason.pop_back();
        return fail(reason, name);
    }
    m_handles.push_back(handle);
    LoadedPlugin loaded;
    loaded.name = name;
    loaded.version = info->version ? info->version : "";
    loaded.description = info->description ? info->description : "";
    loaded.apiVersionMajor = info->apiVersionMajor;
    loaded.apiVersionMinor = info->apiVersionMinor;
    loaded.path = path;
    loaded.contribution = m_registry.contributionOf(name);
    m_loaded.push_back(std::move(loaded));
    return true;
}

PluginHost& sharedPluginHost() {
    static PluginHost host;
    return host;
}

std::string pluginReport(const PluginHost& host) {
    std::ostringstream s;
    s << "Isolab plugin API " << apiVersionText(kApiVersionMajor, kApiVersionMinor) << "\n\n";
    auto list = [&](const char* title, const std::vector<std::string>& items) {
        if (items.empty()) return;
        s << "  " << title << ":";
        for (const auto& i : items) s << " " << i;
        s << "\n";
    };
    s << "Loaded plugins (" << host.loaded().size() << "):\n";
    for (const auto& p : host.loaded()) {
        s << "- " << p.name << " " << p.version << " (API " << apiVersionText(p.apiVersionMajor, p.apiVersionMinor) << ")";
        if (!p.description.empty()) s << ": " << p.description;
        s << "\n  file: " << p.path.string() << "\n";
        list("verbs", p.contribution.verbs);
        list("algorithms", p.contribution.algorithms);
        list("node types", p.contribution.nodeTypes);
        list("importers", p.contribution.importers);
        list("exporters", p.contribution.exporters);
        list("renderers", p.contribution.renderers);
        list("video exporters", p.contribution.videoExporters);
    }
    if (!host.failed().empty()) {
        s << "\nSkipped (" << host.failed().size() << "):\n";
        for (const auto& f : host.failed()) s << "- " << f.path.string() << ": " << f.reason << "\n";
    }
    s << "\nSearched:";
    for (const auto& f : host.searchedFolders()) s << "\n  " << f.string();
    s << "\n";
    return s.str();
}

}  // namespace isolab::plugin
