#pragma once
/// @file PluginsDialog.h
/// @brief Help > Plugins: the loaded plugins (name, version, API version, verbs, algorithms, node
/// types, importers, exporters, panels) and those skipped, with the reason.

#include <QDialog>

namespace isolab::plugin {

class PluginHost;
class PanelRegistry;

class PluginsDialog : public QDialog {
    Q_OBJECT
public:
    /// @p panels (optional) adds the ui modules and their failures to the list.
    explicit PluginsDialog(const PluginHost& host, const PanelRegistry* panels = nullptr, QWidget* parent = nullptr);
};

/// Shows the dialog for the process's plugin host (sharedPluginHost(), default plugins loaded on
/// first use). The one call Help > Plugins needs.
void showPluginsDialog(QWidget* parent);

}  // namespace isolab::plugin
