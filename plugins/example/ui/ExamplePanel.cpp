// The example plugin's ui module (example.ui.so): one panel for example.scale-mesh.
#include "ExamplePanel.h"

#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include "isolab/plugin/ui/ParameterForm.h"

namespace isolab::example {

using namespace plugin;

ExamplePanel::ExamplePanel(PanelHost& host, const Algorithm& algorithm, QWidget* parent)
    : QWidget(parent), m_host(host), m_algorithmId(algorithm.info().id) {
    auto* layout = new QVBoxLayout(this);
    auto* summary = new QLabel(QString::fromStdString(algorithm.info().summary), this);
    summary->setWordWrap(true);
    m_form = new ParameterForm(algorithm.parameters(), this);
    auto* runButton = new QPushButton(tr("Scale"), this);
    runButton->setObjectName("run");
    m_status = new QLabel(this);
    m_status->setObjectName("status");
    m_status->setWordWrap(true);
    m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(summary);
    layout->addWidget(m_form);
    layout->addWidget(runButton);
    layout->addWidget(m_status);
    layout->addStretch(1);
    connect(runButton, &QPushButton::clicked, this, &ExamplePanel::run);
}

void ExamplePanel::run() {
    auto result = m_host.run(m_algorithmId, m_form->values());
    if (!result) {
        QString text;
        for (const auto& d : result.diagnostics()) text += QString::fromStdString(d.text()) + "\n";
        m_status->setText(tr("Failed:\n%1").arg(text.trimmed()));
        return;
    }
    const auto& report = *result;
    auto number = [&](const char* key) {
        auto it = report.find(key);
        return it == report.end() ? QString("?") : QString::fromStdString(formatValue(it->second));
    };
    m_status->setText(tr("Wrote %1: %2 vertices, volume %3 -> %4 mm³")
                          .arg(number("output"), number("vertices"), number("volume_before_mm3"), number("volume_after_mm3")));
}

namespace {

class ExamplePanelFactory : public PanelFactory {
public:
    std::string algorithmId() const override { return "example.scale-mesh"; }
    QString title() const override { return QObject::tr("Scale mesh (example)"); }
    QWidget* createPanel(PanelHost& host, QWidget* parent) const override {
        const Algorithm* algorithm = host.registry().algorithm(algorithmId());
        if (!algorithm) return nullptr;  // the compute module is not loaded
        return new ExamplePanel(host, *algorithm, parent);
    }
};

void registerExampleUi(UiRegistrar& registrar) { registrar.addPanel(std::make_unique<ExamplePanelFactory>()); }

}  // namespace

}  // namespace isolab::example

ISOLAB_PLUGIN_UI("example", isolab::example::registerExampleUi)
