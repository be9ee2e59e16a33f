// The shared algorithm panel (AlgorithmPanel.h).
#include "isolab/spec/AlgorithmPanel.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include "isolab/plugin/ui/ParameterForm.h"

namespace isolab::spec {

using namespace plugin;

AlgorithmPanel::AlgorithmPanel(PanelHost& host, const Algorithm& algorithm, QWidget* parent)
    : QWidget(parent), m_host(host), m_algorithmId(algorithm.info().id) {
    auto* layout = new QVBoxLayout(this);
    auto* summary = new QLabel(QString::fromStdString(algorithm.info().summary), this);
    summary->setWordWrap(true);
    m_form = new ParameterForm(algorithm.parameters(), this);
    auto* buttons = new QHBoxLayout;
    auto* previewButton = new QPushButton(tr("Preview"), this);
    previewButton->setObjectName("preview");
    previewButton->setToolTip(tr("Add the result to the scene (shown in the 3D view) without writing a file"));
    auto* runButton = new QPushButton(tr("Run"), this);
    runButton->setObjectName("run");
    buttons->addWidget(previewButton);
    buttons->addWidget(runButton);
    m_status = new QLabel(this);
    m_status->setObjectName("status");
    m_status->setWordWrap(true);
    m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(summary);
    layout->addWidget(m_form);
    layout->addLayout(buttons);
    layout->addWidget(m_status);
    layout->addStretch(1);
    connect(runButton, &QPushButton::clicked, this, &AlgorithmPanel::run);
    connect(previewButton, &QPushButton::clicked, this, &AlgorithmPanel::preview);
}

void AlgorithmPanel::run() { runWith(m_form->values()); }

void AlgorithmPanel::preview() {
    ParameterValues values = m_form->values();
    values.erase("output");
    values.set("add-to-scene", true);
    runWith(std::move(values));
}

void AlgorithmPanel::runWith(ParameterValues values) {
    auto result = m_host.run(m_algorithmId, values);
    if (!result) {
        QString text;
        for (const auto& d : result.diagnostics()) text += QString::fromStdString(d.text()) + "\n";
        m_status->setText(tr("Failed:\n%1").arg(text.trimmed()));
        return;
    }
    QString text;
    for (const auto& [key, value] : *result) text += QString::fromStdString(key + ": " + formatValue(value)) + "\n";
    m_status->setText(text.trimmed());
}

QWidget* AlgorithmPanelFactory::createPanel(PanelHost& host, QWidget* parent) const {
    const Algorithm* algorithm = host.registry().algorithm(m_id);
    if (!algorithm) return nullptr;  // the compute module is not loaded
    return new AlgorithmPanel(host, *algorithm, parent);
}

}  // namespace isolab::spec
