#include "isolab/plugin/ui/PluginsDialog.h"

#include <QDialogButtonBox>
#include <QFontDatabase>
#include <QPlainTextEdit>
#include <QVBoxLayout>

#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/ui/PanelFactory.h"

namespace isolab::plugin {

PluginsDialog::PluginsDialog(const PluginHost& host, const PanelRegistry* panels, QWidget* parent) : QDialog(parent) {
    setWindowTitle(tr("Plugins"));
    std::string text = pluginReport(host);
    if (panels) {
        text += "\nPanels (" + std::to_string(panels->factories().size()) + "):\n";
        for (const auto& f : panels->factories()) text += "- " + f->title().toStdString() + " (" + f->algorithmId() + ")\n";
        for (const auto& f : panels->failed()) text += "- skipped " + f.path.string() + ": " + f.reason + "\n";
    }
    auto* view = new QPlainTextEdit(QString::fromStdString(text), this);
    view->setObjectName("pluginReport");
    view->setReadOnly(true);
    view->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(view);
    layout->addWidget(buttons);
    resize(720, 480);
}

void showPluginsDialog(QWidget* parent) {
    PluginHost& host = sharedPluginHost();
    host.loadDefaultPlugins();
    PluginsDialog dialog(host, nullptr, parent);
    dialog.exec();
}

}  // namespace isolab::plugin
